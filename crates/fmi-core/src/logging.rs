//! Messages to the host's logger, filtered by the log categories of the
//! modelDescription. Errors and fatal errors always reach the host: an
//! importer that turned logging off still needs to learn why a call failed.

// Matches on the header's constants, which keep the header's names.
#![allow(non_upper_case_globals)]

use crate::status::*;
use std::ffi::CString;
use std::os::raw::{c_char, c_void};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Events,
    StatusWarning,
    StatusError,
    StatusFatal,
    Calls,
}

impl Category {
    pub const ALL: [Category; 5] = [
        Category::Events,
        Category::StatusWarning,
        Category::StatusError,
        Category::StatusFatal,
        Category::Calls,
    ];
    /// The pseudo-category that switches every other one.
    pub const LOG_ALL: &'static str = "logAll";

    /// Every name a modelDescription must declare in LogCategories, logAll last.
    pub fn names() -> Vec<&'static str> {
        let mut names: Vec<&str> = Category::ALL.iter().map(|c| c.name()).collect();
        names.push(Category::LOG_ALL);
        names
    }

    pub fn name(self) -> &'static str {
        match self {
            Category::Events => "logEvents",
            Category::StatusWarning => "logStatusWarning",
            Category::StatusError => "logStatusError",
            Category::StatusFatal => "logStatusFatal",
            Category::Calls => "logCalls",
        }
    }

    fn for_status(status: Status) -> Category {
        match status {
            ERROR => Category::StatusError,
            FATAL => Category::StatusFatal,
            _ => Category::StatusWarning,
        }
    }

    fn from_name(name: &str) -> Option<Category> {
        Category::ALL.into_iter().find(|c| c.name() == name)
    }
}

/// FMI 2.0's `LogMessage2`: variadic (printf rules), with the instance name.
pub type LogMessage2 = Option<
    unsafe extern "C" fn(
        component_environment: *mut c_void,
        instance_name: *const c_char,
        status: Status,
        category: *const c_char,
        message: *const c_char,
        ...
    ),
>;

/// FMI 3.0's `fmi3LogMessageCallback`: not variadic, no instance name.
pub type LogMessage3 = Option<
    unsafe extern "C" fn(
        instance_environment: *mut c_void,
        status: Status,
        category: *const c_char,
        message: *const c_char,
    ),
>;

/// The host's callback, of either version.
#[derive(Clone, Copy)]
enum Sink {
    Fmi2(LogMessage2),
    Fmi3(LogMessage3),
}

pub struct Logger {
    callback: Sink,
    environment: *mut c_void,
    instance_name: CString,
    enabled: [bool; Category::ALL.len()],
}

// SAFETY: the environment pointer is only handed back to the host's logger;
// the standard lets the host call an instance from any thread, one at a time.
unsafe impl Send for Logger {}

impl Logger {
    pub fn new(
        callback: LogMessage2,
        environment: *mut c_void,
        instance_name: &str,
        logging_on: bool,
    ) -> Logger {
        Logger::with(Sink::Fmi2(callback), environment, instance_name, logging_on)
    }

    /// A logger for an FMI 3.0 host (the callback may be NULL: then nothing is sent).
    pub fn new_fmi3(
        callback: LogMessage3,
        environment: *mut c_void,
        instance_name: &str,
        logging_on: bool,
    ) -> Logger {
        Logger::with(Sink::Fmi3(callback), environment, instance_name, logging_on)
    }

    fn with(
        callback: Sink,
        environment: *mut c_void,
        instance_name: &str,
        logging_on: bool,
    ) -> Logger {
        let mut logger = Logger {
            callback,
            environment,
            instance_name: to_c_string(instance_name),
            enabled: [false; Category::ALL.len()],
        };
        logger.set_defaults(logging_on);
        logger
    }

    /// With logging off the host still hears of overload episodes and warnings;
    /// with logging on it hears everything, calls included.
    pub fn set_defaults(&mut self, logging_on: bool) {
        for c in Category::ALL {
            self.enabled[c as usize] = logging_on || c != Category::Calls;
        }
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    pub fn is_enabled(&self, category: Category) -> bool {
        self.enabled[category as usize]
    }

    /// fmi2SetDebugLogging: no categories means all of them; logging on for
    /// a list means exactly those; logging off for a list switches those
    /// off. Returns the names it did not know.
    pub fn set_debug_logging<'a>(
        &mut self,
        logging_on: bool,
        categories: impl IntoIterator<Item = &'a str>,
    ) -> Vec<String> {
        let mut unknown = Vec::new();
        let mut listed = [false; Category::ALL.len()];
        let mut any = false;
        for name in categories {
            any = true;
            if name == Category::LOG_ALL {
                listed = [true; Category::ALL.len()];
            } else if let Some(c) = Category::from_name(name) {
                listed[c as usize] = true;
            } else {
                unknown.push(name.to_string());
            }
        }
        // A list of nothing but unknown names changes nothing.
        if any && !listed.contains(&true) {
            return unknown;
        }
        for (enabled, listed) in self.enabled.iter_mut().zip(listed) {
            *enabled = match (any, logging_on) {
                (false, on) => on,
                (true, true) => listed,
                (true, false) => *enabled && !listed,
            };
        }
        unknown
    }

    /// Sends `message` under the category of `status`.
    pub fn log_status(&self, status: Status, message: &str) {
        let category = Category::for_status(status);
        if status >= ERROR || self.is_enabled(category) {
            self.send(status, category, message);
        }
    }

    /// Sends news of the model (a condition beginning or ending) under logEvents,
    /// with the severity of the news (the call itself returns fmi2OK).
    pub fn log_event(&self, status: Status, message: &str) {
        if self.is_enabled(Category::Events) {
            self.send(status, Category::Events, message);
        }
    }

    /// Sends a call trace, built only when logCalls is on.
    pub fn log_call(&self, message: impl FnOnce() -> String) {
        if self.is_enabled(Category::Calls) {
            self.send(OK, Category::Calls, &message());
        }
    }

    fn send(&self, status: Status, category: Category, message: &str) {
        let category = to_c_string(category.name());
        match self.callback {
            Sink::Fmi2(Some(callback)) => {
                // The host formats the message with printf rules: a literal '%' must be "%%".
                let text = to_c_string(&message.replace('%', "%%"));
                // SAFETY: the host gave us this logger for this environment; every
                // string is NUL-terminated and lives across the call, and the
                // message has no conversion left, so no variadic argument is read.
                unsafe {
                    callback(
                        self.environment,
                        self.instance_name.as_ptr(),
                        status,
                        category.as_ptr(),
                        text.as_ptr(),
                    )
                };
            }
            Sink::Fmi3(Some(callback)) => {
                // FMI 3.0's escape character is '#' ("#3#" names a variable): a literal one is "##".
                let text = to_c_string(&fmi3_names(message).replace('#', "##"));
                // SAFETY: as above; the FMI 3.0 logger takes the formatted message.
                unsafe { callback(self.environment, status, category.as_ptr(), text.as_ptr()) };
            }
            Sink::Fmi2(None) | Sink::Fmi3(None) => {}
        }
    }
}

/// A text of the shared layer or a model as an FMI 3.0 host reads it: they name
/// FMI 2.0's calls and statuses (fmi2DoStep, fmi2OK), each of which is fmi3's of the
/// same name, but for fmi2SetupExperiment, whose arguments FMI 3.0 passes to
/// fmi3EnterInitializationMode.
fn fmi3_names(text: &str) -> std::borrow::Cow<'_, str> {
    if !text.contains("fmi2") {
        return text.into();
    }
    text.replace("fmi2SetupExperiment", "fmi3EnterInitializationMode")
        .replace("fmi2", "fmi3")
        .into()
}

/// A C string of `s`, with any interior NUL replaced so nothing is cut off silently.
pub fn to_c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{2400}")).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_debug_logging_switches_categories() {
        let mut l = Logger::new(None, std::ptr::null_mut(), "x", false);
        assert!(l.is_enabled(Category::StatusWarning) && !l.is_enabled(Category::Calls));
        assert!(l
            .set_debug_logging(true, ["logCalls", "logStatusWarning"])
            .is_empty());
        assert!(l.is_enabled(Category::Calls) && l.is_enabled(Category::StatusWarning));
        assert!(
            !l.is_enabled(Category::StatusError),
            "on for a list means only those"
        );
        assert_eq!(
            l.set_debug_logging(true, ["nope"]),
            vec!["nope".to_string()]
        );
        assert!(
            l.is_enabled(Category::Calls),
            "unknown names alone change nothing"
        );
        assert_eq!(
            l.set_debug_logging(false, ["logStatusWarning", "nope"]),
            vec!["nope".to_string()]
        );
        assert!(!l.is_enabled(Category::StatusWarning) && l.is_enabled(Category::Calls));
        l.set_debug_logging(false, []);
        assert!(Category::ALL.iter().all(|&c| !l.is_enabled(c)));
        l.set_debug_logging(true, ["logAll"]);
        assert!(Category::ALL.iter().all(|&c| l.is_enabled(c)));
    }
}
