//! Lumped heat balance of one SMA wire: Joule heating in, natural convection out,
//! optionally the latent heat of the martensite/austenite transformation.
//!
//! ```text
//! m c_eff dT/dt = i² R − h A_s (T − T_amb),   m = ρ A L,  R = ρ_e L / A,  A_s = π d L
//! c_eff = c + L_h |dξ/dT|   (latent heat on; ξ from the project's play-type kinetics)
//! τ = ρ c d / (4 h)          (does not depend on L)
//! ```
//!
//! The wire is driven either by a current ([`Drive::Current`]) or by an ideal current
//! source that tracks a temperature command ([`Drive::Temperature`], see [`driver`]). That
//! second mode lets the finger's PID, whose output is a temperature, drive the wire.
//!
//! Integration (see [`wire`]): constant current without latent heat is integrated exactly;
//! everything else uses fixed RK4 substeps no longer than min(τ, τ_d)/200.

pub mod driver;
pub mod error;
pub mod kinetics;
pub mod params;
pub mod snapshot;
pub mod wire;

pub use error::ThermalError;
pub use params::ThermalParams;
pub use snapshot::STATE_LEN;
pub use wire::{Drive, ThermalOutputs, WireThermal};
