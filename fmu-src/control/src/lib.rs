//! The finger's controller, in plain Rust: a sampled PID with derivative filter and
//! anti-windup (`pid`), and the feed-forward pre-compensator of the paper's Fig. 7
//! (`feedforward`). Gains and angles follow the tuner's convention: the error is
//! e = φ − φ_ref in rad, positive when the finger hangs too low, so heating lifts it.

pub mod feedforward;
pub mod pid;
pub mod tuned_gains;

pub use feedforward::{FeedForward, FeedForwardError};
pub use pid::{Pid, PidError, PidParams};
