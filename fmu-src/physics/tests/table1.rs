//! Table I: blocked stress against the paper's operating points.

use sma_physics::Params;
use sma_physics::report::table1_rows;
use sma_physics::table1::{self, Branch, COOLING, HEATING, UNIT};

#[test]
fn calibrated_set_matches_all_15_points_within_0_08() {
    let rows = table1_rows(&Params::calibrated());
    assert_eq!(rows.len(), 15);
    let mut worst: f64 = 0.0;
    for r in &rows {
        println!(
            "{:?} {:6.2} °C  table {:+.3}  model {:+.4}  residual {:+.4}",
            r.branch, r.t, r.table, r.model, r.residual
        );
        assert!(r.residual.abs() <= 0.08, "{r:?}");
        worst = worst.max(r.residual.abs());
    }
    println!("max |residual| = {worst:.4}");
    // the fit is genuinely better than the literal set, not just inside the band
    let rms = (rows.iter().map(|r| r.residual * r.residual).sum::<f64>() / 15.0).sqrt();
    assert!(rms < 0.04, "rms {rms}");
}

#[test]
fn paper_set_matches_the_four_end_points_within_0_01() {
    let p = Params::paper();
    let ends = [
        (HEATING[0], Branch::Heating),
        (HEATING[7], Branch::Heating),
        (COOLING[0], Branch::Cooling),
        (COOLING[6], Branch::Cooling),
    ];
    for ((t, s), b) in ends {
        let model = table1::blocked_stress(&p, t, b) / UNIT;
        println!("paper {b:?} {t} °C: table {s}, model {model:.4}");
        assert!((model - s).abs() <= 0.01, "{b:?} {t}: {model} vs {s}");
    }
    // Table II's transformation temperatures do not reproduce the interior (docs/model.md)
    let rows = table1_rows(&p);
    let worst = rows.iter().map(|r| r.residual.abs()).fold(0.0, f64::max);
    assert!(worst > 0.3 && worst < 0.5, "literal worst residual {worst}");
}

#[test]
fn blocked_stress_slope_is_the_derivative_along_the_branch() {
    let p = Params::calibrated();
    for &(t, b) in &[
        (70.25, Branch::Heating),
        (44.2, Branch::Cooling),
        (95.0, Branch::Heating),
    ] {
        let h = 1e-4;
        let fd = (table1::blocked_stress(&p, t + h, b) - table1::blocked_stress(&p, t - h, b))
            / (2.0 * h);
        let d = table1::blocked_stress_slope(&p, t, b);
        assert!((fd - d).abs() < 1e-6 * d.abs().max(1e6), "{t}: {fd} vs {d}");
    }
}
