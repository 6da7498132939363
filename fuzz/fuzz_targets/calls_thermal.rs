//! Random FMI 2.0 call sequences against sma_models::thermal::WireThermalModel.
#![no_main]

sma_fmu_fuzz::fuzz_calls!(sma_models::thermal::WireThermalModel);
