//! Solve times of the LMI design for 1, 5 and 15 vertices, each run including input checks,
//! the per-vertex CARE diagnosis, the scaling CARE, assembly, Clarabel set-up and solve, and the
//! post-verification (Lyapunov per vertex). Median of RUNS runs after WARMUP.
//!
//! Run: `OPENBLAS_NUM_THREADS=1 cargo bench -p sma-tune` (single-threaded OpenBLAS is ~15 %
//! faster for these 7×7 cones), then `.venv/bin/python tests/bench/lmi_cvxpy.py` for the cvxpy
//! comparison; `tests/bench/run.sh` does both. The problem data and the Rust gains are written
//! to `<target>/tmp/sma-tune-bench.json`, which the Python script reads.

use std::fmt::Write as _;
use std::time::Instant;

use nalgebra::{DMatrix, DVector};
use sma_tune::{LmiDesign, LmiOptions, Objective, Vertex, Weights, lmi_design};

const WARMUP: usize = 3;
const RUNS: usize = 31;

fn pid_plant(a: f64, b: f64) -> Vertex {
    Vertex {
        a: DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, a, 0.0, 0.0, 1.0, 0.0, 0.0]),
        b: DMatrix::from_column_slice(3, 1, &[0.0, b, 0.0]),
    }
}

/// The lmi-tuning note's polytope family (§5): a ∈ {−3.5, −1.75, 0, 1.75, 3.5}, b ∈ {0.5, 1, 2}·1e4.
fn family(count: usize) -> Vec<Vertex> {
    let a_all = [-3.5, -1.75, 0.0, 1.75, 3.5];
    match count {
        1 => vec![pid_plant(0.0, 1e4)],
        5 => a_all.iter().map(|&a| pid_plant(a, 1e4)).collect(),
        _ => a_all
            .iter()
            .flat_map(|&a| [0.5e4, 1e4, 2e4].map(|b| pid_plant(a, b)))
            .collect(),
    }
}

fn json_matrix(m: &DMatrix<f64>) -> String {
    let rows: Vec<String> = m
        .row_iter()
        .map(|r| {
            format!(
                "[{}]",
                r.iter()
                    .map(|v| format!("{v:?}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
        .collect();
    format!("[{}]", rows.join(", "))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

struct Case {
    name: String,
    vertices: Vec<Vertex>,
    weights: Weights,
    objective: Objective,
}

fn main() {
    let weights = Weights {
        q: DMatrix::identity(3, 3),
        r: DMatrix::from_element(1, 1, 1e8),
    };
    let mut cases = Vec::new();
    for count in [1, 5, 15] {
        for (tag, objective) in [
            (
                "min_gamma",
                Objective::MinGamma {
                    x0: DVector::from_row_slice(&[1.0, 0.0, 0.0]),
                },
            ),
            (
                "min_trace",
                Objective::MinTrace {
                    w: DMatrix::identity(3, 3),
                },
            ),
        ] {
            cases.push(Case {
                name: format!("{tag}/{count}"),
                vertices: family(count),
                weights: weights.clone(),
                objective,
            });
        }
    }

    let threads = std::env::var("OPENBLAS_NUM_THREADS").unwrap_or_else(|_| "unset".into());
    println!(
        "sma-tune LMI bench: median of {RUNS} runs (after {WARMUP} warm-up), OPENBLAS_NUM_THREADS={threads}"
    );
    println!(
        "{:<14} {:>8} {:>11} {:>11} {:>6} {:>16} {:>13} {:>14}",
        "case", "vertices", "median ms", "min ms", "iter", "formulation", "status", "bound"
    );
    let mut json_cases = Vec::new();
    for case in &cases {
        let run = || {
            lmi_design(
                &case.vertices,
                &case.weights,
                &case.objective,
                &LmiOptions::default(),
            )
        };
        let mut last: Option<LmiDesign> = None;
        let mut times = Vec::with_capacity(RUNS);
        for i in 0..WARMUP + RUNS {
            let t0 = Instant::now();
            let d = match run() {
                Ok(d) => d,
                Err(e) => {
                    eprintln!("{}: {e}", case.name);
                    std::process::exit(1);
                }
            };
            let dt = t0.elapsed().as_secs_f64();
            if i >= WARMUP {
                times.push(dt);
            }
            last = Some(d);
        }
        let Some(d) = last else { continue };
        let med = median(times.clone()) * 1e3;
        let min = times.iter().copied().fold(f64::INFINITY, f64::min) * 1e3;
        println!(
            "{:<14} {:>8} {:>11.3} {:>11.3} {:>6} {:>16} {:>13} {:>14.7e}",
            case.name,
            case.vertices.len(),
            med,
            min,
            d.iterations,
            format!("{:?}", d.formulation),
            d.status,
            d.bound
        );
        let mut s = String::new();
        let _ = write!(s, "{{\"name\": \"{}\", ", case.name);
        let _ = write!(
            s,
            "\"vertices\": [{}], ",
            case.vertices
                .iter()
                .map(|v| format!(
                    "{{\"A\": {}, \"B\": {}}}",
                    json_matrix(&v.a),
                    json_matrix(&v.b)
                ))
                .collect::<Vec<_>>()
                .join(", ")
        );
        let _ = write!(
            s,
            "\"Q\": {}, \"R\": {}, ",
            json_matrix(&case.weights.q),
            json_matrix(&case.weights.r)
        );
        match &case.objective {
            Objective::MinGamma { x0 } => {
                let _ = write!(
                    s,
                    "\"objective\": \"min_gamma\", \"x0\": {}, ",
                    json_matrix(&DMatrix::from_column_slice(1, x0.len(), x0.as_slice()))
                );
            }
            Objective::MinTrace { w } => {
                let _ = write!(
                    s,
                    "\"objective\": \"min_trace\", \"W\": {}, ",
                    json_matrix(w)
                );
            }
        }
        let _ = write!(
            s,
            "\"rust\": {{\"K\": {}, \"bound\": {:?}, \"worst_cost\": {:?}, \"iterations\": {}, \"formulation\": \"{:?}\", \"status\": \"{}\", \"median_ms\": {med:?}, \"min_ms\": {min:?}}}}}",
            json_matrix(&d.k),
            d.bound,
            d.verification.worst_cost,
            d.iterations,
            d.formulation,
            d.status
        );
        json_cases.push(s);
    }
    let json = format!(
        "{{\"runs\": {RUNS}, \"openblas_threads\": \"{threads}\", \"cases\": [\n{}\n]}}\n",
        json_cases.join(",\n")
    );
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("sma-tune-bench.json");
    match std::fs::write(&path, json) {
        Ok(()) => println!("problem data + gains: {}", path.display()),
        Err(e) => eprintln!("could not write {}: {e}", path.display()),
    }
}
