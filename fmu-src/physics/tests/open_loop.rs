//! Open loop: the paper's 20° → 5° heating response (Fig. 6).

use sma_physics::report::open_loop_rows;
use sma_physics::table1::HEATING;
use sma_physics::{Mode, Params, Plant};

/// Holds each temperature for `hold` seconds (longer than the delay) and returns the angle
/// reached at the end of each hold.
fn heat_through(mode: Mode, p: Params, temps: &[f64], hold: f64, h: f64) -> Vec<f64> {
    let mut plant = Plant::new(p, mode, 23.0).unwrap();
    let steps = (hold / h).round() as usize;
    temps
        .iter()
        .map(|&t| {
            for _ in 0..steps {
                plant.advance(t, h).unwrap();
            }
            plant.outputs().phi_deg
        })
        .collect()
}

fn heating_temps() -> Vec<f64> {
    HEATING.iter().map(|&(t, _)| t).collect()
}

#[test]
fn quasi_static_heating_from_cold_gives_20_and_5_degrees() {
    for p in [Params::calibrated(), Params::paper()] {
        let phi = heat_through(Mode::QuasiStatic, p, &heating_temps(), 1.0, 1e-2);
        println!("quasi-static: {phi:.4?}");
        assert!((phi[0] - 20.0).abs() <= 0.2, "33 °C: {}", phi[0]);
        assert!((phi[7] - 5.0).abs() <= 0.2, "91.5 °C: {}", phi[7]);
    }
    // calibrated: a monotone lift along the heating branch (the literal set dips below 5°
    // at 81.6 °C and thermal expansion of the austenite lowers it again towards 91.5 °C)
    let phi = heat_through(
        Mode::QuasiStatic,
        Params::calibrated(),
        &heating_temps(),
        1.0,
        1e-2,
    );
    assert!(phi.windows(2).all(|w| w[1] < w[0]), "{phi:?}");
}

#[test]
fn calibrated_map_matches_the_reference_table() {
    // note §2.4, strain-coupled row (verified independently, docs/model.md)
    let reference = [20.00, 15.15, 10.60, 8.12, 6.60, 5.82, 5.37, 5.00];
    let rows = open_loop_rows(&Params::calibrated());
    for (r, want) in rows.iter().zip(reference) {
        println!("{:6.2} °C  xi {:.4}  phi {:.3}°", r.t, r.xi, r.phi_deg);
        assert!((r.phi_deg - want).abs() < 0.006, "{r:?} vs {want}");
    }
}

#[test]
fn dynamic_mode_settles_to_the_quasi_static_angles() {
    let temps = heating_temps();
    for p in [Params::calibrated(), Params::paper()] {
        let qs = heat_through(Mode::QuasiStatic, p, &temps, 3.0, 1e-2);
        let dy = heat_through(Mode::Dynamic, p, &temps, 3.0, 1e-2);
        println!("dynamic: {dy:.6?}");
        for (a, b) in qs.iter().zip(&dy) {
            assert!((a - b).abs() < 1e-6, "{a} vs {b}");
        }
        assert!((dy[0] - 20.0).abs() <= 0.2 && (dy[7] - 5.0).abs() <= 0.2);
    }
}

#[test]
fn cold_start_is_at_rest_at_phi0() {
    let p = Params::calibrated();
    let plant = Plant::new(p, Mode::Dynamic, p.t_phi0).unwrap();
    let o = plant.outputs();
    assert!((o.phi_deg - 20.0).abs() < 1e-12 && o.phi_dot == 0.0 && o.xi == 1.0);
    // the weight of the link is carried by the two tendons (1.064 N at 20°)
    assert!((o.force - 1.0639).abs() < 1e-3, "{}", o.force);
    let cold = Plant::new(p, Mode::Dynamic, 23.0)
        .unwrap()
        .outputs()
        .phi_deg;
    assert!((cold - 19.845).abs() < 1e-3, "{cold}");
}

#[test]
fn a_32_degree_start_needs_only_phi0() {
    let mut p = Params::calibrated();
    p.phi0 = 32.0;
    p.t_phi0 = 23.0;
    let mut plant = Plant::new(p, Mode::Dynamic, 23.0).unwrap();
    assert!((plant.outputs().phi_deg - 32.0).abs() < 1e-12);
    assert!((p.prestrain() - 1.08938e-2).abs() < 1e-7);
    // same geometry: hot, the finger still goes to ≈5°
    for _ in 0..500 {
        plant.advance(91.5, 1e-2).unwrap();
    }
    let hot = plant.outputs().phi_deg;
    assert!((hot - 5.0).abs() < 0.3, "{hot}");
}
