//! The finger's controllers, in plain Rust.
//!
//! - `paper`: a sampled PID with derivative filter and anti-windup (`pid`) and the
//!   feed-forward pre-compensator of the paper's Fig. 7 (`feedforward`), with the gains
//!   `sma-tune` writes to `tuned_gains`.
//! - `tracking`: the hysteresis-aware inverse on an internal copy of the finger, a Smith
//!   predictor and feedback gain-scheduled over the Table I linearisations
//!   (`tracking_schedule`, also written by `sma-tune`).
//!
//! Gains and angles follow the tuner's convention: the error is e = φ − φ_ref in rad,
//! positive when the finger hangs too low, so heating lifts it.

pub mod feedforward;
pub mod pid;
pub mod tracking;
pub mod tracking_schedule;
pub mod tuned_gains;

pub use feedforward::{FeedForward, FeedForwardError};
pub use pid::{Pid, PidError, PidParams};
pub use tracking::{Tracking, TrackingError, TrackingInputs, TrackingParams, TrackingState};
