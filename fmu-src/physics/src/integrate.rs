//! Fixed-stage integration of the link over one smooth segment.
//!
//! The plant splits every `advance` interval at the delayed-input breakpoints, so the
//! temperature and ξ are constant inside a segment and the right-hand side is smooth
//! (apart from the tendon going slack). Each segment is cut into n = ⌈len / dt_max⌉ equal
//! substeps and integrated with classical RK4. Fixed stages and a step count that depends
//! only on the segment length make the result a pure function of the inputs.

use crate::model::Model;

/// Mechanical state: angle φ (rad, down positive) and rate φ̇ (rad/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MechState {
    /// φ, rad
    pub phi: f64,
    /// φ̇, rad/s
    pub omega: f64,
}

fn rhs(m: &Model, t_wire: f64, xi: f64, s: MechState) -> MechState {
    let sigma = m.stress_at(s.phi, t_wire, xi);
    MechState {
        phi: s.omega,
        omega: m.finger.acceleration(s.phi, s.omega, sigma),
    }
}

fn axpy(s: MechState, h: f64, k: MechState) -> MechState {
    MechState {
        phi: s.phi + h * k.phi,
        omega: s.omega + h * k.omega,
    }
}

/// One classical RK4 step of size `dt` (s).
pub fn rk4_step(m: &Model, t_wire: f64, xi: f64, s: MechState, dt: f64) -> MechState {
    let k1 = rhs(m, t_wire, xi, s);
    let k2 = rhs(m, t_wire, xi, axpy(s, 0.5 * dt, k1));
    let k3 = rhs(m, t_wire, xi, axpy(s, 0.5 * dt, k2));
    let k4 = rhs(m, t_wire, xi, axpy(s, dt, k3));
    MechState {
        phi: s.phi + dt / 6.0 * (k1.phi + 2.0 * k2.phi + 2.0 * k3.phi + k4.phi),
        omega: s.omega + dt / 6.0 * (k1.omega + 2.0 * k2.omega + 2.0 * k3.omega + k4.omega),
    }
}

/// Advances `s` by `len` seconds at constant wire temperature `t_wire` (°C) and fraction `xi`.
pub fn segment(m: &Model, t_wire: f64, xi: f64, s: MechState, len: f64) -> MechState {
    if len.is_nan() || len <= 0.0 {
        return s;
    }
    // The slack of 1e-6 substeps keeps round ratios round: a segment length is a difference of
    // times, e.g. 0.5 − 0.49 = 0.010000000000000009, which must give 40 substeps of 0.25 ms,
    // not 41, or the substep grid would depend on how the run is cut into calls. It covers
    // rounding of times up to ~1e6 s and lets a substep exceed dt_max by at most 1e-6·dt_max.
    let n = (len / m.dt_max - 1e-6).ceil().max(1.0);
    let dt = len / n;
    let mut s = s;
    // saturating cast; `len` is bounded by the caller's finite step
    for _ in 0..n as u64 {
        s = rk4_step(m, t_wire, xi, s, dt);
    }
    s
}
