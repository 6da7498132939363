//! Continuous Lyapunov equation A'X + XA + Q = 0 and the spectral abscissa, for small n (≤ ~10).

use nalgebra::{DMatrix, Schur};

use crate::TuneError;

/// Solves A'X + XA + Q = 0 through the n²×n² Kronecker system (I⊗A' + A'⊗I) vec X = −vec Q.
/// Returns the symmetrised X. Fails when some λ_i(A) + λ_j(A) = 0.
pub fn lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, TuneError> {
    let n = a.nrows();
    if a.ncols() != n || q.shape() != (n, n) {
        return Err(TuneError::InvalidInput(format!(
            "lyapunov: A is {:?}, Q is {:?}",
            a.shape(),
            q.shape()
        )));
    }
    let eye = DMatrix::<f64>::identity(n, n);
    let at = a.transpose();
    let kron = eye.kronecker(&at) + at.kronecker(&eye);
    let rhs = -DMatrix::from_column_slice(n * n, 1, q.as_slice());
    let lu = kron.lu();
    let vec_x = lu
        .solve(&rhs)
        .ok_or_else(|| TuneError::Lyapunov("Kronecker matrix singular".into()))?;
    let x = DMatrix::from_column_slice(n, n, vec_x.as_slice());
    if x.iter().any(|v| !v.is_finite()) {
        return Err(TuneError::Lyapunov("non-finite solution".into()));
    }
    Ok(symmetrise(&x))
}

/// ½(X + X').
pub fn symmetrise(x: &DMatrix<f64>) -> DMatrix<f64> {
    (x + x.transpose()) * 0.5
}

/// max Re λ(M) in the units of M (1/s for a system matrix); `None` if M is non-finite or the
/// Schur iteration does not converge.
pub fn spectral_abscissa(m: &DMatrix<f64>) -> Option<f64> {
    if m.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let schur = Schur::try_new(m.clone(), f64::EPSILON, 10_000)?;
    schur
        .complex_eigenvalues()
        .iter()
        .map(|l| l.re)
        .reduce(f64::max)
}

/// Smallest eigenvalue of a symmetric matrix.
pub fn min_eigenvalue(m: &DMatrix<f64>) -> f64 {
    symmetrise(m).symmetric_eigenvalues().min()
}
