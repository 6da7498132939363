//! Step-size independence: the communication step does not change the trajectory.

use sma_physics::{Mode, Params, Plant};

/// Input staircase on a 0.01 s grid (index = time / 0.01 s): heating through the
/// transformation, partial cooling into the forward transformation (the tendon goes slack
/// and takes up again), reheating, cooling to ambient.
fn input(grid: usize) -> f64 {
    match grid {
        0..50 => 33.0,
        50..200 => 70.25,
        200..400 => 91.5,
        400..550 => 60.0,
        550..700 => 45.0,
        700..850 => 75.0,
        _ => 23.0,
    }
}

/// Runs 10 s with step `h` = 0.01 s / `per_grid`; returns the angle (rad) at every 0.01 s.
fn run(per_grid: usize, mode: Mode) -> Vec<f64> {
    let h = 0.01 / per_grid as f64;
    let mut plant = Plant::new(Params::calibrated(), mode, 33.0).unwrap();
    let mut out = Vec::with_capacity(1000);
    for grid in 0..1000 {
        for _ in 0..per_grid {
            plant.advance(input(grid), h).unwrap();
        }
        out.push(plant.outputs().phi_deg.to_radians());
    }
    assert!((plant.time() - 10.0).abs() < 1e-9);
    out
}

#[test]
fn steps_of_1e_4_1e_3_1e_2_give_the_same_angle() {
    for mode in [Mode::Dynamic, Mode::QuasiStatic] {
        let a = run(100, mode);
        let b = run(10, mode);
        let c = run(1, mode);
        let diff = |x: &[f64], y: &[f64]| {
            x.iter()
                .zip(y)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max)
        };
        let (ab, ac, bc) = (diff(&a, &b), diff(&a, &c), diff(&b, &c));
        println!(
            "{mode:?}: max |Δφ| over all 0.01 s points: 1e-4 vs 1e-3 {ab:.2e}, 1e-4 vs 1e-2 {ac:.2e}, 1e-3 vs 1e-2 {bc:.2e} rad; at 10 s {:.2e}",
            (a[999] - c[999]).abs()
        );
        assert!(ab < 1e-6 && ac < 1e-6 && bc < 1e-6);
        // the run is not trivially at rest: it moves by tens of degrees
        let span =
            a.iter().cloned().fold(f64::MIN, f64::max) - a.iter().cloned().fold(f64::MAX, f64::min);
        assert!(span > 0.2, "{span}");
    }
}

#[test]
fn one_big_step_equals_many_small_ones() {
    // a single 10 s call against 10 000 calls: same breakpoints, same substep rule
    let mut a = Plant::new(Params::calibrated(), Mode::Dynamic, 33.0).unwrap();
    let mut b = a.clone();
    a.advance(91.5, 10.0).unwrap();
    for _ in 0..10_000 {
        b.advance(91.5, 1e-3).unwrap();
    }
    let d = (a.outputs().phi_deg - b.outputs().phi_deg)
        .abs()
        .to_radians();
    assert!(d < 1e-9, "{d}");
}
