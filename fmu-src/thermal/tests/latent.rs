//! Latent heat on: energy is conserved, the steady state is unchanged, the band slows the
//! heating, and inside the hysteresis loop (ξ frozen) there is no latent heat at all.

use sma_thermal::{Drive, ThermalParams, WireThermal};

const CURRENT: f64 = 0.153;

fn latent() -> ThermalParams {
    ThermalParams {
        latent_heat_enabled: true,
        ..ThermalParams::default()
    }
}

/// Time, s, for a constant `CURRENT` to bring the wire from 23 degC to `target`.
fn time_to(p: ThermalParams, target: f64) -> f64 {
    let mut wire = WireThermal::new(p, 23.0).unwrap();
    let (mut t, h) = (0.0, 1e-3);
    while wire.outputs().t_wire < target {
        wire.advance(Drive::Current(CURRENT), h).unwrap();
        t += h;
    }
    t
}

#[test]
fn energy_in_equals_sensible_plus_latent_heat() {
    let p = latent();
    let mut wire = WireThermal::new(p, 23.0).unwrap();
    let (h, n) = (1e-4, 60_000);
    let (t0, xi0) = (wire.outputs().t_wire, wire.xi());
    // Trapezoidal rule on the convective loss; the Joule power is constant.
    let mut loss = 0.0;
    let mut prev = p.conductance() * (t0 - p.t_ambient);
    for _ in 0..n {
        wire.advance(Drive::Current(CURRENT), h).unwrap();
        let now = p.conductance() * (wire.outputs().t_wire - p.t_ambient);
        loss += 0.5 * h * (prev + now);
        prev = now;
    }
    let joule = CURRENT * CURRENT * p.resistance() * h * n as f64;
    let mass = p.thermal_mass() / p.heat_capacity;
    let (t1, xi1) = (wire.outputs().t_wire, wire.xi());
    let stored = p.thermal_mass() * (t1 - t0) - mass * p.latent_heat * (xi1 - xi0);
    let rel = ((joule - loss) - stored).abs() / stored;
    println!("T {t0} -> {t1:.6} degC, xi {xi0} -> {xi1:.6}, energy balance error {rel:.2e}");
    assert!(rel < 1e-6, "{rel}");
    assert!(xi1 < 0.01, "transformed: xi = {xi1}");
}

#[test]
fn steady_state_is_the_sensible_one_and_heating_is_slower() {
    let p = latent();
    let mut wire = WireThermal::new(p, 23.0).unwrap();
    for _ in 0..300 {
        wire.advance(Drive::Current(CURRENT), 0.1).unwrap();
    }
    let t_ss = p.steady_temperature(CURRENT);
    assert!((wire.outputs().t_wire - t_ss).abs() < 1e-9);
    let without = time_to(ThermalParams::default(), 80.0);
    let with = time_to(p, 80.0);
    println!("23 -> 80 degC at 153 mA: {without:.3} s sensible only, {with:.3} s with latent heat");
    assert!(with > without + 0.5, "{with} vs {without}");
}

#[test]
fn no_latent_heat_inside_the_hysteresis_loop() {
    // Heat partly into the band (to 75 degC), then cool to 55 degC: above M_s, so ξ stays
    // frozen and the cooling must be the plain exponential of the sensible model.
    let p = latent();
    let mut wire = WireThermal::new(p, 23.0).unwrap();
    while wire.outputs().t_wire < 75.0 {
        wire.advance(Drive::Current(0.2), 1e-3).unwrap();
    }
    let (t_top, xi_top) = (wire.outputs().t_wire, wire.xi());
    let (mut t, h) = (0.0, 1e-3);
    while wire.outputs().t_wire > 55.0 {
        wire.advance(Drive::Current(0.0), h).unwrap();
        t += h;
        let passive = p.t_ambient + (t_top - p.t_ambient) * (-t / p.time_constant()).exp();
        assert!((wire.outputs().t_wire - passive).abs() < 1e-9, "t = {t}");
    }
    assert_eq!(wire.xi(), xi_top);
    assert!(
        xi_top > 0.1 && xi_top < 0.9,
        "partial transformation: {xi_top}"
    );
}

#[test]
fn driver_with_latent_heat_reaches_the_command() {
    // c_eff ≤ c + L_h k_A (the heating bound's steepest point, at A_s), so the driver's
    // first-order approach is at worst τ_d c_eff,max / c.
    let p = latent();
    let k_a = p.finish_fraction.ln() / (p.a_s - p.a_f);
    let tau_worst = p.tau_drive * (1.0 + p.latent_heat * k_a / p.heat_capacity);
    let (t_cmd, h) = (75.0, 1e-3);
    let mut wire = WireThermal::new(p, 23.0).unwrap();
    let e0 = t_cmd - 23.0;
    for k in 1..=20_000 {
        wire.advance(Drive::Temperature(t_cmd), h).unwrap();
        let out = wire.outputs();
        assert!(out.current >= 0.0 && out.current <= p.i_max);
        assert!(out.t_wire <= t_cmd + 1e-9);
        let bound = e0 * (-(k as f64) * h / tau_worst).exp();
        assert!(t_cmd - out.t_wire <= bound + 1e-9, "t = {}", k as f64 * h);
    }
    println!(
        "driver, latent heat: worst-case tau {tau_worst:.3} s, T(20 s) = {:.9} degC",
        wire.outputs().t_wire
    );
    assert!((wire.outputs().t_wire - t_cmd).abs() < 1e-6);
}
