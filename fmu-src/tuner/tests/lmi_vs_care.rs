//! Single operating points: the LMI must reproduce the CARE/LQR answer.
//! trace(W X) with W ≻ 0 pins K (compared to 1e-4); the paper's min γ pins only γ = x0'P x0
//! (and J(K) = γ), while K's weakly-costed entries (K_D on the finger) stay loose.

mod common;
use common::*;
use nalgebra::{DMatrix, DVector};
use sma_tune::verify::{closed_loop_cost, cost_of};
use sma_tune::{LmiOptions, Objective, care_design, lmi_design};

fn grid() -> Vec<(sma_tune::Vertex, sma_tune::Weights)> {
    let mut out = Vec::new();
    for a in [-3.5, -2.0, -0.5, 0.5, 2.0, 3.5] {
        for b in [1e3, 1e4, 1e5] {
            out.push((pid_plant(a, 0.0, b), diag_weights([1.0; 3], b * b)));
            out.push((pid_plant(a, 0.0, b), diag_weights([1.0, 0.01, 10.0], 1.0)));
        }
    }
    out
}

/// The finger at every Table I point where heating lifts it (b > 0), default weights.
fn finger_points() -> Vec<(sma_tune::Vertex, sma_tune::Weights)> {
    let p = sma_physics::Params::calibrated();
    sma_tune::linearise::table1_points(&p)
        .into_iter()
        .filter(|o| o.vertex.b[(1, 0)] > 0.0)
        .map(|o| (o.vertex, sma_tune::default_design::weights()))
        .collect()
}

#[test]
fn trace_objective_gain_equals_care_gain() {
    let w = DMatrix::from_diagonal(&DVector::from_row_slice(&[1.0, 2.0, 0.5]));
    let obj = Objective::MinTrace { w: w.clone() };
    let mut worst: f64 = 0.0;
    for (v, wt) in grid() {
        let lqr = care_design(&v, &wt).unwrap();
        let d = lmi_design(std::slice::from_ref(&v), &wt, &obj, &LmiOptions::default())
            .unwrap_or_else(|e| panic!("A = {}, B = {}, Q = {}: {e}", v.a, v.b, wt.q));
        let rel = max_rel_diff(&d.k, &lqr.k);
        worst = worst.max(rel);
        let j_star = (&w * &lqr.p).trace();
        assert!(
            (d.bound - j_star).abs() <= 1e-6 * j_star,
            "bound {} vs {j_star}",
            d.bound
        );
    }
    assert!(worst <= 1e-4, "worst relative K difference {worst:e}");
}

#[test]
fn trace_objective_gain_equals_care_gain_on_the_finger() {
    // W = Q⁻¹: every state direction carries the same expected initial cost. This weights the
    // lightly-costed rate state enough to pin K_D (W = diag(1, 2, 0.5) leaves it at ~1e-4).
    let mut worst: f64 = 0.0;
    for (v, wt) in finger_points() {
        let obj = Objective::MinTrace {
            w: wt.q.clone().try_inverse().unwrap(),
        };
        let lqr = care_design(&v, &wt).unwrap();
        let d = lmi_design(std::slice::from_ref(&v), &wt, &obj, &LmiOptions::default()).unwrap();
        worst = worst.max(max_rel_diff(&d.k, &lqr.k));
    }
    assert!(worst <= 1e-4, "worst relative K difference {worst:e}");
}

#[test]
fn min_gamma_attains_lqr_cost_from_x0() {
    let x0 = DVector::from_row_slice(&[22f64.to_radians(), 0.0, 0.0]);
    let obj = Objective::MinGamma { x0: x0.clone() };
    for (v, wt) in grid().into_iter().chain(finger_points()) {
        let lqr = care_design(&v, &wt).unwrap();
        let j_star = cost_of(&obj, &lqr.p);
        let d = lmi_design(std::slice::from_ref(&v), &wt, &obj, &LmiOptions::default())
            .unwrap_or_else(|e| panic!("A = {}, B = {}, Q = {}: {e}", v.a, v.b, wt.q));
        assert!(
            (d.bound - j_star).abs() <= 1e-6 * j_star,
            "γ {} vs J* {j_star}",
            d.bound
        );
        // The returned K is optimal *from x0*: its true cost equals J*.
        let (p_k, _) = closed_loop_cost(&v, &wt, &d.k).unwrap();
        let j_k = cost_of(&obj, &p_k);
        assert!(
            (j_k - j_star).abs() <= 1e-6 * j_star,
            "J(K) {j_k} vs J* {j_star}"
        );
    }
}

#[test]
fn min_gamma_pins_gain_only_along_the_trajectory() {
    // x0 = a real eigenvector v of A − BK*: the LQR trajectory stays on span(v), so every K with
    // K v = K* v achieves γ* — the min-γ optimum is a whole face (model note §4.2).
    let v = pid_plant(-2.0, 0.0, 1.0);
    let wt = diag_weights([1.0; 3], 1.0);
    let lqr = care_design(&v, &wt).unwrap();
    let a_cl = &v.a - &v.b * &lqr.k;
    // A 3×3 real matrix has at least one real eigenvalue.
    let lambda = a_cl
        .complex_eigenvalues()
        .iter()
        .find(|l| l.im.abs() < 1e-9)
        .expect("odd dimension: a real eigenvalue exists")
        .re;
    let ev = (a_cl - DMatrix::identity(3, 3) * lambda)
        .svd(false, true)
        .v_t
        .unwrap()
        .row(2)
        .transpose();
    let obj = Objective::MinGamma { x0: ev.clone() };
    let d = lmi_design(std::slice::from_ref(&v), &wt, &obj, &LmiOptions::default()).unwrap();
    let j_star = cost_of(&obj, &lqr.p);
    assert!((d.bound - j_star).abs() <= 1e-6 * j_star);
    let kv = (&d.k * &ev)[(0, 0)];
    let kv_star = (&lqr.k * &ev)[(0, 0)];
    assert!(
        (kv - kv_star).abs() <= 1e-4 * kv_star.abs(),
        "K v {kv} vs K* v {kv_star}"
    );
    // ... while the gain itself is far from LQR.
    assert!(
        max_rel_diff(&d.k, &lqr.k) > 1e-2,
        "K {} unexpectedly equals K* {}",
        d.k,
        lqr.k
    );
}
