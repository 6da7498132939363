//! Transport delay: the response starts exactly `delay` after an input step.

mod common;

use common::Rng;
use sma_physics::{DELAY_CAPACITY, Mode, Params, Plant, max_jitter};

/// Runs `steps` from a cold start, stepping the input from 33 to 91.5 °C at the start of
/// step `k_step`; returns (time, phi_deg, t_wire_delayed) after every step and the step time.
fn run(mode: Mode, steps: &[f64], k_step: usize) -> (Vec<(f64, f64, f64)>, f64) {
    let mut plant = Plant::new(Params::calibrated(), mode, 33.0).unwrap();
    let mut out = Vec::new();
    let mut t_step = f64::NAN;
    for (k, &h) in steps.iter().enumerate() {
        if k == k_step {
            t_step = plant.time();
        }
        let t_in = if k >= k_step { 91.5 } else { 33.0 };
        plant.advance(t_in, h).unwrap();
        let o = plant.outputs();
        out.push((plant.time(), o.phi_deg, o.t_wire_delayed));
    }
    (out, t_step)
}

fn check_onset(mode: Mode, steps: &[f64], k_step: usize) -> usize {
    let (out, t_step) = run(mode, steps, k_step);
    let due = t_step + 0.4;
    let phi0 = 20.0;
    let mut after = 0;
    for &(t, phi, td) in &out {
        if t < due {
            assert_eq!(td, 33.0, "{mode:?}: delayed input changed early at {t}");
            assert!(
                (phi - phi0).abs() < 1e-9,
                "{mode:?}: angle moved early at {t}: {phi}"
            );
        } else {
            assert_eq!(td, 91.5, "{mode:?}: delayed input late at {t}");
            if t > due + 0.02 {
                assert!(phi < phi0 - 0.05, "{mode:?}: no response at {t}: {phi}");
                after += 1;
            }
        }
    }
    after
}

#[test]
fn fixed_steps_respond_0_4_s_later_not_before() {
    let steps = vec![1e-3; 3000];
    for mode in [Mode::Dynamic, Mode::QuasiStatic] {
        assert!(check_onset(mode, &steps, 1000) > 100);
    }
    // quasi-static: the first output at or after the breakpoint is already at 5°
    let (out, t_step) = run(Mode::QuasiStatic, &[0.1; 20], 3);
    let first = out.iter().find(|o| o.0 >= t_step + 0.4).unwrap();
    assert!((first.1 - 5.0).abs() < 1e-9, "{first:?}");
}

#[test]
fn irregular_steps_respond_0_4_s_later_not_before() {
    let mut rng = Rng::new(7);
    for trial in 0..20 {
        let steps: Vec<f64> = (0..600).map(|_| rng.log_range(1e-5, 0.05)).collect();
        let k_step = 50 + trial * 7;
        for mode in [Mode::Dynamic, Mode::QuasiStatic] {
            check_onset(mode, &steps, k_step);
        }
    }
}

#[test]
fn irregular_steps_follow_the_same_trajectory() {
    // the delayed breakpoint falls inside different intervals; the trajectories agree
    let mut rng = Rng::new(11);
    let steps: Vec<f64> = (0..800).map(|_| rng.log_range(1e-4, 0.05)).collect();
    let (a, _) = run(Mode::Dynamic, &steps, 100);
    // the same run with every interval split in three uneven parts
    let mut fine = Vec::new();
    let mut ends = Vec::new();
    for (k, &h) in steps.iter().enumerate() {
        for part in [0.3, 0.5, 0.2] {
            fine.push(h * part);
        }
        ends.push(3 * k + 2);
        let _ = k;
    }
    let (b, _) = run(Mode::Dynamic, &fine, 300);
    let mut worst: f64 = 0.0;
    for (k, &e) in ends.iter().enumerate() {
        assert!((a[k].0 - b[e].0).abs() < 1e-12);
        worst = worst.max((a[k].1 - b[e].1).abs().to_radians());
    }
    println!("max angle difference, split vs unsplit: {worst:.3e} rad");
    assert!(worst < 1e-6, "{worst}");
}

#[test]
fn zero_delay_applies_the_input_at_once() {
    let p = Params {
        delay: 0.0,
        ..Params::calibrated()
    };
    let mut plant = Plant::new(p, Mode::QuasiStatic, 33.0).unwrap();
    plant.advance(91.5, 1e-3).unwrap();
    assert_eq!(plant.outputs().t_wire_delayed, 91.5);
    assert!((plant.outputs().phi_deg - 5.0).abs() < 1e-9);
}

#[test]
fn more_changes_than_capacity_are_merged_never_early() {
    // an input ramp that changes every 1e-5 s: 40 000 changes per 0.4 s window
    let p = Params::calibrated();
    let mut plant = Plant::new(p, Mode::Dynamic, 30.0).unwrap();
    let h = 1e-5;
    let value_at = |k: usize| 30.0 + 1e-3 * k as f64;
    let jitter = max_jitter(p.delay);
    for k in 0..60_000 {
        let t_in = plant.time();
        plant.advance(value_at(k), h).unwrap();
        assert!(plant.pending_inputs() <= DELAY_CAPACITY);
        let now = plant.time();
        let td = plant.outputs().t_wire_delayed;
        if now > p.delay + 2e-3 {
            // which input is shown: invert the ramp, compare its application time
            let shown = ((td - 30.0) / 1e-3).round() as usize;
            let applied = shown as f64 * h;
            assert!(
                applied <= now - p.delay + 1e-9,
                "early at {now}: input of {applied}"
            );
            assert!(
                applied >= now - p.delay - jitter - 2.0 * h,
                "late at {now}: input of {applied}"
            );
        }
        let _ = t_in;
    }
    assert!(plant.delay_merges() > 0);
    println!(
        "merges {}, jitter bound {:.1} µs",
        plant.delay_merges(),
        jitter * 1e6
    );
}
