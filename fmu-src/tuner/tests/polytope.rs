//! Robust (polytopic) designs: common P̃ and Y over all vertices, then verified per vertex.

mod common;
use common::*;
use nalgebra::{DMatrix, DVector};
use sma_tune::verify::{closed_loop_cost, cost_of};
use sma_tune::{LmiOptions, Objective, ScalingMode, lmi_design};

#[test]
fn min_gamma_15_vertices_stable_with_true_cost_below_gamma() {
    let verts = polytope15();
    let wt = diag_weights([1.0; 3], 1e8);
    let obj = Objective::MinGamma {
        x0: DVector::from_row_slice(&[1.0, 0.0, 0.0]),
    };
    let d = lmi_design(&verts, &wt, &obj, &LmiOptions::default()).unwrap();
    // Independent re-check (not the crate's verifier): Lyapunov cost and poles per vertex.
    for (i, v) in verts.iter().enumerate() {
        let (p_k, abscissa) =
            closed_loop_cost(v, &wt, &d.k).unwrap_or_else(|s| panic!("vertex {i}: Re λ {s}"));
        assert!(abscissa < 0.0);
        let j = cost_of(&obj, &p_k);
        assert!(
            j <= d.bound * (1.0 + 1e-8),
            "vertex {i}: J {j} > γ {}",
            d.bound
        );
    }
    assert_eq!(d.verification.vertices.len(), 15);
    assert!(d.bound >= d.verification.lqr_lower_bound.unwrap());
    // lmi-tuning note §5 (Rust and cvxpy+Clarabel agree): γ = 74.32444, worst cost 67.92101.
    assert!((d.bound - 74.32444).abs() < 1e-4, "γ = {}", d.bound);
    assert!((d.verification.worst_cost - 67.92101).abs() < 1e-4);
}

#[test]
fn trace_objective_15_vertices_is_scaling_invariant() {
    let verts = polytope15();
    let wt = diag_weights([1.0; 3], 1e8);
    let obj = Objective::MinTrace {
        w: DMatrix::identity(3, 3),
    };
    let run = |scaling| {
        lmi_design(
            &verts,
            &wt,
            &obj,
            &LmiOptions {
                scaling,
                ..Default::default()
            },
        )
        .unwrap()
    };
    let raw = run(ScalingMode::None);
    let scaled = run(ScalingMode::CareCholesky);
    assert_eq!(scaled.scaling, ScalingMode::CareCholesky);
    assert!(
        (raw.bound - scaled.bound).abs() < 1e-6 * scaled.bound,
        "{} vs {}",
        raw.bound,
        scaled.bound
    );
    assert!(max_rel_diff(&raw.k, &scaled.k) < 1e-4);
    assert!(
        (scaled.bound - 111.3687).abs() < 1e-3,
        "note §3.2 value, got {}",
        scaled.bound
    );
}

#[test]
fn lyapunov_cost_agrees_with_simulated_cost() {
    // Integrate ẋ = (A − BK)x and ∫ x'Qx + u'Ru dt by RK4 on the worst vertex.
    let verts = polytope15();
    let wt = diag_weights([1.0; 3], 1e8);
    let x0 = DVector::from_row_slice(&[1.0, 0.0, 0.0]);
    let d = lmi_design(
        &verts,
        &wt,
        &Objective::MinGamma { x0: x0.clone() },
        &LmiOptions::default(),
    )
    .unwrap();
    let v = &verts[d.verification.worst_vertex];
    let a_cl = &v.a - &v.b * &d.k;
    let m = wt.q.clone() + d.k.transpose() * &wt.r * &d.k;
    let f = |x: &DVector<f64>| (&a_cl * x, (x.transpose() * &m * x)[(0, 0)]);
    let (mut x, mut j, h) = (x0, 0.0, 1e-3);
    for _ in 0..400_000 {
        let (k1, c1) = f(&x);
        let (k2, c2) = f(&(&x + &k1 * (h / 2.0)));
        let (k3, c3) = f(&(&x + &k2 * (h / 2.0)));
        let (k4, c4) = f(&(&x + &k3 * h));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        j += (c1 + 2.0 * c2 + 2.0 * c3 + c4) * (h / 6.0);
    }
    let rel = (j - d.verification.worst_cost).abs() / d.verification.worst_cost;
    assert!(
        rel < 1e-3,
        "simulated {j} vs Lyapunov {}",
        d.verification.worst_cost
    );
}
