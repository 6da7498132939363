//! `sma-tune`: tunes the finger PID (paper §V), prints the gains with units and the
//! verification, and writes them to the PID FMU's defaults (fmu-src/control/src/tuned_gains.rs).
//!
//! Usage: sma-tune [--check | --no-write] [--out PATH]
//!   (no flag)    compute, print, write the defaults file
//!   --check      compute and compare with the file; exit 1 if it is missing or stale (> 1e-9)
//!   --no-write   compute and print only
//!   --out PATH   write (or check) PATH instead of the default location

#![forbid(unsafe_code)]

use std::path::PathBuf;
use std::process::ExitCode;

use sma_physics::Params;
use sma_tune::LmiDesign;
use sma_tune::closed_loop::{LoopSetup, StepResponse, step_response};
use sma_tune::default_design::{self, FingerDesign};
use sma_tune::gains_file::{self, PidGains};
use sma_tune::linearise::table1_points;
use sma_tune::tracking_design::{self, ScheduleEntry};

/// References of the paper's Figs. 8–11, deg.
const REFERENCES: [f64; 4] = [5.0, 10.0, 15.0, 20.0];
/// Closed-loop horizon and settling band.
const HORIZON: f64 = 20.0;
const BAND_DEG: f64 = 0.3;

enum Mode {
    Write,
    Check,
    Print,
}

fn usage() -> ExitCode {
    eprintln!("usage: sma-tune [--check | --no-write] [--out PATH]");
    ExitCode::from(2)
}

fn print_linearisation(p: &Params) {
    println!(
        "Linearised plant at the Table I points (eqs. 8-10 corrected, θ = −φ up-positive, u = δT):"
    );
    println!(
        "  {:<8} {:>7} {:>8} {:>13} {:>10} {:>8} {:>14} {:>11}",
        "point",
        "ξ",
        "φ0 deg",
        "dσ/dT MPa/°C",
        "A21 1/s²",
        "A22 1/s",
        "b rad/(s²·°C)",
        "dφ/dT °/°C"
    );
    for op in table1_points(p) {
        let l = &op.lin;
        println!(
            "  {:<8} {:>7.4} {:>8.2} {:>13.3} {:>10.1} {:>8.2} {:>14.3} {:>11.3}",
            op.label,
            l.xi,
            l.phi_deg,
            l.dsigma_dt * 1e-6,
            l.a[1][0],
            l.a[1][1],
            l.b[1],
            (l.b[1] / l.a[1][0]).to_degrees()
        );
    }
    println!("  (b < 0 at the pure-phase points h33, h91.5, c99: there heating lowers the finger)");
}

fn print_verification(d: &LmiDesign) {
    let v = &d.verification;
    let worst_re = v
        .vertices
        .iter()
        .map(|c| c.max_real_part)
        .fold(f64::NEG_INFINITY, f64::max);
    println!(
        "  Clarabel {} in {} iterations, scaling {:?}, {:.2} ms incl. set-up and verification",
        d.status,
        d.iterations,
        d.scaling,
        d.wall_time * 1e3
    );
    println!(
        "  verification on {} vertex(es): max Re λ(A_i − B_i K) = {:.4} 1/s < 0; worst true cost x0'P_K x0 = {:.6e} ≤ γ = {:.6e}{}",
        v.vertices.len(),
        worst_re,
        v.worst_cost,
        v.bound,
        v.lqr_lower_bound
            .map(|l| format!(" (per-vertex LQR lower bound {l:.6e})"))
            .unwrap_or_default()
    );
    if let Some(r) = v.certificate_residual {
        println!(
            "  certificate P = P̃⁻¹: Lyapunov residual λmax(P̃L)/λmax(P̃S) = {r:.1e} (accepted ≤ 1e-6), x0'P x0 ≤ γ"
        );
    }
}

fn print_gains(label: &str, g: &PidGains) {
    println!("{label}");
    println!(
        "  K_P = {:>+.6e} °C/rad        ({:+.4e} °C/deg)",
        g.kp,
        g.kp.to_radians()
    );
    println!(
        "  K_I = {:>+.6e} °C/(rad·s)    ({:+.4e} °C/(deg·s))",
        g.ki,
        g.ki.to_radians()
    );
    println!(
        "  K_D = {:>+.6e} °C·s/rad      ({:+.4e} °C·s/deg)",
        g.kd,
        g.kd.to_radians()
    );
}

fn closed_loop_line(p: &Params, g: &PidGains) -> Vec<Option<StepResponse>> {
    let setup = LoopSetup::nominal(p);
    REFERENCES
        .iter()
        .map(|&r| step_response(&setup, g, r, HORIZON, BAND_DEG))
        .collect()
}

fn print_closed_loop(results: &[Option<StepResponse>]) {
    println!(
        "  {:>5} {:>10} {:>14} {:>16} {:>11}",
        "ref", "φ(20 s)", "overshoot deg", "in ±0.3° from s", "T_cmd max"
    );
    for r in results {
        match r {
            Some(s) => println!(
                "  {:>4}° {:>10.3} {:>14.2} {:>16} {:>9.1} °C",
                s.phi_ref,
                s.phi_end,
                s.overshoot,
                s.settle_time
                    .map(|t| format!("{t:.1}"))
                    .unwrap_or_else(|| "not settled".into()),
                s.t_cmd_max
            ),
            None => println!("  simulation failed"),
        }
    }
}

fn report(p: &Params, d: &FingerDesign) {
    println!(
        "\nDefault design: LMI (15)-(17), min γ, one vertex (Table I heating {} °C)",
        d.point.lin.t0
    );
    println!(
        "  Q = diag({:e}, {:e}, {:e}) on [δθ rad, δθ̇ rad/s, −∫e rad·s], R = {:.6} on δT °C, x0 = [{}°, 0, 0]",
        default_design::Q_DIAG[0],
        default_design::Q_DIAG[1],
        default_design::Q_DIAG[2],
        default_design::R,
        default_design::X0_DEG[0]
    );
    print_verification(&d.lmi);
    let k = &d.lmi.k;
    println!(
        "  LMI  K = [K_P, K_D, K_I] = [{:+.6e}, {:+.6e}, {:+.6e}]",
        k[0], k[1], k[2]
    );
    let c = &d.care.k;
    println!(
        "  CARE K = [K_P, K_D, K_I] = [{:+.6e}, {:+.6e}, {:+.6e}]  (relative residual {:.1e})",
        c[0], c[1], c[2], d.care.residual
    );
    println!(
        "  max relative LMI − CARE difference {:.2e}: the written values are the exact optimum (CARE)",
        d.lmi_care_diff
    );
    print_gains(
        "\nPID gains (e = φ − φ_ref in rad; T_cmd = T_ff(φ_ref) + K_P e + K_I ∫e dt + K_D ė):",
        &d.gains,
    );
    println!(
        "\nClosed loop, nonlinear (Fig. 7: feed-forward + PID, clip [23, 120] °C, 0.4 s delay, start 32° cold):"
    );
    print_closed_loop(&closed_loop_line(p, &d.gains));
    println!(
        "  (20° fails as in the paper's Fig. 11: the feed-forward asks for 33 °C, below A_s, and only"
    );
    println!("   the integrator can add heat.)");

    match default_design::robust_heating_design(p) {
        Ok((points, r)) => {
            let names: Vec<_> = points.iter().map(|o| o.label.as_str()).collect();
            println!(
                "\nPaper's robust design (common P̃, Y) over the heating band [{}] (not the default):",
                names.join(", ")
            );
            print_verification(&r);
            let k = &r.k;
            println!(
                "  K = [K_P, K_D, K_I] = [{:+.6e}, {:+.6e}, {:+.6e}]",
                k[0], k[1], k[2]
            );
            if let Some(g) = PidGains::from_state_gain(k) {
                print_closed_loop(&closed_loop_line(p, &g));
                println!(
                    "  (overshoot past 10°/15° cannot be undone without cooling below M_s: the hysteresis trap)"
                );
            }
        }
        Err(e) => println!("\nPaper's robust design over the heating band: {e}"),
    }
}

fn print_schedule(entries: &[ScheduleEntry]) {
    println!(
        "\nTracking strategy: gain schedule over the 15 Table I linearisations (one LMI vertex each, CARE optimum written):"
    );
    println!(
        "  {:<8} {:>7} {:>8} {:>13} {:>13} {:>13} {:>9}",
        "point", "ξ", "φ0 deg", "K_P °C/rad", "K_I °C/(rad·s)", "K_D °C·s/rad", "LMI−CARE"
    );
    for e in entries {
        println!(
            "  {:<8} {:>7.4} {:>8.2} {:>+13.5e} {:>+13.5e} {:>+13.5e} {:>9.1e}",
            e.point.label,
            e.point.lin.xi,
            e.point.lin.phi_deg,
            e.gains.kp,
            e.gains.ki,
            e.gains.kd,
            e.lmi_care_diff
        );
    }
}

fn main() -> ExitCode {
    let mut mode = Mode::Write;
    let mut out: Option<PathBuf> = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--check" => mode = Mode::Check,
            "--no-write" => mode = Mode::Print,
            "--out" => match args.next() {
                Some(p) => out = Some(PathBuf::from(p)),
                None => return usage(),
            },
            "-h" | "--help" => {
                println!("usage: sma-tune [--check | --no-write] [--out PATH]");
                println!(
                    "  computes the default PID gains and writes {}",
                    gains_file::default_path().display()
                );
                return ExitCode::SUCCESS;
            }
            _ => return usage(),
        }
    }
    let path = out.unwrap_or_else(gains_file::default_path);
    let p = Params::calibrated();
    println!(
        "sma-tune: LQR-via-LMI tuning of the SMA finger PID (paper §V), plant Params::calibrated()\n"
    );
    print_linearisation(&p);
    let design = match default_design::default_design(&p) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    report(&p, &design);
    let text = gains_file::render(&design.gains, &default_design::describe(&design));
    let schedule = match tracking_design::tracking_schedule(&p) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: tracking schedule: {e}");
            return ExitCode::FAILURE;
        }
    };
    print_schedule(&schedule);
    let schedule_path = tracking_design::schedule_path();
    match mode {
        Mode::Print => {}
        Mode::Write => {
            if let Err(e) = std::fs::write(&schedule_path, tracking_design::render(&schedule)) {
                eprintln!("error: cannot write {}: {e}", schedule_path.display());
                return ExitCode::FAILURE;
            }
            println!("\nwrote {}", schedule_path.display());
        }
        Mode::Check => {
            let diff =
                tracking_design::max_rel_diff(&sma_control::tracking_schedule::POINTS, &schedule);
            if diff > 1e-9 {
                eprintln!(
                    "\n{} is stale (differs by {diff:e}); run `cargo run --release -p sma-tune`",
                    schedule_path.display()
                );
                return ExitCode::FAILURE;
            }
            println!("\n{} is up to date", schedule_path.display());
        }
    }
    match mode {
        Mode::Print => ExitCode::SUCCESS,
        Mode::Write => match std::fs::write(&path, text) {
            Ok(()) => {
                let shown = std::fs::canonicalize(&path).unwrap_or(path);
                println!("\nwrote {}", shown.display());
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: cannot write {}: {e}", path.display());
                ExitCode::FAILURE
            }
        },
        Mode::Check => {
            let current = std::fs::read_to_string(&path)
                .ok()
                .and_then(|t| gains_file::parse(&t));
            match current {
                Some(g) if g.max_rel_diff(&design.gains) <= 1e-9 => {
                    println!("\n{} is up to date", path.display());
                    ExitCode::SUCCESS
                }
                Some(g) => {
                    eprintln!(
                        "\n{} is stale (differs by {:e}); run `cargo run --release -p sma-tune`",
                        path.display(),
                        g.max_rel_diff(&design.gains)
                    );
                    ExitCode::FAILURE
                }
                None => {
                    eprintln!("\n{} is missing or unreadable", path.display());
                    ExitCode::FAILURE
                }
            }
        }
    }
}
