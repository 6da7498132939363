//! Post-verification of an answer, independent of the solver and of the scaling, in original
//! units. On every vertex: A_i − B_i K must be Hurwitz and its true LQR cost (one Lyapunov solve)
//! must not exceed the bound γ. If the LMI's P̃ is given, the certificate itself is checked too:
//! P = P̃⁻¹ must satisfy L_i = A_cl,i'P + P A_cl,i + S ⪯ 0 (S = Q + K'RK) on every vertex, which is
//! what makes γ a bound over the whole polytope, not only at the vertices, and x0'P x0 ≤ γ
//! (or trace(W P) ≤ bound). A solver's `Solved` status is not evidence; this is.

use nalgebra::DMatrix;

use crate::care::care;
use crate::design::{Objective, Vertex, Weights};
use crate::error::VerificationFailure;
use crate::lyap::{lyapunov, min_eigenvalue, spectral_abscissa, symmetrise};

/// Relative slack allowed between the true cost and the bound (the SDP is solved to ~1e-10).
pub const BOUND_REL_TOL: f64 = 1e-6;
/// Largest accepted certificate residual λ_max(P̃ L_i) / λ_max(P̃ S), a coordinate-free
/// measure: the fraction of the required cost decay that the certificate fails to deliver.
/// Solved answers measure ≤ ~5e-9 on the test problems.
pub const CERTIFICATE_TOL: f64 = 1e-6;

/// `x ≤ limit`, and false when x is NaN (every check below must fail on NaN).
pub fn at_most(x: f64, limit: f64) -> bool {
    x <= limit
}

/// The check of one vertex.
#[derive(Debug, Clone)]
pub struct VertexCheck {
    /// max Re λ(A_i − B_i K), 1/s.
    pub max_real_part: f64,
    /// True cost of K on this vertex: x0'P_K x0 (min-γ) or trace(W P_K) (trace objective).
    pub cost: f64,
    /// The same cost for this vertex's own LQR gain (a lower bound for any gain), if its CARE solves.
    pub lqr_cost: Option<f64>,
}

/// The full verification record.
#[derive(Debug, Clone)]
pub struct Verification {
    pub vertices: Vec<VertexCheck>,
    /// The certified bound γ (or trace(W X)) in original units.
    pub bound: f64,
    /// max_i cost_i.
    pub worst_cost: f64,
    /// Index of the vertex with the worst cost.
    pub worst_vertex: usize,
    /// max_i lqr_cost_i: no common gain can do better than this.
    pub lqr_lower_bound: Option<f64>,
    /// max_i of the certificate residual (None when no P̃ was given).
    pub certificate_residual: Option<f64>,
}

/// What is being verified: a gain, the bound claimed for it, and optionally the LMI's P̃.
#[derive(Debug, Clone, Copy)]
pub struct Claim<'a> {
    /// Gain (m×n), u = −K x.
    pub k: &'a DMatrix<f64>,
    /// Claimed bound γ (or trace(W X)), original units.
    pub bound: f64,
    /// P̃ = P⁻¹ of the certificate, original coordinates.
    pub ptilde: Option<&'a DMatrix<f64>>,
}

/// Certificate residual λ_max(P̃ L) / λ_max(P̃ S) on one vertex (≤ 0 when the certificate holds).
/// With P̃ = C C': eig(P̃ L) = eig(C⁻¹ N C⁻ᵀ), N = A_cl P̃ + P̃ A_cl' + P̃ S P̃, and
/// eig(P̃ S) = eig(C' S C); both symmetric.
pub fn certificate_residual(
    v: &Vertex,
    w: &Weights,
    k: &DMatrix<f64>,
    ptilde: &DMatrix<f64>,
) -> Option<f64> {
    let c = ptilde.clone().cholesky()?.l();
    let c_inv = c.clone().try_inverse()?;
    let a_cl = &v.a - &v.b * k;
    let s = &w.q + k.transpose() * &w.r * k;
    let n = &a_cl * ptilde + ptilde * a_cl.transpose() + ptilde * &s * ptilde;
    let top = symmetrise(&(&c_inv * n * c_inv.transpose()))
        .symmetric_eigenvalues()
        .max();
    let scale = symmetrise(&(c.transpose() * &s * &c))
        .symmetric_eigenvalues()
        .max();
    (scale > 0.0 && top.is_finite()).then(|| top / scale)
}

/// The cost functional x0'Px or trace(WP) of a cost matrix P.
pub fn cost_of(objective: &Objective, p: &DMatrix<f64>) -> f64 {
    match objective {
        Objective::MinGamma { x0 } => (x0.transpose() * p * x0)[(0, 0)],
        Objective::MinTrace { w } => (w * p).trace(),
    }
}

/// True cost matrix P_K of gain K on one vertex: (A−BK)'P + P(A−BK) + Q + K'RK = 0.
/// Returns (P_K, spectral abscissa); `Err(abscissa)` if A − BK is not Hurwitz.
pub fn closed_loop_cost(
    v: &Vertex,
    w: &Weights,
    k: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, f64), f64> {
    let a_cl = &v.a - &v.b * k;
    let abscissa = spectral_abscissa(&a_cl).unwrap_or(f64::NAN);
    if abscissa.is_nan() || abscissa >= 0.0 {
        return Err(abscissa);
    }
    let rhs = &w.q + k.transpose() * &w.r * k;
    lyapunov(&a_cl, &rhs)
        .map(|p| (p, abscissa))
        .map_err(|_| abscissa)
}

/// Verifies K against the bound on every vertex. With one vertex the bound must also equal the
/// LQR optimum (the single-vertex LMI is exact), which exposes false optima.
/// `lqr_costs` are the per-vertex LQR costs if already known (else they are computed here).
pub fn verify(
    vertices: &[Vertex],
    weights: &Weights,
    objective: &Objective,
    claim: Claim<'_>,
    lqr_costs: Option<&[f64]>,
) -> Result<Verification, VerificationFailure> {
    let Claim { k, bound, ptilde } = claim;
    let mut certificate: Option<f64> = None;
    if let Some(pt) = ptilde {
        let p = pt
            .clone()
            .cholesky()
            .ok_or(VerificationFailure::PtildeNotPositive {
                min_eigenvalue: min_eigenvalue(pt),
            })?
            .inverse();
        let value = cost_of(objective, &p);
        if !at_most(value, bound * (1.0 + BOUND_REL_TOL)) {
            return Err(VerificationFailure::BoundNotCertified { value, bound });
        }
        for (i, v) in vertices.iter().enumerate() {
            let r = certificate_residual(v, weights, k, pt).unwrap_or(f64::NAN);
            if !at_most(r, CERTIFICATE_TOL) {
                return Err(VerificationFailure::CertificateViolated {
                    vertex: i,
                    residual: r,
                });
            }
            certificate = Some(certificate.map_or(r, |c: f64| c.max(r)));
        }
    }
    let mut checks = Vec::with_capacity(vertices.len());
    for (i, v) in vertices.iter().enumerate() {
        let (p_k, max_real_part) =
            closed_loop_cost(v, weights, k).map_err(|s| VerificationFailure::Unstable {
                vertex: i,
                max_real_part: s,
            })?;
        let cost = cost_of(objective, &p_k);
        if !at_most(cost, bound * (1.0 + BOUND_REL_TOL)) {
            return Err(VerificationFailure::CostAboveBound {
                vertex: i,
                cost,
                bound,
            });
        }
        let lqr_cost = match lqr_costs {
            Some(c) => c.get(i).copied(),
            None => care(&v.a, &v.b, &weights.q, &weights.r)
                .ok()
                .map(|s| cost_of(objective, &s.p)),
        };
        checks.push(VertexCheck {
            max_real_part,
            cost,
            lqr_cost,
        });
    }
    let (worst_vertex, worst_cost) = checks.iter().enumerate().map(|(i, c)| (i, c.cost)).fold(
        (0, f64::NEG_INFINITY),
        |acc, x| if x.1 > acc.1 { x } else { acc },
    );
    let lqr_lower_bound = checks
        .iter()
        .map(|c| c.lqr_cost)
        .try_fold(f64::NEG_INFINITY, |acc, c| c.map(|c| acc.max(c)));
    if let (1, Some(lqr)) = (checks.len(), lqr_lower_bound)
        && bound > lqr * (1.0 + BOUND_REL_TOL)
    {
        return Err(VerificationFailure::Suboptimal {
            bound,
            lqr_cost: lqr,
        });
    }
    Ok(Verification {
        vertices: checks,
        bound,
        worst_cost,
        worst_vertex,
        lqr_lower_bound,
        certificate_residual: certificate,
    })
}
