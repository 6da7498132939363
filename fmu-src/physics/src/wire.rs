//! Constitutive law of the wire (paper eqs. 1–3).
//!
//! σ = E(ξ)·[ε − H0·ξ − α(ξ)·(T − T_r)],  E = E_A + ξ(E_M − E_A),  α = α_A + ξ(α_M − α_A),
//! with the transformation strain ε^t = H0·ξ. H0 is the wire's detwinned pre-strain
//! ([`Params::prestrain`]), not Table II's 3.5 %, which only bounds it (docs/model.md).

use crate::params::Params;

/// Constitutive constants of one wire.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Constitutive {
    e_a: f64,
    e_m: f64,
    alpha_a: f64,
    alpha_m: f64,
    t_ref: f64,
    h: f64,
}

/// Partial derivatives of σ(ε, T, ξ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StressPartials {
    /// ∂σ/∂ε, Pa
    pub d_eps: f64,
    /// ∂σ/∂T at fixed ξ, Pa/°C
    pub d_t: f64,
    /// ∂σ/∂ξ, Pa
    pub d_xi: f64,
}

impl Constitutive {
    /// From a parameter set; the transformation strain is `p.prestrain()`.
    pub fn new(p: &Params) -> Constitutive {
        let s = &p.sma;
        Constitutive {
            e_a: s.e_a,
            e_m: s.e_m,
            alpha_a: s.alpha_a,
            alpha_m: s.alpha_m,
            t_ref: s.t_ref,
            h: p.prestrain(),
        }
    }

    /// Transformation strain H0 used in ε^t = H0·ξ, dimensionless.
    pub fn transformation_strain(&self) -> f64 {
        self.h
    }

    /// Mixed Young's modulus E(ξ), Pa (eq. 2).
    pub fn modulus(&self, xi: f64) -> f64 {
        self.e_a + xi * (self.e_m - self.e_a)
    }

    /// Mixed thermal expansion α(ξ), 1/°C (eq. 3).
    pub fn expansion(&self, xi: f64) -> f64 {
        self.alpha_a + xi * (self.alpha_m - self.alpha_a)
    }

    /// Elastic strain ε − H0 ξ − α(ξ)(T − T_r), dimensionless.
    fn elastic_strain(&self, eps: f64, t: f64, xi: f64) -> f64 {
        eps - self.h * xi - self.expansion(xi) * (t - self.t_ref)
    }

    /// Stress σ(ε, T, ξ), Pa (eq. 1); tension positive, not clipped.
    pub fn stress(&self, eps: f64, t: f64, xi: f64) -> f64 {
        self.modulus(xi) * self.elastic_strain(eps, t, xi)
    }

    /// Strain at which the wire is stress-free, dimensionless.
    pub fn free_strain(&self, t: f64, xi: f64) -> f64 {
        self.h * xi + self.expansion(xi) * (t - self.t_ref)
    }

    /// ∂σ/∂ε, ∂σ/∂T and ∂σ/∂ξ at (ε, T, ξ).
    pub fn partials(&self, eps: f64, t: f64, xi: f64) -> StressPartials {
        let e = self.modulus(xi);
        let dt = t - self.t_ref;
        StressPartials {
            d_eps: e,
            d_t: -e * self.expansion(xi),
            d_xi: (self.e_m - self.e_a) * self.elastic_strain(eps, t, xi)
                - e * (self.h + (self.alpha_m - self.alpha_a) * dt),
        }
    }
}

/// σ(ε, T, ξ) for parameter set `p`, Pa. `eps` dimensionless, `t` °C.
pub fn stress(p: &Params, eps: f64, t: f64, xi: f64) -> f64 {
    Constitutive::new(p).stress(eps, t, xi)
}

/// Partial derivatives of σ(ε, T, ξ) for parameter set `p`.
pub fn stress_partials(p: &Params, eps: f64, t: f64, xi: f64) -> StressPartials {
    Constitutive::new(p).partials(eps, t, xi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partials_match_finite_differences() {
        let c = Constitutive::new(&Params::calibrated());
        let (e, t, x) = (8e-3, 70.0, 0.4);
        let d = c.partials(e, t, x);
        let fd = |f: &dyn Fn(f64) -> f64, h: f64| (f(h) - f(-h)) / (2.0 * h);
        assert!((fd(&|h| c.stress(e + h, t, x), 1e-7) / d.d_eps - 1.0).abs() < 1e-6);
        assert!((fd(&|h| c.stress(e, t + h, x), 1e-3) / d.d_t - 1.0).abs() < 1e-6);
        assert!((fd(&|h| c.stress(e, t, x + h), 1e-6) / d.d_xi - 1.0).abs() < 1e-6);
    }
}
