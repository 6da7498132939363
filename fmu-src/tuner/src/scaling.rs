//! CARE-Cholesky scaling of the LMI data: x = T z, u = S v, t = τ s.
//!
//! In scaled coordinates ż = Â z + B̂ v with Â = τ T⁻¹ A T, B̂ = τ T⁻¹ B S, weights Q̂ = T'QT,
//! R̂ = S'RS, and every cost is divided by τ. Recovery: K = S K̂ T⁻¹, γ = τ γ̂, ẑ0 = T⁻¹ x0,
//! Ŵ = T⁻¹ W T⁻ᵀ. Steps (lmi-tuning note §4):
//! 1. diagonal: T1 = diag(1/√q_ii), S = diag(1/√r_jj), so Q̂ and R̂ have unit diagonals; then
//!    τ = 1/√(max|Â|·max|B̂|) over all vertices;
//! 2. congruence: the CARE of the vertex-mean (Â, B̂) gives P_nom = L L'; T2 = L⁻ᵀ makes the
//!    scaled nominal P̂ = I. T = T1 T2. If that CARE fails (e.g. the mean B is 0) step 1 stands.

use nalgebra::{DMatrix, DVector};

use crate::care::care;
use crate::design::{Vertex, Weights};

/// Which scaling to apply before the SDP solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScalingMode {
    /// Raw units (for comparison only; can give "Solved" answers that are far off).
    None,
    /// Step 1 only: unit weight diagonals and a balancing time scale.
    Diagonal,
    /// Steps 1 and 2 (default).
    CareCholesky,
}

/// The change of coordinates x = T z, u = S v, t = τ s.
#[derive(Debug, Clone)]
pub struct Scaling {
    /// State map T (n×n), x = T z.
    pub t: DMatrix<f64>,
    /// T⁻¹.
    pub t_inv: DMatrix<f64>,
    /// Input map S (m×m, diagonal), u = S v.
    pub s: DMatrix<f64>,
    /// Time scale τ (s per scaled time unit).
    pub tau: f64,
    /// What was actually applied (CareCholesky falls back to Diagonal if the nominal CARE fails).
    pub applied: ScalingMode,
}

impl Scaling {
    /// No scaling.
    pub fn identity(n: usize, m: usize) -> Self {
        Self {
            t: DMatrix::identity(n, n),
            t_inv: DMatrix::identity(n, n),
            s: DMatrix::identity(m, m),
            tau: 1.0,
            applied: ScalingMode::None,
        }
    }

    /// Builds the scaling for the given vertices and weights.
    pub fn compute(vertices: &[Vertex], weights: &Weights, mode: ScalingMode) -> Self {
        let n = weights.q.nrows();
        let m = weights.r.nrows();
        let mut sc = Self::identity(n, m);
        if mode == ScalingMode::None || vertices.is_empty() {
            return sc;
        }
        let inv_sqrt = |v: f64| if v > 0.0 { 1.0 / v.sqrt() } else { 1.0 };
        let t1 = DVector::from_iterator(n, weights.q.diagonal().iter().map(|&v| inv_sqrt(v)));
        let s = DVector::from_iterator(m, weights.r.diagonal().iter().map(|&v| inv_sqrt(v)));
        sc.t = DMatrix::from_diagonal(&t1);
        sc.t_inv = DMatrix::from_diagonal(&t1.map(|v| 1.0 / v));
        sc.s = DMatrix::from_diagonal(&s);
        let (mut max_a, mut max_b) = (0.0_f64, 0.0_f64);
        for v in vertices {
            let (a, b) = sc.vertex(v);
            max_a = max_a.max(a.amax());
            max_b = max_b.max(b.amax());
        }
        if max_a > 0.0 && max_b > 0.0 && (max_a * max_b).is_finite() {
            sc.tau = 1.0 / (max_a * max_b).sqrt();
        }
        sc.applied = ScalingMode::Diagonal;
        if mode == ScalingMode::Diagonal {
            return sc;
        }

        let count = vertices.len() as f64;
        let mut a_mean = DMatrix::zeros(n, n);
        let mut b_mean = DMatrix::zeros(n, m);
        for v in vertices {
            let (a, b) = sc.vertex(v);
            a_mean += a / count;
            b_mean += b / count;
        }
        let q1 = sc.weight_q(&weights.q);
        let r1 = sc.weight_r(&weights.r);
        let Ok(nominal) = care(&a_mean, &b_mean, &q1, &r1) else {
            return sc;
        };
        let Some(chol) = nominal.p.cholesky() else {
            return sc;
        };
        let l = chol.l();
        let Some(l_inv) = l.clone().try_inverse() else {
            return sc;
        };
        // T2 = L⁻ᵀ, T2⁻¹ = Lᵀ.
        sc.t = &sc.t * l_inv.transpose();
        sc.t_inv = l.transpose() * &sc.t_inv;
        sc.applied = ScalingMode::CareCholesky;
        sc
    }

    /// (Â, B̂) = (τ T⁻¹ A T, τ T⁻¹ B S).
    pub fn vertex(&self, v: &Vertex) -> (DMatrix<f64>, DMatrix<f64>) {
        (
            &self.t_inv * &v.a * &self.t * self.tau,
            &self.t_inv * &v.b * &self.s * self.tau,
        )
    }

    /// Q̂ = T'QT.
    pub fn weight_q(&self, q: &DMatrix<f64>) -> DMatrix<f64> {
        self.t.transpose() * q * &self.t
    }

    /// R̂ = S'RS.
    pub fn weight_r(&self, r: &DMatrix<f64>) -> DMatrix<f64> {
        self.s.transpose() * r * &self.s
    }

    /// Factor of Q̂ from a factor of Q: Q̂h = T' Qh (Q̂h Q̂h' = Q̂).
    pub fn factor_q(&self, qh: &DMatrix<f64>) -> DMatrix<f64> {
        self.t.transpose() * qh
    }

    /// Factor of R̂ from a factor of R: R̂h = S' Rh.
    pub fn factor_r(&self, rh: &DMatrix<f64>) -> DMatrix<f64> {
        self.s.transpose() * rh
    }

    /// ẑ0 = T⁻¹ x0.
    pub fn initial_state(&self, x0: &DVector<f64>) -> DVector<f64> {
        &self.t_inv * x0
    }

    /// Ŵ = T⁻¹ W T⁻ᵀ.
    pub fn trace_weight(&self, w: &DMatrix<f64>) -> DMatrix<f64> {
        &self.t_inv * w * self.t_inv.transpose()
    }

    /// K = S K̂ T⁻¹.
    pub fn gain_back(&self, k_hat: &DMatrix<f64>) -> DMatrix<f64> {
        &self.s * k_hat * &self.t_inv
    }

    /// Cost in original units: J = τ Ĵ.
    pub fn cost_back(&self, cost_hat: f64) -> f64 {
        self.tau * cost_hat
    }

    /// P̃ in original coordinates from the scaled P̃ (P = T⁻ᵀ τ P̂ T⁻¹ ⇒ P̃ = T P̃ₛ T' / τ).
    pub fn ptilde_back(&self, ptilde_hat: &DMatrix<f64>) -> DMatrix<f64> {
        &self.t * ptilde_hat * self.t.transpose() / self.tau
    }
}

/// A square factor F of a symmetric Q ⪰ 0 with F F' = Q (Cholesky if Q ≻ 0, else eigen-factor).
pub fn psd_factor(q: &DMatrix<f64>) -> DMatrix<f64> {
    if let Some(c) = q.clone().cholesky() {
        return c.l();
    }
    let eig = crate::lyap::symmetrise(q).symmetric_eigen();
    let roots = eig.eigenvalues.map(|l| l.max(0.0).sqrt());
    &eig.eigenvectors * DMatrix::from_diagonal(&roots)
}
