//! The derived constants of a validated parameter set, bundled for the hot paths
//! (integrator, equilibrium solver), so nothing is recomputed per substep.

use std::f64::consts::FRAC_PI_2;

use crate::finger::Finger;
use crate::kinetics::Kinetics;
use crate::params::Params;
use crate::wire::Constitutive;

/// Upper bound on the internal substep, s. With the wire mode at ≈54–83 rad/s this keeps
/// ω·dt ≤ 0.021; communication steps of 1e-4…1e-2 s then agree to < 1e-7 rad.
pub const DT_MAX: f64 = 2.5e-4;

/// Stability margin: substeps never exceed `DT_STABILITY / λ_max` (λ_max =
/// [`Params::mechanical_rate`] bounds the eigenvalues of the linearised mechanics), so odd
/// parameter sets stay well inside RK4's stability region (|λ·dt| ≲ 2.8).
const DT_STABILITY: f64 = 0.25;

/// Derived constants of one parameter set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Model {
    /// constitutive law with the plant's pre-strain
    pub wire: Constitutive,
    /// phase kinetics
    pub kin: Kinetics,
    /// link mechanics
    pub finger: Finger,
    /// largest internal substep, s
    pub dt_max: f64,
}

impl Model {
    /// Derives the constants; `p` should be validated first (invalid sets give NaNs, not panics).
    pub fn new(p: &Params) -> Model {
        let finger = Finger::new(p);
        let lambda = p.mechanical_rate();
        let dt_max = if lambda > 0.0 {
            DT_MAX.min(DT_STABILITY / lambda)
        } else {
            DT_MAX
        };
        Model {
            wire: Constitutive::new(p),
            kin: Kinetics::new(&p.sma),
            finger,
            dt_max,
        }
    }

    /// Wire stress (Pa, not clipped) at angle `phi` (rad), temperature `t` (°C), fraction `xi`.
    pub fn stress_at(&self, phi: f64, t: f64, xi: f64) -> f64 {
        self.wire.stress(self.finger.strain(phi), t, xi)
    }

    /// Net torque lifting the link (tendons minus gravity and load), N·m.
    fn net_lift(&self, phi: f64, t: f64, xi: f64) -> f64 {
        let f = &self.finger;
        f.tendon_torque(self.stress_at(phi, t, xi)) - f.gravity_torque(phi) - f.load
    }

    /// Static equilibrium angle (rad) at temperature `t` and fraction `xi`: the root of
    /// κ·max(σ(ε(φ)), 0) = τ_g cos φ + τ_load in [−π/2, π/2].
    ///
    /// Above the slack angle the net lift is strictly increasing (validation demands a wire
    /// stiffer than gravity), so the root is unique and found by plain bisection: fixed
    /// iteration count, independent of any history, hence bit-reproducible.
    /// Returns π/2 if the tendons cannot hold the link even there, and the slack angle
    /// (or −π/2) if the load pushes the link up harder than gravity pulls it down there.
    pub fn equilibrium(&self, t: f64, xi: f64) -> f64 {
        let slack = self.finger.angle_at_strain(self.wire.free_strain(t, xi));
        let mut lo = if slack > -FRAC_PI_2 {
            slack
        } else {
            -FRAC_PI_2
        };
        let mut hi = FRAC_PI_2;
        if lo.is_nan() || lo >= hi {
            // slack beyond π/2 (or NaN input): the wire cannot reach tension
            return if lo.is_nan() { f64::NAN } else { hi };
        }
        if self.net_lift(hi, t, xi) <= 0.0 {
            return hi;
        }
        if self.net_lift(lo, t, xi) >= 0.0 {
            return lo;
        }
        for _ in 0..64 {
            let mid = 0.5 * (lo + hi);
            if !(mid > lo && mid < hi) {
                break;
            }
            if self.net_lift(mid, t, xi) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    }
}
