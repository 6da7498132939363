//! The tracking controller outside the envelope it was tuned in (issue #16), in the fast Rust
//! closed loop: the controller and the sma-physics plant (and for `thermal` the sma-thermal
//! wire) stepped Gauss-Seidel as the FMUs are through fmpy (the controller reads φ and steps,
//! then the plant reads T_cmd and steps), start at rest at 32° with the wire at 23 °C.
//! Prototyping only: every target is measured through fmpy in tests/test_tracking_robust.py.
//!
//!     cargo run --release -p sma-control --example robust_sim -- SCENARIO [--n N]
//!
//! SCENARIO: nominal, sine, ramp, delay, noise, step, load, spread, thermal, start, all.
//! Controller tuning from the environment (names as SmaPid's variables): e.g. SETTLE=0.3.

use sma_control::tracking::{HeatPath, SchedulePoint};
use sma_control::tracking_schedule::POINTS;
use sma_control::{Tracking, TrackingInputs, TrackingParams};
use sma_physics::{Mode, Outputs, Params, Plant};
use sma_thermal::{Drive, ThermalParams, WireThermal};

static SCHEDULE: &[SchedulePoint] = &POINTS;

fn env_f(name: &str) -> Option<f64> {
    std::env::var(name).ok().and_then(|v| v.parse().ok())
}

fn tuning() -> TrackingParams {
    let mut p = TrackingParams::default();
    let set = |v: &mut f64, name: &str| {
        if let Some(x) = env_f(name) {
            *v = x;
        }
    };
    set(&mut p.settle, "SETTLE");
    set(&mut p.band_margin, "BAND_MARGIN");
    set(&mut p.dwell, "DWELL");
    set(&mut p.approach_margin, "APPROACH");
    set(&mut p.branch_margin, "BRANCH");
    set(&mut p.branch_uncertainty, "UNCERTAINTY");
    set(&mut p.doubt_shift, "DOUBT");
    set(&mut p.caution_min, "CAUTION_MIN");
    if let Some(f) = env_f("FEEDBACK") {
        p.feedback = f != 0.0;
    }
    if let Some(f) = env_f("LOAD") {
        p.load_estimation = f != 0.0;
    }
    if let Some(f) = env_f("DELAYEST") {
        p.delay_estimation = f != 0.0;
    }
    if let Some(f) = env_f("LEAD") {
        p.reference_lead = f != 0.0;
    }
    if let Some(f) = env_f("HUNT") {
        p.hunt_reversals = f as u32;
    }
    set(&mut p.slew_rate, "SLEW");
    if let Some(f) = env_f("WIRE") {
        p.wire_feedback = f != 0.0;
    }
    p
}

/// The loop's start: at rest at 32° with the wire at 23 °C.
fn start_params() -> Params {
    Params {
        phi0: 32.0,
        t_phi0: 23.0,
        ..Params::calibrated()
    }
}

/// Deterministic normal deviates (LCG + Box–Muller).
struct Noise {
    seed: u64,
    sd: f64,
}

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.seed = self
            .seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.seed >> 11) as f64 + 0.5) / ((1u64 << 53) as f64)
    }
    fn next(&mut self) -> f64 {
        if self.sd == 0.0 {
            return 0.0;
        }
        let (u, v) = (self.uniform(), self.uniform());
        self.sd * (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// One closed-loop case.
#[derive(Clone)]
struct Case {
    plant: Params,
    model: Params,
    tuning: TrackingParams,
    /// communication step, s
    h: f64,
    stop: f64,
    noise_sd: f64,
    /// (time, load torque N·m) set on the plant from that time
    load: Option<(f64, f64)>,
    /// the wire's heat balance between command and finger (finger delay 0)
    thermal: Option<ThermalParams>,
    /// controller's T_wire0, °C
    t_wire0_model: f64,
    /// plant's T_wire0, °C
    t_wire0_plant: f64,
}

impl Case {
    fn nominal(stop: f64) -> Case {
        Case {
            plant: start_params(),
            model: start_params(),
            tuning: tuning(),
            h: 1e-3,
            stop,
            noise_sd: 0.0,
            load: None,
            thermal: None,
            t_wire0_model: 23.0,
            t_wire0_plant: 23.0,
        }
    }
}

/// One row per communication point: time, true φ, command, plant ξ.
#[derive(Clone, Copy, Debug)]
struct Row {
    t: f64,
    phi: f64,
    cmd: f64,
    xi: f64,
}

fn run(case: &Case, refs: &dyn Fn(f64) -> f64) -> Result<Vec<Row>, String> {
    let mut ctrl = Tracking::new(case.tuning, SCHEDULE, case.model, case.t_wire0_model, 0.0)
        .map_err(|e| e.to_string())?;
    let mut plant =
        Plant::new(case.plant, Mode::Dynamic, case.t_wire0_plant).map_err(|e| e.to_string())?;
    let mut wire = match case.thermal {
        Some(tp) => Some(WireThermal::new(tp, case.t_wire0_plant).map_err(|e| e.to_string())?),
        None => None,
    };
    let mut noise = Noise {
        seed: 12345,
        sd: case.noise_sd,
    };
    let n = (case.stop / case.h).round() as usize;
    let mut out = Vec::with_capacity(n + 1);
    let o = plant.outputs();
    out.push(Row {
        t: 0.0,
        phi: o.phi_deg,
        cmd: ctrl.output(),
        xi: o.xi,
    });
    let mut loaded = false;
    let moves = std::env::var("MOVES").is_ok();
    let mut last_move = (f64::NEG_INFINITY, true, f64::NAN);
    for k in 0..n {
        let t = k as f64 * case.h;
        if let Some((tl, tau)) = case.load
            && !loaded
            && t >= tl - 1e-12
        {
            let mut p = *plant.params();
            p.finger.load_torque = tau;
            plant.set_params(p).map_err(|e| e.to_string())?;
            loaded = true;
        }
        let measured = plant.outputs().phi_deg + noise.next();
        let wire_now = wire.as_ref().map_or(f64::NAN, |w| w.outputs().t_wire);
        let r = refs(t);
        let cmd = ctrl
            .advance(
                t,
                case.h,
                TrackingInputs {
                    phi_ref_deg: r,
                    phi_deg: measured,
                    wire_deg: wire_now,
                },
            )
            .map_err(|e| e.to_string())?;
        let t_wire = match wire.as_mut() {
            Some(w) => {
                w.advance(Drive::Temperature(cmd), case.h)
                    .map_err(|e| e.to_string())?;
                w.outputs().t_wire
            }
            None => cmd,
        };
        plant.advance(t_wire, case.h).map_err(|e| e.to_string())?;
        let o = plant.outputs();
        if moves {
            print_move(t, &ctrl, &o, &mut last_move);
        }
        if let Some(every) = env_f("TRACE")
            && (k + 1) % (every.max(1.0) as usize) == 0
            && env_f("TRACE_FROM").is_none_or(|f| t >= f)
            && env_f("TRACE_TO").is_none_or(|f| t <= f)
        {
            let m = ctrl.model();
            let s = ctrl.state();
            println!(
                "    t {:7.3} r {:7.3} φ {:8.4} cmd {:7.2} ff {:7.2} βA {:+.3} βM {:+.3} kA {:.4} ξnow {:.4} ξseen {:.4} ξp {:.4} load {:+.2e} D {:.3} q {} pr {} σ {:.4} ev {:.3}",
                (k + 1) as f64 * case.h,
                r,
                o.phi_deg,
                cmd,
                ctrl.last().feedforward,
                m.kin.beta_a,
                m.kin.beta_m,
                m.kin.k_a,
                m.xi_now,
                m.seen.xi,
                o.xi,
                s.load,
                ctrl.delay(),
                u8::from(s.quiet),
                u8::from(s.probe.active),
                ctrl.measurements().sigma(),
                s.last_event,
            );
        }
        out.push(Row {
            t: (k + 1) as f64 * case.h,
            phi: o.phi_deg,
            cmd,
            xi: o.xi,
        });
    }
    Ok(out)
}

fn window(rows: &[Row], from: f64, to: f64) -> Vec<Row> {
    rows.iter()
        .filter(|r| r.t >= from - 1e-9 && r.t <= to + 1e-9)
        .copied()
        .collect()
}

/// Time after `from` from which |φ − r| ≤ band to the end of the window (None: outside at
/// its end).
fn settling(seg: &[Row], r: f64, band: f64, from: f64) -> Option<f64> {
    if (seg.last()?.phi - r).abs() > band {
        return None;
    }
    let last_out = seg.iter().rposition(|x| (x.phi - r).abs() > band);
    Some(match last_out {
        None => 0.0,
        Some(i) => seg[i + 1].t - from,
    })
}

fn overshoot(seg: &[Row], r: f64) -> f64 {
    let start = seg[0].phi;
    seg.iter()
        .map(|x| if r < start { r - x.phi } else { x.phi - r })
        .fold(0.0, f64::max)
}

/// Appends one level's cell (settling time, overshoot, "!" when it fails) to `line`: good when
/// the overshoot is at most 0.5° and it settles no later than `base` (the 1 ms run) plus two
/// steps of `h`.
fn step_cell(
    line: &mut String,
    r: f64,
    s: Option<f64>,
    ov: f64,
    base: Option<f64>,
    h: f64,
) -> bool {
    let good = ov <= 0.5 && s.is_some_and(|v| v <= base.unwrap_or(0.0) + 2.0 * h + 1e-9);
    line.push_str(&format!(
        " {r}° {} ({ov:.2}){}",
        fmt_s(s),
        if good { "" } else { "!" }
    ));
    good
}

fn fmt_s(s: Option<f64>) -> String {
    s.map_or("never".into(), |v| format!("{v:.2}"))
}

/// Command reversals: direction changes of T_cmd by more than `dead` K.
fn reversals(seg: &[Row], dead: f64) -> usize {
    let mut n = 0;
    let mut dir = 0i32;
    let mut anchor = seg[0].cmd;
    for x in seg {
        let d = x.cmd - anchor;
        if d.abs() > dead {
            let s = d.signum() as i32;
            if dir != 0 && s != dir {
                n += 1;
            }
            dir = s;
            anchor = x.cmd;
        } else if (dir > 0 && x.cmd > anchor) || (dir < 0 && x.cmd < anchor) {
            anchor = x.cmd;
        }
    }
    n
}

/// Transformations of the plant (|Δξ| over a step beyond 1e-4), counted as separate events.
fn transformations(seg: &[Row]) -> usize {
    let mut n = 0;
    let mut active = false;
    for w in seg.windows(2) {
        let moving = (w[1].xi - w[0].xi).abs() > 1e-5;
        if moving && !active {
            n += 1;
        }
        active = moving;
    }
    n
}

fn steps_report(case: &Case, refs: &[f64], label: &str) -> bool {
    let mut ok = true;
    for &r in refs {
        let rows = match run(case, &|_| r) {
            Ok(x) => x,
            Err(e) => {
                println!("  {label} {r}°: error {e}");
                return false;
            }
        };
        let s = settling(&rows, r, 0.5, 0.0);
        let ov = overshoot(&rows, r);
        let last5 = window(&rows, case.stop - 5.0, case.stop);
        let (lo, hi) = last5.iter().fold((f64::MAX, f64::MIN), |(a, b), x| {
            (a.min(x.phi), b.max(x.phi))
        });
        let good = s.is_some_and(|v| v <= 4.0) && ov <= 1.0 && hi - lo <= 0.2;
        ok &= good;
        println!(
            "  {label} {r:>4}°: settle {:>6} overshoot {ov:.2} p2p(last 5 s) {:.3} end {:.3} {}",
            fmt_s(s),
            hi - lo,
            rows.last().map_or(f64::NAN, |x| x.phi),
            if good { "" } else { "FAIL" }
        );
    }
    ok
}

fn nominal() {
    println!("nominal steps (±0.5° within 1.0 s, overshoot ≤ 0.5°):");
    let case = Case::nominal(20.0);
    for r in [5.0, 10.0, 15.0, 20.0, 25.0] {
        if env_f("ONLY").is_some_and(|o| o != r) {
            continue;
        }
        let rows = run(&case, &|_| r).expect("run");
        let late = window(&rows, 1.0, 20.0);
        let worst = late.iter().map(|x| (x.phi - r).abs()).fold(0.0, f64::max);
        println!(
            "  {r:>4}°: settle {} worst after 1 s {worst:.4} overshoot {:.3} end {:.5}",
            fmt_s(settling(&rows, r, 0.5, 0.0)),
            overshoot(&rows, r),
            rows.last().unwrap().phi
        );
    }
    let levels = [20.0, 8.0, 25.0, 12.0, 28.0, 5.0];
    let stair = move |t: f64| levels[((t / 8.0) as usize).min(5)];
    let rows = run(&Case::nominal(48.0), &stair).expect("run");
    print!("  staircase:");
    for (i, &r) in levels.iter().enumerate() {
        let seg = window(&rows, 8.0 * i as f64, 8.0 * (i + 1) as f64);
        print!(
            " {r}° {} ({:.3})",
            fmt_s(settling(&seg, r, 0.5, 8.0 * i as f64)),
            seg.last().unwrap().phi - r
        );
    }
    println!();
    let mut t2 = Case::nominal(20.0);
    t2.plant.sma.a_s = 66.0;
    t2.plant.sma.a_f = 83.0;
    t2.plant.sma.m_s = 49.0;
    t2.plant.sma.m_f = 33.0;
    for r in [10.0, 20.0] {
        if env_f("ONLY").is_some_and(|o| o != r) {
            continue;
        }
        let rows = run(&t2, &|_| r).expect("run");
        println!(
            "  Table II plant {r}°: settle {} end {:.4}",
            fmt_s(settling(&rows, r, 0.5, 0.0)),
            rows.last().unwrap().phi
        );
    }
}

/// Error against the reference delayed by `delay`, after `from`: (rms, max, range excess).
fn tracking_error(rows: &[Row], refs: &dyn Fn(f64) -> f64, delay: f64, from: f64) -> (f64, f64) {
    let seg: Vec<_> = rows.iter().filter(|x| x.t >= from).collect();
    let errs: Vec<f64> = seg
        .iter()
        .map(|x| x.phi - refs((x.t - delay).max(0.0)))
        .collect();
    let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
    let max = errs.iter().map(|e| e.abs()).fold(0.0, f64::max);
    if std::env::var("VERBOSE").is_ok() {
        let i = errs.iter().position(|e| e.abs() == max).unwrap_or(0);
        println!("    largest error {:.3} at t = {:.3}", errs[i], seg[i].t);
    }
    (rms, max)
}

fn periodic(name: &str, refs: &dyn Fn(f64) -> f64, period: f64, lo: f64, hi: f64) -> bool {
    let stop = (3.0 * period).max(period + 30.0);
    let case = Case::nominal(stop);
    let rows = run(&case, refs).expect("run");
    let (rms, max) = tracking_error(&rows, refs, case.plant.delay, period);
    let late: Vec<_> = rows.iter().filter(|x| x.t >= period).collect();
    let above = late.iter().map(|x| x.phi - hi).fold(f64::MIN, f64::max);
    let below = late.iter().map(|x| lo - x.phi).fold(f64::MIN, f64::max);
    let excess = above.max(below).max(0.0);
    let ok = rms <= 0.5 && max <= 1.5 && excess <= 1.0;
    println!(
        "  {name}: rms {rms:.3} max {max:.3} beyond range {excess:.3} reversals {} {}",
        reversals(&late.iter().map(|x| **x).collect::<Vec<_>>(), 2.0),
        if ok { "" } else { "FAIL" }
    );
    ok
}

fn sine() -> bool {
    println!("sines c ± 8° (error vs reference delayed 0.4 s, after the first period):");
    let mut ok = true;
    let centres: Vec<f64> = env_f("CENTRE").map_or(vec![14.0, 17.0, 20.0], |c| vec![c]);
    let freqs: Vec<f64> = env_f("FREQ").map_or(vec![0.05, 0.1, 0.15, 0.25, 0.4, 0.5], |f| vec![f]);
    for &c in &centres {
        for &f in &freqs {
            let refs = move |t: f64| c + 8.0 * (std::f64::consts::TAU * f * t).sin();
            ok &= periodic(&format!("{c}° {f} Hz"), &refs, 1.0 / f, c - 8.0, c + 8.0);
        }
    }
    ok
}

fn ramp() -> bool {
    println!("triangle 10 ↔ 26° (error vs reference delayed 0.4 s, after the first period):");
    let mut ok = true;
    for rate in [1.0, 2.0, 4.0] {
        let span = 16.0;
        let period = 2.0 * span / rate;
        let refs = move |t: f64| {
            let p = (t / period).fract();
            if p < 0.5 {
                26.0 - span * 2.0 * p
            } else {
                10.0 + span * (2.0 * p - 1.0)
            }
        };
        ok &= periodic(&format!("{rate}°/s"), &refs, period, 10.0, 26.0);
    }
    ok
}

fn delay() -> bool {
    println!("plant delay mismatch (SmaPid at 0.4 s), steps, 20 s:");
    let mut ok = true;
    for d in [0.2, 0.25, 0.3, 0.4, 0.5, 0.55, 0.6, 0.65, 0.7, 0.8] {
        let mut case = Case::nominal(20.0);
        case.plant.delay = d;
        ok &= steps_report(&case, &[5.0, 10.0, 15.0, 20.0, 25.0], &format!("delay {d}"));
    }
    ok
}

/// Hysteresis-band crossings and command-rate std while holding.
fn noise() -> bool {
    println!("measurement noise (50 s holds):");
    let mut ok = true;
    let sds: Vec<f64> = env_f("SD").map_or(vec![0.05, 0.1, 0.2], |v| vec![v]);
    let refs: Vec<f64> = env_f("ONLY").map_or(vec![10.0, 15.0, 20.0], |v| vec![v]);
    for &sd in &sds {
        for &r in &refs {
            let mut case = Case::nominal(50.0);
            case.noise_sd = sd;
            let rows = run(&case, &|_| r).expect("run");
            let s = settling(&rows, r, 0.5, 0.0).unwrap_or(50.0);
            let from = s.max(4.0);
            let late = window(&rows, from, 50.0);
            let rms =
                (late.iter().map(|x| (x.phi - r).powi(2)).sum::<f64>() / late.len() as f64).sqrt();
            // command rate on the 10 ms sample grid
            let cmds: Vec<f64> = late.iter().step_by(10).map(|x| x.cmd).collect();
            let rates: Vec<f64> = cmds.windows(2).map(|w| (w[1] - w[0]) / 0.01).collect();
            let mean = rates.iter().sum::<f64>() / rates.len() as f64;
            let sdr =
                (rates.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / rates.len() as f64).sqrt();
            let crossings = transformations(&late);
            let good = rms <= 0.1 && sdr <= 3.0 && crossings == 0;
            ok &= good;
            println!(
                "  σ {sd} {r}°: settle {s:.2} rms {rms:.3} std dT/dt {sdr:.2} K/s band crossings {crossings} {}",
                if good { "" } else { "FAIL" }
            );
        }
    }
    ok
}

fn step_size() -> bool {
    println!("exchange steps (overshoot ≤ 0.5°, settle ≤ 1 ms figure + 2 h):");
    let mut ok = true;
    let base: Vec<Option<f64>> = [5.0, 10.0, 15.0, 20.0, 25.0]
        .iter()
        .map(|&r| {
            let rows = run(&Case::nominal(20.0), &|_| r).expect("run");
            settling(&rows, r, 0.5, 0.0)
        })
        .collect();
    let levels = [20.0, 8.0, 25.0, 12.0, 28.0, 5.0];
    let stair = move |t: f64| levels[((t / 8.0) as usize).min(5)];
    let stair_base = run(&Case::nominal(48.0), &stair).expect("run");
    let stair_settle = |rows: &[Row], i: usize, r: f64| {
        let seg = window(rows, 8.0 * i as f64, 8.0 * (i + 1) as f64);
        (settling(&seg, r, 0.5, 8.0 * i as f64), overshoot(&seg, r))
    };
    for h in [0.002, 0.005, 0.01, 0.015, 0.02, 0.03, 0.05, 0.1] {
        let mut stair_case = Case::nominal(48.0);
        stair_case.h = h;
        let rows = run(&stair_case, &stair).expect("run");
        let mut line = format!("  h {:>5.0} ms staircase:", h * 1e3);
        for (i, &r) in levels.iter().enumerate() {
            let (s0, _) = stair_settle(&stair_base, i, r);
            let (s, ov) = stair_settle(&rows, i, r);
            ok &= step_cell(&mut line, r, s, ov, s0, h);
        }
        println!("{line}");
        let mut case = Case::nominal(20.0);
        case.h = h;
        let mut line = format!("  h {:>5.0} ms:", h * 1e3);
        for (i, &r) in [5.0, 10.0, 15.0, 20.0, 25.0].iter().enumerate() {
            let rows = run(&case, &|_| r).expect("run");
            let s = settling(&rows, r, 0.5, 0.0);
            let ov = overshoot(&rows, r);
            ok &= step_cell(&mut line, r, s, ov, base[i], h);
        }
        println!("{line}");
    }
    ok
}

fn load() -> bool {
    println!("unmeasured load steps while holding 15° (±20 % of the gravity torque at 10 s):");
    let tau_g = sma_physics::Model::new(&start_params()).finger.tau_g;
    let mut ok = true;
    for frac in [0.2, 0.1, -0.1, -0.2] {
        let mut case = Case::nominal(20.0);
        case.load = Some((10.0, frac * tau_g));
        let rows = run(&case, &|_| 15.0).expect("run");
        let after = window(&rows, 10.0, 20.0);
        let peak = after
            .iter()
            .map(|x| (x.phi - 15.0).abs())
            .fold(0.0, f64::max);
        let back = settling(&after, 15.0, 0.1, 10.0);
        let rev = reversals(&after, 2.0);
        let good = peak <= 1.0 && back.is_some_and(|b| b <= 2.5) && rev <= 2;
        ok &= good;
        println!(
            "  load {:+.0} %: peak {peak:.3}° back within 0.1° after {} s, reversals {rev} {}",
            frac * 100.0,
            fmt_s(back),
            if good { "" } else { "FAIL" }
        );
    }
    ok
}

fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64) / ((1u64 << 53) as f64)
}

fn spread(n: usize) -> bool {
    println!("wide spread: A_s..M_f ±4 °C, E_A, E_M ±20 %, delay 0.2–0.6 s; {n} plants:");
    let mut seed = 16u64;
    let mut good = 0;
    let mut per = [0usize; 2];
    for i in 0..n {
        let mut u = || 2.0 * lcg(&mut seed) - 1.0;
        let mut p = start_params();
        p.sma.a_s += 4.0 * u();
        p.sma.a_f += 4.0 * u();
        p.sma.m_s += 4.0 * u();
        p.sma.m_f += 4.0 * u();
        p.sma.e_a *= 1.0 + 0.2 * u();
        p.sma.e_m *= 1.0 + 0.2 * u();
        p.delay = 0.4 + 0.2 * u();
        if env_f("PLANT").is_some_and(|k| k as usize != i) {
            continue;
        }
        let mut case = Case::nominal(20.0);
        case.plant = p;
        let mut all = true;
        let mut line = String::new();
        for (j, r) in [10.0, 20.0].into_iter().enumerate() {
            if env_f("ONLY").is_some_and(|o| o != r) {
                continue;
            }
            let rows = match run(&case, &|_| r) {
                Ok(x) => x,
                Err(e) => {
                    line += &format!(" {r}: {e}");
                    all = false;
                    continue;
                }
            };
            let s = settling(&rows, r, 0.5, 0.0);
            let ov = overshoot(&rows, r);
            let ok = s.is_some_and(|v| v <= 4.0) && ov <= 1.0;
            per[j] += usize::from(ok);
            all &= ok;
            line += &format!(" {r}: {} ({ov:.2})", fmt_s(s));
        }
        good += usize::from(all);
        if !all && std::env::var("VERBOSE").is_ok() {
            println!(
                "  plant {i} (A_s {:.2} A_f {:.2} M_s {:.2} M_f {:.2} E_A {:.3e} E_M {:.3e} delay {:.3}):{line}",
                p.sma.a_s, p.sma.a_f, p.sma.m_s, p.sma.m_f, p.sma.e_a, p.sma.e_m, p.delay
            );
        }
    }
    println!(
        "  both: {good}/{n}; 10°: {}/{n}; 20°: {}/{n}",
        per[0], per[1]
    );
    good as f64 >= 0.9 * n as f64
}

/// Plants from a file, one per line: A_s A_f M_s M_f E_A E_M delay (e.g. the numpy-seeded
/// spread of tests/cosim/tracking_spread.py); each must settle at 10° and 20° within ±0.5°
/// by 4 s and end within 0.1° (issue #9's rule), and the overshoot is reported.
fn plants(path: &str) -> bool {
    let text = std::fs::read_to_string(path).expect("plant file");
    let mut ok = 0;
    let mut n = 0;
    for (i, line) in text.lines().enumerate() {
        let v: Vec<f64> = line
            .split_whitespace()
            .filter_map(|x| x.parse().ok())
            .collect();
        if v.len() != 7 || env_f("PLANT").is_some_and(|k| k as usize != i) {
            continue;
        }
        n += 1;
        let mut case = Case::nominal(20.0);
        case.plant.sma.a_s = v[0];
        case.plant.sma.a_f = v[1];
        case.plant.sma.m_s = v[2];
        case.plant.sma.m_f = v[3];
        case.plant.sma.e_a = v[4];
        case.plant.sma.e_m = v[5];
        case.plant.delay = v[6];
        let mut good = true;
        let mut line = String::new();
        for r in [10.0, 20.0] {
            if env_f("ONLY").is_some_and(|o| o != r) {
                continue;
            }
            let rows = run(&case, &|_| r).expect("run");
            let s = settling(&rows, r, 0.5, 0.0);
            let end = rows.last().map_or(f64::NAN, |x| x.phi);
            good &= s.is_some_and(|v| v <= 4.0) && (end - r).abs() <= 0.1;
            line += &format!(
                " {r}: {} ({:.2}) end {end:.3}",
                fmt_s(s),
                overshoot(&rows, r)
            );
        }
        ok += usize::from(good);
        if !good || std::env::var("VERBOSE").is_ok() {
            println!("  plant {i}:{line}");
        }
    }
    println!("  {ok}/{n} pass");
    ok == n
}

fn thermal() -> bool {
    println!(
        "three-FMU loop (driver), staircase 20 8 25 12 28 5 (8 s each): within ±0.5° by 2 s, overshoot ≤ 1°:"
    );
    let levels = [20.0, 8.0, 25.0, 12.0, 28.0, 5.0];
    let stair = move |t: f64| levels[((t / 8.0) as usize).min(5)];
    let mut ok = true;
    let taus: Vec<f64> = env_f("TAU").map_or(vec![0.2, 0.4, 0.6], |v| vec![v]);
    let convs: Vec<f64> = env_f("CONV").map_or(vec![0.7, 1.0, 1.3], |v| vec![v]);
    let latents: Vec<bool> = env_f("LATENT").map_or(vec![false, true], |v| vec![v != 0.0]);
    for &tau_d in &taus {
        for &conv in &convs {
            for &latent in &latents {
                let mut case = Case::nominal(48.0);
                case.plant.delay = 0.0;
                case.model.delay = 0.0;
                case.tuning.heat_path = HeatPath {
                    tau_drive: env_f("MODEL_TAU_DRIVE").unwrap_or(0.4),
                    tau_passive: env_f("MODEL_TAU_PASSIVE")
                        .unwrap_or(6450.0 * 837.0 * 1e-4 / (4.0 * 137.0)),
                    t_ambient: 23.0,
                };
                case.thermal = Some(ThermalParams {
                    tau_drive: tau_d,
                    convection: 137.0 * conv,
                    latent_heat_enabled: latent,
                    ..ThermalParams::default()
                });
                let rows = match run(&case, &stair) {
                    Ok(r) => r,
                    Err(e) => {
                        println!("  error {e}");
                        ok = false;
                        continue;
                    }
                };
                let mut line = format!("  τ_d {tau_d} h×{conv} latent {}:", u8::from(latent));
                let mut all = true;
                for (i, &r) in levels.iter().enumerate() {
                    let seg = window(&rows, 8.0 * i as f64, 8.0 * (i + 1) as f64);
                    let s = settling(&seg, r, 0.5, 8.0 * i as f64);
                    let ov = overshoot(&seg, r);
                    let good = s.is_some_and(|v| v <= 2.0) && ov <= 1.0;
                    all &= good;
                    line += &format!(" {} ({ov:.1}){}", fmt_s(s), if good { "" } else { "!" });
                }
                ok &= all;
                println!("{line}");
            }
        }
    }
    ok
}

fn start() -> bool {
    println!("finger started elsewhere, SmaPid's model at its defaults (phi0 20, T_phi0 33):");
    let mut ok = true;
    let phis: Vec<f64> = env_f("PHI0").map_or(vec![15.0, 20.0, 25.0, 32.0, 35.0], |v| vec![v]);
    let temps: Vec<f64> = env_f("TPHI0").map_or(vec![20.0, 23.0, 35.0], |v| vec![v]);
    for &phi0 in &phis {
        for &t_phi0 in &temps {
            let mut case = Case::nominal(20.0);
            case.plant.phi0 = phi0;
            case.plant.t_phi0 = t_phi0;
            case.model = Params::calibrated();
            let mut line = format!("  phi0 {phi0} T_phi0 {t_phi0}:");
            // the finger starts cold and fully martensitic: it can only be lifted
            let start = Plant::new(case.plant, Mode::Dynamic, 23.0)
                .expect("plant")
                .outputs()
                .phi_deg;
            for r in [5.0, 10.0, 15.0, 20.0, 25.0, 30.0] {
                if r > start - 1.0 || env_f("ONLY").is_some_and(|o| o != r) {
                    continue;
                }
                let rows = run(&case, &|_| r).expect("run");
                let s = settling(&rows, r, 0.5, 0.0);
                let good = s.is_some_and(|v| v <= 4.0);
                ok &= good;
                line += &format!(" {r}° {}{}", fmt_s(s), if good { "" } else { "!" });
            }
            println!("{line}");
        }
    }
    ok
}

/// With `MOVES=1`: a line for each new move of the controller (a change of direction, of
/// the target temperature by more than 0.05 K, or a move issued after a pause), with what the
/// observer has learnt when it is issued.
fn print_move(t: f64, ctrl: &Tracking, o: &Outputs, last: &mut (f64, bool, f64)) {
    let s = ctrl.state();
    let mv = (s.dwell_until, s.heating, s.dwell_temp);
    let new =
        mv.0 != last.0 && (mv.1 != last.1 || (mv.2 - last.2).abs() > 0.05 || mv.0 > last.0 + 0.011);
    if new {
        let kin = &ctrl.model().kin;
        println!(
            "    move t {t:.3} {} to {:.2} (plant ξ {:.3}, φ {:.2}; βA {:+.2} kA {:.3} βM {:+.2} D {:.3}) doubt {} miss {:.2}",
            if s.heating { "heat" } else { "cool" },
            s.dwell_temp,
            o.xi,
            o.phi_deg,
            kin.beta_a,
            kin.k_a,
            kin.beta_m,
            ctrl.delay(),
            s.heat_doubt,
            s.heat_miss
        );
    }
    *last = mv;
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map_or("all", String::as_str);
    let n: usize = args
        .iter()
        .position(|a| a == "--n")
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(100);
    let all = which == "all";
    let mut verdicts = Vec::new();
    if all || which == "nominal" {
        nominal();
    }
    let mut check = |name: &str, f: &dyn Fn() -> bool| {
        if all || which == name {
            verdicts.push((name.to_string(), f()));
        }
    };
    check("sine", &sine);
    check("ramp", &ramp);
    check("delay", &delay);
    check("noise", &noise);
    check("step", &step_size);
    check("load", &load);
    check("spread", &|| spread(n));
    check("thermal", &thermal);
    check("start", &start);
    if which == "plants" {
        let path = args.get(2).map_or("/dev/stdin", String::as_str);
        verdicts.push(("plants".into(), plants(path)));
    }
    for (name, ok) in verdicts {
        println!("{name}: {}", if ok { "pass" } else { "FAIL" });
    }
}
