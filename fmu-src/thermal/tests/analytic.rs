//! Constant current, no latent heat: the wire must follow the closed-form solution of the
//! lumped ODE, T(t) = T_ss + (T0 − T_ss) exp(−t/τ), whatever the step sequence.

use sma_thermal::{Drive, ThermalParams, WireThermal};

const CURRENT: f64 = 0.153;
const T0: f64 = 23.0;

fn analytic(p: &ThermalParams, t: f64) -> f64 {
    let t_ss = p.steady_temperature(CURRENT);
    t_ss + (T0 - t_ss) * (-t / p.time_constant()).exp()
}

/// Steps of sizes `steps` (cycled) up to `stop`, s; returns the worst relative error of the
/// temperature rise T − T_amb against the closed form, and the final temperature.
fn run(steps: &[f64], stop: f64) -> (f64, f64) {
    let p = ThermalParams::default();
    let mut wire = WireThermal::new(p, T0).unwrap();
    let (mut t, mut worst) = (0.0, 0.0f64);
    for &h in steps.iter().cycle() {
        let h = h.min(stop - t);
        wire.advance(Drive::Current(CURRENT), h).unwrap();
        t += h;
        let exact = analytic(&p, t) - p.t_ambient;
        let got = wire.outputs().t_wire - p.t_ambient;
        worst = worst.max(((got - exact) / exact).abs());
        if t >= stop {
            break;
        }
    }
    (worst, wire.outputs().t_wire)
}

/// Deterministic irregular steps between 1e-5 s and 0.3 s.
fn irregular() -> Vec<f64> {
    let mut x: u64 = 0x2545_f491_4f6c_dd1d;
    (0..997)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let r = (x >> 11) as f64 / (1u64 << 53) as f64;
            1e-5 * (3e4f64).powf(r)
        })
        .collect()
}

#[test]
fn default_wire_constants_match_the_note() {
    let p = ThermalParams::default();
    let t_ss = p.steady_temperature(CURRENT);
    let tau = p.time_constant();
    println!(
        "T_ss = {t_ss:.4} degC, tau = {tau:.5} s, R = {:.4} Ohm",
        p.resistance()
    );
    // "about 91 degC in still air", "about 1 s" (note: 0.99 s, 153 mA for 91.5 degC)
    assert!((90.0..93.0).contains(&t_ss), "T_ss = {t_ss}");
    assert!((0.95..1.02).contains(&tau), "tau = {tau}");
    assert!((34.0..36.0).contains(&p.resistance()));
    let i_ss = p.steady_current(91.5);
    assert!((0.150..0.156).contains(&i_ss), "i_ss(91.5) = {i_ss}");
}

#[test]
fn matches_closed_form_for_many_step_sequences() {
    let stop = 8.0;
    let sequences: [(&str, Vec<f64>); 5] = [
        ("1 ms", vec![1e-3]),
        ("10 ms", vec![1e-2]),
        ("0.25 s", vec![0.25]),
        ("mixed", vec![1e-4, 0.05, 3e-3, 0.4, 0.0]),
        ("irregular", irregular()),
    ];
    for (name, steps) in sequences {
        let (worst, t_end) = run(&steps, stop);
        println!("{name}: max rel. error {worst:.2e}, T(8 s) = {t_end:.6}");
        assert!(worst < 1e-12, "{name}: {worst}");
    }
}

#[test]
fn reaches_steady_state_with_the_time_constant() {
    let p = ThermalParams::default();
    let mut wire = WireThermal::new(p, T0).unwrap();
    let t_ss = p.steady_temperature(CURRENT);
    let target = T0 + (1.0 - (-1.0f64).exp()) * (t_ss - T0);
    let (mut t, mut prev, h) = (0.0, T0, 1e-3);
    let mut t63 = f64::NAN;
    while t < 10.0 {
        wire.advance(Drive::Current(CURRENT), h).unwrap();
        t += h;
        let now = wire.outputs().t_wire;
        if t63.is_nan() && now >= target {
            t63 = t - h + h * (target - prev) / (now - prev);
        }
        prev = now;
    }
    let out = wire.outputs();
    println!("T(10 s) = {:.6} degC, 63 % rise at {t63:.5} s", out.t_wire);
    assert!((t63 - p.time_constant()).abs() < 1e-4, "t63 = {t63}");
    assert!((out.t_wire - t_ss).abs() / (t_ss - T0) < 1e-4);
    assert!((out.power - CURRENT * CURRENT * out.resistance).abs() < 1e-15);
    assert_eq!(out.current, CURRENT);
}
