//! Martensite fraction ξ and the latent heat it carries.
//!
//! ξ follows the finger's play-type rule (docs/model.md, sma-model note §1.1), so the latent
//! heat is absorbed and released exactly where the finger transforms:
//!
//! ```text
//! heating bound  ξ_A(T) = min(1, exp[k_A (A_s − T)]),      k_A = ln p / (A_s − A_f) > 0
//! cooling bound  ξ_M(T) = max(0, 1 − exp[k_M (M_s − T)]),  k_M = ln p / (M_s − M_f) < 0
//! update         ξ ← min(max(ξ, ξ_M(T)), ξ_A(T))
//! ```
//!
//! Latent heat enters through the specific enthalpy u = c T − L_h ξ (J/kg): the austenite
//! is L_h richer than the martensite. Integrating du/dt = (P_in − P_out)/m and recovering T
//! from u is the same as c_eff = c + L_h |dξ/dT| along the active bound, but it conserves
//! energy exactly, needs no heating/cooling switch, and gives no latent heat inside the
//! hysteresis loop, where ξ is frozen.

use sma_physics::kinetics::Kinetics as Play;
use sma_physics::{Branch, Params, SmaParams};

use crate::ThermalParams;

/// The finger's own play rule (sma_physics), with the slope the latent heat needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinetics {
    play: Play,
}

impl Kinetics {
    /// Assumes `params` validated (A_s < A_f, M_f < M_s, 0 < p < 1).
    pub fn new(params: &ThermalParams) -> Kinetics {
        // Only the transformation temperatures and the finish fraction enter the kinetics.
        let sma = SmaParams {
            a_s: params.a_s,
            a_f: params.a_f,
            m_s: params.m_s,
            m_f: params.m_f,
            finish_fraction: params.finish_fraction,
            ..Params::calibrated().sma
        };
        Kinetics {
            play: Play::new(&sma),
        }
    }

    /// ξ after the wire moved monotonically from the state that had `xi0` to `t` (degC),
    /// and dξ/dT there, 1/K (0 inside the loop, where ξ is frozen).
    pub fn play(&self, xi0: f64, t: f64) -> (f64, f64) {
        let xi = self.play.update(xi0, t);
        let slope = if xi < xi0.max(self.play.xi_cooling(t)) {
            self.play.branch_dxi_dt(t, Branch::Heating)
        } else if xi > xi0 {
            self.play.branch_dxi_dt(t, Branch::Cooling)
        } else {
            0.0
        };
        (xi, slope)
    }
}

/// Specific enthalpy model u = c T − L ξ, J/kg, with ξ from the play rule.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Enthalpy {
    /// J/(kg K)
    c: f64,
    /// J/kg; 0 when latent heat is off
    latent: f64,
    kinetics: Kinetics,
}

impl Enthalpy {
    pub fn new(params: &ThermalParams) -> Enthalpy {
        Enthalpy {
            c: params.heat_capacity,
            latent: if params.latent_heat_enabled {
                params.latent_heat
            } else {
                0.0
            },
            kinetics: Kinetics::new(params),
        }
    }

    pub fn kinetics(&self) -> &Kinetics {
        &self.kinetics
    }

    /// u for temperature `t` (degC) and fraction `xi`, J/kg.
    pub fn of(&self, t: f64, xi: f64) -> f64 {
        self.c * t - self.latent * xi
    }

    /// The temperature (degC) with enthalpy `u` on the path that starts at fraction `xi0`;
    /// `guess` (degC) is where Newton's method starts.
    ///
    /// u(T) is strictly increasing (slope ≥ c), and ξ ∈ [0, 1] brackets the root in
    /// [u/c, (u + L)/c]; Newton steps that leave the bracket fall back to bisection, so the
    /// kinks at A_s and at the branch switches cannot stall it.
    pub fn temperature(&self, u: f64, xi0: f64, guess: f64) -> f64 {
        if self.latent == 0.0 {
            return u / self.c;
        }
        let (mut lo, mut hi) = (u / self.c, (u + self.latent) / self.c);
        let mut t = guess.clamp(lo, hi);
        for _ in 0..200 {
            let (xi, slope) = self.kinetics.play(xi0, t);
            let f = self.c * t - self.latent * xi - u;
            if f == 0.0 {
                return t;
            }
            if f < 0.0 {
                lo = t;
            } else {
                hi = t;
            }
            let newton = t - f / (self.c - self.latent * slope);
            let next = if newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if (next - t).abs() <= 1e-14 * (1.0 + t.abs()) {
                return next;
            }
            t = next;
        }
        t
    }
}
