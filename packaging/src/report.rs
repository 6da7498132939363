//! The physics tables the main job prints: the open-loop angle-vs-temperature map (paper
//! Fig. 6) and the blocked stress against Table I, for both parameter sets.

use std::fmt::Write;

use sma_physics::report::{open_loop_rows, table1_rows};
use sma_physics::{Branch, Params};

/// Open-loop heating sweep from cold at the Table I heating temperatures.
pub fn open_loop_table(p: &Params) -> String {
    let mut s = String::from("  T (degC)      xi   phi (deg below horizontal)\n");
    for r in open_loop_rows(p) {
        let _ = writeln!(s, "  {:8.2}  {:6.4}  {:7.2}", r.t, r.xi, r.phi_deg);
    }
    s
}

/// Blocked stress of the model against Table I, in the table's unit of 100 MPa.
pub fn table1_comparison(p: &Params) -> String {
    let mut s = String::from("  branch   T (degC)  Table I   model  residual\n");
    let mut worst: f64 = 0.0;
    for r in table1_rows(p) {
        let branch = match r.branch {
            Branch::Heating => "heating",
            Branch::Cooling => "cooling",
        };
        worst = worst.max(r.residual.abs());
        let _ = writeln!(
            s,
            "  {branch:8} {:8.2}  {:7.3} {:7.3}  {:+8.3}",
            r.t, r.table, r.model, r.residual
        );
    }
    let _ = writeln!(s, "  largest |residual|: {worst:.3} (x 100 MPa)");
    s
}

/// Both tables for the calibrated default and for Table II taken literally.
pub fn physics_report() -> String {
    let mut s = String::new();
    for (name, p) in [
        ("calibrated (default)", Params::calibrated()),
        ("paper (Table II literally)", Params::paper()),
    ] {
        let _ = writeln!(s, "Open loop, quasi-static heating from cold, {name}:");
        s.push_str(&open_loop_table(&p));
        let _ = writeln!(s, "Blocked stress vs Table I, {name}:");
        s.push_str(&table1_comparison(&p));
    }
    s
}
