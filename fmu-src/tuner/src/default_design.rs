//! The finger's default PID design, which `sma-tune` writes to the PID FMU's defaults.
//!
//! Paper method: LQR via the LMIs (15)–(17), objective min γ with x0 = [22°, 0, 0]
//! (the 32° start against the 10° operating point), on the augmented model (20) linearised at the
//! Table I heating point 70.25 °C (φ0 = 10.6°, the paper's θ0 = 10°), Q = diag(1e-3, 1e-6, 1),
//! R = 1/60 (model note §4.5).
//!
//! Why one vertex and not the paper's robust polytope: the common-P̃ design over the six
//! heating-band vertices (67.42–81.6 °C) is verified stable with γ honoured, but its gains
//! (K_P ≈ 13.7 °C/rad) overshoot the 10° and 15° targets into the hysteresis trap in the nonlinear
//! loop. The single-vertex design passes 5/10/15° and keeps that margin with LITERAL kinetics.
//!
//! Which digits are written: on one vertex the LMI optimum is the LQR gain (every feasible
//! P̃ has P̃⁻¹ ⪰ P_lqr, and K_lqr attains γ* = x0'P_lqr x0). The interior-point answer resolves
//! it only to ~1e-4, and its last digits follow round-off (a 4e-16 change of the data moves them
//! by ~2e-7), so the file holds the exact optimum from the CARE, after the verified LMI answer
//! has been checked to agree with it to [`LMI_CARE_AGREEMENT`].

use nalgebra::{DMatrix, DVector};
use sma_physics::{Branch, Params};

use crate::CareSolution;
use crate::design::{LmiDesign, LmiOptions, Objective, Weights, care_design, lmi_design};
use crate::error::TuneError;
use crate::gains_file::PidGains;
use crate::linearise::{OperatingPoint, heating_band_points, operating_point};
use crate::verify::at_most;

/// Design temperature: Table I heating point nearest the paper's θ0 = 10°, °C.
pub const DESIGN_T0: f64 = 70.25;
/// Initial error of the min-γ objective: 22° (32° start, 10° operating point), rad.
pub const X0_DEG: [f64; 3] = [22.0, 0.0, 0.0];
/// State weights on [δθ (rad), δθ̇ (rad/s), −∫e (rad·s)].
pub const Q_DIAG: [f64; 3] = [1e-3, 1e-6, 1.0];
/// Input weight on δT (°C).
pub const R: f64 = 1.0 / 60.0;
/// Largest relative difference allowed between the LMI and CARE gains.
pub const LMI_CARE_AGREEMENT: f64 = 1e-3;

/// The default weights.
pub fn weights() -> Weights {
    Weights {
        q: DMatrix::from_diagonal(&DVector::from_row_slice(&Q_DIAG)),
        r: DMatrix::from_element(1, 1, R),
    }
}

/// The paper's objective with the default x0.
pub fn objective() -> Objective {
    Objective::MinGamma {
        x0: DVector::from_iterator(3, X0_DEG.iter().map(|d| d.to_radians())),
    }
}

/// The default design and the data it came from.
#[derive(Debug, Clone)]
pub struct FingerDesign {
    /// The linearised design vertex.
    pub point: OperatingPoint,
    /// Verified LMI (min γ) answer.
    pub lmi: LmiDesign,
    /// CARE solution of the same vertex and weights (the exact optimum).
    pub care: CareSolution,
    /// max relative difference LMI vs CARE gains.
    pub lmi_care_diff: f64,
    /// The gains written to the defaults file (the exact optimum, from the CARE).
    pub gains: PidGains,
}

/// Computes the default design for parameter set `p` (normally `Params::calibrated()`).
pub fn default_design(p: &Params) -> Result<FingerDesign, TuneError> {
    let point = operating_point(p, DESIGN_T0, Branch::Heating);
    let VertexDesign {
        lmi,
        care,
        lmi_care_diff,
        gains,
    } = vertex_design(&point)?;
    Ok(FingerDesign {
        point,
        lmi,
        care,
        lmi_care_diff,
        gains,
    })
}

/// The paper's method on one vertex, as the default design and every point of the tracking
/// schedule use it.
#[derive(Debug, Clone)]
pub struct VertexDesign {
    /// Verified LMI (min γ) answer.
    pub lmi: LmiDesign,
    /// CARE solution of the same vertex and weights (the exact optimum).
    pub care: CareSolution,
    /// max relative difference LMI vs CARE gains.
    pub lmi_care_diff: f64,
    /// The gains to write: the exact optimum, from the CARE.
    pub gains: PidGains,
}

/// LMI (15)–(17) with the default weights and objective on `point`'s vertex, verified, checked
/// against the CARE to [`LMI_CARE_AGREEMENT`]; the CARE's gains are the ones written.
pub fn vertex_design(point: &OperatingPoint) -> Result<VertexDesign, TuneError> {
    let w = weights();
    let lmi = lmi_design(
        std::slice::from_ref(&point.vertex),
        &w,
        &objective(),
        &LmiOptions::default(),
    )?;
    let care = care_design(&point.vertex, &w)?;
    // A zero CARE gain component (none in the Table I data) must not divide by zero.
    let lmi_care_diff = lmi
        .k
        .iter()
        .zip(care.k.iter())
        .map(|(a, b)| (a - b).abs() / b.abs().max(f64::MIN_POSITIVE))
        .fold(0.0, f64::max);
    if !at_most(lmi_care_diff, LMI_CARE_AGREEMENT) {
        return Err(TuneError::OracleMismatch {
            rel_diff: lmi_care_diff,
        });
    }
    let gains = PidGains::from_state_gain(&care.k)
        .ok_or_else(|| TuneError::InvalidInput("gain is not 1×3".into()))?;
    Ok(VertexDesign {
        lmi,
        care,
        lmi_care_diff,
        gains,
    })
}

/// The paper's robust design: common P̃ and Y over the heating-band vertices (b > 0), same
/// weights and objective. Reported by the CLI, not written (see the module doc).
pub fn robust_heating_design(p: &Params) -> Result<(Vec<OperatingPoint>, LmiDesign), TuneError> {
    let points = heating_band_points(p);
    let vertices: Vec<_> = points.iter().map(|o| o.vertex.clone()).collect();
    let d = lmi_design(&vertices, &weights(), &objective(), &LmiOptions::default())?;
    Ok((points, d))
}

/// The header lines of the defaults file.
pub fn describe(d: &FingerDesign) -> Vec<String> {
    let l = &d.point.lin;
    vec![
        "Design (sma-tune, fmu-src/tuner/src/default_design.rs):".into(),
        format!(
            "  plant: sma_physics::Params::calibrated(), strain-coupled finger linearised at the Table I heating point {} °C",
            l.t0
        ),
        format!(
            "         (φ0 = {:.2}°, ξ = {:.4}); augmented model (eq. 20): A21 = {:.1} 1/s², A22 = {:.2} 1/s, b = {:.3} rad/(s²·°C)",
            l.phi_deg, l.xi, l.a[1][0], l.a[1][1], l.b[1]
        ),
        "  vertex set: that single vertex (the 6-vertex heating-band polytope overshoots 10°/15° into the hysteresis trap)".into(),
        format!("  weights: Q = diag({:e}, {:e}, {:e}) on [δθ, δθ̇, −∫e], R = {R:e} (= 1/60) on δT", Q_DIAG[0], Q_DIAG[1], Q_DIAG[2]),
        format!("  objective: LMI (15)–(17), min γ with x0 = [{}°, 0, 0]; γ = {:.6e}", X0_DEG[0], d.lmi.bound),
        format!(
            "  values: the exact optimum (CARE/LQR gain); the verified LMI answer agrees to {:.1e}",
            d.lmi_care_diff
        ),
    ]
}
