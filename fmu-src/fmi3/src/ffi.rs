//! The C boundary of the FMI 3.0 skin: each function [`crate::export_fmu3!`] exports forwards
//! to one generic function here. They null-check and convert the master's pointers, check the
//! call against the FMI 3.0 state machine, run the fmi2 core's safe `Instance` method under
//! `catch_unwind`, and map the outcome: `Err` → logged fmi3Error (instance → Error) or
//! fmi3Discard; a panic → logged fmi3Fatal (instance → Fatal), never an abort.
//!
//! An instance is a `Box<Shell<M>>` whose address is the `fmi3Instance`; no global state.

use std::borrow::Cow;
use std::cell::UnsafeCell;
use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use fmi_core::boundary::{Busy, busy_message, check_array, guarded, panic_text};
use fmi_core::instance::{Answer, Failure, Instance, Kind, Stepped, Success};
use fmi_core::log::LogSinkExt;
use fmi_core::model::Model;

use crate::abi::*;
use crate::decl3::{TIME_NAME, TIME_VR, instantiation_token};
use crate::logger::Logger;
use crate::state::{Allowed, State};

/// What an `fmi3Instance` points to.
#[repr(C)]
pub struct Shell<M: Model> {
    /// [`tag::<M>`] while alive, 0 once freed (at offset 0, see [`shell`])
    alive: AtomicU64,
    /// set for the duration of a call: a second thread on the same instance gets an error
    busy: AtomicBool,
    /// the master's `logMessage`; also the core's [`fmi_core::log::LogSink`]
    log: Logger,
    /// the core instance; its state is the FMI 3.0 state too ([`State::of`])
    inner: UnsafeCell<Instance<M>>,
}

// SAFETY: `inner` is only accessed by the thread that holds `busy` (see `Busy`); the logger's
// mutable part is atomic and its environment pointer is never dereferenced by the FMU.
unsafe impl<M: Model> Sync for Shell<M> {}
// SAFETY: all fields are owned data (`Instance<M>` is Send); see above for the pointer.
unsafe impl<M: Model> Send for Shell<M> {}

/// A per-model constant stored in each live shell; its seed differs from the FMI 2.0 layer's,
/// so an `fmi2Component` of the same model is not taken for an FMI 3.0 instance.
const fn tag<M: Model>() -> u64 {
    fmi_core::boundary::tag::<M>(0x6a09_e667_f3bc_c908)
}

/// The shell behind `c`, if `c` is a live instance of this model.
///
/// # Safety
/// `c` is NULL or a value returned by [`instantiate_co_simulation::<M>`] (the master passes
/// back what it got) that FreeInstance has not freed.
unsafe fn shell<'a, M: Model>(c: fmi3Instance) -> Option<&'a Shell<M>> {
    if c.is_null() {
        return None;
    }
    // SAFETY: per this function's contract `c` points to a live `Shell<M>`; `alive` is at
    // offset 0 (`repr(C)`), so a shell of another model is read at a valid address and
    // rejected by the tag.
    let shell = unsafe { &*(c as *const Shell<M>) };
    (shell.alive.load(Ordering::Relaxed) == const { tag::<M>() }).then_some(shell)
}

/// Runs `body` on the instance of `shell` (from [`shell`]) under the core's
/// [`fmi_core::boundary::guarded`], after the FMI 3.0 state table allowed it.
fn call<M: Model, R: Into<Success>>(
    shell: Option<&Shell<M>>,
    func: &'static str,
    allowed: Allowed,
    body: impl FnOnce(&mut Instance<M>, &Shell<M>) -> Answer<R>,
) -> fmi3Status {
    let Some(shell) = shell else {
        // NULL or not ours: there is no logger to tell.
        return fmi3Error;
    };
    let Some(_busy) = Busy::enter(&shell.busy) else {
        shell.log.error(&busy_message(func));
        return fmi3Error;
    };
    // SAFETY: `_busy` is held until this function returns, so this is the only reference to
    // the instance (other calls fail `enter` above).
    let inst = unsafe { &mut *shell.inner.get() };
    let permitted = |inst: &Instance<M>| {
        let state = State::of(inst.state());
        if allowed.contains(state) {
            Ok(())
        } else {
            Err(Failure::error(format!(
                "Illegal call sequence: not allowed in state {} (allowed in: {})",
                state.name(),
                allowed.names().join(", ")
            )))
        }
    };
    guarded(func, inst, &shell.log, permitted, |inst| body(inst, shell)).code()
}

/// `n` elements at `p`, or an error naming the argument.
///
/// # Safety
/// If `n > 0` and `p` is non-NULL, `p` points to `n` initialized `T` valid for `'a`.
#[inline]
unsafe fn slice_in<'a, T>(p: *const T, n: usize, what: &str) -> Answer<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    check_array(p, n, what)?;
    // SAFETY: non-NULL, aligned, length in range, and valid per this function's contract.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// As [`slice_in`], for an output array.
///
/// # Safety
/// If `n > 0` and `p` is non-NULL, `p` points to `n` writable `T` valid for `'a` that nothing
/// else references during the call.
#[inline]
unsafe fn slice_out<'a, T>(p: *mut T, n: usize, what: &str) -> Answer<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_array(p, n, what)?;
    // SAFETY: as for `slice_in`; the master does not alias an output array.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A C string argument, NULL → `None`.
///
/// # Safety
/// `p` is NULL or a NUL-terminated string valid for `'a`.
unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a CStr> {
    // SAFETY: per this function's contract.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
}

/// The models have only scalar variables, so each value reference has exactly one value.
fn check_n_values(n_values: usize, nvr: usize) -> Answer {
    if n_values == nvr {
        Ok(())
    } else {
        Err(Failure::error(format!(
            "nValues = {n_values}, but every variable of this FMU is a scalar, so it must equal nValueReferences = {nvr}"
        )))
    }
}

// ---------------------------------------------------------------------------------------
// Functions without an instance

pub fn get_version() -> *const c_char {
    fmi3Version.as_ptr()
}

/// `fmi3InstantiateCoSimulation`. On any failure: logged (if there is a callback) and NULL.
///
/// # Safety
/// FMI 3.0 §2.3.1: the strings are NULL or NUL-terminated, `required` is NULL or points to
/// `n_required` value references; all are valid for this call only, so nothing is kept but
/// copies, the callback and the environment.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: fmi3String,
    token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required: *const fmi3ValueReference,
    n_required: usize,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    // SAFETY: NULL or NUL-terminated strings valid during this call (contract).
    let (name, token) = unsafe { (c_str(instance_name), c_str(token)) };
    let log = Logger::new(log_message, env, M::DECL.log_categories, logging_on);
    let outcome = catch_unwind(AssertUnwindSafe(|| -> Result<Instance<M>, String> {
        match name {
            None => return Err("Missing instance name: instanceName is NULL".into()),
            Some(n) if n.to_string_lossy().trim().is_empty() => {
                return Err(format!(
                    "Missing instance name: instanceName is empty or only whitespace ({:?}); the standard requires a non-empty name",
                    n.to_string_lossy()
                ));
            }
            Some(_) => {}
        }
        let expected = instantiation_token::<M>();
        match token {
            None => {
                return Err(format!(
                    "Wrong instantiationToken: none given, expected {expected}"
                ));
            }
            Some(t) if t.to_bytes() != expected.as_bytes() => {
                return Err(format!(
                    "Wrong instantiationToken: got {}, expected {expected} (modelDescription.xml and binary differ)",
                    t.to_string_lossy()
                ));
            }
            Some(_) => {}
        }
        if event_mode_used {
            return Err(
                "eventModeUsed = true, but this FMU has hasEventMode=\"false\"".to_string(),
            );
        }
        if n_required > 0 {
            return Err(format!(
                "{n_required} required intermediate variables given, but this FMU has providesIntermediateUpdate=\"false\""
            ));
        }
        // The resource path (a directory path in FMI 3.0, not a URI) is not needed: none of
        // the models reads resources.
        Instance::new(None, &log)
    }));
    match outcome {
        Ok(Ok(inst)) => {
            let shell = Box::new(Shell {
                alive: AtomicU64::new(tag::<M>()),
                busy: AtomicBool::new(false),
                log,
                inner: UnsafeCell::new(inst),
            });
            Box::into_raw(shell).cast()
        }
        Ok(Err(why)) => {
            log.error(&format!("fmi3InstantiateCoSimulation: {why}"));
            std::ptr::null_mut()
        }
        Err(payload) => {
            log.fatal(&format!(
                "fmi3InstantiateCoSimulation: panicked ({})",
                panic_text(payload.as_ref())
            ));
            std::ptr::null_mut()
        }
    }
}

/// `fmi3InstantiateModelExchange` / `fmi3InstantiateScheduledExecution`: this FMU has only
/// the Co-Simulation interface, so NULL, with the reason logged through `log_message`.
pub fn instantiate_unsupported<M: Model>(
    func: &str,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let log = Logger::new(log_message, env, M::DECL.log_categories, false);
    log.error(&format!(
        "{func}: not supported; this FMU implements only Co-Simulation (fmi3InstantiateCoSimulation)"
    ));
    std::ptr::null_mut()
}

/// `fmi3FreeInstance`: NULL (or an instance not of this FMU) is a no-op.
///
/// # Safety
/// `c` is NULL or a live instance of this FMU; the master does not use it afterwards.
pub unsafe fn free_instance<M: Model>(c: fmi3Instance) {
    // SAFETY: this function has the same contract as the callee.
    let Some(shell) = (unsafe { shell::<M>(c) }) else {
        return;
    };
    match Busy::enter(&shell.busy) {
        // Not released: the memory goes away below.
        Some(busy) => std::mem::forget(busy),
        None => {
            shell.log.error(
                "fmi3FreeInstance: called while another call on this instance is running; not freed",
            );
            return;
        }
    }
    shell.alive.store(0, Ordering::Relaxed);
    // SAFETY: `c` came from `Box::into_raw` in `instantiate_co_simulation::<M>` (checked by
    // the tag), no other call is running (busy was taken), and `shell` is not used after.
    let boxed = unsafe { Box::from_raw(c.cast::<Shell<M>>()) };
    // A panicking Drop of the model must not abort the master either.
    let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
}

// ---------------------------------------------------------------------------------------
// Life cycle

/// # Safety
/// `c` as for every function here; `categories` is NULL or points to `n` C strings.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: `c` is NULL or a live instance of this model (this function's contract).
    let shell = unsafe { shell::<M>(c) };
    let mut warned = false;
    let status = call(
        shell,
        "fmi3SetDebugLogging",
        Allowed::SET_DEBUG_LOGGING,
        |_, shell| {
            if n == 0 {
                shell.log.set_all(logging_on);
                return Ok(());
            }
            // SAFETY: `n` pointers at `categories` per the contract.
            let names = unsafe { slice_in(categories, n, "categories[]") }?;
            if let Some(i) = names.iter().position(|p| p.is_null()) {
                return Err(Failure::error(format!("categories[{i}] is NULL")));
            }
            // SAFETY: each entry is a non-NULL NUL-terminated string (checked/contract).
            let names = names
                .iter()
                .map(|p| unsafe { CStr::from_ptr(*p) }.to_bytes());
            if let Some(warning) = shell.log.set_categories(logging_on, names) {
                shell
                    .log
                    .warning_unfiltered(&format!("fmi3SetDebugLogging: {warning}"));
                warned = true;
            }
            Ok(())
        },
    );
    if warned && status == fmi3OK {
        fmi3Warning
    } else {
        status
    }
}

/// FMI 3.0 merges FMI 2.0's SetupExperiment into this call.
///
/// # Safety
/// `c` is NULL or a live instance of this FMU.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    let stop = stop_time_defined.then_some(stop_time);
    // SAFETY: `c` is NULL or a live instance of this model (this function's contract).
    let shell = unsafe { shell::<M>(c) };
    call(
        shell,
        "fmi3EnterInitializationMode",
        Allowed::ENTER_INITIALIZATION_MODE,
        |inst, _| {
            inst.setup_experiment(start_time, stop)?;
            inst.enter_initialization_mode()
        },
    )
}

/// # Safety
/// `c` is NULL or a live instance of this FMU.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: `c` is NULL or a live instance of this model (this function's contract).
    let shell = unsafe { shell::<M>(c) };
    call(
        shell,
        "fmi3ExitInitializationMode",
        Allowed::EXIT_INITIALIZATION_MODE,
        |inst, shell| {
            // No Event Mode: straight into Step Mode (the core's stepComplete).
            inst.exit_initialization_mode(&shell.log)
        },
    )
}

/// # Safety
/// `c` is NULL or a live instance of this FMU.
pub unsafe fn terminate<M: Model>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: `c` is NULL or a live instance of this model (this function's contract).
    let shell = unsafe { shell::<M>(c) };
    call(shell, "fmi3Terminate", Allowed::TERMINATE, |inst, shell| {
        inst.terminate(&shell.log)
    })
}

/// # Safety
/// `c` is NULL or a live instance of this FMU.
pub unsafe fn reset<M: Model>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: `c` is NULL or a live instance of this model (this function's contract).
    let shell = unsafe { shell::<M>(c) };
    call(shell, "fmi3Reset", Allowed::RESET, |inst, shell| {
        inst.reset(&shell.log)
    })
}

// ---------------------------------------------------------------------------------------
// Variables

/// An FMI 3.0 C value type the FMUs have variables of, and the core kind it maps onto
/// (Float64 → Real, Int32 → Integer, Boolean → Boolean). Booleans cross the boundary as
/// bytes: the master's `bool` array is read as `u8` (any non-zero byte is true), so a
/// malformed C `bool` is never undefined behaviour, and 0/1 bytes are written back.
pub trait Fmi3Value: Copy + Default {
    type Core: Kind<C: Default>;
    const GET: &'static str;
    const SET: &'static str;
    fn to_core(values: &[Self]) -> Cow<'_, [<Self::Core as Kind>::C]>;
    fn from_core(c: <Self::Core as Kind>::C) -> Self;
    /// The value of the independent variable `time` (s), when it is of this type.
    fn time(t: f64) -> Option<Self>;
}

impl Fmi3Value for f64 {
    type Core = f64;
    const GET: &'static str = "fmi3GetFloat64";
    const SET: &'static str = "fmi3SetFloat64";
    fn to_core(values: &[f64]) -> Cow<'_, [f64]> {
        Cow::Borrowed(values)
    }
    fn from_core(c: f64) -> f64 {
        c
    }
    fn time(t: f64) -> Option<f64> {
        Some(t)
    }
}

impl Fmi3Value for i32 {
    type Core = i32;
    const GET: &'static str = "fmi3GetInt32";
    const SET: &'static str = "fmi3SetInt32";
    fn to_core(values: &[i32]) -> Cow<'_, [i32]> {
        Cow::Borrowed(values)
    }
    fn from_core(c: i32) -> i32 {
        c
    }
    fn time(_: f64) -> Option<i32> {
        None
    }
}

impl Fmi3Value for u8 {
    /// the core speaks FMI 2.0's int booleans
    type Core = bool;
    const GET: &'static str = "fmi3GetBoolean";
    const SET: &'static str = "fmi3SetBoolean";
    fn to_core(values: &[u8]) -> Cow<'_, [i32]> {
        Cow::Owned(values.iter().map(|b| i32::from(*b != 0)).collect())
    }
    fn from_core(c: i32) -> u8 {
        u8::from(c != 0)
    }
    fn time(_: f64) -> Option<u8> {
        None
    }
}

/// `fmi3Get{Float64,Int32,Boolean}`; `time` reads the current communication point.
///
/// # Safety
/// `c` as for every function here; `vr` has `nvr` elements, `value` `n_values` (or NULL).
pub unsafe fn get_values<M: Model, T: Fmi3Value>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *mut T,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: `c` is NULL or a live instance of this model (this function's contract).
    let shell = unsafe { shell::<M>(c) };
    call(shell, T::GET, Allowed::GET, |inst, _| {
        check_n_values(n_values, nvr)?;
        // SAFETY: arrays of `nvr` elements per the contract.
        let (vrs, out) = unsafe {
            (
                slice_in(vr, nvr, "valueReferences[]")?,
                slice_out(value, nvr, "values[]")?,
            )
        };
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            *slot = match T::time(inst.time()) {
                Some(t) if *vr == TIME_VR => t,
                _ => {
                    let mut core = [<T::Core as Kind>::C::default()];
                    inst.get::<T::Core>(std::slice::from_ref(vr), &mut core)?;
                    T::from_core(core[0])
                }
            };
        }
        Ok(())
    })
}

/// `fmi3Set{Float64,Int32,Boolean}`: all-or-nothing, by the core's rules; `time` is refused.
///
/// # Safety
/// `c` as for every function here; `vr` has `nvr` elements, `value` `n_values` (or NULL).
pub unsafe fn set_values<M: Model, T: Fmi3Value>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *const T,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: `c` is NULL or a live instance of this model (this function's contract).
    let shell = unsafe { shell::<M>(c) };
    call(shell, T::SET, Allowed::SET, |inst, shell| {
        check_n_values(n_values, nvr)?;
        // SAFETY: arrays of `nvr` elements per the contract.
        let (vrs, values) = unsafe {
            (
                slice_in(vr, nvr, "valueReferences[]")?,
                slice_in(value, nvr, "values[]")?,
            )
        };
        inst.set::<T::Core>(vrs, &T::to_core(values), &shell.log)
            .map_err(|f| time_not_settable(vrs, f))
    })
}

/// Why a set that names `time` failed (the core does not know the variable).
fn time_not_settable(vrs: &[u32], failure: Failure) -> Failure {
    if vrs.contains(&TIME_VR) {
        Failure::error(format!(
            "`{TIME_NAME}` (vr {TIME_VR}) is the independent variable; it cannot be set"
        ))
    } else {
        failure
    }
}

/// Get/Set of a type the FMU has no variables of (Float32, Int8…UInt64, String, Binary,
/// Clock): legal with no value references, an unknown-reference error otherwise. The
/// values are never touched.
///
/// # Safety
/// `c` as for every function here; `vr` is NULL or has `nvr` elements.
pub unsafe fn no_variables<M: Model>(
    c: fmi3Instance,
    func: &'static str,
    allowed: Allowed,
    vr: *const fmi3ValueReference,
    nvr: usize,
    n_values: Option<usize>,
    type_name: &'static str,
) -> fmi3Status {
    // SAFETY: `c` is NULL or a live instance of this model (this function's contract).
    let shell = unsafe { shell::<M>(c) };
    call(shell, func, allowed, |_, _| {
        if let Some(n) = n_values {
            check_n_values(n, nvr)?;
        }
        // SAFETY: `nvr` elements per the contract.
        let vrs = unsafe { slice_in(vr, nvr, "valueReferences[]") }?;
        match vrs.first() {
            None => Ok(()),
            Some(vr) => Err(Failure::error(format!(
                "unknown value reference {vr}: this FMU has no {type_name} variables"
            ))),
        }
    })
}

// ---------------------------------------------------------------------------------------
// Stepping

/// `fmi3DoStep`: never returns early, never asks for event handling. FMI 3.0 has no
/// stepFailed state, so a step the model cut short (fmi3Discard) leaves the instance in Step
/// Mode at the time it reached, which is `lastSuccessfulTime` and where the next step must
/// start (or the master restores an FMU state). A model that asks to end the simulation
/// gives fmi3Discard with `terminateSimulation = true`; fmi3DoStep then refuses to go on
/// (the master must call fmi3Terminate). The rule is in docs/architecture.md, "Step
/// outcomes".
///
/// # Safety
/// `c` as for every function here; the four out-arguments are NULL or writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: fmi3Instance,
    tc: fmi3Float64,
    h: fmi3Float64,
    _no_set_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    // SAFETY: `c` is NULL or a live instance of this model (this function's contract).
    let shell = unsafe { shell::<M>(c) };
    call(shell, "fmi3DoStep", Allowed::DO_STEP, |inst, _| {
        for (p, what) in [
            (event_handling_needed, "eventHandlingNeeded"),
            (terminate_simulation, "terminateSimulation"),
            (early_return, "earlyReturn"),
        ] {
            if p.is_null() {
                return Err(Failure::error(format!("{what} is NULL")));
            }
        }
        if last_successful_time.is_null() {
            return Err(Failure::error("lastSuccessfulTime is NULL"));
        }
        // After a terminate request the out-arguments still say where the FMU is and that
        // it wants to end.
        let stepped = if inst.terminate_requested() {
            Err(Failure::error(format!(
                "the model asked to end the simulation at t = {} (terminateSimulation was true); call fmi3Terminate (or restore an FMU state)",
                inst.time()
            )))
        } else {
            inst.step(tc, h)
        };
        let result = match stepped {
            Ok(Stepped::Done(success)) => Ok(success),
            Ok(Stepped::Cut(cut)) => {
                let next = if cut.terminate {
                    "the model asks to end the simulation there (terminateSimulation = true)"
                        .to_string()
                } else {
                    inst.continue_after_discard();
                    format!(
                        "the instance stays in Step Mode at t = {}: go on from there with a smaller step, or restore an FMU state",
                        cut.reached
                    )
                };
                Err(Failure::discard(format!("{}; {next}", cut.describe())))
            }
            Err(failure) => Err(failure),
        };
        // SAFETY: non-NULL (checked above) and writable per the contract; a bool written
        // as `false` is the C `bool` 0.
        unsafe {
            event_handling_needed.write(false);
            terminate_simulation.write(inst.terminate_requested());
            early_return.write(false);
            last_successful_time.write(inst.time());
        }
        result
    })
}

// ---------------------------------------------------------------------------------------
// FMU states: the core's generation-counted handles and checksummed snapshots. A snapshot
// holds the core's life-cycle state, which is the FMI 3.0 state too, so a restore restores
// both.

/// Writes an out-argument.
///
/// # Safety
/// `p` is NULL or points to a writable `T` (the master's out-argument).
unsafe fn write_out<T>(p: *mut T, value: T, what: &str) -> Answer {
    if p.is_null() {
        return Err(Failure::error(format!("{what} is NULL")));
    }
    // SAFETY: non-NULL and writable per this function's contract.
    unsafe { p.write(value) };
    Ok(())
}

/// `fmi3GetFMUState`: a new state, or `*state` overwritten when it is one of ours.
///
/// # Safety
/// `c` as for every function here; `state` is NULL or points to an `fmi3FMUState`.
pub unsafe fn get_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: `c` is NULL or a live instance of this model (this function's contract).
    let shell = unsafe { shell::<M>(c) };
    call(shell, "fmi3GetFMUState", Allowed::FMU_STATE, |inst, _| {
        if state.is_null() {
            return Err(Failure::error("FMUState is NULL"));
        }
        // SAFETY: non-NULL and readable per the contract.
        let existing = unsafe { state.read() };
        let handle = inst.get_fmu_state(existing)?;
        // SAFETY: non-NULL and writable per the contract.
        unsafe { write_out(state, handle, "FMUState") }
    })
}

/// # Safety
/// `c` as for every function here; `state` is only decoded as a number, never dereferenced.
pub unsafe fn set_fmu_state<M: Model>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    // SAFETY: `c` is NULL or a live instance of this model (this function's contract).
    let shell = unsafe { shell::<M>(c) };
    call(
        shell,
        "fmi3SetFMUState",
        Allowed::FMU_STATE,
        |inst, shell| inst.set_fmu_state(state, &shell.log),
    )
}

/// `fmi3FreeFMUState`: `*state == NULL` is a no-op; the handle is set to NULL.
///
/// # Safety
/// `c` as for every function here; `state` is NULL or points to an `fmi3FMUState`.
pub unsafe fn free_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: `c` is NULL or a live instance of this model (this function's contract).
    let shell = unsafe { shell::<M>(c) };
    call(shell, "fmi3FreeFMUState", Allowed::FMU_STATE, |inst, _| {
        if state.is_null() {
            return Err(Failure::error("FMUState is NULL"));
        }
        // SAFETY: non-NULL and readable per the contract.
        inst.free_fmu_state(unsafe { state.read() })?;
        // SAFETY: non-NULL and writable per the contract.
        unsafe { write_out(state, std::ptr::null_mut(), "FMUState") }
    })
}

/// # Safety
/// `c` as for every function here; `size` is NULL or points to a writable `size_t`.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: `c` is NULL or a live instance of this model (this function's contract).
    let shell = unsafe { shell::<M>(c) };
    call(
        shell,
        "fmi3SerializedFMUStateSize",
        Allowed::FMU_STATE,
        |inst, _| {
            let n = inst.serialized_fmu_state(state)?.len();
            // SAFETY: NULL-checked by `write_out`, writable per the contract.
            unsafe { write_out(size, n, "size") }
        },
    )
}

/// # Safety
/// `c` as for every function here; `bytes` is NULL or points to `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: `c` is NULL or a live instance of this model (this function's contract).
    let shell = unsafe { shell::<M>(c) };
    call(
        shell,
        "fmi3SerializeFMUState",
        Allowed::FMU_STATE,
        |inst, _| {
            let data =
                inst.serialized_fmu_state_of_size(state, size, "fmi3SerializedFMUStateSize")?;
            // SAFETY: `size` writable bytes per the contract.
            let out = unsafe { slice_out(bytes, size, "serializedState[]") }?;
            out.copy_from_slice(data);
            Ok(())
        },
    )
}

/// `fmi3DeserializeFMUState`: always a new state ("constructs a copy"); what `*state` held
/// on entry is not read.
///
/// # Safety
/// `c` as for every function here; `bytes` is NULL or points to `size` readable bytes;
/// `state` is NULL or points to a writable `fmi3FMUState`.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: `c` is NULL or a live instance of this model (this function's contract).
    let shell = unsafe { shell::<M>(c) };
    call(
        shell,
        "fmi3DeserializeFMUState",
        Allowed::FMU_STATE,
        |inst, _| {
            if state.is_null() {
                return Err(Failure::error("FMUState is NULL"));
            }
            // SAFETY: `size` readable bytes per the contract.
            let data = unsafe { slice_in(bytes, size, "serializedState[]") }?;
            let handle = inst.deserialize_fmu_state(data)?;
            // SAFETY: non-NULL and writable per the contract.
            unsafe { write_out(state, handle, "FMUState") }
        },
    )
}

// ---------------------------------------------------------------------------------------
// Capabilities the FMUs do not have (their flags in modelDescription.xml say so)

/// Answers fmi3Error with "`func`: not supported by this FMU (`why`)"; reads no pointer but
/// the instance.
///
/// # Safety
/// `c` is NULL or a live instance of this FMU.
pub unsafe fn unsupported<M: Model>(
    c: fmi3Instance,
    func: &'static str,
    why: &'static str,
) -> fmi3Status {
    // SAFETY: `c` is NULL or a live instance of this model (this function's contract).
    let shell = unsafe { shell::<M>(c) };
    call(shell, func, Allowed::UNSUPPORTED, |_, _| {
        Err::<(), _>(Failure::error(format!("not supported by this FMU ({why})")))
    })
}

/// The FMI 3.0 state of an instance (for tests).
///
/// # Safety
/// `c` is NULL or a live instance of this FMU.
pub unsafe fn state_of<M: Model>(c: fmi3Instance) -> Option<State> {
    // SAFETY: this function has the same contract as the callee.
    let shell = unsafe { shell::<M>(c) }?;
    let _busy = Busy::enter(&shell.busy)?;
    // SAFETY: exclusive while `_busy` is held.
    Some(State::of(unsafe { &*shell.inner.get() }.state()))
}
