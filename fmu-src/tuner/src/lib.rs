//! `sma-tune`: LQR-via-LMI tuning of the SMA finger PID (paper §V, eqs. 11–20).
//!
//! * [`care`]: nalgebra CARE solver (sign function + Newton–Kleinman), the oracle;
//! * [`lyap`]: Lyapunov solve and spectral abscissa;
//! * [`scaling`]: CARE-Cholesky scaling of the SDP data;
//! * [`lmi`]: factor-form LMIs (15)–(17) on Clarabel PSD cones (per-vertex or shared-quadratic);
//! * [`verify`]: stability, true cost vs γ and the Lyapunov certificate on every vertex;
//! * [`design`]: the entry points [`lmi_design`] and [`care_design`];
//! * [`linearise`]: the finger at the Table I points (eqs. 8–10, 20, corrected);
//! * [`closed_loop`]: the nonlinear Fig. 7 loop, to judge gains;
//! * [`default_design`]: the finger's default gains and why;
//! * [`gains_file`]: the PID FMU's defaults file;
//! * [`tracking_design`]: the tracking strategy's gain schedule and its file.

#![forbid(unsafe_code)]

pub mod care;
pub mod closed_loop;
pub mod default_design;
pub mod design;
pub mod error;
pub mod gains_file;
pub mod linearise;
pub mod lmi;
pub mod lyap;
pub mod scaling;
pub mod tracking_design;
pub mod verify;

pub use care::{CareSolution, care};
pub use design::{LmiDesign, LmiOptions, Objective, Vertex, Weights, care_design, lmi_design};
pub use error::{TuneError, VerificationFailure};
pub use gains_file::PidGains;
pub use lmi::{Formulation, SolverOptions};
pub use scaling::ScalingMode;
pub use verify::Verification;
