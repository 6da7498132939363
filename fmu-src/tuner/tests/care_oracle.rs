//! The nalgebra CARE solver: residual, closed form, scipy reference values, failure modes.

mod common;
use common::*;
use nalgebra::DMatrix;
use sma_tune::lyap::lyapunov;
use sma_tune::{TuneError, care};

#[test]
fn residual_is_tiny_and_closed_loop_hurwitz_on_plant_grid() {
    let mut worst: f64 = 0.0;
    for a in [-3.5, -2.0, -0.5, 0.5, 2.0, 3.5] {
        for b in [1e3, 1e4, 1e5] {
            for w in [
                diag_weights([1.0; 3], b * b),
                diag_weights([1.0, 0.01, 10.0], 1.0),
            ] {
                let v = pid_plant(a, 0.0, b);
                let s = care(&v.a, &v.b, &w.q, &w.r).expect("stabilisable plant");
                assert!(s.closed_loop_abscissa < 0.0);
                worst = worst.max(s.residual);
            }
        }
    }
    // The strain-coupled finger (model note §3.2) with the default weights.
    let v = pid_plant(-5122.0, -75.2, 105.0);
    let w = diag_weights([1e-3, 1e-6, 1.0], 1.0 / 60.0);
    worst = worst.max(care(&v.a, &v.b, &w.q, &w.r).unwrap().residual);
    assert!(worst < 1e-12, "worst relative residual {worst:e}");
}

#[test]
fn matches_scalar_closed_form() {
    // ẋ = a x + b u: 2aP − P²b²/r + q = 0 ⇒ P = r(a + √(a² + b²q/r))/b² = 3 for (1, 2, 3, 4).
    let m = |v: f64| DMatrix::from_element(1, 1, v);
    let s = care(&m(1.0), &m(2.0), &m(3.0), &m(4.0)).unwrap();
    assert!((s.p[(0, 0)] - 3.0).abs() < 1e-13, "P = {}", s.p[(0, 0)]);
    assert!((s.k[(0, 0)] - 1.5).abs() < 1e-13, "K = {}", s.k[(0, 0)]);
}

/// One reference case: plant pid_plant(a, c, b), Q = diag(q), R = r, and scipy's K and P (row-major).
struct ScipyCase {
    a: f64,
    c: f64,
    b: f64,
    q: [f64; 3],
    r: f64,
    k: [f64; 3],
    p: [f64; 9],
}

/// Reference values computed in this session with scipy 1.17.1 `scipy.linalg.solve_continuous_are`
/// (.venv/bin/python), K = R⁻¹B'P, copied verbatim from repr() (hence the allow).
#[test]
#[allow(clippy::excessive_precision)]
fn matches_scipy_solve_continuous_are() {
    let cases = [
        ScipyCase {
            a: -2.0,
            c: 0.0,
            b: 1e4,
            q: [1.0, 1.0, 1.0],
            r: 1e8,
            k: [
                8.8619008217946980e-05,
                1.6650465952473863e-04,
                9.9999999999210340e-05,
            ],
            p: [
                3.805640969611382,
                0.8861900821794697,
                1.6650465952515874, //
                0.8861900821794697,
                1.6650465952473863,
                0.9999999999921034, //
                1.6650465952515874,
                0.9999999999921034,
                2.886190082181734,
            ],
        },
        ScipyCase {
            a: 3.5,
            c: 0.0,
            b: 1.0,
            q: [1.0, 0.01, 10.0],
            r: 1.0,
            k: [9.938497621746718, 4.459483741812886, 3.162277660168391],
            p: [
                25.550097805711967,
                9.938497621746718,
                14.102125812618993, //
                9.938497621746718,
                4.459483741812886,
                3.162277660168391, //
                14.102125812618993,
                3.162277660168391,
                20.360317194296844,
            ],
        },
        ScipyCase {
            a: -5122.0,
            c: -75.2,
            b: 105.0,
            q: [1e-3, 1e-6, 1.0],
            r: 1.0 / 60.0,
            k: [
                1.1445324536718499e-01,
                1.5621692260759177e-03,
                7.7459666924149957e+00,
            ],
            p: [
                1.4097018485112528e-03,
                1.8167181804315076e-05,
                9.2661468079825726e-02, //
                1.8167181804315076e-05,
                2.4796336921839966e-07,
                1.2295185226055549e-03, //
                9.2661468079825726e-02,
                1.2295185226055549e-03,
                6.3123697232265785e+00,
            ],
        },
    ];
    for case in cases {
        let v = pid_plant(case.a, case.c, case.b);
        let w = diag_weights(case.q, case.r);
        let s = care(&v.a, &v.b, &w.q, &w.r).unwrap();
        let k_ref = DMatrix::from_row_slice(1, 3, &case.k);
        let p_ref = DMatrix::from_row_slice(3, 3, &case.p);
        let dk = max_rel_diff(&s.k, &k_ref);
        let dp = (&s.p - &p_ref).norm() / p_ref.norm();
        assert!(
            dk < 1e-9,
            "a = {}: K {} vs scipy {k_ref}: rel {dk:e}",
            case.a,
            s.k
        );
        assert!(dp < 1e-10, "a = {}: P rel diff {dp:e}", case.a);
    }
}

#[test]
fn rejects_unstabilisable_pair() {
    // B = 0 and A has the integrator eigenvalue 0 and +√2: no stabilising P.
    let v = pid_plant(2.0, 0.0, 0.0);
    let w = diag_weights([1.0; 3], 1.0);
    assert!(matches!(
        care(&v.a, &v.b, &w.q, &w.r),
        Err(TuneError::Care(_))
    ));
}

#[test]
fn lyapunov_matches_closed_form() {
    // A = diag(−1, −2), Q = [[2, 1], [1, 4]]: X_ij = Q_ij / (−λ_i − λ_j).
    let a = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -2.0]);
    let q = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 4.0]);
    let x = lyapunov(&a, &q).unwrap();
    let expect = DMatrix::from_row_slice(2, 2, &[1.0, 1.0 / 3.0, 1.0 / 3.0, 1.0]);
    assert!((x - expect).norm() < 1e-14);
}
