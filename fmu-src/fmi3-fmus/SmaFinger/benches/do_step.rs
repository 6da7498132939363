//! ns per step of SmaFinger's FMI 3.0 library against its FMI 2.0 library and the physics
//! core, on the same input sequence, in one process.
//!
//! `cargo build --release -p sma-finger && cargo bench -p sma-finger-fmi3` (the FMI 2.0
//! library is another package's cdylib, which a bench cannot depend on; it is loaded from
//! `target/release/libsma_finger.so`, so build it first). Each pass runs 20 s of simulated
//! time (20 000 steps at 1 ms) with the wire temperature sweeping 23..100 degC; the figure
//! is the median of 15 passes, the paths alternating within each pass so drift hits all
//! alike. Prints the README table.

#![allow(unsafe_code)]

use std::ffi::{CString, c_char, c_int, c_uint, c_void};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use libloading::{Library, Symbol};
use sma_physics::{Mode, Params, Plant};

const STEP: f64 = 1e-3;
const STEPS: usize = 20_000;
const PASSES: usize = 15;
const VR_T_WIRE: c_uint = 0;
const VR_PHI: c_uint = 10;

type Instance = *mut c_void;

/// Wire temperature at step k, degC: a 10 s triangle between 23 and 100 degC.
fn input(k: usize) -> f64 {
    let phase = (k as f64 * STEP / 10.0).fract();
    23.0 + 77.0 * (1.0 - (2.0 * phase - 1.0).abs())
}

fn hot(_: usize) -> f64 {
    91.5
}

fn find(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("bench executable path");
    let deps = exe.parent().expect("deps folder");
    for dir in [deps, deps.parent().unwrap_or(deps)] {
        let candidate = dir.join(name);
        if candidate.exists() {
            return candidate;
        }
    }
    panic!(
        "{name} not found next to {}; run `cargo build --release -p sma-finger` first",
        exe.display()
    );
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// One step path: with `t_wire`, set the input, step from `t`, get phi; without, step only.
/// Returns phi (0 when not read) and the worst status of the calls.
trait Path {
    fn step(&self, t: f64, t_wire: Option<f64>) -> (f64, c_int);
    fn set_input(&self, t_wire: f64) -> c_int;
}

struct Fmi2<'l> {
    c: Instance,
    set: Symbol<'l, unsafe extern "C" fn(Instance, *const c_uint, usize, *const f64) -> c_int>,
    get: Symbol<'l, unsafe extern "C" fn(Instance, *const c_uint, usize, *mut f64) -> c_int>,
    do_step: Symbol<'l, unsafe extern "C" fn(Instance, f64, f64, c_int) -> c_int>,
    free: Symbol<'l, unsafe extern "C" fn(Instance)>,
}

type Fmi2Instantiate = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const c_void,
    c_int,
    c_int,
) -> Instance;

impl<'l> Fmi2<'l> {
    fn new(lib: &'l Library) -> Fmi2<'l> {
        let guid = CString::new(fmi2::decl::guid_str(&sma_models::finger::GUID)).expect("no NUL");
        // SAFETY: SmaFinger's fmi2 functions with their FMI 2.0 C signatures; every pointer
        // is valid for the call; NULL callbacks are allowed.
        unsafe {
            let instantiate: Symbol<Fmi2Instantiate> = lib.get(b"fmi2Instantiate\0").expect("sym");
            let setup: Symbol<
                unsafe extern "C" fn(Instance, c_int, f64, f64, c_int, f64) -> c_int,
            > = lib.get(b"fmi2SetupExperiment\0").expect("sym");
            let plain = |name: &[u8]| -> Symbol<unsafe extern "C" fn(Instance) -> c_int> {
                lib.get(name).expect("sym")
            };
            let c = instantiate(
                c"b2".as_ptr(),
                1,
                guid.as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                0,
                0,
            );
            assert!(!c.is_null());
            assert_eq!(setup(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!(plain(b"fmi2EnterInitializationMode\0")(c), 0);
            assert_eq!(plain(b"fmi2ExitInitializationMode\0")(c), 0);
            Fmi2 {
                c,
                set: lib.get(b"fmi2SetReal\0").expect("sym"),
                get: lib.get(b"fmi2GetReal\0").expect("sym"),
                do_step: lib.get(b"fmi2DoStep\0").expect("sym"),
                free: lib.get(b"fmi2FreeInstance\0").expect("sym"),
            }
        }
    }
}

impl Path for Fmi2<'_> {
    fn step(&self, t: f64, t_wire: Option<f64>) -> (f64, c_int) {
        let mut phi = 0.0;
        // SAFETY: live instance; one-element arrays that outlive the calls.
        unsafe {
            match t_wire {
                Some(v) => {
                    let a = (self.set)(self.c, &VR_T_WIRE, 1, &v);
                    let b = (self.do_step)(self.c, t, STEP, 1);
                    let c = (self.get)(self.c, &VR_PHI, 1, &mut phi);
                    (phi, a.max(b).max(c))
                }
                None => (phi, (self.do_step)(self.c, t, STEP, 1)),
            }
        }
    }
    fn set_input(&self, t_wire: f64) -> c_int {
        // SAFETY: live instance; a one-element array that outlives the call.
        unsafe { (self.set)(self.c, &VR_T_WIRE, 1, &t_wire) }
    }
}

impl Drop for Fmi2<'_> {
    fn drop(&mut self) {
        // SAFETY: freed once, here.
        unsafe { (self.free)(self.c) }
    }
}

type Fmi3Instantiate = unsafe extern "C" fn(
    *const c_char,
    *const c_char,
    *const c_char,
    bool,
    bool,
    bool,
    bool,
    *const c_uint,
    usize,
    *mut c_void,
    *const c_void,
    *const c_void,
) -> Instance;
type Fmi3DoStep = unsafe extern "C" fn(
    Instance,
    f64,
    f64,
    bool,
    *mut bool,
    *mut bool,
    *mut bool,
    *mut f64,
) -> c_int;

struct Fmi3<'l> {
    c: Instance,
    set: Symbol<
        'l,
        unsafe extern "C" fn(Instance, *const c_uint, usize, *const f64, usize) -> c_int,
    >,
    get: Symbol<'l, unsafe extern "C" fn(Instance, *const c_uint, usize, *mut f64, usize) -> c_int>,
    do_step: Symbol<'l, Fmi3DoStep>,
    free: Symbol<'l, unsafe extern "C" fn(Instance)>,
}

impl<'l> Fmi3<'l> {
    fn new(lib: &'l Library) -> Fmi3<'l> {
        let token = CString::new(fmi2::decl::guid_str(&sma_models::finger::GUID)).expect("no NUL");
        // SAFETY: SmaFinger's fmi3 functions with their FMI 3.0 C signatures; every pointer
        // is valid for the call; a NULL logMessage is allowed.
        unsafe {
            let instantiate: Symbol<Fmi3Instantiate> =
                lib.get(b"fmi3InstantiateCoSimulation\0").expect("sym");
            let enter: Symbol<unsafe extern "C" fn(Instance, bool, f64, f64, bool, f64) -> c_int> =
                lib.get(b"fmi3EnterInitializationMode\0").expect("sym");
            let exit: Symbol<unsafe extern "C" fn(Instance) -> c_int> =
                lib.get(b"fmi3ExitInitializationMode\0").expect("sym");
            let n = std::ptr::null();
            let c = instantiate(
                c"b3".as_ptr(),
                token.as_ptr(),
                n as *const c_char,
                false,
                false,
                false,
                false,
                n as *const c_uint,
                0,
                std::ptr::null_mut(),
                n,
                n,
            );
            assert!(!c.is_null());
            assert_eq!(enter(c, false, 0.0, 0.0, false, 0.0), 0);
            assert_eq!(exit(c), 0);
            Fmi3 {
                c,
                set: lib.get(b"fmi3SetFloat64\0").expect("sym"),
                get: lib.get(b"fmi3GetFloat64\0").expect("sym"),
                do_step: lib.get(b"fmi3DoStep\0").expect("sym"),
                free: lib.get(b"fmi3FreeInstance\0").expect("sym"),
            }
        }
    }
}

impl Path for Fmi3<'_> {
    fn step(&self, t: f64, t_wire: Option<f64>) -> (f64, c_int) {
        let mut phi = 0.0;
        let (mut e, mut term, mut early, mut last) = (false, false, false, 0.0);
        // SAFETY: live instance; one-element arrays and out-arguments that outlive the calls.
        unsafe {
            let set = match t_wire {
                Some(v) => (self.set)(self.c, &VR_T_WIRE, 1, &v, 1),
                None => 0,
            };
            let step = (self.do_step)(
                self.c, t, STEP, true, &mut e, &mut term, &mut early, &mut last,
            );
            let get = match t_wire {
                Some(_) => (self.get)(self.c, &VR_PHI, 1, &mut phi, 1),
                None => 0,
            };
            (phi, set.max(step).max(get))
        }
    }
    fn set_input(&self, t_wire: f64) -> c_int {
        // SAFETY: live instance; a one-element array that outlives the call.
        unsafe { (self.set)(self.c, &VR_T_WIRE, 1, &t_wire, 1) }
    }
}

impl Drop for Fmi3<'_> {
    fn drop(&mut self) {
        // SAFETY: freed once, here.
        unsafe { (self.free)(self.c) }
    }
}

/// One pass: `full` = Set + DoStep + Get with the sweeping input; else DoStep alone with the
/// input held hot (set once). Returns the last phi read; panics if any call failed.
fn pass(path: &dyn Path, pass: usize, full: bool) -> f64 {
    let t0 = pass as f64 * STEPS as f64 * STEP;
    if !full {
        assert_eq!(path.set_input(91.5), 0);
    }
    let (mut phi, mut worst) = (0.0, 0);
    for k in 0..STEPS {
        let (p, status) = path.step(t0 + k as f64 * STEP, full.then(|| input(k)));
        phi = p;
        worst = worst.max(status);
        black_box(phi);
    }
    assert_eq!(worst, 0, "a call failed during the pass");
    phi
}

fn core_pass(plant: &mut Plant, u: fn(usize) -> f64) -> f64 {
    let mut phi = 0.0;
    for k in 0..STEPS {
        plant.advance(u(k), STEP).expect("valid step");
        black_box(plant.outputs());
        phi = plant.outputs().phi_deg;
    }
    phi
}

/// Median ns/step of FMI 2.0, FMI 3.0 and the core, alternating within each pass.
fn measure(full: bool) -> (f64, f64, f64) {
    // SAFETY: loading the libraries runs no initialisers beyond Rust's own (no global state).
    let (lib2, lib3) = unsafe {
        (
            Library::new(find("libsma_finger.so")).expect("load FMI 2.0 SmaFinger"),
            Library::new(find("libsma_finger_fmi3.so")).expect("load FMI 3.0 SmaFinger"),
        )
    };
    let (f2, f3) = (Fmi2::new(&lib2), Fmi3::new(&lib3));
    let mut plant = Plant::new(Params::calibrated(), Mode::Dynamic, 23.0).expect("valid plant");
    let (mut n2, mut n3, mut nc) = (Vec::new(), Vec::new(), Vec::new());
    for p in 0..PASSES {
        let timed = |f: &mut dyn FnMut() -> f64, into: &mut Vec<f64>| {
            let start = Instant::now();
            let phi = f();
            into.push(start.elapsed().as_nanos() as f64 / STEPS as f64);
            phi
        };
        let a = timed(&mut || pass(&f2, p, full), &mut n2);
        let b = timed(&mut || pass(&f3, p, full), &mut n3);
        let c = timed(
            &mut || core_pass(&mut plant, if full { input } else { hot }),
            &mut nc,
        );
        if full {
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "FMI 2.0 and FMI 3.0 must agree bit for bit"
            );
            assert_eq!(
                a.to_bits(),
                c.to_bits(),
                "the FMUs must compute the core's trajectory"
            );
        }
    }
    (median(n2), median(n3), median(nc))
}

fn main() {
    println!(
        "SmaFinger, 1 ms step, default parameters, {STEPS} steps per pass, median of {PASSES} passes, FMI 2.0 / FMI 3.0 / core alternating"
    );
    println!(
        "| path | FMI 2.0 ns/step | FMI 3.0 ns/step | FMI 3.0 vs 2.0 | core ns/step | 2.0 vs core | 3.0 vs core |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (what, full) in [
        ("Set + DoStep + Get, input sweeping 23-100 °C", true),
        ("DoStep alone, input held at 91.5 °C", false),
    ] {
        let (n2, n3, nc) = measure(full);
        let pct = |a: f64, b: f64| (a / b - 1.0) * 100.0;
        println!(
            "| {what} | {n2:.1} | {n3:.1} | {:+.1} % | {nc:.1} | {:+.1} % | {:+.1} % |",
            pct(n3, n2),
            pct(n2, nc),
            pct(n3, nc)
        );
    }
}
