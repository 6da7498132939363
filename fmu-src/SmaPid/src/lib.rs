//! SmaPid.fmu: the exported FMI 2.0 functions of `sma_models::pid::PidController`.

fmi2::export_fmu!(sma_models::pid::PidController);
