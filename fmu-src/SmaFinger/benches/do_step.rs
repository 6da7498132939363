//! ns per `fmi2DoStep` of SmaFinger.so at a 1 ms communication step, side by side with the
//! physics core called directly on the same input sequence.
//!
//! `cargo bench -p sma-finger`. Each pass runs 20 s of simulated time (20 000 steps) with a
//! wire temperature that sweeps through both transformations, so the hysteresis and the delay
//! line are exercised; the figure is the median pass of 15, the two paths alternating.

// The bench calls the FMU's C functions through libloading, which is `unsafe` by nature: it
// opts out of the workspace's `unsafe_code = "deny"`, and every block says why it is sound.
#![allow(unsafe_code)]

use std::ffi::{CString, c_char, c_int, c_uint, c_void};
use std::hint::black_box;
use std::time::Instant;

use libloading::{Library, Symbol};
use sma_physics::{Mode, Params, Plant};

const STEP: f64 = 1e-3;
const STEPS: usize = 20_000;
const PASSES: usize = 15;
const VR_T_WIRE: c_uint = 0;
const VR_PHI: c_uint = 10;

type Component = *mut c_void;
type Instantiate = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const c_void,
    c_int,
    c_int,
) -> Component;
type Setup = unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> c_int;
type Plain = unsafe extern "C" fn(Component) -> c_int;
type DoStep = unsafe extern "C" fn(Component, f64, f64, c_int) -> c_int;
type RealIo = unsafe extern "C" fn(Component, *const c_uint, usize, *mut f64) -> c_int;
type SetRealIo = unsafe extern "C" fn(Component, *const c_uint, usize, *const f64) -> c_int;
type Free = unsafe extern "C" fn(Component);

/// Wire temperature at step k, degC: a 10 s triangle between 23 and 100 degC.
fn input(k: usize) -> f64 {
    let phase = (k as f64 * STEP / 10.0).fract();
    23.0 + 77.0 * (1.0 - (2.0 * phase - 1.0).abs())
}

fn library_path() -> std::path::PathBuf {
    let exe = std::env::current_exe().expect("bench executable path");
    let deps = exe.parent().expect("deps folder");
    for dir in [deps, deps.parent().unwrap_or(deps)] {
        let candidate = dir.join("libsma_finger.so");
        if candidate.exists() {
            return candidate;
        }
    }
    panic!("libsma_finger.so not found next to {}", exe.display());
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

struct Fmu<'l> {
    c: Component,
    set_real: Symbol<'l, SetRealIo>,
    get_real: Symbol<'l, RealIo>,
    do_step: Symbol<'l, DoStep>,
    free: Symbol<'l, Free>,
}

impl<'l> Fmu<'l> {
    fn new(lib: &'l Library) -> Fmu<'l> {
        let guid = CString::new(fmi2::decl::guid_str(&sma_models::finger::GUID)).expect("no NUL");
        // SAFETY: the symbols are SmaFinger's fmi2 functions with these C signatures (FMI 2.0
        // headers); every pointer passed is valid for the call; NULL callbacks are allowed.
        unsafe {
            let instantiate: Symbol<Instantiate> = lib.get(b"fmi2Instantiate\0").expect("symbol");
            let setup: Symbol<Setup> = lib.get(b"fmi2SetupExperiment\0").expect("symbol");
            let enter: Symbol<Plain> = lib.get(b"fmi2EnterInitializationMode\0").expect("symbol");
            let exit: Symbol<Plain> = lib.get(b"fmi2ExitInitializationMode\0").expect("symbol");
            let c = instantiate(
                c"bench".as_ptr(),
                1,
                guid.as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                0,
                0,
            );
            assert!(!c.is_null(), "instantiate failed");
            assert_eq!(setup(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!(enter(c), 0);
            assert_eq!(exit(c), 0);
            Fmu {
                c,
                set_real: lib.get(b"fmi2SetReal\0").expect("symbol"),
                get_real: lib.get(b"fmi2GetReal\0").expect("symbol"),
                do_step: lib.get(b"fmi2DoStep\0").expect("symbol"),
                free: lib.get(b"fmi2FreeInstance\0").expect("symbol"),
            }
        }
    }

    /// One pass through the FMI calls a master makes per step: SetReal, DoStep, GetReal.
    fn pass(&self, t0: f64, input: fn(usize) -> f64) -> f64 {
        let mut phi = 0.0;
        for k in 0..STEPS {
            let t = input(k);
            // SAFETY: live component; one-element arrays that outlive the calls.
            unsafe {
                (self.set_real)(self.c, &VR_T_WIRE, 1, &t);
                (self.do_step)(self.c, t0 + k as f64 * STEP, STEP, 1);
                (self.get_real)(self.c, &VR_PHI, 1, &mut phi);
            }
            black_box(phi);
        }
        phi
    }

    /// DoStep alone, the input set once before the pass.
    fn pass_do_step_only(&self, t0: f64, t_wire: f64) {
        // SAFETY: live component; a one-element array that outlives the call.
        unsafe { (self.set_real)(self.c, &VR_T_WIRE, 1, &t_wire) };
        for k in 0..STEPS {
            // SAFETY: live component.
            unsafe { (self.do_step)(self.c, t0 + k as f64 * STEP, STEP, 1) };
        }
    }
}

impl Drop for Fmu<'_> {
    fn drop(&mut self) {
        // SAFETY: the component came from fmi2Instantiate and is freed once, here.
        unsafe { (self.free)(self.c) }
    }
}

fn direct_pass(plant: &mut Plant, input: fn(usize) -> f64) -> f64 {
    let mut phi = 0.0;
    for k in 0..STEPS {
        plant.advance(input(k), STEP).expect("valid step");
        // What the FMU publishes after each step.
        black_box(plant.outputs());
        phi = plant.outputs().phi_deg;
    }
    phi
}

fn hot(_: usize) -> f64 {
    91.5
}

/// Median ns/step of `fmu_pass` and `core_pass`, alternating so drift hits both alike.
fn side_by_side(mut fmu_pass: impl FnMut(f64), mut core_pass: impl FnMut()) -> (f64, f64) {
    let (mut fmi_ns, mut core_ns) = (Vec::new(), Vec::new());
    for pass in 0..PASSES {
        let start = Instant::now();
        fmu_pass(pass as f64 * STEPS as f64 * STEP);
        fmi_ns.push(start.elapsed().as_nanos() as f64 / STEPS as f64);
        let start = Instant::now();
        core_pass();
        core_ns.push(start.elapsed().as_nanos() as f64 / STEPS as f64);
    }
    (median(fmi_ns), median(core_ns))
}

fn report(what: &str, fmi: f64, core: f64) {
    println!("{what}");
    println!("  physics core (Plant::advance + outputs): {core:7.1} ns/step");
    println!(
        "  FMU:                                     {fmi:7.1} ns/step   ({:+.1} %)",
        (fmi / core - 1.0) * 100.0
    );
}

fn main() {
    // SAFETY: loading SmaFinger.so runs no initialisers beyond Rust's own (no global state).
    let lib = unsafe { Library::new(library_path()).expect("load SmaFinger") };
    println!(
        "SmaFinger, 1 ms communication step, default parameters, {STEPS} steps per pass, median of {PASSES} passes"
    );

    let fmu = Fmu::new(&lib);
    let mut plant = Plant::new(Params::calibrated(), Mode::Dynamic, 23.0).expect("valid plant");
    let (mut phi_fmi, mut phi_core) = (0.0, 0.0);
    let (fmi, core) = side_by_side(
        |t0| phi_fmi = fmu.pass(t0, input),
        || phi_core = direct_pass(&mut plant, input),
    );
    assert_eq!(
        phi_fmi, phi_core,
        "FMU and core must compute the same trajectory"
    );
    report(
        "fmi2SetReal + fmi2DoStep + fmi2GetReal, input sweeping 23..100 degC:",
        fmi,
        core,
    );
    let (sweep_fmi, sweep_core) = (fmi, core);
    drop(fmu);

    let fmu = Fmu::new(&lib);
    let mut plant = Plant::new(Params::calibrated(), Mode::Dynamic, 23.0).expect("valid plant");
    let (fmi, core) = side_by_side(
        |t0| fmu.pass_do_step_only(t0, 91.5),
        || {
            direct_pass(&mut plant, hot);
        },
    );
    report("fmi2DoStep alone, input held at 91.5 degC:", fmi, core);
    let (held_fmi, held_core) = (fmi, core);
    println!();
    println!(
        "{}",
        markdown_table(sweep_fmi, sweep_core, held_fmi, held_core)
    );
}

/// The README's table, ready to paste.
fn markdown_table(sweep_fmi: f64, sweep_core: f64, held_fmi: f64, held_core: f64) -> String {
    let vs = |fmi: f64, core: f64| format!("{:+.1} %", (fmi / core - 1.0) * 100.0);
    [
        "| path | ns/step | vs core |".to_string(),
        "|---|---|---|".to_string(),
        format!(
            "| physics core, `Plant::advance` + outputs, input sweeping 23–100 °C | {sweep_core:.1} | — |"
        ),
        format!(
            "| FMU, `fmi2SetReal` + `fmi2DoStep` + `fmi2GetReal`, same input | {sweep_fmi:.1} | {} |",
            vs(sweep_fmi, sweep_core)
        ),
        format!("| physics core, input held at 91.5 °C | {held_core:.1} | — |"),
        format!(
            "| FMU, `fmi2DoStep` alone, same input | {held_fmi:.1} | {} |",
            vs(held_fmi, held_core)
        ),
    ]
    .join("\n")
}
