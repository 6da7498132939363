//! Closed loops against the sma-physics plant (Gauss-Seidel at 1 ms, as the FMUs run).

use crate::tracking::step_loop::{at, nominal, overshoot, step_response};
use crate::tracking::{Tracking, TrackingError, TrackingParams};
use crate::tracking_schedule::POINTS;

fn tuning(approach_margin: f64) -> TrackingParams {
    TrackingParams {
        approach_margin,
        ..TrackingParams::default()
    }
}

/// The plant's angle every 1 ms for a step to `phi_ref`, deg.
fn run(plant_p: sma_physics::Params, approach_margin: f64, phi_ref: f64, stop: f64) -> Vec<f64> {
    step_response(tuning(approach_margin), plant_p, phi_ref, stop)
}

#[test]
fn a_first_move_stops_short_and_is_completed_after_the_look() {
    let phi = run(nominal(), 2.0, 10.0, 3.0);
    // the first move lands at the aim (the hold's expansion still to come) ...
    let first = at(&phi, 0.55);
    assert!((first - 12.0).abs() < 0.5, "after the first move {first}");
    // ... and the second, issued once the observer has seen the plant, on the target
    assert!((at(&phi, 3.0) - 10.0).abs() < 0.05, "{}", at(&phi, 3.0));
    assert!(overshoot(&phi, 10.0) < 0.05, "{}", overshoot(&phi, 10.0));
}

#[test]
fn a_plant_with_a_colder_heating_branch_overshoots_less() {
    let mut cold = nominal();
    cold.sma.a_s -= 2.0;
    cold.sma.a_f -= 2.0;
    let direct = run(cold, 0.0, 10.0, 10.0);
    let careful = run(cold, 2.0, 10.0, 10.0);
    let (o0, o2) = (overshoot(&direct, 10.0), overshoot(&careful, 10.0));
    assert!(
        o0 > 1.0,
        "the direct move must overshoot on this plant: {o0}"
    );
    assert!(o2 < o0 - 1.0, "margin 2°: {o2}, without: {o0}");
    assert!(
        (at(&careful, 10.0) - 10.0).abs() < 0.1,
        "{}",
        at(&careful, 10.0)
    );
}

#[test]
fn a_move_shorter_than_the_margin_goes_straight() {
    let phi = run(nominal(), 2.0, 31.0, 5.0);
    assert!((at(&phi, 5.0) - 31.0).abs() < 0.1, "{}", at(&phi, 5.0));
}

#[test]
fn a_negative_or_nan_margin_is_refused_by_name() {
    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        let err = Tracking::new(tuning(bad), &POINTS, nominal(), 23.0, 0.0).unwrap_err();
        assert!(
            matches!(err, TrackingError::Param("approach_margin", ..)),
            "{bad}: {err:?}"
        );
    }
}
