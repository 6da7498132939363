//! Fuzz drivers for the FMUs: they decode libFuzzer's bytes into FMI 2.0 calls made through
//! the exported C functions of one FMU, linked into the fuzz binary with
//! `fmi2::export_fmu!` (see [`fuzz_calls!`] and [`fuzz_deserialize!`]), and into FMI 3.0
//! calls through the FMI 3.0 skin, linked with `fmi3::export_fmu3!` ([`fuzz_calls3!`]).
//!
//! What every target asserts: each call returns a valid `fmi2Status` (OK … Fatal; these FMUs
//! never answer `fmi2Pending`), every logger call is well formed, strings an FMU hands out are
//! readable, and nothing crashes, hangs or leaks (AddressSanitizer and LeakSanitizer, on by
//! default under cargo-fuzz, catch the memory side).
//!
//! The drivers only pass what a master may legally pass as pointers: NULL or a live
//! component, NULL or arrays at least as long as the length given. Everything else is fair
//! game: unknown value references, NaN and infinities, h ≤ 0, illegal call orders, freed,
//! foreign and made-up FMU-state handles, and altered serialized states.

pub mod api;
pub mod api3;
pub mod calls;
pub mod calls3;
pub mod deserialize;
pub mod input;
pub mod logger;
pub mod memory;
pub mod values;

use fmi2::abi::{fmi2Fatal, fmi2OK, fmi2Status};

/// Panics unless `s` is one of the statuses an FMU may return here (OK … Fatal).
#[track_caller]
pub fn check(function: &str, s: fmi2Status) -> fmi2Status {
    assert!(
        (fmi2OK..=fmi2Fatal).contains(&s),
        "{function} returned {s}, not a valid fmi2Status"
    );
    s
}
