//! Raw and altered bytes for fmi2DeSerializeFMUstate of sma_models::thermal::WireThermalModel.
#![no_main]

sma_fmu_fuzz::fuzz_deserialize!(sma_models::thermal::WireThermalModel);
