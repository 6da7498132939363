//! Quasi-static helpers for the tuner and the feed-forward: equilibrium angle, the
//! open-loop map, and the linearisation of the plant at an operating point.

use crate::kinetics::{Branch, Kinetics};
use crate::model::Model;
use crate::params::Params;

pub use crate::finger::{gravity_torque, strain};
pub use crate::kinetics::{branch_dxi_dt, branch_xi, update_xi};
pub use crate::wire::{StressPartials, stress, stress_partials};

/// Static equilibrium angle (deg below horizontal) at wire temperature `t_wire` (°C) and
/// martensite fraction `xi`: root of κ·max(σ(ε(φ), T, ξ), 0) = τ_g cos φ + τ_load.
/// `p` should be valid; otherwise the result is unspecified (never a panic).
pub fn equilibrium_phi_deg(p: &Params, t_wire: f64, xi: f64) -> f64 {
    Model::new(p).equilibrium(t_wire, xi).to_degrees()
}

/// One point of a quasi-static temperature sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepPoint {
    /// wire temperature, °C
    pub t: f64,
    /// martensite fraction after the play-rule update, dimensionless
    pub xi: f64,
    /// equilibrium angle, deg below horizontal
    pub phi_deg: f64,
}

/// Quasi-static sweep through `temps` (°C) in the given order, starting fully martensitic
/// (ξ = 1) and applying the play rule at each temperature. For an increasing list this is the
/// open-loop map along the heating branch from cold (paper Fig. 6).
pub fn open_loop_sweep(p: &Params, temps: &[f64]) -> Vec<SweepPoint> {
    let m = Model::new(p);
    let mut xi = 1.0;
    temps
        .iter()
        .map(|&t| {
            xi = m.kin.update(xi, t);
            SweepPoint {
                t,
                xi,
                phi_deg: m.equilibrium(t, xi).to_degrees(),
            }
        })
        .collect()
}

/// Linear model of the plant at an operating point, in the paper's up-positive frame
/// θ = −φ (rad): x = [δθ, δθ̇], u = δT (°C), ẋ = A·x + B·u + f.
///
/// A = [[0, 1], [−(κ·E(ξ)·δ/L_w + τ_g sin φ)/I, −c/I]],  B = [0, κ·dσ/dT/I],
/// f = [0, (κ·σ⁺ − τ_g cos φ − τ_load)/I]; dσ/dT is taken along the branch at fixed strain
/// (∂σ/∂T + ∂σ/∂ξ·dξ/dT). The tendon terms vanish where the wire is slack.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linearization {
    /// operating temperature, °C
    pub t0: f64,
    /// branch the operating point lies on
    pub branch: Branch,
    /// ξ at the operating point, dimensionless
    pub xi: f64,
    /// operating angle, deg below horizontal
    pub phi_deg: f64,
    /// wire stress at the operating point (tension only), Pa
    pub sigma: f64,
    /// dσ/dT along the branch at fixed strain, Pa/°C
    pub dsigma_dt: f64,
    /// state matrix, [[1/s]] (row 2: 1/s², 1/s)
    pub a: [[f64; 2]; 2],
    /// input vector, [0, rad/(s²·°C)]
    pub b: [f64; 2],
    /// constant term, [0, rad/s²] (zero at an equilibrium)
    pub f: [f64; 2],
}

/// Linearisation at temperature `t0` (°C) on `branch`, about the angle `phi_deg`.
pub fn linearize_at(p: &Params, t0: f64, branch: Branch, phi_deg: f64) -> Linearization {
    let m = Model::new(p);
    let kin = Kinetics::new(&p.sma);
    let xi = kin.branch_xi(t0, branch);
    let phi = phi_deg.to_radians();
    let fg = &m.finger;
    let eps = fg.strain(phi);
    let raw = m.wire.stress(eps, t0, xi);
    let d = m.wire.partials(eps, t0, xi);
    let dsigma_dt = d.d_t + d.d_xi * kin.branch_dxi_dt(t0, branch);
    let taut = if raw > 0.0 { 1.0 } else { 0.0 };
    let i = fg.inertia;
    let k = taut * fg.kappa * d.d_eps * fg.strain_per_rad + fg.tau_g * phi.sin();
    Linearization {
        t0,
        branch,
        xi,
        phi_deg,
        sigma: raw.max(0.0),
        dsigma_dt,
        a: [[0.0, 1.0], [-k / i, -fg.damping / i]],
        b: [0.0, taut * fg.kappa * dsigma_dt / i],
        f: [
            0.0,
            (fg.tendon_torque(raw) - fg.gravity_torque(phi) - fg.load) / i,
        ],
    }
}

/// Linearisation at the static equilibrium for temperature `t0` (°C) on `branch`.
pub fn linearize(p: &Params, t0: f64, branch: Branch) -> Linearization {
    let xi = branch_xi(p, t0, branch);
    linearize_at(p, t0, branch, equilibrium_phi_deg(p, t0, xi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linearisation_at_70_25_matches_the_note() {
        // The note linearises with ζ = 0.7 (the default is 1.5; only A22 depends on it).
        let mut p = Params::calibrated();
        p.finger.damping_ratio = 0.7;
        let l = linearize(&p, 70.25, Branch::Heating);
        assert!((l.phi_deg - 10.60).abs() < 0.01, "{}", l.phi_deg);
        assert!((l.a[1][0] + 5122.0).abs() < 3.0, "{:?}", l.a);
        assert!((l.a[1][1] + 75.17).abs() < 0.05, "{:?}", l.a);
        assert!((l.b[1] - 105.0).abs() < 0.5, "{:?}", l.b);
        assert!(l.f[1].abs() < 1e-9);
    }

    #[test]
    fn linearisation_predicts_a_small_temperature_change() {
        let p = Params::calibrated();
        let l = linearize(&p, 73.0, Branch::Heating);
        // static gain dθ/dT = −B/A21; compare with the equilibrium shift for +0.01 °C
        let dtheta = -l.b[1] / l.a[1][0] * 0.01;
        let xi = branch_xi(&p, 73.01, Branch::Heating);
        let dphi = (equilibrium_phi_deg(&p, 73.01, xi) - l.phi_deg).to_radians();
        assert!(
            (dtheta + dphi).abs() < 1e-3 * dphi.abs(),
            "{dtheta} vs {}",
            -dphi
        );
    }
}
