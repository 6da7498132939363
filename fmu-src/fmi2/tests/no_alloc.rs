//! The per-step path (SetReal, DoStep, Get*) allocates nothing, and FreeInstance returns
//! every byte, including FMU states the master never freed. Counted by a global allocator
//! wrapper with per-thread counters, so tests running in parallel do not disturb each other.

mod common;

use common::*;
use fmi2::abi::*;

fmi2::export_fmu!(common::Lag);

#[global_allocator]
static ALLOCATOR: fmi2::alloc_count::CountingAllocator = fmi2::alloc_count::CountingAllocator;

use fmi2::alloc_count::{allocations, live_bytes};

fn steps_allocate_nothing(logging_on: bool) {
    let at_start = allocations();
    let fmu = if logging_on {
        Fmu::with_logging("x")
    } else {
        Fmu::new("x")
    };
    fmu.init(0.0, None);
    assert!(
        allocations() > at_start,
        "the counter counts (Instantiate allocates)"
    );
    fmu.log.take();
    let h = 1e-3;
    let before = allocations();
    let mut y = 0.0;
    let mut steps = 0;
    let mut hold = 0;
    for n in 0..10_000 {
        let t = n as f64 * h;
        let u = (5.0 * t).sin();
        // SAFETY: live component, one-element arrays.
        unsafe {
            assert_eq!(fmi2SetReal(fmu.c, &VR_U, 1, &u), fmi2OK);
            assert_eq!(fmi2SetBoolean(fmu.c, &VR_HOLD, 1, &hold), fmi2OK);
            assert_eq!(fmi2DoStep(fmu.c, t, h, fmi2True), fmi2OK);
            assert_eq!(fmi2GetReal(fmu.c, &VR_Y, 1, &mut y), fmi2OK);
            assert_eq!(fmi2GetInteger(fmu.c, &VR_STEPS, 1, &mut steps), fmi2OK);
            assert_eq!(fmi2GetBoolean(fmu.c, &VR_HOLD, 1, &mut hold), fmi2OK);
        }
    }
    let during = allocations() - before;
    assert_eq!(
        during, 0,
        "the step path allocated {during} times (logging on: {logging_on})"
    );
    assert_eq!(steps, 10_000);
    assert!(fmu.log.take().is_empty());
}

#[test]
fn the_step_path_does_not_allocate() {
    steps_allocate_nothing(false);
}

#[test]
fn the_step_path_does_not_allocate_with_logging_on() {
    steps_allocate_nothing(true);
}

#[test]
fn free_instance_returns_everything_including_unfreed_fmu_states() {
    let log = Box::new(Log::default());
    let functions = callbacks(&log);
    let g = guid();
    let before = live_bytes();
    // SAFETY: valid arguments; freed below.
    unsafe {
        let c = fmi2Instantiate(
            c"x".as_ptr(),
            fmi2CoSimulation,
            g.as_ptr(),
            c"file:///tmp/r".as_ptr(),
            &functions,
            0,
            1,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        for _ in 0..3 {
            let mut s: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(fmi2GetFMUstate(c, &mut s), fmi2OK);
        }
        assert_eq!(fmi2::ffi::outstanding_fmu_states::<Lag>(c), Some(3));
        fmi2FreeInstance(c);
    }
    // the recording logger's entries are this test's own allocations; drop them first
    drop(log.take());
    assert_eq!(live_bytes(), before, "bytes still held after FreeInstance");
}
