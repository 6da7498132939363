//! Driver mode: the wire follows a temperature command within the bound derived in
//! `sma_thermal::driver`, the current stays in [0, i_max], and results do not depend on
//! the communication step.

use sma_thermal::{Drive, ThermalParams, WireThermal};

/// Runs `Drive::Temperature(t_cmd)` from `t0` with step `h` to `stop` and calls `each(t, wire)`.
fn drive(
    p: ThermalParams,
    t0: f64,
    t_cmd: f64,
    h: f64,
    stop: f64,
    mut each: impl FnMut(f64, &WireThermal),
) -> WireThermal {
    let mut wire = WireThermal::new(p, t0).unwrap();
    let n = (stop / h).round() as usize;
    for k in 1..=n {
        wire.advance(Drive::Temperature(t_cmd), h).unwrap();
        each(k as f64 * h, &wire);
    }
    wire
}

#[test]
fn unsaturated_approach_is_first_order_with_tau_drive() {
    let p = ThermalParams::default();
    let (t0, t_cmd) = (23.0, 91.5);
    let mut worst = 0.0f64;
    let mut i_peak = 0.0f64;
    drive(p, t0, t_cmd, 1e-3, 5.0, |t, w| {
        let exact = t_cmd + (t0 - t_cmd) * (-t / p.tau_drive).exp();
        worst = worst.max((w.outputs().t_wire - exact).abs());
        i_peak = i_peak.max(w.outputs().current);
    });
    println!("max |T - first-order| = {worst:.2e} K, peak current {i_peak:.4} A");
    assert!(worst < 1e-9 * (t_cmd - t0), "{worst}");
    assert!(i_peak < p.i_max);
}

#[test]
fn saturated_approach_stays_within_the_derived_bound() {
    let p = ThermalParams {
        i_max: 0.2,
        ..ThermalParams::default()
    };
    let (t0, t_cmd) = (23.0, 91.5);
    let e0 = t_cmd - t0;
    let delta = p.steady_temperature(p.i_max) - t_cmd;
    let tau_bound = p.tau_drive.max(p.time_constant() * e0 / (e0 + delta));
    let (mut saturated, mut worst_margin) = (false, f64::INFINITY);
    let wire = drive(p, t0, t_cmd, 1e-3, 10.0, |t, w| {
        let out = w.outputs();
        assert!(
            out.current >= 0.0 && out.current <= p.i_max,
            "i = {}",
            out.current
        );
        assert!(
            out.t_wire <= t_cmd + 1e-9,
            "overshoot at {t}: {}",
            out.t_wire
        );
        saturated |= out.current == p.i_max;
        let bound = e0 * (-t / tau_bound).exp();
        worst_margin = worst_margin.min(bound - (t_cmd - out.t_wire));
    });
    println!(
        "bound tau {tau_bound:.4} s, smallest margin {worst_margin:.3e} K, T(10 s) = {:.9}",
        wire.outputs().t_wire
    );
    assert!(saturated, "i_max = 0.2 A should saturate the first heating");
    assert!(worst_margin > -1e-9);
    assert!((wire.outputs().t_wire - t_cmd).abs() < 1e-6);
}

#[test]
fn cooling_is_passive_and_never_below_ambient() {
    let p = ThermalParams::default();
    let t0 = 91.5;
    let wire = drive(p, t0, -50.0, 1e-2, 20.0, |t, w| {
        let out = w.outputs();
        assert_eq!(out.current, 0.0);
        let passive = p.t_ambient + (t0 - p.t_ambient) * (-t / p.time_constant()).exp();
        assert!((out.t_wire - passive).abs() < 1e-9, "t = {t}");
        assert!(out.t_wire >= p.t_ambient);
    });
    assert!((wire.outputs().t_wire - p.t_ambient).abs() < 1e-6);
}

#[test]
fn unreachable_command_settles_at_full_current() {
    let p = ThermalParams::default();
    let t_top = p.steady_temperature(p.i_max);
    let wire = drive(p, 23.0, t_top + 100.0, 1e-2, 30.0, |_, w| {
        assert!(w.outputs().current <= p.i_max);
    });
    assert_eq!(wire.outputs().current, p.i_max);
    assert!((wire.outputs().t_wire - t_top).abs() < 1e-6);
}

/// Command schedule that steps up, partly down and up again, so the saturation and the
/// zero-current clip are both crossed. Steps cycle through `steps` (s) and are cut at the
/// command changes, as a master's communication points would be.
fn schedule(p: ThermalParams, steps: &[f64]) -> (f64, f64) {
    let mut wire = WireThermal::new(p, 23.0).unwrap();
    let mut sizes = steps.iter().cycle();
    let mut t = 0.0;
    for (end, t_cmd) in [(2.0, 80.0), (4.0, 45.0), (6.0, 70.0)] {
        while t < end - 1e-12 {
            let h = sizes.next().unwrap().min(end - t);
            wire.advance(Drive::Temperature(t_cmd), h).unwrap();
            t += h;
        }
        t = end;
    }
    (wire.outputs().t_wire, wire.xi())
}

#[test]
fn driver_results_do_not_depend_on_the_step() {
    for latent in [false, true] {
        let p = ThermalParams {
            i_max: 0.25,
            latent_heat_enabled: latent,
            ..ThermalParams::default()
        };
        let reference = schedule(p, &[1e-3]);
        for steps in [
            vec![1e-2],
            vec![0.1],
            vec![0.5],
            vec![0.0137, 7.1e-4, 0.0292, 0.31],
        ] {
            let got = schedule(p, &steps);
            let dt = (got.0 - reference.0).abs();
            println!(
                "latent {latent}, steps {steps:?}: T = {:.12} (dT {dt:.1e}), xi {:.12} (dxi {:.1e})",
                got.0,
                got.1,
                (got.1 - reference.1).abs()
            );
            assert!(dt < 1e-8, "{steps:?}: {got:?} vs {reference:?}");
            // Latent heat makes c_eff jump where ξ starts to move (A_s, M_s, re-entry into
            // a bound); RK4 is only first order across such a kink, and the substep grids of
            // different step sequences straddle it differently.
            assert!((got.1 - reference.1).abs() < 1e-6);
        }
    }
}

#[test]
fn zero_step_refreshes_the_driver_current() {
    let p = ThermalParams::default();
    let mut wire = WireThermal::new(p, 50.0).unwrap();
    wire.advance(Drive::Temperature(50.0), 0.0).unwrap();
    assert_eq!(wire.outputs().t_wire, 50.0);
    let hold = wire.outputs().current;
    assert!((hold - p.steady_current(50.0)).abs() < 1e-12, "{hold}");
}
