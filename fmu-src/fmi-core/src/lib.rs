//! The part of the FMI export layer that does not depend on the FMI version, in safe Rust;
//! `fmi2` (FMI 2.0) and `fmi3` (FMI 3.0) are thin skins over it (each: its C ABI, its
//! exports, its function × state table, its logger implementing [`log::LogSink`]).
//!
//! - [`decl`], [`check`], [`variables!`]: the one declaration per model, its compile-time
//!   and run-time checks, the GUID (FMI 3.0's instantiation token);
//! - [`model`]: the `Model` and `Variables` traits a model implements, and its step outcomes;
//! - [`instance`]: one instance: life cycle, variable table and settability, value checks,
//!   tunables, bounded stepping ([`instance::Instance::step`]);
//! - [`state`]: the life-cycle states and which variables may be set in which;
//! - `handles`, `fmu_state`, [`snapshot`]: FMU-state handles (generation-counted slots) and
//!   checksummed, versioned snapshots;
//! - [`log`]: categories, the per-category filter and the sink the core logs to;
//! - [`boundary`]: the glue both C boundaries share (re-entrancy guard, panic text, the
//!   mapping of an outcome to a status and a log message);
//! - [`uri`]: `fmuResourceLocation` parsing.

pub mod boundary;
pub mod check;
pub mod decl;
mod fmu_state;
mod handles;
pub mod instance;
pub mod log;
pub mod model;
pub mod snapshot;
pub mod state;
pub mod uri;
#[doc(hidden)]
pub mod vars_macro;

pub use check::{check_declaration, check_model};
pub use handles::MAX_FMU_STATES;
pub use log::STANDARD_LOG_CATEGORIES;
pub use model::{Model, Variables};
