//! SmaWireThermal.fmu, FMI 3.0: every function of fmi3Functions.h for `sma_models::thermal::WireThermalModel`, the same
//! `Model` impl and declaration as the FMI 2.0 SmaWireThermal.fmu.

fmi3::export_fmu3!(sma_models::thermal::WireThermalModel);
