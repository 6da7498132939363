//! SmaFinger.fmu: the exported FMI 2.0 functions of `sma_models::finger::Finger`.

fmi2::export_fmu!(sma_models::finger::Finger);
