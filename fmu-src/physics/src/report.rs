//! Plain-data tables for the packaging binary and docs: the open-loop map and the
//! model-vs-Table I stresses.

use crate::kinetics::Branch;
use crate::params::Params;
use crate::statics::open_loop_sweep;
use crate::table1::{self, COOLING, HEATING, UNIT};

/// One point of the quasi-static open-loop heating sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// wire temperature, °C
    pub t: f64,
    /// martensite fraction, dimensionless
    pub xi: f64,
    /// equilibrium angle, deg below horizontal
    pub phi_deg: f64,
}

/// Model against one Table I entry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Table1Row {
    /// branch of the entry
    pub branch: Branch,
    /// temperature, °C
    pub t: f64,
    /// martensite fraction on the branch, dimensionless
    pub xi: f64,
    /// Table I stress, 1e8 Pa
    pub table: f64,
    /// model blocked stress, 1e8 Pa
    pub model: f64,
    /// model − table, 1e8 Pa
    pub residual: f64,
}

/// Open-loop heating sweep from cold at Table I's heating temperatures.
pub fn open_loop_rows(p: &Params) -> Vec<Row> {
    let temps: Vec<f64> = HEATING.iter().map(|&(t, _)| t).collect();
    open_loop_sweep(p, &temps)
        .into_iter()
        .map(|s| Row {
            t: s.t,
            xi: s.xi,
            phi_deg: s.phi_deg,
        })
        .collect()
}

/// All 15 Table I entries (heating first, then cooling) with the model's blocked stress.
pub fn table1_rows(p: &Params) -> Vec<Table1Row> {
    let heat = HEATING.iter().map(|&(t, s)| (Branch::Heating, t, s));
    let cool = COOLING.iter().map(|&(t, s)| (Branch::Cooling, t, s));
    heat.chain(cool)
        .map(|(branch, t, table)| {
            let model = table1::blocked_stress(p, t, branch) / UNIT;
            let xi = crate::kinetics::branch_xi(p, t, branch);
            Table1Row {
                branch,
                t,
                xi,
                table,
                model,
                residual: model - table,
            }
        })
        .collect()
}
