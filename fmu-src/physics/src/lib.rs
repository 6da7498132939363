//! SMA wire and one-DOF finger physics, after "Modelling and Robust PID-Control of a Shape
//! Memory Alloy Actuated Haptic Finger" (paper eqs. 1–7, Tables I–II).
//!
//! Pure Rust, std only, no I/O, no allocation while stepping. Every modelling choice and
//! every correction of the paper is in docs/model.md ("Physics").
//!
//! Conventions: φ is the link angle below the horizontal in degrees at the API (radians
//! inside), positive down, as the paper plots it; θ = −φ is the paper's up-positive angle
//! used by [`statics::linearize`]. Temperatures in °C, stresses in Pa, times in s.
//!
//! ```
//! use sma_physics::{Mode, Params, Plant};
//! let mut plant = Plant::new(Params::calibrated(), Mode::Dynamic, 33.0).unwrap();
//! assert!((plant.outputs().phi_deg - 20.0).abs() < 1e-9);
//! for _ in 0..1000 {
//!     plant.advance(91.5, 1e-2).unwrap();
//! }
//! assert!((plant.outputs().phi_deg - 5.0).abs() < 1e-3);
//! ```

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod delay;
pub mod finger;
mod integrate;
pub mod kinetics;
mod model;
pub mod params;
mod plant;
pub mod report;
mod snapshot;
pub mod statics;
pub mod table1;
pub mod wire;

pub use delay::{DELAY_CAPACITY, max_jitter};
pub use kinetics::Branch;
pub use model::DT_MAX;
pub use params::{
    FIELDS, FieldInfo, FingerParams, N_FIELDS, ParamError, Params, RATE_MAX, SmaParams, WireParams,
};
pub use plant::{H_MAX, MAX_SUBSTEPS, Mode, Outputs, Plant, StepError, T_MAX, T_MIN};
pub use snapshot::{SNAPSHOT_VERSION, StateError};
