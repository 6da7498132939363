//! FMI 2.0 Co-Simulation export layer: the one place with `unsafe`.

pub mod decl;
pub mod model;
pub mod snapshot;

pub use model::{Model, Variables};
