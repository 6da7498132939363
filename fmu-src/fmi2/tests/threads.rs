//! Many instances per process, each usable from any thread; no shared mutable state.

mod common;

use std::ffi::{CStr, c_char, c_void};
use std::ptr::null;
use std::sync::Mutex;

use common::*;
use fmi2::abi::*;

fmi2::export_fmu!(common::Lag);

const H: f64 = 1e-3;
const N: usize = 2000;

fn scenario(id: usize) -> Vec<u64> {
    let fmu = Fmu::new(&format!("lag{id}"));
    assert_eq!(fmu.set_real(VR_K, 1.0 + id as f64), fmi2OK);
    fmu.init(0.0, Some(N as f64 * H));
    let mut ys = run(&fmu, 0.0, H, N / 2, |t| (7.0 * t + id as f64).sin());
    // a tunable change and an FMU-state round trip halfway, to involve every path
    assert_eq!(fmu.set_real(VR_K, 0.5 + id as f64), fmi2OK);
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: live component, valid out pointer.
    unsafe {
        assert_eq!(fmi2GetFMUstate(fmu.c, &mut s), fmi2OK);
        assert_eq!(fmi2SetFMUstate(fmu.c, s), fmi2OK);
    }
    ys.extend(run(&fmu, (N / 2) as f64 * H, H, N / 2, |t| {
        (7.0 * t + id as f64).sin()
    }));
    ys
}

#[test]
fn four_threads_give_the_single_threaded_results() {
    let reference: Vec<Vec<u64>> = (0..4).map(scenario).collect();
    for round in 0..3 {
        let parallel: Vec<Vec<u64>> = std::thread::scope(|s| {
            let handles: Vec<_> = (0..4).map(|id| s.spawn(move || scenario(id))).collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        assert_eq!(parallel, reference, "round {round}");
    }
    assert_ne!(
        reference[0], reference[1],
        "the scenarios differ, so the comparison means something"
    );
}

#[test]
fn an_instance_can_move_between_threads() {
    let fmu = Fmu::new("mover");
    fmu.init(0.0, None);
    let fmu = std::thread::spawn(move || {
        run(&fmu, 0.0, H, 10, |_| 1.0);
        fmu
    })
    .join()
    .unwrap();
    let fmu = std::thread::spawn(move || {
        run(&fmu, 10.0 * H, H, 10, |_| 1.0);
        fmu
    })
    .join()
    .unwrap();
    assert_eq!(fmu.get_integer(VR_STEPS), (fmi2OK, 20));
}

/// A logger that, on its first message, calls back into the instance it is logging for —
/// the same situation as a second thread calling while the first is inside the FMU.
struct Reentrant {
    component: Mutex<fmi2Component>,
    nested_status: Mutex<Option<fmi2Status>>,
    /// set before calling back, so the nested call's own error message does not recurse
    called_back: std::sync::atomic::AtomicBool,
    messages: Mutex<Vec<String>>,
}

unsafe extern "C" fn reentrant_logger(
    env: *mut c_void,
    _instance: *const c_char,
    _status: fmi2Status,
    _category: *const c_char,
    _format: *const c_char,
    message: *const c_char,
) {
    // SAFETY: env is the `Reentrant` we passed; message is a C string.
    let r = unsafe { &*(env as *const Reentrant) };
    r.messages
        .lock()
        .unwrap()
        // SAFETY: NUL-terminated string from the layer.
        .push(
            unsafe { CStr::from_ptr(message) }
                .to_string_lossy()
                .into_owned(),
        );
    let c = *r.component.lock().unwrap();
    let first = !r
        .called_back
        .swap(true, std::sync::atomic::Ordering::SeqCst);
    if first && !c.is_null() {
        let mut y = 0.0;
        // SAFETY: live component; the layer must refuse the nested call, not alias.
        let s = unsafe { fmi2GetReal(c, &VR_Y, 1, &mut y) };
        *r.nested_status.lock().unwrap() = Some(s);
    }
}

#[test]
fn a_call_while_another_runs_is_refused() {
    let r = Box::new(Reentrant {
        component: Mutex::new(std::ptr::null_mut()),
        nested_status: Mutex::new(None),
        called_back: std::sync::atomic::AtomicBool::new(false),
        messages: Mutex::new(Vec::new()),
    });
    type SixArgs = unsafe extern "C" fn(
        *mut c_void,
        *const c_char,
        fmi2Status,
        *const c_char,
        *const c_char,
        *const c_char,
    );
    // SAFETY: see `common`: a six-argument fn stands in for the variadic logger on x86-64 SysV.
    let logger: fmi2CallbackLogger = unsafe {
        std::mem::transmute::<Option<SixArgs>, fmi2CallbackLogger>(Some(
            reentrant_logger as SixArgs,
        ))
    };
    let functions = fmi2CallbackFunctions {
        logger,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: &*r as *const Reentrant as *mut c_void,
    };
    let g = guid();
    // SAFETY: valid arguments; the component is freed at the end.
    unsafe {
        let c = fmi2Instantiate(
            c"r".as_ptr(),
            fmi2CoSimulation,
            g.as_ptr(),
            null(),
            &functions,
            0,
            0,
        );
        assert!(!c.is_null());
        *r.component.lock().unwrap() = c;
        // an illegal call logs an error, and the logger calls back in during it
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 1), fmi2Error);
        assert_eq!(*r.nested_status.lock().unwrap(), Some(fmi2Error));
        let messages = r.messages.lock().unwrap().clone();
        assert!(
            messages.iter().any(|m| m
                .contains("fmi2GetReal: called while another call on this instance is running")),
            "{messages:#?}"
        );
        // afterwards the instance is usable again (Reset from the error state)
        assert_eq!(fmi2Reset(c), fmi2OK);
        fmi2FreeInstance(c);
    }
}
