//! Inputs that have no (trustworthy) answer must come back as errors, never as gains.

mod common;
use common::*;
use nalgebra::{DMatrix, DVector};
use sma_tune::verify::{Claim, verify};
use sma_tune::{
    LmiOptions, Objective, ScalingMode, TuneError, VerificationFailure, Vertex, care_design,
    lmi_design,
};

fn gamma_e1() -> Objective {
    Objective::MinGamma {
        x0: DVector::from_row_slice(&[1.0, 0.0, 0.0]),
    }
}

#[test]
fn input_sign_change_across_vertices_is_infeasible() {
    // Like the 15 tangent models of Table I: B passes through 0 inside the polytope.
    let verts = [
        pid_plant(-2.0, 0.0, 1e4),
        pid_plant(-1.0, 0.0, 2e4),
        pid_plant(-2.0, 0.0, -1e2),
    ];
    let r = lmi_design(
        &verts,
        &diag_weights([1.0; 3], 1e8),
        &gamma_e1(),
        &LmiOptions::default(),
    );
    assert!(
        matches!(
            r,
            Err(TuneError::InputVanishesInPolytope {
                vertices: (0, 2),
                ..
            })
        ),
        "{r:?}"
    );
}

#[test]
fn zero_input_inside_the_hull_but_on_no_edge_gives_no_gains() {
    // 0 = (B1 + B2 + B3)/3 lies inside the triangle, not on an edge, and every vertex is
    // controllable: the cheap diagnosis cannot see it, so the solver + verification must refuse.
    let mk = |b: [f64; 3]| Vertex {
        a: pid_plant(-2.0, 0.0, 1.0).a,
        b: DMatrix::from_column_slice(3, 1, &b),
    };
    let verts = [
        mk([0.0, 1.0, 0.0]),
        mk([1.0, -1.0, -1.0]),
        mk([-1.0, 0.0, 1.0]),
    ];
    let r = lmi_design(
        &verts,
        &diag_weights([1.0; 3], 1.0),
        &gamma_e1(),
        &LmiOptions::default(),
    );
    assert!(
        matches!(
            r,
            Err(TuneError::Infeasible { .. }
                | TuneError::SolverFailed { .. }
                | TuneError::Verification(_))
        ),
        "{r:?}"
    );
}

#[test]
fn unstabilisable_vertex_is_reported() {
    let verts = [pid_plant(-2.0, 0.0, 1e4), pid_plant(2.0, 0.0, 0.0)];
    let r = lmi_design(
        &verts,
        &diag_weights([1.0; 3], 1e8),
        &gamma_e1(),
        &LmiOptions::default(),
    );
    assert!(
        matches!(r, Err(TuneError::VertexNotStabilisable { vertex: 1, .. })),
        "{r:?}"
    );
}

#[test]
fn ill_scaled_raw_problem_is_an_error_not_wrong_gains() {
    // Cheap-control weights in raw units (lmi-tuning note §4.1, W2): Clarabel cannot meet the
    // tolerance without the CARE-Cholesky scaling. Every raw answer must be an error or right.
    let mut errors = 0;
    for a in [-3.5, 2.0, 3.5] {
        for b in [1e3, 1e4, 1e5] {
            let v = pid_plant(a, 0.0, b);
            let wt = diag_weights([1.0, 0.01, 10.0], 1.0);
            let lqr = care_design(&v, &wt).unwrap();
            let raw = LmiOptions {
                scaling: ScalingMode::None,
                ..Default::default()
            };
            match lmi_design(std::slice::from_ref(&v), &wt, &gamma_e1(), &raw) {
                Ok(d) => assert!(
                    max_rel_diff(&d.k, &lqr.k) < 1e-3,
                    "raw a={a} b={b}: wrong gains accepted"
                ),
                Err(TuneError::SolverFailed { .. } | TuneError::Verification(_)) => errors += 1,
                Err(e) => panic!("unexpected error {e}"),
            }
            // The scaled solve of the same data succeeds.
            let d = lmi_design(
                std::slice::from_ref(&v),
                &wt,
                &gamma_e1(),
                &LmiOptions::default(),
            )
            .unwrap();
            assert!((d.bound / lqr.p[(0, 0)] - 1.0).abs() < 1e-6);
        }
    }
    assert!(errors > 0, "expected the raw cheap-control solves to fail");
}

#[test]
fn malformed_inputs_are_invalid() {
    let v = pid_plant(-2.0, 0.0, 1.0);
    let opts = LmiOptions::default();
    let bad = |r: Result<_, TuneError>| matches!(r, Err(TuneError::InvalidInput(_)));
    assert!(bad(lmi_design(
        std::slice::from_ref(&v),
        &diag_weights([1.0; 3], 0.0),
        &gamma_e1(),
        &opts
    )));
    assert!(bad(lmi_design(
        std::slice::from_ref(&v),
        &diag_weights([1.0, -1.0, 1.0], 1.0),
        &gamma_e1(),
        &opts
    )));
    assert!(bad(lmi_design(
        &[],
        &diag_weights([1.0; 3], 1.0),
        &gamma_e1(),
        &opts
    )));
    let mut nan = v.clone();
    nan.a[(1, 0)] = f64::NAN;
    assert!(bad(lmi_design(
        &[nan],
        &diag_weights([1.0; 3], 1.0),
        &gamma_e1(),
        &opts
    )));
    let short = Objective::MinGamma {
        x0: DVector::from_row_slice(&[1.0, 0.0]),
    };
    assert!(bad(lmi_design(
        std::slice::from_ref(&v),
        &diag_weights([1.0; 3], 1.0),
        &short,
        &opts
    )));
}

fn claim(k: &DMatrix<f64>, bound: f64) -> Claim<'_> {
    Claim {
        k,
        bound,
        ptilde: None,
    }
}

#[test]
fn verifier_rejects_unstable_gain_and_violated_bound() {
    let verts = [pid_plant(-2.0, 0.0, 1.0), pid_plant(-2.0, 0.0, 3.0)];
    let wt = diag_weights([1.0; 3], 1.0);
    let lqr = care_design(&verts[0], &wt).unwrap();
    // K = 0 leaves the integrator pole at 0.
    let zero = DMatrix::zeros(1, 3);
    assert!(matches!(
        verify(&verts, &wt, &gamma_e1(), claim(&zero, 1e9), None),
        Err(VerificationFailure::Unstable { vertex: 0, .. })
    ));
    // A bound below the true cost.
    let j0 = lqr.p[(0, 0)];
    assert!(matches!(
        verify(&verts, &wt, &gamma_e1(), claim(&lqr.k, 0.5 * j0), None),
        Err(VerificationFailure::CostAboveBound { vertex: 0, .. })
    ));
    // One vertex: a valid but loose bound is a false optimum.
    assert!(matches!(
        verify(&verts[..1], &wt, &gamma_e1(), claim(&lqr.k, 2.0 * j0), None),
        Err(VerificationFailure::Suboptimal { .. })
    ));
    assert!(
        verify(
            &verts[..1],
            &wt,
            &gamma_e1(),
            claim(&lqr.k, j0 * (1.0 + 1e-9)),
            None
        )
        .is_ok()
    );
    // The exact certificate P̃ = P_lqr⁻¹ passes; half of P_lqr leaves half the decay undelivered
    // (residual 0.5) even though the claimed bound is met.
    let exact = lqr.p.clone().try_inverse().unwrap();
    let ok = Claim {
        k: &lqr.k,
        bound: j0 * (1.0 + 1e-9),
        ptilde: Some(&exact),
    };
    assert!(verify(&verts[..1], &wt, &gamma_e1(), ok, None).is_ok());
    let loose = &exact * 2.0;
    let bad = Claim {
        k: &lqr.k,
        bound: j0 * (1.0 + 1e-9),
        ptilde: Some(&loose),
    };
    match verify(&verts[..1], &wt, &gamma_e1(), bad, None) {
        Err(VerificationFailure::CertificateViolated {
            vertex: 0,
            residual,
        }) => assert!((residual - 0.5).abs() < 1e-6),
        r => panic!("{r:?}"),
    }
}
