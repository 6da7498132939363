//! Messages to the master's FMI 3.0 `logMessage` callback, filtered by `loggingOn` and the
//! categories enabled with `fmi3SetDebugLogging`.
//!
//! The same rules as the FMI 2.0 logger: the category is always one the declaration lists
//! (the layer's standard categories, which `fmi2::check` requires); the master's
//! `instanceEnvironment` is passed back unchanged; a NULL callback is never called; Error
//! and Fatal messages are sent whatever the filter says; nothing is formatted unless sent.
//! FMI 3.0's callback is not printf-style, so the text is passed as it is (NULs replaced).

use std::ffi::CString;
use std::sync::atomic::{AtomicU64, Ordering};

use fmi2::logging::{LogCategory, Status};

use crate::abi::{c_void, fmi3LogMessageCallback};

/// The master's `instanceEnvironment`, only ever handed back to its own callback.
#[derive(Clone, Copy, Debug)]
struct Env(*mut c_void);
// SAFETY: the pointer is never dereferenced by the FMU, only passed back to the master's
// callback, so sharing or moving it between threads cannot race on our side.
unsafe impl Send for Env {}
// SAFETY: as above; `&Env` allows nothing but copying the address.
unsafe impl Sync for Env {}

#[derive(Debug)]
pub struct Logger {
    callback: fmi3LogMessageCallback,
    env: Env,
    categories: &'static [(&'static str, &'static str)],
    /// bit `i` is `categories[i]`
    enabled: AtomicU64,
}

impl Logger {
    pub fn new(
        callback: fmi3LogMessageCallback,
        env: *mut c_void,
        categories: &'static [(&'static str, &'static str)],
        logging_on: bool,
    ) -> Logger {
        let logger = Logger {
            callback,
            env: Env(env),
            categories,
            enabled: AtomicU64::new(0),
        };
        logger.set_all(logging_on);
        logger
    }

    fn all_bits(&self) -> u64 {
        match self.categories.len() {
            n if n >= 64 => u64::MAX,
            n => (1u64 << n) - 1,
        }
    }

    fn bit(&self, category: LogCategory) -> u64 {
        self.categories
            .iter()
            .position(|(name, _)| *name == category.name())
            .filter(|i| *i < 64)
            .map_or(0, |i| 1 << i)
    }

    pub fn set_all(&self, on: bool) {
        let bits = if on { self.all_bits() } else { 0 };
        self.enabled.store(bits, Ordering::Relaxed);
    }

    /// `fmi3SetDebugLogging(loggingOn, n > 0, names)`: with `on` exactly the named categories
    /// are enabled, with `!on` the named ones are disabled; an unknown name changes nothing.
    pub fn set_categories<'a>(
        &self,
        on: bool,
        names: impl Iterator<Item = &'a [u8]>,
    ) -> Result<(), String> {
        let mut mask = 0u64;
        for name in names {
            match self
                .categories
                .iter()
                .position(|(declared, _)| declared.as_bytes() == name)
            {
                Some(i) if i < 64 => mask |= 1 << i,
                _ => {
                    let declared: Vec<&str> = self.categories.iter().map(|c| c.0).collect();
                    return Err(format!(
                        "unknown log category \"{}\"; the FMU declares {}",
                        String::from_utf8_lossy(name),
                        declared.join(", ")
                    ));
                }
            }
        }
        // `logAll` stands for every category.
        if mask & self.bit(LogCategory::All) != 0 {
            mask = self.all_bits();
        }
        if on {
            self.enabled.store(mask, Ordering::Relaxed);
        } else {
            self.enabled.fetch_and(!mask, Ordering::Relaxed);
        }
        Ok(())
    }

    pub fn enabled(&self, category: LogCategory) -> bool {
        let e = self.enabled.load(Ordering::Relaxed);
        e & (self.bit(category) | self.bit(LogCategory::All)) != 0
    }

    /// Sends `text()` if the callback exists and the category is on (always for Error and
    /// Fatal).
    pub fn log_with(&self, status: Status, category: LogCategory, text: impl FnOnce() -> String) {
        let Some(callback) = self.callback else {
            return;
        };
        let always = matches!(status, Status::Error | Status::Fatal);
        if !(always || self.enabled(category)) {
            return;
        }
        let message = CString::new(text().replace('\0', "\\0")).unwrap_or_default();
        let category = CString::new(category.name()).unwrap_or_default();
        // SAFETY: the master gave us this callback for the lifetime of the instance; the
        // strings are NUL-terminated and live until it returns, and `env` is the master's.
        unsafe {
            callback(
                self.env.0,
                status.code(),
                category.as_ptr(),
                message.as_ptr(),
            )
        };
    }

    pub fn error(&self, text: &str) {
        self.log_with(Status::Error, LogCategory::StatusError, || text.to_string());
    }

    pub fn fatal(&self, text: &str) {
        self.log_with(Status::Fatal, LogCategory::StatusFatal, || text.to_string());
    }

    pub fn event(&self, text: impl FnOnce() -> String) {
        self.log_with(Status::Ok, LogCategory::Events, text);
    }
}
