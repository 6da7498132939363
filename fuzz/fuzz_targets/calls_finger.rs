//! Random FMI 2.0 call sequences against sma_models::finger::Finger.
#![no_main]

sma_fmu_fuzz::fuzz_calls!(sma_models::finger::Finger);
