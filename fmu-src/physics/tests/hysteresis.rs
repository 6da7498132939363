//! Hysteresis memory: the play rule on the major loop, minor loops, continuity.

mod common;

use common::Rng;
use sma_physics::kinetics::Kinetics;
use sma_physics::table1::blocked_stress;
use sma_physics::{Branch, Mode, Params, Plant};

/// Ramps the plant's input linearly to `target` in steps of at most `dt_max` °C, each held
/// for `h` seconds, calling `visit` after every step.
fn ramp(
    plant: &mut Plant,
    from: f64,
    target: f64,
    dt_max: f64,
    h: f64,
    visit: &mut dyn FnMut(&Plant, f64),
) {
    let n = ((target - from).abs() / dt_max).ceil().max(1.0) as usize;
    for k in 1..=n {
        let t = from + (target - from) * k as f64 / n as f64;
        plant.advance(t, h).unwrap();
        visit(plant, t);
    }
}

#[test]
fn heating_and_cooling_passes_differ_at_the_same_temperature() {
    let p = Params {
        delay: 0.0,
        ..Params::calibrated()
    };
    // blocked wire, major branches
    for t in [45.0, 60.0, 70.0] {
        let (h, c) = (
            blocked_stress(&p, t, Branch::Heating),
            blocked_stress(&p, t, Branch::Cooling),
        );
        assert!((c - h).abs() > 50e6, "{t} °C: heating {h} vs cooling {c}");
    }
    // the finger, quasi-statically: up 23 → 99 then down to 23
    let mut plant = Plant::new(p, Mode::QuasiStatic, 23.0).unwrap();
    let mut up = Vec::new();
    let mut down = Vec::new();
    ramp(&mut plant, 23.0, 99.0, 0.5, 0.01, &mut |pl, t| {
        up.push((t, pl.outputs()))
    });
    ramp(&mut plant, 99.0, 23.0, 0.5, 0.01, &mut |pl, t| {
        down.push((t, pl.outputs()))
    });
    for t in [45.0, 60.0, 70.0] {
        let u = up.iter().find(|(x, _)| (x - t).abs() < 1e-9).unwrap().1;
        let d = down.iter().find(|(x, _)| (x - t).abs() < 1e-9).unwrap().1;
        println!(
            "{t} °C: up xi {:.4} phi {:.3}°, down xi {:.4} phi {:.3}°",
            u.xi, u.phi_deg, d.xi, d.phi_deg
        );
        assert!(d.xi < u.xi - 0.2, "{t}: xi up {} down {}", u.xi, d.xi);
        assert!(
            u.phi_deg - d.phi_deg > 2.0,
            "{t}: the cooling pass holds the link higher"
        );
    }
}

#[test]
fn reversal_holds_xi_and_minor_loops_return_to_the_branch() {
    let k = Kinetics::new(&Params::calibrated().sma);
    let xi72 = k.update(1.0, 72.0);
    assert!(xi72 > 0.2 && xi72 < 0.5);
    // reverse mid-transformation: ξ holds all the way down to M_s
    let mut xi = xi72;
    let mut t = 72.0;
    while t > 50.0 {
        t -= 0.5;
        xi = k.update(xi, t);
        assert_eq!(xi, xi72, "holds at {t}");
    }
    // partial cooling into the forward transformation, then heat back to 72 °C
    let xi40 = k.update(xi, 40.0);
    assert!(xi40 > xi72 && xi40 < 1.0);
    let mut back = xi40;
    let mut t: f64 = 40.0;
    while t < 72.0 {
        t += 0.25;
        back = k.update(back, t.min(72.0));
    }
    assert_eq!(back, xi72, "return-point memory");
}

#[test]
fn random_partial_cycles_stay_continuous_and_inside_the_major_loop() {
    let p = Params {
        delay: 0.0,
        ..Params::calibrated()
    };
    let k = Kinetics::new(&p.sma);
    let slope = k.max_slope();
    let mut rng = Rng::new(0x5eed_0001);
    let mut plant = Plant::new(p, Mode::Dynamic, 23.0).unwrap();
    let dt_max = 0.02;
    let mut prev = plant.outputs();
    let mut prev_t = 23.0;
    let mut prev_blocked_xi = 1.0;
    let mut xi_min: f64 = 1.0;
    let mut reversals = 0;
    let mut from = 23.0;
    for _ in 0..120 {
        let target = rng.range(20.0, 100.0);
        reversals += 1;
        ramp(&mut plant, from, target, dt_max, 2e-3, &mut |pl, t| {
            let o = pl.outputs();
            assert!((0.0..=1.0).contains(&o.xi));
            assert!(
                o.xi >= k.xi_cooling(t) && o.xi <= k.xi_heating(t),
                "outside major loop at {t}: {}",
                o.xi
            );
            let dt = (t - prev_t).abs();
            assert!(
                (o.xi - prev.xi).abs() <= slope * dt + 1e-15,
                "xi jumps at {t}"
            );
            // blocked stress along the same history: bounded by the total T-derivative
            let xi_b = k.update(prev_blocked_xi, t);
            let s_new = blocked_at(&p, t, xi_b);
            let s_old = blocked_at(&p, prev_t, prev_blocked_xi);
            assert!(
                (s_new - s_old).abs() <= 160e6 * dt,
                "stress jumps at {t}: {s_old} -> {s_new}"
            );
            prev_blocked_xi = xi_b;
            xi_min = xi_min.min(o.xi);
            prev = o;
            prev_t = t;
        });
        from = target;
    }
    assert!(
        reversals > 100 && xi_min < 0.05,
        "cycles reached deep into the loop"
    );
    let o = plant.outputs();
    assert!(o.phi_deg > 0.0 && o.phi_deg < 25.0, "{}", o.phi_deg);
}

fn blocked_at(p: &Params, t: f64, xi: f64) -> f64 {
    let h = p.prestrain();
    sma_physics::wire::stress(p, h, t, xi)
}
