//! Tanaka's exponential phase kinetics (paper eqs. 4–5) with hysteresis memory.
//!
//! The two exponentials are the boundaries of the major loop:
//! heating  ξ_A(T) = min(1, exp[k_A (A_s − T)]),      k_A = ln p / (A_s − A_f) > 0,
//! cooling  ξ_M(T) = max(0, 1 − exp[k_M (M_s − T)]),  k_M = ln p / (M_s − M_f) < 0.
//! The martensite fraction ξ is a state updated by the play rule
//! ξ ← min(max(ξ, ξ_M(T)), ξ_A(T)): it holds inside the loop, falls only on the heating
//! boundary and rises only on the cooling boundary. Both boundaries are continuous and
//! non-increasing in T and ξ_M ≤ ξ_A whenever M_s ≤ A_s (checked by validation), so ξ is a
//! Lipschitz-continuous function of the temperature history and stays in the major loop.

use crate::params::{Params, SmaParams};

/// Which major-loop branch a temperature refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Branch {
    /// heating from fully martensitic (ξ = 1): ξ = ξ_A(T)
    Heating,
    /// cooling from fully austenitic (ξ = 0): ξ = ξ_M(T)
    Cooling,
}

/// Precomputed kinetics constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinetics {
    a_s: f64,
    k_a: f64,
    m_s: f64,
    k_m: f64,
}

impl Kinetics {
    /// Rate constants from the material parameters.
    pub fn new(s: &SmaParams) -> Kinetics {
        let ln_p = s.finish_fraction.ln();
        Kinetics {
            a_s: s.a_s,
            k_a: ln_p / (s.a_s - s.a_f),
            m_s: s.m_s,
            k_m: ln_p / (s.m_s - s.m_f),
        }
    }

    /// Heating boundary ξ_A(T) (eq. 5, continued outside [A_s, A_f] and clipped to 1).
    pub fn xi_heating(&self, t: f64) -> f64 {
        (self.k_a * (self.a_s - t)).exp().min(1.0)
    }

    /// Cooling boundary ξ_M(T) (eq. 4, continued outside [M_f, M_s] and clipped to 0).
    pub fn xi_cooling(&self, t: f64) -> f64 {
        (1.0 - (self.k_m * (self.m_s - t)).exp()).max(0.0)
    }

    /// Play-rule update of the state ξ for a wire now at temperature `t`, °C.
    pub fn update(&self, xi: f64, t: f64) -> f64 {
        xi.max(self.xi_cooling(t)).min(self.xi_heating(t))
    }

    /// ξ on a major-loop branch at `t`, °C.
    pub fn branch_xi(&self, t: f64, branch: Branch) -> f64 {
        match branch {
            Branch::Heating => self.xi_heating(t),
            Branch::Cooling => self.xi_cooling(t),
        }
    }

    /// dξ/dT along a major-loop branch, 1/°C (0 where the branch is clipped).
    pub fn branch_dxi_dt(&self, t: f64, branch: Branch) -> f64 {
        match branch {
            Branch::Heating => {
                let e = (self.k_a * (self.a_s - t)).exp();
                if e < 1.0 { -self.k_a * e } else { 0.0 }
            }
            Branch::Cooling => {
                let e = (self.k_m * (self.m_s - t)).exp();
                if e < 1.0 { self.k_m * e } else { 0.0 }
            }
        }
    }

    /// Largest |dξ/dT| on either boundary, 1/°C: the Lipschitz constant of the play rule.
    pub fn max_slope(&self) -> f64 {
        self.k_a.abs().max(self.k_m.abs())
    }
}

/// ξ on a major-loop branch at `t` (°C) for parameter set `p`.
pub fn branch_xi(p: &Params, t: f64, branch: Branch) -> f64 {
    Kinetics::new(&p.sma).branch_xi(t, branch)
}

/// dξ/dT along a major-loop branch at `t` (°C), 1/°C.
pub fn branch_dxi_dt(p: &Params, t: f64, branch: Branch) -> f64 {
    Kinetics::new(&p.sma).branch_dxi_dt(t, branch)
}

/// Play-rule update of ξ at temperature `t` (°C) for parameter set `p`.
pub fn update_xi(p: &Params, xi: f64, t: f64) -> f64 {
    Kinetics::new(&p.sma).update(xi, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finish_points_and_rates() {
        let k = Kinetics::new(&Params::paper().sma);
        assert!((k.k_a - 0.270_89).abs() < 1e-4 && (k.k_m + 0.287_82).abs() < 1e-4);
        assert_eq!(k.xi_heating(66.0), 1.0);
        assert!((k.xi_heating(83.0) - 0.01).abs() < 1e-12);
        assert_eq!(k.xi_cooling(49.0), 0.0);
        assert!((k.xi_cooling(33.0) - 0.99).abs() < 1e-12);
    }

    #[test]
    fn slope_matches_finite_difference() {
        let k = Kinetics::new(&Params::calibrated().sma);
        for &(t, b) in &[(70.0, Branch::Heating), (40.0, Branch::Cooling)] {
            let fd = (k.branch_xi(t + 1e-6, b) - k.branch_xi(t - 1e-6, b)) / 2e-6;
            assert!((fd - k.branch_dxi_dt(t, b)).abs() < 1e-6);
        }
    }
}
