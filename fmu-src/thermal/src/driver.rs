//! The temperature-command driver: an ideal current source, limited to [0, i_max], that
//! makes the wire follow a temperature command.
//!
//! Law (written on the power i²R, because the heat balance is linear in the power, not in
//! the current):
//!
//! ```text
//! P_cmd = G_ss (T_cmd − T_amb) + G (T_cmd − T)      G_ss = h π d L,  G = m c / τ_d − G_ss
//!       = G_ss (T − T_amb) + (m c / τ_d)(T_cmd − T)  (same thing: cancel today's loss, add
//!                                                   the sensible heat for a τ_d approach)
//! P     = clamp(P_cmd, 0, i_max² R),   i = √(P / R)
//! ```
//!
//! The first term is the steady-state power of T_cmd (i_ss(T_cmd)² R), the second a
//! proportional correction on the temperature error. While P is not clipped and latent
//! heat is off, the loop is exactly first order: m c dT/dt = (m c / τ_d)(T_cmd − T), so
//! T → T_cmd as exp(−t/τ_d) with no steady error and no overshoot, for any τ_d > 0.
//!
//! Clipped, it stays monotone and settles at clamp(T_cmd, T_amb, T_ss(i_max)):
//! - P = 0 (T_cmd below T): passive cooling with the wire's own τ; the wire cannot be
//!   cooled below ambient, and the current is never negative.
//! - P = i_max² R: heating at full power towards T_ss(i_max). With e = T_cmd − T and
//!   Δ = T_ss(i_max) − T_cmd ≥ 0, de/dt ≤ −e / max(τ_d, τ e₀ / (e₀ + Δ)), so
//!   |T − T_cmd| ≤ e₀ exp(−t / max(τ_d, τ e₀ / (e₀ + Δ))) for a heating command.
//! - With latent heat the same holds with c replaced by c_eff ≥ c: slower through the
//!   transformation band, same end point.

use crate::ThermalParams;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Driver {
    /// G_ss, W/K
    conductance: f64,
    /// m c / τ_d, W/K
    pull: f64,
    /// ambient, degC
    t_ambient: f64,
    /// i_max² R, W
    p_max: f64,
}

impl Driver {
    /// Assumes `params` validated.
    pub fn new(params: &ThermalParams) -> Driver {
        Driver {
            conductance: params.conductance(),
            pull: params.thermal_mass() / params.tau_drive,
            t_ambient: params.t_ambient,
            p_max: params.i_max * params.i_max * params.resistance(),
        }
    }

    /// Joule power the source delivers at wire temperature `t` for command `t_cmd`
    /// (both degC), W.
    pub fn power(&self, t_cmd: f64, t: f64) -> f64 {
        let p = self.conductance * (t - self.t_ambient) + self.pull * (t_cmd - t);
        p.clamp(0.0, self.p_max)
    }
}
