//! SmaWireThermal.fmu: the exported FMI 2.0 functions of `sma_models::thermal::WireThermalModel`.

fmi2::export_fmu!(sma_models::thermal::WireThermalModel);
