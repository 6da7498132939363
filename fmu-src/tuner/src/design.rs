//! The tuning entry points: LQR-via-LMI on one vertex or a polytope (common P̃ and Y, the paper's
//! robust design), and the CARE oracle. Inputs in original units; every LMI answer is verified.

use std::time::Instant;

use nalgebra::{DMatrix, DVector};

use crate::care::{CareSolution, care, check_weights};
use crate::error::{TuneError, VerificationFailure};
use crate::lmi::{Formulation, ScaledLmi, ScaledObjective, SolverOptions, solve_lmi};
use crate::lyap::{min_eigenvalue, spectral_abscissa};
use crate::scaling::{Scaling, ScalingMode, psd_factor};
use crate::verify::{Claim, Verification, cost_of, verify};

/// One linear plant ẋ = A x + B u (a vertex of the polytope).
#[derive(Debug, Clone, PartialEq)]
pub struct Vertex {
    /// n×n system matrix (1/s).
    pub a: DMatrix<f64>,
    /// n×m input matrix.
    pub b: DMatrix<f64>,
}

/// LQR weights of J = ∫ x'Qx + u'Ru dt (eq. 13).
#[derive(Debug, Clone, PartialEq)]
pub struct Weights {
    /// n×n, symmetric ⪰ 0.
    pub q: DMatrix<f64>,
    /// m×m, symmetric ≻ 0.
    pub r: DMatrix<f64>,
}

/// What the LMI minimises.
#[derive(Debug, Clone, PartialEq)]
pub enum Objective {
    /// The paper's objective: min γ with (17) [[γ, x0'], [x0, P̃]] ⪰ 0, so J(x0) ≤ x0'P̃⁻¹x0 ≤ γ.
    /// On one vertex γ* = x0'P_lqr x0, but K is pinned only along the trajectory from x0
    /// (non-unique for non-cyclic x0, ~√tol otherwise).
    MinGamma { x0: DVector<f64> },
    /// min trace(W X) with [[X, I], [I, P̃]] ⪰ 0, i.e. the expected cost for E[x0 x0'] = W.
    /// With W ≻ 0 the single-vertex answer is exactly the LQR gain; W is in original units.
    MinTrace { w: DMatrix<f64> },
}

/// Options of the LMI path.
#[derive(Debug, Clone, Copy)]
pub struct LmiOptions {
    pub scaling: ScalingMode,
    pub solver: SolverOptions,
}

impl Default for LmiOptions {
    fn default() -> Self {
        Self {
            scaling: ScalingMode::CareCholesky,
            solver: SolverOptions::default(),
        }
    }
}

/// A verified LMI design.
#[derive(Debug, Clone)]
pub struct LmiDesign {
    /// Gain (m×n), u = −K x.
    pub k: DMatrix<f64>,
    /// P̃ = P⁻¹ in original coordinates.
    pub ptilde: DMatrix<f64>,
    /// Certified bound γ (or trace(W X)) in original cost units.
    pub bound: f64,
    /// The post-verification record (every vertex).
    pub verification: Verification,
    /// Clarabel iterations (of the accepted solve).
    pub iterations: u32,
    /// Clarabel's status ("Solved" or "AlmostSolved"); the verification is what counts.
    pub status: String,
    /// Formulation of the accepted solve.
    pub formulation: Formulation,
    /// Scaling actually applied.
    pub scaling: ScalingMode,
    /// Wall-clock time of the whole call (set-up, scaling CARE, solve, verification), s.
    pub wall_time: f64,
}

/// Rejects malformed requests before any numerics.
fn check_inputs(
    vertices: &[Vertex],
    weights: &Weights,
    objective: &Objective,
) -> Result<(usize, usize), TuneError> {
    let first = vertices
        .first()
        .ok_or_else(|| TuneError::InvalidInput("no vertices".into()))?;
    let (n, m) = first.b.shape();
    if n == 0 || m == 0 {
        return Err(TuneError::InvalidInput("empty B".into()));
    }
    for (i, v) in vertices.iter().enumerate() {
        if v.a.shape() != (n, n) || v.b.shape() != (n, m) {
            return Err(TuneError::InvalidInput(format!(
                "vertex {i}: A {:?}, B {:?}",
                v.a.shape(),
                v.b.shape()
            )));
        }
        if v.a.iter().chain(v.b.iter()).any(|x| !x.is_finite()) {
            return Err(TuneError::InvalidInput(format!(
                "vertex {i}: non-finite entry"
            )));
        }
    }
    check_weights(&weights.q, &weights.r, n, m)?;
    match objective {
        Objective::MinGamma { x0 } => {
            if x0.len() != n || x0.iter().any(|x| !x.is_finite()) || x0.norm() == 0.0 {
                return Err(TuneError::InvalidInput(
                    "x0 must be a finite, non-zero n-vector".into(),
                ));
            }
        }
        Objective::MinTrace { w } => {
            if w.shape() != (n, n) || w.iter().any(|x| !x.is_finite()) {
                return Err(TuneError::InvalidInput(
                    "W must be a finite n×n matrix".into(),
                ));
            }
            if (w - w.transpose()).norm() > 1e-12 * w.norm()
                || min_eigenvalue(w) < -1e-12 * w.norm()
            {
                return Err(TuneError::InvalidInput("W must be symmetric ⪰ 0".into()));
            }
        }
    }
    Ok((n, m))
}

/// LQR-via-LMI over all `vertices` with a common P̃ and Y (one vertex: nominal design).
/// Returns gains only if they pass [`verify`].
pub fn lmi_design(
    vertices: &[Vertex],
    weights: &Weights,
    objective: &Objective,
    opts: &LmiOptions,
) -> Result<LmiDesign, TuneError> {
    let started = Instant::now();
    check_inputs(vertices, weights, objective)?;
    let scaling = Scaling::compute(vertices, weights, opts.scaling);
    let problem = ScaledLmi {
        vertices: vertices.iter().map(|v| scaling.vertex(v)).collect(),
        qh: scaling.factor_q(&psd_factor(&weights.q)),
        rh: scaling.factor_r(&psd_factor(&weights.r)),
        objective: match objective {
            Objective::MinGamma { x0 } => ScaledObjective::MinGamma(scaling.initial_state(x0)),
            Objective::MinTrace { w } => ScaledObjective::MinTrace(scaling.trace_weight(w)),
        },
    };
    let lqr_costs = diagnose_polytope(vertices, weights, objective)?;
    let attempt = |formulation| -> Result<LmiDesign, TuneError> {
        let sol = solve_lmi(
            &problem,
            &SolverOptions {
                formulation,
                ..opts.solver
            },
        )?;
        let chol = sol
            .ptilde
            .clone()
            .cholesky()
            .ok_or(VerificationFailure::PtildeNotPositive {
                min_eigenvalue: min_eigenvalue(&sol.ptilde),
            })?;
        // K̂ = −Y P̃⁻¹  ⇔  K̂' = −P̃⁻¹ Y'.
        let k = scaling.gain_back(&-chol.solve(&sol.y.transpose()).transpose());
        let bound = scaling.cost_back(sol.objective_value);
        let ptilde = scaling.ptilde_back(&sol.ptilde);
        let claim = Claim {
            k: &k,
            bound,
            ptilde: Some(&ptilde),
        };
        let verification = verify(vertices, weights, objective, claim, Some(&lqr_costs))?;
        Ok(LmiDesign {
            k,
            ptilde,
            bound,
            verification,
            iterations: sol.iterations,
            status: sol.status,
            formulation,
            scaling: scaling.applied,
            wall_time: 0.0,
        })
    };
    let first = match opts.solver.formulation {
        Formulation::Auto if vertices.len() > 1 => Formulation::SharedQuadratic,
        Formulation::Auto => Formulation::PerVertex,
        f => f,
    };
    // The shared-quadratic form is ~3× faster but more often ends AlmostSolved on stiff data;
    // a rejected answer is re-solved once in the per-vertex form.
    let retry =
        opts.solver.formulation == Formulation::Auto && first == Formulation::SharedQuadratic;
    let mut design = match attempt(first) {
        Err(TuneError::Verification(_) | TuneError::SolverFailed { .. }) if retry => {
            attempt(Formulation::PerVertex)?
        }
        r => r?,
    };
    design.wall_time = started.elapsed().as_secs_f64();
    Ok(design)
}

/// Cheap checks that certify infeasibility before the SDP is attempted (an interior-point solver
/// meets these weakly infeasible problems as AlmostSolved/InsufficientProgress, not as a clean
/// certificate). Returns the per-vertex LQR costs (lower bounds for the robust cost).
fn diagnose_polytope(
    vertices: &[Vertex],
    weights: &Weights,
    objective: &Objective,
) -> Result<Vec<f64>, TuneError> {
    let mut costs = Vec::with_capacity(vertices.len());
    for (i, v) in vertices.iter().enumerate() {
        let sol = care(&v.a, &v.b, &weights.q, &weights.r).map_err(|e| {
            TuneError::VertexNotStabilisable {
                vertex: i,
                reason: e.to_string(),
            }
        })?;
        costs.push(cost_of(objective, &sol.p));
    }
    for i in 0..vertices.len() {
        for j in i + 1..vertices.len() {
            let (bi, bj) = (&vertices[i].b, &vertices[j].b);
            let d = bi - bj;
            let dd = d.norm_squared();
            if dd == 0.0 {
                continue;
            }
            // λ minimising ‖λ B_i + (1−λ) B_j‖ = ‖B_j + λ d‖.
            let lambda = (-(bj.dot(&d)) / dd).clamp(0.0, 1.0);
            let b_min = bj + &d * lambda;
            if b_min.norm() > 1e-9 * bi.norm().max(bj.norm()) {
                continue;
            }
            let a = &vertices[i].a * lambda + &vertices[j].a * (1.0 - lambda);
            if !spectral_abscissa(&a).is_some_and(|s| s < 0.0) {
                return Err(TuneError::InputVanishesInPolytope {
                    vertices: (i, j),
                    lambda,
                });
            }
        }
    }
    Ok(costs)
}

/// The CARE/LQR design of one vertex (the oracle).
pub fn care_design(vertex: &Vertex, weights: &Weights) -> Result<CareSolution, TuneError> {
    care(&vertex.a, &vertex.b, &weights.q, &weights.r)
}
