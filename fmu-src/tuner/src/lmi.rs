//! Assembly and solution of the factor-form LQR LMIs (paper eqs. 15–17) on Clarabel's PSD cones.
//!
//! Decision vector x = [P̃ (upper triangle, column-major), Y (m×n, column-major), Z, γ | X].
//! Constraints, each written F(x) = F0 + Σ x_j F_j ⪰ 0 and passed as A = −[svec F_j], b = svec F0:
//! * per vertex, the factor form of (15) (Schur-equivalent, valid for singular Q):
//!   −[[ÂP̃ + P̃Â' + B̂Y + Y'B̂', P̃Q̂h, Y'R̂h], [Q̂h'P̃, −I, 0], [R̂h'Y, 0, −I]] ⪰ 0,
//!   or its shared-quadratic equivalent (see [`Formulation`]);
//! * (16) as P̃ − εI ⪰ 0;
//! * the objective block: (17) [[γ, ẑ0'], [ẑ0, P̃]] ⪰ 0 with cost γ, or [[X, I], [I, P̃]] ⪰ 0
//!   (X ⪰ P̃⁻¹) with cost trace(Ŵ X).
//!
//! Everything here is in the scaled coordinates of `scaling.rs`; the gain is K̂ = −Y P̃⁻¹.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{DMatrix, DVector};

use crate::TuneError;

/// The objective in scaled coordinates.
#[derive(Debug, Clone)]
pub enum ScaledObjective {
    /// min γ s.t. [[γ, ẑ0'], [ẑ0, P̃]] ⪰ 0.
    MinGamma(DVector<f64>),
    /// min trace(Ŵ X) s.t. [[X, I], [I, P̃]] ⪰ 0.
    MinTrace(DMatrix<f64>),
}

/// One scaled LMI problem: vertices (Â_i, B̂_i), factors Q̂h Q̂h' = Q̂ and R̂h R̂h' = R̂, objective.
#[derive(Debug, Clone)]
pub struct ScaledLmi {
    pub vertices: Vec<(DMatrix<f64>, DMatrix<f64>)>,
    pub qh: DMatrix<f64>,
    pub rh: DMatrix<f64>,
    pub objective: ScaledObjective,
}

/// Interior-point settings.
#[derive(Debug, Clone, Copy)]
pub struct SolverOptions {
    /// tol_gap_abs = tol_gap_rel = tol_feas (1e-10; 1e-12 ends AlmostSolved).
    pub tol: f64,
    /// Iteration limit.
    pub max_iter: u32,
    /// ε in P̃ ⪰ εI (scaled units; the scaled nominal P̃ is I).
    pub ptilde_floor: f64,
    /// How the vertex LMIs are written.
    pub formulation: Formulation,
    /// Cost on trace(Z) in the shared form (scaled units; the objective itself is O(1)).
    pub z_trace_weight: f64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self {
            tol: 1e-10,
            max_iter: 200,
            ptilde_floor: 1e-9,
            formulation: Formulation::Auto,
            z_trace_weight: 1e-6,
        }
    }
}

/// Raw solver answer in scaled coordinates.
#[derive(Debug, Clone)]
pub struct LmiSolution {
    /// P̃ (n×n, scaled).
    pub ptilde: DMatrix<f64>,
    /// Y (m×n, scaled).
    pub y: DMatrix<f64>,
    /// Optimal γ̂ or trace(Ŵ X̂), scaled.
    pub objective_value: f64,
    /// Clarabel iterations.
    pub iterations: u32,
    /// Clarabel's own solve time (s).
    pub solve_time: f64,
    /// Clarabel's status, "Solved" or "AlmostSolved" (not evidence of anything; see verify.rs).
    pub status: String,
}

/// How the vertex LMIs (15) are written. Both describe the same feasible set of (P̃, Y).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Formulation {
    /// One (2n+m)-cone per vertex: the factor form of (15) as in the lmi-tuning note §3.1.
    PerVertex,
    /// The quadratic part P̃QP̃ + Y'RY of (15) is the same on every vertex, so it is bounded once
    /// by a slack Z: [[Z, P̃Q̂h, Y'R̂h], [Q̂h'P̃, I, 0], [R̂h'Y, 0, I]] ⪰ 0, and each vertex keeps only
    /// the n×n cone −(ÂP̃ + P̃Â' + B̂Y + Y'B̂') − Z ⪰ 0. (Z = P̃QP̃ + Y'RY is feasible whenever the
    /// per-vertex form is, and the converse follows by transitivity.) 15 vertices: 134 cone rows
    /// instead of 436.
    SharedQuadratic,
    /// `PerVertex` for one vertex (fewer rows), `SharedQuadratic` otherwise.
    Auto,
}

/// Index layout of the decision vector [P̃, Y, Z (shared form only), γ | X].
struct Layout {
    n: usize,
    m: usize,
    shared: bool,
    extra: usize,
}

impl Layout {
    fn new(p: &ScaledLmi, formulation: Formulation) -> Self {
        let n = p.qh.nrows();
        let shared = match formulation {
            Formulation::PerVertex => false,
            Formulation::SharedQuadratic => true,
            Formulation::Auto => p.vertices.len() > 1,
        };
        let extra = match p.objective {
            ScaledObjective::MinGamma(_) => 1,
            ScaledObjective::MinTrace(_) => n * (n + 1) / 2,
        };
        Self {
            n,
            m: p.rh.nrows(),
            shared,
            extra,
        }
    }
    fn n_sym(&self) -> usize {
        self.n * (self.n + 1) / 2
    }
    fn y_offset(&self) -> usize {
        self.n_sym()
    }
    fn z_offset(&self) -> usize {
        self.y_offset() + self.m * self.n
    }
    fn extra_offset(&self) -> usize {
        self.z_offset() + if self.shared { self.n_sym() } else { 0 }
    }
    fn n_var(&self) -> usize {
        self.extra_offset() + self.extra
    }
    /// Symmetric matrix from its upper-triangle column-major entries.
    fn sym(&self, entries: &[f64]) -> DMatrix<f64> {
        let mut s = DMatrix::zeros(self.n, self.n);
        let mut k = 0;
        for col in 0..self.n {
            for row in 0..=col {
                s[(row, col)] = entries[k];
                s[(col, row)] = entries[k];
                k += 1;
            }
        }
        s
    }
}

/// [[top, −P̃Q̂h, −Y'R̂h], [·, c·I, 0], [·, 0, c·I]] (symmetric), the factor-form block.
fn quadratic_block(
    top: &DMatrix<f64>,
    ptq: &DMatrix<f64>,
    ytr: &DMatrix<f64>,
    corner: f64,
) -> DMatrix<f64> {
    let (n, nq, mr) = (top.nrows(), ptq.ncols(), ytr.ncols());
    let d = n + nq + mr;
    let mut f = DMatrix::zeros(d, d);
    f.view_mut((0, 0), (n, n)).copy_from(top);
    f.view_mut((0, n), (n, nq)).copy_from(&(-ptq));
    f.view_mut((n, 0), (nq, n)).copy_from(&(-ptq.transpose()));
    f.view_mut((0, n + nq), (n, mr)).copy_from(&(-ytr));
    f.view_mut((n + nq, 0), (mr, n))
        .copy_from(&(-ytr.transpose()));
    if corner != 0.0 {
        f.view_mut((n, n), (nq + mr, nq + mr)).fill_with_identity();
        f.view_mut((n, n), (nq + mr, nq + mr)).scale_mut(corner);
    }
    f
}

/// Every constraint block F(x) = F0 + Σ x_j F_j ⪰ 0 at decision vector `x`; with
/// `constant = false` only the linear part Σ x_j F_j, with `constant = true` (and x = 0) F0.
fn blocks(p: &ScaledLmi, lay: &Layout, x: &[f64], constant: bool, floor: f64) -> Vec<DMatrix<f64>> {
    let (n, m) = (lay.n, lay.m);
    let pt = lay.sym(&x[..lay.n_sym()]);
    let y = DMatrix::from_column_slice(m, n, &x[lay.y_offset()..lay.z_offset()]);
    let extra = &x[lay.extra_offset()..];
    let c = if constant { 1.0 } else { 0.0 };
    let ptq = &pt * &p.qh;
    let ytr = y.transpose() * &p.rh;
    let mut out = Vec::with_capacity(p.vertices.len() + 3);
    let lin = |a: &DMatrix<f64>, b: &DMatrix<f64>| {
        let by = b * &y;
        a * &pt + &pt * a.transpose() + &by + by.transpose()
    };
    if lay.shared {
        let z = lay.sym(&x[lay.z_offset()..lay.extra_offset()]);
        out.push(quadratic_block(&z, &ptq, &ytr, c));
        for (a, b) in &p.vertices {
            out.push(-lin(a, b) - &z);
        }
    } else {
        for (a, b) in &p.vertices {
            out.push(quadratic_block(&(-lin(a, b)), &ptq, &ytr, c));
        }
    }
    out.push(pt.clone() - DMatrix::identity(n, n) * (c * floor));
    let obj = match &p.objective {
        ScaledObjective::MinGamma(z0) => {
            let mut f = DMatrix::zeros(n + 1, n + 1);
            f[(0, 0)] = extra[0];
            if constant {
                f.view_mut((1, 0), (n, 1)).copy_from(z0);
                f.view_mut((0, 1), (1, n)).copy_from(&z0.transpose());
            }
            f.view_mut((1, 1), (n, n)).copy_from(&pt);
            f
        }
        ScaledObjective::MinTrace(_) => {
            let mut f = DMatrix::zeros(2 * n, 2 * n);
            f.view_mut((0, 0), (n, n)).copy_from(&lay.sym(extra));
            f.view_mut((n, n), (n, n)).copy_from(&pt);
            if constant {
                f.view_mut((0, n), (n, n)).fill_with_identity();
                f.view_mut((n, 0), (n, n)).fill_with_identity();
            }
            f
        }
    };
    out.push(obj);
    out
}

/// Clarabel's svec: upper triangle, column-major, off-diagonals × √2.
fn svec_into(out: &mut Vec<f64>, f: &DMatrix<f64>) {
    for col in 0..f.ncols() {
        for row in 0..=col {
            let v = f[(row, col)];
            out.push(if row == col {
                v
            } else {
                v * std::f64::consts::SQRT_2
            });
        }
    }
}

/// Assembles and solves the SDP. Returns the scaled (P̃, Y, objective) when Clarabel ends
/// `Solved` or `AlmostSolved` (reduced accuracy; often as accurate, see docs): neither status is
/// trusted, the caller verifies. Infeasibility certificates and other stops are errors.
pub fn solve_lmi(p: &ScaledLmi, opts: &SolverOptions) -> Result<LmiSolution, TuneError> {
    let n = p.qh.nrows();
    let m = p.rh.nrows();
    if p.vertices.is_empty() {
        return Err(TuneError::InvalidInput("no vertices".into()));
    }
    let lay = Layout::new(p, opts.formulation);
    let n_var = lay.n_var();

    // b = svec(F0), cones.
    let f0 = blocks(p, &lay, &vec![0.0; n_var], true, opts.ptilde_floor);
    let mut b = Vec::new();
    let mut cones = Vec::with_capacity(f0.len());
    for f in &f0 {
        svec_into(&mut b, f);
        cones.push(SupportedConeT::PSDTriangleConeT(f.nrows()));
    }
    let n_rows = b.len();

    // A[:, j] = −svec(F_j), F_j from the unit vector e_j.
    let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
    let mut unit = vec![0.0; n_var];
    let mut column = Vec::with_capacity(n_rows);
    for j in 0..n_var {
        unit[j] = 1.0;
        column.clear();
        for f in blocks(p, &lay, &unit, false, 0.0) {
            svec_into(&mut column, &f);
        }
        unit[j] = 0.0;
        for (i, &v) in column.iter().enumerate() {
            if v != 0.0 {
                rows.push(i);
                cols.push(j);
                vals.push(-v);
            }
        }
    }
    let a = CscMatrix::new_from_triplets(n_rows, n_var, rows, cols, vals);

    // Cost.
    let mut c = vec![0.0; n_var];
    let off = lay.extra_offset();
    match &p.objective {
        ScaledObjective::MinGamma(_) => c[off] = 1.0,
        ScaledObjective::MinTrace(w) => {
            let mut k = 0;
            for col in 0..n {
                for row in 0..=col {
                    c[off + k] = if row == col {
                        w[(row, col)]
                    } else {
                        w[(row, col)] + w[(col, row)]
                    };
                    k += 1;
                }
            }
        }
    }
    // Shared form: Z is free between P̃QP̃ + Y'RY and every −(ÂP̃ + ...), so the optimum is a face
    // and the interior-point method crawls along it. A small cost on trace(Z) pins Z to its lower
    // bound (where it is unique) without moving (P̃, Y); it is left out of the reported objective.
    let objective_cost = c.clone();
    if lay.shared {
        let mut k = 0;
        for col in 0..n {
            for row in 0..=col {
                if row == col {
                    c[lay.z_offset() + k] = opts.z_trace_weight;
                }
                k += 1;
            }
        }
    }
    let p_quad = CscMatrix::zeros((n_var, n_var));

    let settings = DefaultSettings {
        verbose: false,
        tol_gap_abs: opts.tol,
        tol_gap_rel: opts.tol,
        tol_feas: opts.tol,
        max_iter: opts.max_iter,
        chordal_decomposition_enable: false,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p_quad, &c, &a, &b, &cones, settings)
        .map_err(|e| TuneError::SolverSetup(e.to_string()))?;
    solver.solve();
    let sol = &solver.solution;
    let status = sol.status;
    let iterations = sol.iterations;
    match status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        SolverStatus::PrimalInfeasible
        | SolverStatus::AlmostPrimalInfeasible
        | SolverStatus::DualInfeasible
        | SolverStatus::AlmostDualInfeasible => {
            return Err(TuneError::Infeasible {
                status: format!("{status:?}"),
                iterations,
            });
        }
        _ => {
            return Err(TuneError::SolverFailed {
                status: format!("{status:?}"),
                iterations,
            });
        }
    }
    let x = &sol.x;
    if x.iter().any(|v| !v.is_finite()) {
        return Err(TuneError::SolverFailed {
            status: "Solved with non-finite x".into(),
            iterations,
        });
    }
    let ptilde = lay.sym(&x[..lay.n_sym()]);
    let y = DMatrix::from_column_slice(m, n, &x[lay.y_offset()..lay.z_offset()]);
    let objective_value = objective_cost
        .iter()
        .zip(x.iter())
        .map(|(ci, xi)| ci * xi)
        .sum();
    Ok(LmiSolution {
        ptilde,
        y,
        objective_value,
        iterations,
        solve_time: sol.solve_time,
        status: format!("{status:?}"),
    })
}
