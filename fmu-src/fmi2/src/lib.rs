//! FMI 2.0 Co-Simulation export layer: the one place with `unsafe`.
//!
//! A model crate writes its variables once with [`variables!`], a `ModelDecl` naming that
//! table, and `impl Model`; a thin `cdylib` crate then says `fmi2::export_fmu!(TheModel);`.
//! This crate supplies everything between the master's C calls and the model's safe Rust:
//!
//! - [`abi`]: the FMI 2.0 C types, hand-written;
//! - [`state`]: the Co-Simulation state machine (§4.2.4) and per-state settability;
//! - [`instance`]: one instance in safe Rust: life cycle, checked get/set, DoStep;
//! - `fmu_state`: FMU-state snapshots and their versioned, checksummed bytes;
//! - `handles`: the FMU-state handles, generation-counted slots of a per-instance table;
//! - [`logging`]: the master's logger, filtered by `loggingOn` and categories;
//! - [`uri`]: `fmuResourceLocation` parsing;
//! - [`check`]: declaration checks, at compile time and at run time;
//! - `ffi` (hidden): pointer checks, `catch_unwind`, status mapping, behind [`export_fmu!`].
//!
//! No global mutable state: an instance is a heap object reached only through its
//! `fmi2Component`, so any number of instances can live in one process, each usable from any
//! thread (one call at a time per instance, as FMI requires; a concurrent second call is
//! refused with `fmi2Error`). The one process-wide value is an atomic counter that numbers
//! instances, so that an FMU-state handle of one instance is refused by another.
//!
//! Feature `test-support` (tests only, never in an FMU): the counting allocator
//! [`alloc_count`] and the hook `ffi::outstanding_fmu_states`.

// Every `unsafe` block of the project is here; each says why it is sound.
#![deny(clippy::undocumented_unsafe_blocks)]

// The layer promises that a panicking model answers fmi2Fatal instead of taking the master
// down; `catch_unwind` can only keep that promise when panics unwind.
#[cfg(panic = "abort")]
compile_error!(
    "fmi2 needs panic = \"unwind\": with panic = \"abort\" a panicking model would abort the master instead of answering fmi2Fatal (see [profile.release] in the workspace Cargo.toml)"
);

pub mod abi;
/// The counting allocator of the no-allocation tests: only with the `test-support`
/// feature, so it is never part of an FMU.
#[cfg(feature = "test-support")]
pub mod alloc_count;
pub mod check;
pub mod decl;
mod exports;
#[doc(hidden)]
pub mod ffi;
mod fmu_state;
mod handles;
pub mod instance;
pub mod logging;
pub mod model;
pub mod snapshot;
pub mod state;
pub mod uri;
#[doc(hidden)]
pub mod vars_macro;

pub use check::{check_declaration, check_model};
pub use handles::MAX_FMU_STATES;
pub use logging::STANDARD_LOG_CATEGORIES;
pub use model::{Model, Variables};
