//! Link mechanics (paper eq. 7 with inertia kept, joint damping and tendon coupling).
//!
//! φ is the angle below the horizontal (rad, positive down):
//! I φ̈ = τ_g cos φ + τ_load − κ·max(σ, 0) − c φ̇,   I = M l²/3,  τ_g = M g l/2,  κ = n A δ,
//! with the tendon strain tied to the angle, ε(φ) = ε_h + (δ/L_w)·φ (lower link, longer wire).
//! The tendons only pull: a slack wire (σ ≤ 0) carries no force.

use crate::params::Params;

/// Precomputed mechanical constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Finger {
    /// I, kg·m²
    pub inertia: f64,
    /// τ_g, N·m
    pub tau_g: f64,
    /// κ, m³
    pub kappa: f64,
    /// c, N·m·s/rad
    pub damping: f64,
    /// ε_h, dimensionless
    pub strain_h: f64,
    /// δ/L_w, 1/rad
    pub strain_per_rad: f64,
    /// τ_load, N·m
    pub load: f64,
}

impl Finger {
    /// From a parameter set.
    pub fn new(p: &Params) -> Finger {
        Finger {
            inertia: p.inertia(),
            tau_g: p.gravity_torque_max(),
            kappa: p.tendon_gain(),
            damping: p.damping_coefficient(),
            strain_h: p.wire.strain_horizontal,
            strain_per_rad: p.strain_per_rad(),
            load: p.finger.load_torque,
        }
    }

    /// Tendon strain at angle `phi` (rad), dimensionless.
    pub fn strain(&self, phi: f64) -> f64 {
        self.strain_h + self.strain_per_rad * phi
    }

    /// Angle (rad) at which the tendon strain is `eps`.
    pub fn angle_at_strain(&self, eps: f64) -> f64 {
        (eps - self.strain_h) / self.strain_per_rad
    }

    /// Gravity torque pulling the link down at `phi` (rad), N·m.
    pub fn gravity_torque(&self, phi: f64) -> f64 {
        self.tau_g * phi.cos()
    }

    /// Torque of all tendons lifting the link at wire stress `sigma` (Pa), N·m.
    pub fn tendon_torque(&self, sigma: f64) -> f64 {
        self.kappa * sigma.max(0.0)
    }

    /// Angular acceleration φ̈ (rad/s²) at angle `phi`, rate `omega` and wire stress `sigma`.
    pub fn acceleration(&self, phi: f64, omega: f64, sigma: f64) -> f64 {
        (self.gravity_torque(phi) + self.load - self.tendon_torque(sigma) - self.damping * omega)
            / self.inertia
    }
}

/// Tendon strain at `phi_deg` (deg below horizontal) for parameter set `p`, dimensionless.
pub fn strain(p: &Params, phi_deg: f64) -> f64 {
    Finger::new(p).strain(phi_deg.to_radians())
}

/// Gravity torque pulling the link down at `phi_deg` (deg below horizontal), N·m.
pub fn gravity_torque(p: &Params, phi_deg: f64) -> f64 {
    Finger::new(p).gravity_torque(phi_deg.to_radians())
}
