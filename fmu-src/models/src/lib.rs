//! The three FMUs' interfaces and behaviour, written against `fmi2::Model`: each module
//! declares its variables once and maps them onto the plain-Rust physics or controller.
//! Nothing here touches a pointer; the thin cdylib crates (fmu-src/SmaFinger, …) export them.

pub mod finger;
mod physics_params;
pub mod pid;
pub mod pid_model;
pub mod thermal;
pub mod units;
