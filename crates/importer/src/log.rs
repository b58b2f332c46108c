//! What the logger callbacks of both versions collect: every message the FMU
//! sent, kept with its instance until the host takes them.
use std::ffi::c_uint;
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
