"""sma-sweep: robustness studies of the sma-fmu loops on dask.distributed."""
