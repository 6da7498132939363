//! Every way a design can fail. Solver results are never unwrapped: each failure is one of these.

use std::fmt;

/// Why a tuning request produced no gains.
#[derive(Debug, Clone, PartialEq)]
pub enum TuneError {
    /// The request itself is malformed (dimensions, non-finite entries, Q not ⪰ 0, R not ≻ 0, ...).
    InvalidInput(String),
    /// The Riccati equation has no stabilising solution, e.g. (A, B) is not stabilisable
    /// or (A, Q) has an unobservable mode on the imaginary axis.
    Care(String),
    /// Vertex `vertex` has no stabilising LQR solution, so no common design exists: (A_i, B_i) is
    /// not stabilisable, or (Q, A_i) has an unobservable mode on the imaginary axis.
    VertexNotStabilisable { vertex: usize, reason: String },
    /// The input matrix passes through zero on the edge between two vertices (B changes sign),
    /// and the plant there, A = λA_i + (1−λ)A_j with B = 0, is not Hurwitz: the polytope contains
    /// an unstabilisable plant, so the robust LMIs are infeasible.
    InputVanishesInPolytope {
        vertices: (usize, usize),
        lambda: f64,
    },
    /// A Lyapunov equation A'X + XA + Q = 0 is singular (λ_i + λ_j = 0 for some eigenvalues of A).
    Lyapunov(String),
    /// Clarabel refused the problem data (dimension or settings error).
    SolverSetup(String),
    /// Clarabel certified the LMIs infeasible: no common P̃, Y exists (e.g. the polytope contains
    /// an unstabilisable member such as B = 0, which happens when B changes sign across vertices).
    Infeasible { status: String, iterations: u32 },
    /// Clarabel stopped without a usable answer (MaxIterations, NumericalError, InsufficientProgress,
    /// ...). `Solved` and `AlmostSolved` answers go on to the post-verification instead.
    SolverFailed { status: String, iterations: u32 },
    /// The verified LMI answer and the CARE oracle disagree on a single vertex (they must not).
    OracleMismatch { rel_diff: f64 },
    /// The solver reported success but the answer does not survive the post-verification.
    Verification(VerificationFailure),
}

/// Which post-verification check an answer failed.
#[derive(Debug, Clone, PartialEq)]
pub enum VerificationFailure {
    /// The recovered P̃ is not positive definite.
    PtildeNotPositive { min_eigenvalue: f64 },
    /// A_i − B_i K is not Hurwitz on vertex `vertex` (spectral abscissa in 1/s).
    Unstable { vertex: usize, max_real_part: f64 },
    /// The true LQR cost of K on vertex `vertex` exceeds the certified bound γ.
    CostAboveBound {
        vertex: usize,
        cost: f64,
        bound: f64,
    },
    /// The bound γ is below the unbeatable per-vertex LQR cost, so it cannot be a valid certificate.
    BoundBelowLqr {
        vertex: usize,
        bound: f64,
        lqr_cost: f64,
    },
    /// The certificate P = P̃⁻¹ does not bound the cost from x0: x0'P x0 (or trace(W P)) > γ.
    BoundNotCertified { value: f64, bound: f64 },
    /// The certificate's Lyapunov inequality fails on vertex `vertex` by more than the tolerance
    /// (residual λ_max(P̃ L_i) / λ_max(P̃ S), see verify.rs).
    CertificateViolated { vertex: usize, residual: f64 },
    /// One vertex only: the LMI optimum must equal the LQR cost; a larger γ means a false optimum.
    Suboptimal { bound: f64, lqr_cost: f64 },
}

impl fmt::Display for VerificationFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::PtildeNotPositive { min_eigenvalue } => {
                write!(
                    f,
                    "P̃ not positive definite (min eigenvalue {min_eigenvalue:e})"
                )
            }
            Self::Unstable {
                vertex,
                max_real_part,
            } => {
                write!(
                    f,
                    "vertex {vertex}: A−BK not Hurwitz (max Re λ = {max_real_part:e} 1/s)"
                )
            }
            Self::CostAboveBound {
                vertex,
                cost,
                bound,
            } => {
                write!(
                    f,
                    "vertex {vertex}: true cost {cost:e} exceeds the bound γ = {bound:e}"
                )
            }
            Self::BoundBelowLqr {
                vertex,
                bound,
                lqr_cost,
            } => write!(
                f,
                "vertex {vertex}: bound γ = {bound:e} is below that vertex's LQR cost {lqr_cost:e}"
            ),
            Self::BoundNotCertified { value, bound } => {
                write!(f, "certificate gives x0'P̃⁻¹x0 = {value:e} > γ = {bound:e}")
            }
            Self::CertificateViolated { vertex, residual } => write!(
                f,
                "vertex {vertex}: Lyapunov certificate violated (relative residual {residual:e})"
            ),
            Self::Suboptimal { bound, lqr_cost } => write!(
                f,
                "single vertex: γ = {bound:e} is not the LQR optimum {lqr_cost:e} (false optimum)"
            ),
        }
    }
}

impl fmt::Display for TuneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidInput(s) => write!(f, "invalid input: {s}"),
            Self::Care(s) => write!(f, "CARE has no stabilising solution: {s}"),
            Self::VertexNotStabilisable { vertex, reason } => {
                write!(
                    f,
                    "vertex {vertex} has no stabilising LQR solution ({reason}); no common design exists"
                )
            }
            Self::InputVanishesInPolytope {
                vertices: (i, j),
                lambda,
            } => write!(
                f,
                "B changes sign between vertices {i} and {j} (B = 0 at λ = {lambda:.4}) and that plant is not \
                 Hurwitz: the polytope contains an unstabilisable plant, the robust LMIs are infeasible"
            ),
            Self::Lyapunov(s) => write!(f, "Lyapunov equation singular: {s}"),
            Self::SolverSetup(s) => write!(f, "Clarabel setup failed: {s}"),
            Self::Infeasible { status, iterations } => {
                write!(
                    f,
                    "LMIs infeasible (Clarabel {status} after {iterations} iterations)"
                )
            }
            Self::SolverFailed { status, iterations } => {
                write!(
                    f,
                    "Clarabel gave no usable answer ({status} after {iterations} iterations)"
                )
            }
            Self::OracleMismatch { rel_diff } => {
                write!(
                    f,
                    "LMI and CARE gains differ by {rel_diff:e} on a single vertex"
                )
            }
            Self::Verification(v) => write!(f, "answer rejected by post-verification: {v}"),
        }
    }
}

impl std::error::Error for TuneError {}

impl From<VerificationFailure> for TuneError {
    fn from(v: VerificationFailure) -> Self {
        Self::Verification(v)
    }
}
