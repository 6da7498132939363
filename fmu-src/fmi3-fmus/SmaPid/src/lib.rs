//! SmaPid.fmu, FMI 3.0: every function of fmi3Functions.h for `sma_models::pid::PidController`, the same
//! `Model` impl and declaration as the FMI 2.0 SmaPid.fmu.

fmi3::export_fmu3!(sma_models::pid::PidController);
