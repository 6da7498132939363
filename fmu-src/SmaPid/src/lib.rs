//! SmaPid.fmu: the exported FMI 2.0 functions of `sma_models::pid`.
