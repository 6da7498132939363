//! Raw and altered bytes for fmi2DeSerializeFMUstate of sma_models::pid::PidController.
#![no_main]

sma_fmu_fuzz::fuzz_deserialize!(sma_models::pid::PidController);
