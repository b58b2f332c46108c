//! What the logger callbacks of both versions collect: every message the FMU
//! sent, kept with its instance until the host takes them.
use crate::library::text;
use std::ffi::{c_char, c_uint, c_void, CString};
use std::sync::Mutex;

/// One message the FMU sent to the logger.
#[derive(Clone, Debug, PartialEq)]
pub struct LogMessage {
    /// The instance's name (FMI 2.0 passes it; for FMI 3.0 the name given at
    /// instantiation).
    pub instance: String,
    /// The fmi2Status or fmi3Status (both C enums of the same values).
    pub status: c_uint,
    pub category: String,
    /// The format string as received (a literal '%' arrives as "%%").
    pub raw: String,
}

impl LogMessage {
    /// The message as printf would print it: our FMUs send no arguments, so
    /// only "%%" needs resolving.
    pub fn text(&self) -> String {
        self.raw.replace("%%", "%")
    }
}

/// `text` as a C string for instantiating `instance`; with a NUL in it, the
/// importer's own message (status `status`, category "importer") that NUL in
/// `what` stops it, as the instantiation's log.
pub(crate) fn c_string(
    instance: &str,
    status: c_uint,
    text: &str,
    what: &str,
) -> Result<CString, Vec<LogMessage>> {
    CString::new(text).map_err(|_| {
        vec![LogMessage {
            instance: instance.to_string(),
            status,
            category: "importer".into(),
            raw: format!("NUL in {what}"),
        }]
    })
}

/// The messages of one instance; boxed by the instance so that its address,
/// the callbacks' environment, stays fixed while the FMU holds it.
#[derive(Default)]
pub struct Log {
    records: Mutex<Vec<LogMessage>>,
    /// The name FMI 3.0's logger does not pass.
    pub(crate) instance: String,
}

impl Log {
    pub(crate) fn named(instance: &str) -> Log {
        Log {
            records: Mutex::default(),
            instance: instance.to_string(),
        }
    }

    /// Keeps one message (`FMU_HOST_ECHO` set: also prints it to stderr).
    pub(crate) fn push(&self, entry: LogMessage) {
        if std::env::var_os("FMU_HOST_ECHO").is_some() {
            eprintln!(
                "[{}] {} {}: {}",
                entry.category,
                entry.status,
                entry.instance,
                entry.text()
            );
        }
        if let Ok(mut records) = self.records.lock() {
            records.push(entry);
        }
    }

    /// The messages logged since the last call, emptied.
    pub fn take(&self) -> Vec<LogMessage> {
        self.records
            .lock()
            .map(|mut r| std::mem::take(&mut *r))
            .unwrap_or_default()
    }

    /// The messages so far, kept.
    pub fn copy(&self) -> Vec<LogMessage> {
        self.records.lock().map(|r| r.clone()).unwrap_or_default()
    }
}

/// What the logger callbacks of both versions do with a message: kept in the
/// [`Log`] `env` (none: dropped), under `instance` or, where that is `None`
/// (FMI 3.0 passes no name), the Log's own name. Never unwinds into the FMU.
///
/// # Safety
/// `env` is NULL or the Log an instance owns, alive; the strings are NULL or
/// NUL-terminated.
pub(crate) unsafe fn record(
    env: *mut c_void,
    instance: Option<*const c_char>,
    status: c_uint,
    category: *const c_char,
    message: *const c_char,
) {
    if env.is_null() {
        return;
    }
    // No panic may cross back into the FMU.
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: as the caller promises.
        let log = unsafe { &*(env as *const Log) };
        log.push(LogMessage {
            instance: match instance {
                Some(name) => unsafe { text(name) },
                None => log.instance.clone(),
            },
            status,
            category: unsafe { text(category) },
            raw: unsafe { text(message) },
        });
    });
}
