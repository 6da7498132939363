//! The master's logger for fuzzing: checks every message the FMU sends and counts them.
//!
//! `checking_logger` is a non-variadic `extern "C" fn` with six arguments, transmuted to the
//! variadic `fmi2CallbackLogger`. That is sound only because on x86-64 System V (and AArch64
//! Linux) the first six integer/pointer arguments of a variadic call travel in the same
//! registers as in a non-variadic call, and the layer always passes exactly one vararg (the
//! `"%s"` message). Stable Rust cannot define a variadic function.

use std::cell::Cell;
use std::ffi::{CStr, c_char, c_void};

use fmi2::abi::*;

/// Where one instance's logger writes; its address is the `componentEnvironment`.
#[derive(Default)]
pub struct Sink {
    pub messages: Cell<u64>,
}

unsafe extern "C" fn checking_logger(
    env: *mut c_void,
    instance: *const c_char,
    status: fmi2Status,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    // A panic here aborts (extern "C" cannot unwind), which libFuzzer reports as a crash.
    assert!(
        !env.is_null(),
        "logger called with a NULL componentEnvironment"
    );
    assert!(!format.is_null(), "logger called with a NULL format");
    assert!(!category.is_null(), "logger called with a NULL category");
    assert!(!message.is_null(), "logger called with a NULL message");
    assert!(
        (fmi2OK..=fmi2Fatal).contains(&status),
        "logger called with status {status}"
    );
    // SAFETY: the layer passes NUL-terminated strings (read here to prove it) and, as env,
    // the `&Sink` this driver gave it, which outlives the instance.
    unsafe {
        assert_eq!(
            CStr::from_ptr(format).to_bytes(),
            b"%s",
            "format must be \"%s\""
        );
        let _ = CStr::from_ptr(category).to_bytes().len();
        let _ = CStr::from_ptr(message).to_bytes().len();
        if !instance.is_null() {
            let _ = CStr::from_ptr(instance).to_bytes().len();
        }
        let sink = &*(env as *const Sink);
        sink.messages.set(sink.messages.get() + 1);
    }
}

/// Callbacks whose logger checks and counts into `sink`; `logger: false` leaves it NULL.
pub fn callbacks(sink: &Sink, logger: bool) -> fmi2CallbackFunctions {
    type SixArgs = unsafe extern "C" fn(
        *mut c_void,
        *const c_char,
        fmi2Status,
        *const c_char,
        *const c_char,
        *const c_char,
    );
    // SAFETY: same size (fn pointers); calling convention compatible on x86-64 SysV for a
    // call with exactly one vararg, see the module comment.
    let checking: fmi2CallbackLogger = unsafe {
        std::mem::transmute::<Option<SixArgs>, fmi2CallbackLogger>(Some(checking_logger as SixArgs))
    };
    fmi2CallbackFunctions {
        logger: if logger { checking } else { None },
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: sink as *const Sink as *mut c_void,
    }
}
