//! Messages to the master's logger callback, filtered by `loggingOn` and the categories the
//! master enabled with `fmi2SetDebugLogging`.
//!
//! Rules kept here: the format is always `"%s"` with the text as its one argument (so a `%`
//! in a message cannot be misread); the category is always one the declaration lists; the
//! master's `componentEnvironment` is passed back unchanged; a NULL logger is never called.
//! Each category is switched on its own: `loggingOn` of fmi2Instantiate switches all of them,
//! except that `logStatusError` and `logStatusFatal` start on even with `loggingOn = false`
//! (errors are not debug output); fmi2SetDebugLogging with categories switches exactly the
//! listed ones and leaves the others as they were (`logAll` stands for all of them), and
//! without categories switches all, the error categories too (as the Reference FMUs do).
//! Nothing is formatted unless it will be sent, so logging costs nothing on the happy path.

use std::ffi::{CStr, CString, c_void};

use crate::abi::{fmi2CallbackFunctions, fmi2CallbackLogger};

pub use fmi_core::log::{
    CategoryFilter, LogCategory, LogSink, LogSinkExt, STANDARD_LOG_CATEGORIES, Status,
};

/// The master's `componentEnvironment`: an opaque value we only hand back to its logger.
#[derive(Clone, Copy, Debug)]
struct Env(*mut c_void);
// SAFETY: the pointer is never dereferenced by the FMU, only passed back to the master's own
// callback, so moving or sharing it between threads cannot create a data race on our side.
unsafe impl Send for Env {}
// SAFETY: as above; `&Env` allows nothing but copying the address.
unsafe impl Sync for Env {}

/// One instance's logger: a copy of the callback and environment, the instance name, and
/// which declared categories are on.
#[derive(Debug)]
pub struct Logger {
    callback: fmi2CallbackLogger,
    env: Env,
    instance_name: CString,
    filter: CategoryFilter,
}

impl Logger {
    /// `functions` is the master's struct, already copied; `None` means no callbacks at all.
    pub fn new(
        functions: Option<fmi2CallbackFunctions>,
        instance_name: CString,
        categories: &'static [(&'static str, &'static str)],
        logging_on: bool,
    ) -> Logger {
        Logger {
            callback: functions.and_then(|f| f.logger),
            env: Env(functions.map_or(std::ptr::null_mut(), |f| f.componentEnvironment)),
            instance_name,
            filter: CategoryFilter::new(categories, logging_on),
        }
    }

    pub fn instance_name(&self) -> &CStr {
        &self.instance_name
    }

    /// `loggingOn` of Instantiate, or SetDebugLogging with no categories: all on or all off.
    pub fn set_all(&self, on: bool) {
        self.filter.set_all(on);
    }

    /// `fmi2SetDebugLogging(loggingOn, n > 0, names)`: [`CategoryFilter::set_categories`].
    pub fn set_categories<'a>(
        &self,
        on: bool,
        names: impl Iterator<Item = &'a [u8]>,
    ) -> Option<String> {
        self.filter.set_categories(on, names)
    }

    /// Whether a message of this category would be sent now.
    pub fn enabled(&self, category: LogCategory) -> bool {
        self.callback.is_some() && self.filter.passes(category)
    }

    fn send_now(&self, status: Status, category: LogCategory, text: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        // A C string cannot hold NUL; replace any instead of dropping the message.
        let mut bytes: Vec<u8> = text
            .bytes()
            .map(|b| if b == 0 { b'?' } else { b })
            .collect();
        bytes.push(0);
        let message = CString::from_vec_with_nul(bytes).unwrap_or_default();
        // SAFETY: `callback` is the master's logger, non-NULL, and valid for the instance's
        // lifetime (spec 2.1.5). Every pointer argument is a NUL-terminated string that lives
        // until the call returns; the format "%s" consumes exactly the one vararg passed.
        unsafe {
            callback(
                self.env.0,
                self.instance_name.as_ptr(),
                status.code(),
                category.c_name().as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

impl LogSink for Logger {
    fn enabled(&self, category: LogCategory) -> bool {
        Logger::enabled(self, category)
    }
    fn send(&self, status: Status, category: LogCategory, text: &str) {
        self.send_now(status, category, text);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filter_follows_logging_on_and_categories() {
        let l = Logger::new(None, c"x".into(), STANDARD_LOG_CATEGORIES, true);
        // no callback: nothing is ever "enabled", and sending is a no-op
        assert!(!l.enabled(LogCategory::Events));
        l.error("no logger: must not crash");
    }

    #[test]
    fn unknown_category_is_reported_and_known_ones_still_switch() {
        let l = Logger::new(None, c"x".into(), STANDARD_LOG_CATEGORIES, false);
        let warning = l
            .set_categories(true, [b"logNope".as_slice(), b"logEvents"].into_iter())
            .expect("a warning");
        assert!(
            warning.contains("\"logNope\"") && warning.contains("logEvents"),
            "{warning}"
        );
        assert!(l.filter.passes(LogCategory::Events));
        assert!(
            l.set_categories(false, [b"logEvents".as_slice()].into_iter())
                .is_none()
        );
        assert!(!l.filter.passes(LogCategory::Events));
    }

    #[test]
    fn errors_start_on_without_logging_on_and_events_off() {
        let l = Logger::new(None, c"x".into(), STANDARD_LOG_CATEGORIES, false);
        assert!(l.filter.passes(LogCategory::StatusError));
        assert!(l.filter.passes(LogCategory::StatusFatal));
        assert!(!l.filter.passes(LogCategory::Events));
        l.set_all(false);
        assert!(LogCategory::ALL.iter().all(|c| !l.filter.passes(*c)));
    }
}
