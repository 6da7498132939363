//! Bad parameters and bad step inputs give the documented errors, never a panic.

mod common;

use common::Rng;
use sma_physics::{FIELDS, Mode, N_FIELDS, ParamError, Params, Plant, StepError};

/// A change to a parameter set.
type Mutation = fn(&mut Params);

fn field_of(p: &Params) -> &'static str {
    match p.validate() {
        Err(ParamError { field, .. }) => field,
        Ok(()) => "ok",
    }
}

#[test]
fn each_rule_names_its_field() {
    let base = Params::calibrated();
    let cases: &[(Mutation, &str)] = &[
        (|p| p.sma.a_f = p.sma.a_s, "sma.a_f"),
        (|p| p.sma.a_f = 60.0, "sma.a_f"),
        (|p| p.sma.m_f = p.sma.m_s, "sma.m_f"),
        (|p| p.sma.m_f = 55.0, "sma.m_f"),
        (|p| p.sma.m_s = 70.0, "sma.m_s"),
        (|p| p.sma.e_a = 0.0, "sma.e_a"),
        (|p| p.sma.e_m = -30e9, "sma.e_m"),
        (|p| p.sma.finish_fraction = 1.0, "sma.finish_fraction"),
        (|p| p.sma.finish_fraction = 0.0, "sma.finish_fraction"),
        (|p| p.sma.h_max = 0.0, "sma.h_max"),
        (|p| p.finger.mass = 0.0, "finger.mass"),
        (|p| p.finger.mass = -0.03, "finger.mass"),
        (|p| p.finger.length = 0.0, "finger.length"),
        (|p| p.finger.delta = -1e-3, "finger.delta"),
        (|p| p.finger.g = 0.0, "finger.g"),
        (|p| p.finger.damping_ratio = -0.1, "finger.damping_ratio"),
        (|p| p.wire.diameter = 0.0, "wire.diameter"),
        (|p| p.wire.length = -0.2, "wire.length"),
        (|p| p.wire.count = 0.0, "wire.count"),
        (|p| p.wire.count = 1.5, "wire.count"),
        (|p| p.delay = -0.4, "delay"),
        (|p| p.phi0 = 95.0, "phi0"),
        (|p| p.t_phi0 = 70.0, "t_phi0"),
        (|p| p.phi0 = -10.0, "prestrain (from phi0)"),
        (|p| p.phi0 = 89.0, "prestrain (from phi0)"),
        (|p| p.wire.length = 50.0, "wire stiffness n·A·δ²·min(E)/L_w"),
        (|p| p.finger.load_torque = 1.0, "finger.load_torque"),
        (|p| p.finger.mass = 1e-9, "mechanical rate c/I + √(k/I)"),
        (
            |p| p.finger.damping_ratio = 1e4,
            "mechanical rate c/I + √(k/I)",
        ),
        (|p| p.sma.e_a = f64::NAN, "sma.e_a"),
        (|p| p.delay = f64::INFINITY, "delay"),
        (
            |p| p.finger.load_torque = f64::NEG_INFINITY,
            "finger.load_torque",
        ),
    ];
    for &(mutate, want) in cases {
        let mut p = base;
        mutate(&mut p);
        assert_eq!(field_of(&p), want, "{:?}", p.validate());
        let e = Plant::new(p, Mode::Dynamic, 23.0).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains(want), "{msg}");
        assert!(msg.contains(&format!("{}", e.value)), "{msg}");
    }
}

#[test]
fn messages_name_field_and_value() {
    let mut p = Params::calibrated();
    p.sma.a_f = 60.0;
    let msg = p.validate().unwrap_err().to_string();
    assert_eq!(
        msg,
        "invalid parameter sma.a_f = 60: must exceed sma.a_s (A_f ≤ A_s) (sma.a_s = 65.5)"
    );
    let e: Box<dyn std::error::Error> = Box::new(p.validate().unwrap_err());
    assert!(!e.to_string().is_empty());
}

#[test]
fn arbitrary_garbage_never_panics() {
    let specials = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        0.0,
        -0.0,
        -1.0,
        1e-300,
        1e300,
        f64::MAX,
        f64::MIN_POSITIVE,
    ];
    let mut rng = Rng::new(3);
    for i in 0..N_FIELDS {
        for &v in &specials {
            let mut a = Params::calibrated().to_array();
            a[i] = v;
            let p = Params::from_array(&a);
            let r = std::panic::catch_unwind(|| {
                let _ = p.validate();
                if let Ok(mut plant) = Plant::new(p, Mode::Dynamic, 40.0) {
                    plant.advance(90.0, 0.05).unwrap();
                    assert!(
                        plant.outputs().phi_deg.is_finite(),
                        "{} = {v}",
                        FIELDS[i].name
                    );
                }
                let _ = sma_physics::statics::equilibrium_phi_deg(&p, 70.0, 0.5);
                let _ = sma_physics::report::table1_rows(&p);
                let _ = sma_physics::statics::linearize(&p, 70.0, sma_physics::Branch::Heating);
            });
            assert!(r.is_ok(), "panic with {} = {v}", FIELDS[i].name);
        }
    }
    // random perturbations of everything at once
    for _ in 0..2000 {
        let mut a = Params::calibrated().to_array();
        for x in a.iter_mut() {
            *x *= rng.range(-2.0, 3.0);
        }
        let p = Params::from_array(&a);
        let r = std::panic::catch_unwind(|| {
            if let Ok(mut plant) = Plant::new(p, Mode::QuasiStatic, 40.0) {
                plant.advance(90.0, 0.5).unwrap();
            }
        });
        assert!(r.is_ok(), "{p:?}");
    }
}

#[test]
fn bad_steps_are_refused_and_leave_the_plant_unchanged() {
    let mut plant = Plant::new(Params::calibrated(), Mode::Dynamic, 33.0).unwrap();
    plant.advance(80.0, 0.3).unwrap();
    let mut before = Vec::new();
    plant.save(&mut before);
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(
            plant
                .advance(50.0, h)
                .map_err(|e| matches!(e, StepError::InvalidStep(_))),
            Err(true),
            "h = {h}"
        );
    }
    // Finite but beyond the largest step: refused before any work, as too long.
    for h in [f64::MAX, 1e4, plant.max_step() * 1.000_001] {
        assert_eq!(
            plant.advance(50.0, h),
            Err(StepError::TooLong {
                h,
                max: plant.max_step()
            }),
            "h = {h}"
        );
    }
    for t in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -300.0, 2e4] {
        let e = plant.advance(t, 1e-3).unwrap_err();
        assert!(matches!(e, StepError::InvalidTemperature(_)), "{t}");
        assert!(e.to_string().contains("temperature"));
    }
    let mut after = Vec::new();
    plant.save(&mut after);
    assert_eq!(before, after);
    assert!(Plant::new(Params::calibrated(), Mode::Dynamic, f64::NAN).is_err());
    assert_eq!(
        Plant::new(Params::calibrated(), Mode::Dynamic, f64::NAN)
            .unwrap_err()
            .field,
        "t_wire_initial"
    );
}

#[test]
fn set_params_accepts_tunables_and_refuses_fixed_fields() {
    let mut plant = Plant::new(Params::calibrated(), Mode::QuasiStatic, 70.0).unwrap();
    let phi = plant.outputs().phi_deg;
    let mut p = *plant.params();
    p.finger.damping_ratio = 0.2;
    p.finger.load_torque = 1e-3;
    plant.set_params(p).unwrap();
    assert!(plant.outputs().phi_deg > phi, "extra load lowers the link");
    let fixed: &[(&str, Mutation)] = &[
        ("delay", |p| p.delay = 0.5),
        ("phi0", |p| p.phi0 = 25.0),
        ("wire.length", |p| p.wire.length *= 1.01),
        ("finger.mass", |p| p.finger.mass = 0.04),
    ];
    for &(name, mutate) in fixed {
        let mut q = *plant.params();
        mutate(&mut q);
        assert!(!q.fixed_fields_equal(plant.params()));
        let e = plant.set_params(q).unwrap_err();
        assert_eq!(e.field, name);
    }
    let mut q = *plant.params();
    q.finger.damping_ratio = f64::NAN;
    assert_eq!(
        plant.set_params(q).unwrap_err().field,
        "finger.damping_ratio"
    );
    assert_eq!(
        plant.params().finger.damping_ratio,
        0.2,
        "unchanged after a refusal"
    );
}

#[test]
fn the_step_cap_leaves_room_for_every_normal_step() {
    // At the defaults the cap is 1e6 substeps of 0.25 ms: 250 s, far above a 10 s step.
    let mut plant = Plant::new(Params::calibrated(), Mode::Dynamic, 33.0).unwrap();
    assert!(
        (plant.max_step() - 250.0).abs() < 1e-9,
        "{}",
        plant.max_step()
    );
    plant.advance(80.0, 10.0).unwrap();
    let quasi = Plant::new(Params::calibrated(), Mode::QuasiStatic, 33.0).unwrap();
    assert_eq!(quasi.max_step(), sma_physics::H_MAX);
}
