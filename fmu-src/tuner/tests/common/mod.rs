//! Plant families shared by the integration tests (lmi-tuning note §4.1, §5).
#![allow(dead_code)]

use nalgebra::{DMatrix, DVector};
use sma_tune::{Vertex, Weights};

/// A = [[0,1,0],[a,c,0],[1,0,0]], B = [0,b,0]': oscillator/pendulum plus the integral state.
pub fn pid_plant(a: f64, c: f64, b: f64) -> Vertex {
    Vertex {
        a: DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, a, c, 0.0, 1.0, 0.0, 0.0]),
        b: DMatrix::from_column_slice(3, 1, &[0.0, b, 0.0]),
    }
}

pub fn diag_weights(q: [f64; 3], r: f64) -> Weights {
    Weights {
        q: DMatrix::from_diagonal(&DVector::from_row_slice(&q)),
        r: DMatrix::from_element(1, 1, r),
    }
}

/// The note's 15-vertex polytope: a ∈ {−3.5, −1.75, 0, 1.75, 3.5} × b ∈ {0.5, 1, 2}·1e4.
pub fn polytope15() -> Vec<Vertex> {
    let mut v = Vec::new();
    for a in [-3.5, -1.75, 0.0, 1.75, 3.5] {
        for b in [0.5e4, 1e4, 2e4] {
            v.push(pid_plant(a, 0.0, b));
        }
    }
    v
}

pub fn max_rel_diff(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    a.iter()
        .zip(b.iter())
        .map(|(x, y)| (x - y).abs() / y.abs().max(1e-300))
        .fold(0.0, f64::max)
}
