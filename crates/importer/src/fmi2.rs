//! FMI 2.0 through the C API: an FMU loaded from its `.fmu` ([`Fmu`]) or a
//! binary alone ([`Library`]), instances ([`Instance`]; [`Slave`] borrows its
//! FMU to look variables up by name) whose logger keeps every message.
#![allow(non_snake_case)]

use crate::library::functions;
use crate::loaded::{self, Loaded};
use crate::log::{self, Log, LogMessage};
use crate::platform::Platform;
use crate::unpack::file_uri;
use fmi2::types::*;
use landing_gear_md::{ModelDescription, VarType};
use std::ffi::{c_char, c_int, c_uint, c_void, CString};
use std::path::Path;
use std::sync::Arc;

fmi2::fmi2_functions!(functions[fmi2Status]);

// SAFETY: the handle and the function pointers may be used from any thread;
// an instance's calls go through the one Instance that owns it.
unsafe impl Send for Library {}
unsafe impl Sync for Library {}

pub type Status = fmi2Status;
pub type Component = fmi2Component;
pub const OK: Status = fmi2OK;
pub const WARNING: Status = fmi2Warning;
pub const DISCARD: Status = fmi2Discard;
pub const ERROR: Status = fmi2Error;
pub const FATAL: Status = fmi2Fatal;
pub const PENDING: Status = fmi2Pending;
pub const MODEL_EXCHANGE: c_uint = fmi2ModelExchange;
pub const CO_SIMULATION: c_uint = fmi2CoSimulation;

pub fn status_name(s: Status) -> &'static str {
    match s {
        OK => "fmi2OK",
        WARNING => "fmi2Warning",
        DISCARD => "fmi2Discard",
        ERROR => "fmi2Error",
        FATAL => "fmi2Fatal",
        PENDING => "fmi2Pending",
        _ => "an unknown fmi2Status",
    }
}

/// The path of the binary of this platform in the FMU unpacked in `dir`.
pub fn binary(dir: &Path, model_identifier: &str) -> std::path::PathBuf {
    dir.join(Platform::HOST.binary_entry(model_identifier))
}

/// A loaded FMU: its unpacked folder, modelDescription and binary.
pub type Fmu = Loaded<Library>;

impl Fmu {
    /// Unpacks `path` into a fresh temporary folder and loads its binary.
    pub fn load(path: &Path) -> Result<Fmu, String> {
        Loaded::unpack_and_open(path, read, |dir, md| {
            Library::open(&binary(dir, &md.model_identifier))
        })
    }

    /// A Co-Simulation instance.
    pub fn instantiate(&self, name: &str, logging_on: bool) -> Result<Slave<'_>, Vec<LogMessage>> {
        self.instantiate_with(name, &self.md.guid, CO_SIMULATION, logging_on)
    }

    /// fmi2Instantiate with any GUID and fmuType, for tests of its checks.
    pub fn instantiate_with(
        &self,
        name: &str,
        guid: &str,
        fmu_type: c_uint,
        logging_on: bool,
    ) -> Result<Slave<'_>, Vec<LogMessage>> {
        let resources = file_uri(&self.dir().join("resources"));
        let instance = Instance::instantiate(
            self.library.clone(),
            name,
            fmu_type,
            guid,
            &resources,
            logging_on,
        )?;
        Ok(Slave {
            fmu: self,
            instance,
        })
    }
}

/// Reads an FMI 2.0 modelDescription.xml: what the loader needs.
pub fn read(xml: &str) -> Result<ModelDescription, String> {
    let md = loaded::read(
        xml,
        "2.0",
        "modelDescription.xml: the FMU does not implement Co-Simulation",
    )?;
    for v in md
        .variables
        .iter()
        .filter(|v| v.var_type != VarType::String)
    {
        for number in [v.start_value(), v.min_value(), v.max_value()] {
            number.map_err(|e| format!("modelDescription.xml: {e}"))?;
        }
    }
    Ok(md)
}

/// The logger as we define it: without the variadic tail. Our FMUs pass no
/// variadic arguments (their messages have no conversions), and on the C ABIs
/// we target a variadic call to a non-variadic function is sound.
type Logger = unsafe extern "C" fn(*mut c_void, fmi2String, Status, fmi2String, fmi2String);
type VariadicLogger =
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, Status, fmi2String, fmi2String, ...);

unsafe extern "C" fn record_message(
    env: *mut c_void,
    instance: *const c_char,
    status: Status,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: env is the Log that Instance owns until after fmi2FreeInstance;
    // the FMU passes NUL-terminated strings.
    unsafe { log::record(env, Some(instance), status, category, message) }
}

unsafe extern "C" fn allocate(n: usize, size: usize) -> *mut c_void {
    // SAFETY: calloc as the standard asks.
    unsafe { libc::calloc(n, size) }
}

unsafe extern "C" fn free(p: *mut c_void) {
    // SAFETY: p came from allocate (or is NULL).
    unsafe { libc::free(p) }
}

/// One instance, freed on drop. Every call returns the FMU's status.
pub struct Instance {
    pub c: Component,
    lib: Arc<Library>,
    // Boxed so that their addresses stay fixed while the FMU holds them.
    log: Box<Log>,
    _callbacks: Box<fmi2CallbackFunctions>,
    _name: CString,
}

// SAFETY: FMI 2.0 allows calls on an instance from any thread, one at a time,
// which `&mut self` on every call guarantees.
unsafe impl Send for Instance {}
// SAFETY: through a shared reference no call reaches the FMU (only `f()`, whose
// entry points are plain function pointers, and the Mutex-guarded log).
unsafe impl Sync for Instance {}

impl Instance {
    /// fmi2Instantiate: the instance, or the messages of its refusal.
    pub fn instantiate(
        lib: Arc<Library>,
        name: &str,
        fmu_type: c_uint,
        guid: &str,
        resource_uri: &str,
        logging_on: bool,
    ) -> Result<Instance, Vec<LogMessage>> {
        let log = Box::new(Log::named(name));
        let callbacks = Box::new(fmi2CallbackFunctions {
            // SAFETY: the same function without the variadic tail (see Logger).
            logger: Some(unsafe { std::mem::transmute::<Logger, VariadicLogger>(record_message) }),
            allocateMemory: Some(allocate),
            freeMemory: Some(free),
            stepFinished: None,
            componentEnvironment: &*log as *const Log as *mut c_void,
        });
        let c_name = log::c_string(name, ERROR, name, "the instance name")?;
        let c_guid = log::c_string(name, ERROR, guid, "the GUID")?;
        let c_uri = log::c_string(name, ERROR, resource_uri, "the resource location")?;
        // SAFETY: NUL-terminated strings and callbacks that outlive the
        // instance (the FMU may keep the pointers).
        let c = unsafe {
            (lib.functions.fmi2Instantiate)(
                c_name.as_ptr(),
                fmu_type,
                c_guid.as_ptr(),
                c_uri.as_ptr(),
                &*callbacks,
                0,
                c_int::from(logging_on),
            )
        };
        if c.is_null() {
            return Err(log.copy());
        }
        Ok(Instance {
            c,
            lib,
            log,
            _callbacks: callbacks,
            _name: c_name,
        })
    }

    /// A Co-Simulation instance without logging; the refusal's messages
    /// joined into the error.
    pub fn new(
        lib: Arc<Library>,
        name: &str,
        guid: &str,
        resource_uri: &str,
    ) -> Result<Instance, String> {
        Instance::instantiate(lib, name, CO_SIMULATION, guid, resource_uri, false).map_err(|log| {
            let why: Vec<String> = log.iter().map(LogMessage::text).collect();
            format!("{name}: fmi2Instantiate failed: {}", why.join("; "))
        })
    }

    #[inline]
    pub fn f(&self) -> &Functions {
        &self.lib.functions
    }

    /// Messages logged so far, and forgets them.
    pub fn take_log(&self) -> Vec<LogMessage> {
        self.log.take()
    }

    /// The messages logged since the last call as (status, category, text), emptied.
    pub fn take_messages(&self) -> Vec<(Status, String, String)> {
        self.log
            .take()
            .into_iter()
            .map(|m| (m.status, m.text(), m.category))
            .map(|(status, message, category)| (status, category, message))
            .collect()
    }

    pub fn set_debug_logging(&mut self, categories: &[&str]) -> Status {
        let c: Vec<CString> = categories
            .iter()
            .map(|s| CString::new(*s).expect("no NUL in a log category"))
            .collect();
        let p: Vec<*const c_char> = c.iter().map(|s| s.as_ptr()).collect();
        // SAFETY: p holds p.len() valid strings.
        unsafe { (self.f().fmi2SetDebugLogging)(self.c, 1, p.len(), p.as_ptr()) }
    }

    /// fmi2SetupExperiment without tolerance, from `start` to `stop` if given.
    pub fn setup(&mut self, start: f64, stop: Option<f64>) -> Status {
        // SAFETY: a live instance.
        unsafe {
            (self.f().fmi2SetupExperiment)(
                self.c,
                0,
                0.0,
                start,
                c_int::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    /// fmi2SetupExperiment from 0, no tolerance or stop time.
    pub fn setup_experiment(&mut self) -> Status {
        self.setup(0.0, None)
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        // SAFETY: a live instance.
        unsafe { (self.f().fmi2EnterInitializationMode)(self.c) }
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        // SAFETY: a live instance.
        unsafe { (self.f().fmi2ExitInitializationMode)(self.c) }
    }

    /// SetupExperiment, Enter and Exit initialization: the worst status.
    pub fn initialize(&mut self) -> Status {
        self.setup_experiment()
            .max(self.enter_initialization_mode())
            .max(self.exit_initialization_mode())
    }

    #[inline]
    pub fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: both buffers hold vr.len() elements.
        unsafe { (self.f().fmi2SetReal)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }

    #[inline]
    pub fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: both buffers hold vr.len() elements.
        unsafe { (self.f().fmi2GetReal)(self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr()) }
    }

    pub fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: both buffers hold vr.len() elements.
        unsafe { (self.f().fmi2SetInteger)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }

    pub fn get_integer(&mut self, vr: &[u32], values: &mut [i32]) -> Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: both buffers hold vr.len() elements.
        unsafe { (self.f().fmi2GetInteger)(self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr()) }
    }

    pub fn set_boolean(&mut self, vr: &[u32], values: &[i32]) -> Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: both buffers hold vr.len() elements.
        unsafe { (self.f().fmi2SetBoolean)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }

    #[inline]
    pub fn get_boolean(&mut self, vr: &[u32], values: &mut [i32]) -> Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: both buffers hold vr.len() elements.
        unsafe { (self.f().fmi2GetBoolean)(self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr()) }
    }

    /// fmi2DoStep with noSetFMUStatePriorToCurrentPoint = true.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        // SAFETY: a live instance.
        unsafe { (self.f().fmi2DoStep)(self.c, t, h, 1) }
    }

    pub fn reset(&mut self) -> Status {
        // SAFETY: a live instance.
        unsafe { (self.f().fmi2Reset)(self.c) }
    }

    pub fn terminate(&mut self) -> Status {
        // SAFETY: a live instance.
        unsafe { (self.f().fmi2Terminate)(self.c) }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once; the callbacks outlive it.
        unsafe { (self.f().fmi2FreeInstance)(self.c) };
    }
}

/// An instance beside its FMU, for calls by variable name.
pub struct Slave<'a> {
    pub fmu: &'a Fmu,
    pub instance: Instance,
}

impl std::ops::Deref for Slave<'_> {
    type Target = Instance;
    fn deref(&self) -> &Instance {
        &self.instance
    }
}

impl std::ops::DerefMut for Slave<'_> {
    fn deref_mut(&mut self) -> &mut Instance {
        &mut self.instance
    }
}

impl Slave<'_> {
    /// The Real variable `name`: the status and its value.
    pub fn real(&mut self, name: &str) -> (Status, f64) {
        let mut v = [f64::NAN];
        let vr = self.fmu.vr(name);
        let s = self.instance.get_real(&[vr], &mut v);
        (s, v[0])
    }
}
