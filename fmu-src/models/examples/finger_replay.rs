//! Runs the finger physics core directly, without the FMI layer, on a step sequence read
//! from stdin, so tests can compare SmaFinger.fmu against the core it wraps.
//!
//! Input: first line `phi0 T_wire0` (deg, degC); then one line `h T_wire` per step (s, degC).
//! Output: one line `phi xi sigma force` per step, in round-trip precision.

use std::io::{self, BufRead, Write};

use sma_physics::{Mode, Params, Plant};

fn numbers(line: &str) -> Result<Vec<f64>, String> {
    line.split_whitespace()
        .map(|w| {
            w.parse::<f64>()
                .map_err(|e| format!("bad number {w:?}: {e}"))
        })
        .collect()
}

fn run() -> Result<(), String> {
    let stdin = io::stdin();
    let mut lines = stdin.lock().lines();
    let header = lines
        .next()
        .ok_or("missing header line")?
        .map_err(|e| e.to_string())?;
    let [phi0, t_wire0] = numbers(&header)?[..] else {
        return Err("header must be `phi0 T_wire0`".into());
    };
    let mut params = Params::calibrated();
    params.phi0 = phi0;
    let mut plant = Plant::new(params, Mode::Dynamic, t_wire0).map_err(|e| e.to_string())?;
    let stdout = io::stdout();
    let mut out = io::BufWriter::new(stdout.lock());
    for line in lines {
        let line = line.map_err(|e| e.to_string())?;
        let [h, t_wire] = numbers(&line)?[..] else {
            return Err(format!("step line must be `h T_wire`: {line:?}"));
        };
        plant.advance(t_wire, h).map_err(|e| e.to_string())?;
        let o = plant.outputs();
        writeln!(
            out,
            "{:?} {:?} {:?} {:?}",
            o.phi_deg, o.xi, o.sigma, o.force
        )
        .map_err(|e| e.to_string())?;
    }
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("finger_replay: {e}");
        std::process::exit(1);
    }
}
