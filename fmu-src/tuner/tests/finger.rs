//! The finger: linearisation at the Table I points, the default design and its closed loop.

use sma_physics::statics::{branch_xi, gravity_torque, strain, stress};
use sma_physics::{Branch, Params};
use sma_tune::closed_loop::{LoopSetup, step_response};
use sma_tune::default_design::{default_design, robust_heating_design};
use sma_tune::linearise::{heating_band_points, table1_points};
use sma_tune::{LmiOptions, TuneError, lmi_design};

/// θ̈ (rad/s²) of the nonlinear plant in the up-positive frame θ = −φ, with ξ on `branch`.
fn theta_ddot(p: &Params, theta: f64, theta_dot: f64, t: f64, branch: Branch) -> f64 {
    let phi_deg = (-theta).to_degrees();
    let sigma = stress(p, strain(p, phi_deg), t, branch_xi(p, t, branch)).max(0.0);
    (p.tendon_gain() * sigma
        - gravity_torque(p, phi_deg)
        - p.finger.load_torque
        - p.damping_coefficient() * theta_dot)
        / p.inertia()
}

#[test]
fn linearisation_matches_finite_differences_of_the_nonlinear_plant() {
    let p = Params::calibrated();
    for op in table1_points(&p) {
        let l = &op.lin;
        let (th0, t0, br) = (-l.phi_deg.to_radians(), l.t0, l.branch);
        let (hth, ht) = (1e-6, 1e-4);
        let d_theta = (theta_ddot(&p, th0 + hth, 0.0, t0, br)
            - theta_ddot(&p, th0 - hth, 0.0, t0, br))
            / (2.0 * hth);
        let d_rate =
            (theta_ddot(&p, th0, 1e-3, t0, br) - theta_ddot(&p, th0, -1e-3, t0, br)) / 2e-3;
        let d_temp = (theta_ddot(&p, th0, 0.0, t0 + ht, br)
            - theta_ddot(&p, th0, 0.0, t0 - ht, br))
            / (2.0 * ht);
        let v = &op.vertex;
        assert!(
            (v.a[(1, 0)] / d_theta - 1.0).abs() < 1e-5,
            "{}: A21 {} vs FD {d_theta}",
            op.label,
            v.a[(1, 0)]
        );
        assert!(
            (v.a[(1, 1)] / d_rate - 1.0).abs() < 1e-9,
            "{}: A22",
            op.label
        );
        assert!(
            (v.b[(1, 0)] - d_temp).abs() < 1e-4 * d_temp.abs().max(1.0),
            "{}: b {} vs FD {d_temp}",
            op.label,
            v.b[(1, 0)]
        );
        // At the equilibrium the constant term of eq. 10 vanishes.
        assert!(
            theta_ddot(&p, th0, 0.0, t0, br).abs() < 1e-6,
            "{}: not an equilibrium",
            op.label
        );
        // Eq. 20: d(−∫e)/dt = δθ; the integral state has no input and no feedback of its own.
        assert_eq!(
            (v.a[(2, 0)], v.a[(2, 1)], v.a[(2, 2)], v.b[(2, 0)]),
            (1.0, 0.0, 0.0, 0.0)
        );
        assert_eq!((v.a[(0, 0)], v.a[(0, 1)], v.b[(0, 0)]), (0.0, 1.0, 0.0));
    }
}

#[test]
fn design_vertex_matches_the_model_note() {
    // sma-model note §3.2: A_a = [[0,1,0],[−5122,−75.2,0],[1,0,0]], B_a = [0, 105.0, 0]', φ0 = 10.60°,
    // for its joint damping ζ = 0.7; A22 = −c/I scales with ζ (the default is 1.5).
    let d = default_design(&Params::calibrated()).unwrap();
    let v = &d.point.vertex;
    let zeta = Params::calibrated().finger.damping_ratio;
    assert!((d.point.lin.phi_deg - 10.60).abs() < 0.01);
    assert!((v.a[(1, 0)] + 5122.0).abs() < 3.0);
    assert!((v.a[(1, 1)] + 75.2 * zeta / 0.7).abs() < 0.1 * zeta / 0.7);
    assert!((v.b[(1, 0)] - 105.0).abs() < 0.5);
}

#[test]
fn pure_phase_points_reverse_the_input_and_all_15_cannot_share_a_design() {
    let p = Params::calibrated();
    let pts = table1_points(&p);
    for op in &pts {
        let pure = matches!(op.label.as_str(), "h33" | "h91.5" | "c99");
        assert_eq!(
            op.vertex.b[(1, 0)] < 0.0,
            pure,
            "{}: b = {}",
            op.label,
            op.vertex.b[(1, 0)]
        );
    }
    let all: Vec<_> = pts.iter().map(|o| o.vertex.clone()).collect();
    let d = sma_tune::default_design::weights();
    let r = lmi_design(
        &all,
        &d,
        &sma_tune::default_design::objective(),
        &LmiOptions::default(),
    );
    assert!(
        matches!(r, Err(TuneError::InputVanishesInPolytope { .. })),
        "{r:?}"
    );
    assert_eq!(heating_band_points(&p).len(), 6);
}

#[test]
fn default_design_is_verified_and_equals_lqr() {
    let d = default_design(&Params::calibrated()).unwrap();
    assert!(d.lmi_care_diff < 1e-3, "LMI vs CARE {}", d.lmi_care_diff);
    let v = &d.lmi.verification;
    assert!(v.vertices[0].max_real_part < 0.0);
    assert!(v.worst_cost <= v.bound * (1.0 + 1e-6));
    // Signs: heating for a too-low finger (K_P, K_I > 0), damping (K_D > 0).
    assert!(
        d.gains.kp > 0.0 && d.gains.ki > 0.0 && d.gains.kd > 0.0,
        "{:?}",
        d.gains
    );
}

#[test]
fn default_gains_meet_the_closed_loop_spec() {
    // ±0.3° by 20 s for 5/10/15° with 0.4 s delay; overshoot ≤ 1° (thermal: quasi-static plant;
    // the dynamic 5° step swings the wire mode past the target for any gains, so only 10/15°
    // are held to it there). 20° fails as in the paper's Fig. 11.
    let p = Params::calibrated();
    let g = default_design(&p).unwrap().gains;
    let dynamic = LoopSetup::nominal(&p);
    let quasi = LoopSetup {
        mode: sma_physics::Mode::QuasiStatic,
        ..dynamic
    };
    for r in [5.0, 10.0, 15.0] {
        for (name, setup) in [("dynamic", &dynamic), ("quasi-static", &quasi)] {
            let s = step_response(setup, &g, r, 20.0, 0.3).unwrap();
            assert!(
                s.settle_time.is_some_and(|t| t <= 20.0),
                "{name} {r}°: φ(20 s) = {}",
                s.phi_end
            );
            if r > 5.0 || name == "quasi-static" {
                assert!(s.overshoot <= 1.0, "{name} {r}°: overshoot {}", s.overshoot);
            }
        }
    }
    let s20 = step_response(&dynamic, &g, 20.0, 20.0, 0.3).unwrap();
    assert!(
        s20.phi_end > 25.0,
        "20° unexpectedly reached: {}",
        s20.phi_end
    );
}

#[test]
fn default_gains_keep_their_margin_with_literal_kinetics() {
    let lit = Params::paper();
    let g = default_design(&Params::calibrated()).unwrap().gains;
    for r in [10.0, 15.0] {
        let s = step_response(&LoopSetup::nominal(&lit), &g, r, 20.0, 0.3).unwrap();
        assert!(
            s.settle_time.is_some() && s.overshoot <= 1.0,
            "LITERAL {r}°: {s:?}"
        );
    }
}

#[test]
fn robust_heating_polytope_is_verified_but_overshoots_into_the_trap() {
    // Why the paper's robust polytope is not the default.
    let p = Params::calibrated();
    let (points, d) = robust_heating_design(&p).unwrap();
    assert_eq!(d.verification.vertices.len(), points.len());
    assert!(
        d.verification
            .vertices
            .iter()
            .all(|c| c.max_real_part < 0.0 && c.cost <= d.bound * (1.0 + 1e-6))
    );
    let g = sma_tune::PidGains::from_state_gain(&d.k).unwrap();
    let s = step_response(&LoopSetup::nominal(&p), &g, 10.0, 20.0, 0.3).unwrap();
    assert!(s.overshoot > 1.0 && s.settle_time.is_none(), "{s:?}");
}
