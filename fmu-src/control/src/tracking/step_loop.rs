//! Test support: a step response of the tracking controller closed around the sma-physics
//! plant, Gauss-Seidel at 1 ms as the FMUs run, for the unit tests of the parts that shape a
//! move (approach.rs, caution.rs), and the start every closed-loop unit test uses (tests.rs).

use sma_physics::{Mode, Params, Plant};

use super::{Tracking, TrackingInputs, TrackingParams};
use crate::tracking_schedule::POINTS;

/// Communication step of the loop, s.
pub const H: f64 = 1e-3;

/// The calibrated finger started at rest at 32° with the wire at 23 °C (the README's loop).
pub fn nominal() -> Params {
    Params {
        phi0: 32.0,
        t_phi0: 23.0,
        ..Params::calibrated()
    }
}

/// The plant's angle every [`H`] from 0 to `stop` (s) for a step to `phi_ref` (deg), the
/// controller tuned by `params` with the nominal internal model, the plant by `plant_p`.
pub fn step_response(params: TrackingParams, plant_p: Params, phi_ref: f64, stop: f64) -> Vec<f64> {
    let mut c = Tracking::new(params, &POINTS, nominal(), 23.0, 0.0).expect("controller");
    let mut plant = Plant::new(plant_p, Mode::Dynamic, 23.0).expect("plant");
    let n = (stop / H).round() as usize;
    let mut phi = vec![plant.outputs().phi_deg];
    for k in 0..n {
        let inputs = TrackingInputs {
            phi_ref_deg: phi_ref,
            phi_deg: plant.outputs().phi_deg,
            wire_deg: f64::NAN,
        };
        let cmd = c.advance(k as f64 * H, H, inputs).expect("step");
        plant.advance(cmd, H).expect("plant step");
        phi.push(plant.outputs().phi_deg);
    }
    phi
}

/// How far the finger went past `phi_ref` while lifting (the angle falls as it lifts), deg.
pub fn overshoot(phi: &[f64], phi_ref: f64) -> f64 {
    phi.iter().map(|&p| phi_ref - p).fold(0.0, f64::max)
}

/// The time from which the finger stays within ±`band` (deg) of `phi_ref`, s.
pub fn settled_from(phi: &[f64], phi_ref: f64, band: f64) -> f64 {
    phi.iter()
        .rposition(|&p| (p - phi_ref).abs() > band)
        .map_or(0.0, |k| (k + 1) as f64 * H)
}

/// The angle at `t` (s), deg.
pub fn at(phi: &[f64], t: f64) -> f64 {
    phi[(t / H).round() as usize]
}
