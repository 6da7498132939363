//! Continuous algebraic Riccati equation A'P + PA − P B R⁻¹ B' P + Q = 0 (eq. 14), nalgebra only.
//!
//! Method: matrix sign function of the Hamiltonian H = [[A, −BR⁻¹B'], [−Q, −A']] with determinant
//! scaling, the stable invariant subspace [I; P] read off sign(H) by least squares, then
//! Newton–Kleinman refinement (each step one Lyapunov solve). This is the oracle for the LMI path
//! and the source of the CARE-Cholesky scaling.

use nalgebra::DMatrix;

use crate::TuneError;
use crate::lyap::{lyapunov, min_eigenvalue, spectral_abscissa, symmetrise};
use crate::verify::at_most;

/// A stabilising CARE solution and its LQR gain.
#[derive(Debug, Clone)]
pub struct CareSolution {
    /// Riccati solution P = P' ⪰ 0; x'Px is the optimal cost from x.
    pub p: DMatrix<f64>,
    /// LQR gain K = R⁻¹B'P, control law u = −Kx.
    pub k: DMatrix<f64>,
    /// ‖A'P + PA − PBR⁻¹B'P + Q‖_F / ‖Q‖_F.
    pub residual: f64,
    /// Spectral abscissa of A − BK (1/s), negative.
    pub closed_loop_abscissa: f64,
    /// Sign-function iterations used.
    pub sign_iterations: usize,
}

const SIGN_MAX_ITER: usize = 100;
const SIGN_TOL: f64 = 1e-13;
const NEWTON_STEPS: usize = 6;
/// Accept only if the residual is this small against the size of the terms.
const ACCEPT_RESIDUAL: f64 = 1e-9;

/// Checks that the weights are well-formed: Q n×n symmetric ⪰ 0, R m×m symmetric ≻ 0.
pub fn check_weights(
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: usize,
    m: usize,
) -> Result<(), TuneError> {
    let bad = |s: String| Err(TuneError::InvalidInput(s));
    if q.shape() != (n, n) || r.shape() != (m, m) {
        return bad(format!(
            "Q is {:?}, R is {:?}, expected {n}×{n} and {m}×{m}",
            q.shape(),
            r.shape()
        ));
    }
    if q.iter().chain(r.iter()).any(|v| !v.is_finite()) {
        return bad("non-finite weight".into());
    }
    let asym =
        |x: &DMatrix<f64>| (x - x.transpose()).norm() > 1e-12 * x.norm().max(f64::MIN_POSITIVE);
    if asym(q) || asym(r) {
        return bad("Q and R must be symmetric".into());
    }
    if min_eigenvalue(q) < -1e-12 * q.norm() {
        return bad("Q must be positive semidefinite".into());
    }
    if r.clone().cholesky().is_none() {
        return bad("R must be positive definite".into());
    }
    Ok(())
}

/// Solves the CARE for the stabilising P. Errors if (A, B) is not stabilisable, (Q, A) has an
/// unobservable mode on the imaginary axis, or the refinement does not reach a tiny residual.
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<CareSolution, TuneError> {
    let n = a.nrows();
    let m = b.ncols();
    if a.ncols() != n || b.nrows() != n || m == 0 {
        return Err(TuneError::InvalidInput(format!(
            "A is {:?}, B is {:?}",
            a.shape(),
            b.shape()
        )));
    }
    if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
        return Err(TuneError::InvalidInput("non-finite A or B".into()));
    }
    check_weights(q, r, n, m)?;
    let r_inv = r
        .clone()
        .cholesky()
        .map(|c| c.inverse())
        .ok_or_else(|| TuneError::InvalidInput("R not positive definite".into()))?;
    let g = symmetrise(&(b * &r_inv * b.transpose()));

    let (p0, sign_iterations) = sign_function_solution(a, &g, q)?;
    let mut p = p0;
    let gain = |p: &DMatrix<f64>| &r_inv * b.transpose() * p;
    for _ in 0..NEWTON_STEPS {
        let k = gain(&p);
        let a_cl = a - b * &k;
        match spectral_abscissa(&a_cl) {
            Some(s) if s < 0.0 => {}
            _ => {
                return Err(TuneError::Care(
                    "sign-function solution is not stabilising".into(),
                ));
            }
        }
        let rhs = q + k.transpose() * r * &k;
        let next = lyapunov(&a_cl, &rhs).map_err(|e| TuneError::Care(e.to_string()))?;
        let change = (&next - &p).norm() / next.norm().max(f64::MIN_POSITIVE);
        p = next;
        if change < 1e-15 {
            break;
        }
    }

    let k = gain(&p);
    let a_cl = a - b * &k;
    let closed_loop_abscissa = spectral_abscissa(&a_cl)
        .filter(|s| *s < 0.0)
        .ok_or_else(|| TuneError::Care("A − BK not Hurwitz".into()))?;
    let atp = a.transpose() * &p;
    let pgp = &p * &g * &p;
    let res = &atp + atp.transpose() - &pgp + q;
    let scale = 2.0 * atp.norm() + pgp.norm() + q.norm();
    if !at_most(res.norm(), ACCEPT_RESIDUAL * scale) {
        return Err(TuneError::Care(format!(
            "residual {:e} of scale {scale:e}",
            res.norm()
        )));
    }
    if min_eigenvalue(&p) < -1e-10 * p.norm() {
        return Err(TuneError::Care("P not positive semidefinite".into()));
    }
    Ok(CareSolution {
        residual: res.norm() / q.norm().max(f64::MIN_POSITIVE),
        p,
        k,
        closed_loop_abscissa,
        sign_iterations,
    })
}

/// sign(H) by the scaled Newton iteration Z ← ½(cZ + (cZ)⁻¹), c = |det Z|^(−1/2n); then P from
/// [W12; W22 + I] P = −[W11 + I; W21] (least squares via SVD).
fn sign_function_solution(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, usize), TuneError> {
    let n = a.nrows();
    let mut z = DMatrix::<f64>::zeros(2 * n, 2 * n);
    z.view_mut((0, 0), (n, n)).copy_from(a);
    z.view_mut((0, n), (n, n)).copy_from(&(-g));
    z.view_mut((n, 0), (n, n)).copy_from(&(-q));
    z.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));

    let mut iterations = 0;
    loop {
        iterations += 1;
        let det = z.determinant();
        if !det.is_finite() || det == 0.0 {
            return Err(TuneError::Care(
                "Hamiltonian singular: eigenvalue on the imaginary axis (not stabilisable/detectable)".into(),
            ));
        }
        let c = det.abs().powf(-1.0 / (2 * n) as f64);
        let cz = &z * c;
        let cz_inv = cz
            .clone()
            .try_inverse()
            .ok_or_else(|| TuneError::Care("sign iteration hit a singular matrix".into()))?;
        let next = (cz + cz_inv) * 0.5;
        let change = (&next - &z).norm() / next.norm();
        z = next;
        if !change.is_finite() {
            return Err(TuneError::Care("sign iteration diverged".into()));
        }
        if change < SIGN_TOL {
            break;
        }
        if iterations >= SIGN_MAX_ITER {
            return Err(TuneError::Care(
                "sign iteration did not converge: Hamiltonian eigenvalue (near) the imaginary axis"
                    .into(),
            ));
        }
    }
    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::<f64>::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&z.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(z.view((n, n), (n, n)) + &eye));
    let mut rhs = DMatrix::<f64>::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(z.view((0, 0), (n, n)) + &eye)));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-z.view((n, 0), (n, n))));
    let svd = lhs.svd(true, true);
    let eps = 1e-14 * svd.singular_values.max();
    let p = svd
        .solve(&rhs, eps)
        .map_err(|e| TuneError::Care(e.into()))?;
    if p.iter().any(|v| !v.is_finite()) {
        return Err(TuneError::Care("non-finite P".into()));
    }
    Ok((symmetrise(&p), iterations))
}
