//! Linearisation of the strain-coupled finger at the Table I operating points (paper eqs. 8–10)
//! and the PID-augmented model (eq. 20), corrected (docs/model.md, "Control design").
//!
//! Frame: θ = −φ (rad, up-positive, as eq. 7 is written), u = δT (°C). At an equilibrium on a
//! major-loop branch `sma_physics::statics::linearize` gives
//!   δθ̈ = A21 δθ + A22 δθ̇ + b δT,  A21 = −(κ E(ξ) δ/L_w + τ_g sin φ0)/I,  A22 = −c/I,
//!   b = κ (∂σ/∂T + ∂σ/∂ξ · dξ/dT)/I   (dσ/dT along the branch at the operating strain),
//! and the augmented state x = [δθ, δθ̇, −∫e dt] with e = θ_ref − θ has
//!   A_a = [[0, 1, 0], [A21, A22, 0], [1, 0, 0]],  B_a = [0, b, 0]'.
//! Corrections relative to the printed paper: A21 carries a minus sign and the wire stiffness,
//! B carries the wire area (κ = n·A·δ, σ in Pa), eq. 9 has δθ (not δθ̇) on the left and the
//! constant term is κσ0 − τ_g cos φ0 (zero at an equilibrium), not β_coeff.

use nalgebra::DMatrix;
use sma_physics::statics::{self, Linearization};
use sma_physics::{Branch, Params, table1};

use crate::design::Vertex;

/// One linearised operating point.
#[derive(Debug, Clone)]
pub struct OperatingPoint {
    /// "h70.25" (heating) or "c44.2" (cooling).
    pub label: String,
    /// The 2-state linearisation from sma-physics (A in 1/s², 1/s; B in rad/(s²·°C)).
    pub lin: Linearization,
    /// The augmented eq.-20 model (3 states, 1 input).
    pub vertex: Vertex,
}

/// A_a, B_a of eq. 20 from the 2-state model.
pub fn augment(lin: &Linearization) -> Vertex {
    let [[a11, a12], [a21, a22]] = lin.a;
    Vertex {
        a: DMatrix::from_row_slice(3, 3, &[a11, a12, 0.0, a21, a22, 0.0, 1.0, 0.0, 0.0]),
        b: DMatrix::from_column_slice(3, 1, &[lin.b[0], lin.b[1], 0.0]),
    }
}

fn label(t0: f64, branch: Branch) -> String {
    let tag = match branch {
        Branch::Heating => 'h',
        Branch::Cooling => 'c',
    };
    format!("{tag}{t0}")
}

/// Linearisation at the static equilibrium for `t0` (°C) on `branch`.
pub fn operating_point(p: &Params, t0: f64, branch: Branch) -> OperatingPoint {
    let lin = statics::linearize(p, t0, branch);
    OperatingPoint {
        label: label(t0, branch),
        vertex: augment(&lin),
        lin,
    }
}

/// All 15 Table I points: 8 heating, then 7 cooling.
pub fn table1_points(p: &Params) -> Vec<OperatingPoint> {
    let heating = table1::HEATING.iter().map(|&(t, _)| (t, Branch::Heating));
    let cooling = table1::COOLING.iter().map(|&(t, _)| (t, Branch::Cooling));
    heating
        .chain(cooling)
        .map(|(t, b)| operating_point(p, t, b))
        .collect()
}

/// The Table I heating points inside the transformation band, where heating lifts the finger
/// (b > 0). The end points (33 and 91.5 °C, nearly pure phases) have b < 0: there ∂σ/∂T = −Eα
/// dominates, so they cannot share a polytope with the others (B would change sign).
pub fn heating_band_points(p: &Params) -> Vec<OperatingPoint> {
    table1_points(p)
        .into_iter()
        .filter(|op| op.lin.branch == Branch::Heating && op.lin.b[1] > 0.0)
        .collect()
}
