//! Random FMI 3.0 call sequences against sma_models::pid::PidController, through the FMI 3.0 skin.
#![no_main]

sma_fmu_fuzz::fuzz_calls3!(sma_models::pid::PidController);
