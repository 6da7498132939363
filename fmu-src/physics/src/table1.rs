//! Table I of the paper (operating points) and the blocked stress it tabulates.
//!
//! Table I's stresses are in units of 1e8 Pa (docs/model.md): the blocked recovery stress of
//! a wire held at its stress-free martensite strain ε = H0, on the major heating branch
//! (ξ = ξ_A(T), from fully martensitic) and the major cooling branch (ξ = ξ_M(T), from fully
//! austenitic).

pub use crate::kinetics::Branch;
use crate::kinetics::Kinetics;
use crate::params::Params;
use crate::wire::Constitutive;

/// Unit of Table I's stress columns, Pa.
pub const UNIT: f64 = 1e8;

/// Heating operating points: (temperature °C, blocked stress in [`UNIT`]).
pub const HEATING: [(f64, f64); 8] = [
    (33.0, -0.02),
    (67.42, 0.55),
    (70.25, 1.57),
    (73.0, 2.26),
    (76.0, 2.7),
    (78.75, 2.98),
    (81.6, 3.2),
    (91.5, 3.4),
];

/// Cooling operating points: (temperature °C, blocked stress in [`UNIT`]).
pub const COOLING: [(f64, f64); 7] = [
    (99.0, 3.34),
    (47.4, 1.78),
    (44.2, 0.84),
    (41.0, 0.33),
    (37.8, 0.176),
    (34.6, 0.08),
    (33.0, -0.002),
];

/// Blocked stress σ(ε = H0, T, ξ_branch(T)) at `t` (°C) on `branch`, Pa (not clipped).
pub fn blocked_stress(p: &Params, t: f64, branch: Branch) -> f64 {
    let c = Constitutive::new(p);
    let xi = Kinetics::new(&p.sma).branch_xi(t, branch);
    c.stress(c.transformation_strain(), t, xi)
}

/// Slope of the blocked stress along `branch` at `t` (°C), Pa/°C (tangent, includes dξ/dT).
pub fn blocked_stress_slope(p: &Params, t: f64, branch: Branch) -> f64 {
    let c = Constitutive::new(p);
    let kin = Kinetics::new(&p.sma);
    let xi = kin.branch_xi(t, branch);
    let d = c.partials(c.transformation_strain(), t, xi);
    d.d_t + d.d_xi * kin.branch_dxi_dt(t, branch)
}
