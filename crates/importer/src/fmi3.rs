//! FMI 3.0 through the C API, Co-Simulation and Model Exchange: an FMU loaded
//! from its `.fmu` ([`Fmu`]), instances ([`Instance`]) whose logger keeps
//! every message. The modelDescription is read into the same tree as FMI
//! 2.0's (landing_gear_md's; `guid` holds the instantiationToken).
#![allow(non_snake_case)]

use crate::library::functions;
use crate::loaded::{self, Loaded};
use crate::log::{self, Log, LogMessage};
use crate::platform::Platform3;
use fmi3::types::*;
use landing_gear_md::ModelDescription;
use std::ffi::{c_char, c_void};
use std::path::Path;
use std::ptr;
use std::sync::Arc;

fmi3::fmi3_functions!(functions[fmi3Status]);

// SAFETY: see fmi2::Library.
unsafe impl Send for Library {}
unsafe impl Sync for Library {}

pub type Status = fmi3Status;
pub const OK: Status = fmi3OK;
pub const WARNING: Status = fmi3Warning;
pub const ERROR: Status = fmi3Error;

/// The path of the binary of this platform in the FMU unpacked in `dir`.
pub fn binary(dir: &Path, model_identifier: &str) -> std::path::PathBuf {
    dir.join(Platform3::HOST.binary_entry(model_identifier))
}

/// A loaded FMI 3.0 FMU: its unpacked folder, modelDescription and binary.
pub type Fmu = Loaded<Library>;

/// Reads an FMI 3.0 modelDescription.xml: what the loader needs.
fn read(xml: &str) -> Result<ModelDescription, String> {
    loaded::read(
        xml,
        "3.0",
        "modelDescription.xml declares neither <CoSimulation> nor <ModelExchange>",
    )
}

impl Fmu {
    /// Unpacks `path` into a fresh temporary folder and loads the binary of
    /// this platform ([`Platform3::HOST`]).
    pub fn load(path: &Path) -> Result<Fmu, String> {
        Loaded::unpack_and_open(path, read, |dir, md| {
            Library::open(&binary(dir, &md.model_identifier))
        })
    }

    /// The instantiationToken.
    pub fn token(&self) -> &str {
        &self.md.guid
    }

    /// fmi3InstantiateCoSimulation (no event mode, no early return, no
    /// intermediate update) with any instantiation token.
    pub fn instantiate_co_simulation(
        &self,
        name: &str,
        token: &str,
    ) -> Result<Instance, Vec<LogMessage>> {
        self.instantiate(name, token, |f, name, token, resources, env| unsafe {
            (f.fmi3InstantiateCoSimulation)(
                name,
                token,
                resources,
                false,
                false,
                false,
                false,
                ptr::null(),
                0,
                env,
                Some(record_message),
                None,
            )
        })
    }

    pub fn instantiate_model_exchange(
        &self,
        name: &str,
        token: &str,
    ) -> Result<Instance, Vec<LogMessage>> {
        self.instantiate(name, token, |f, name, token, resources, env| unsafe {
            (f.fmi3InstantiateModelExchange)(
                name,
                token,
                resources,
                false,
                false,
                env,
                Some(record_message),
            )
        })
    }

    fn instantiate(
        &self,
        name: &str,
        token: &str,
        call: impl FnOnce(&Functions, fmi3String, fmi3String, fmi3String, *mut c_void) -> fmi3Instance,
    ) -> Result<Instance, Vec<LogMessage>> {
        let log = Box::new(Log::named(name));
        let c_name = log::c_string(name, ERROR, name, "the instance name")?;
        let c_token = log::c_string(name, ERROR, token, "the token")?;
        // FMI 3.0's resourcePath: a native path with a trailing separator.
        let mut resources = self.dir().join("resources").into_os_string();
        resources.push(std::path::MAIN_SEPARATOR_STR);
        let resources = log::c_string(
            name,
            ERROR,
            &resources.to_string_lossy(),
            "the resource path",
        )?;
        let env = &*log as *const Log as *mut c_void;
        let c = call(
            &self.library.functions,
            c_name.as_ptr(),
            c_token.as_ptr(),
            resources.as_ptr(),
            env,
        );
        if c.is_null() {
            return Err(log.copy());
        }
        Ok(Instance {
            c,
            lib: self.library.clone(),
            log,
        })
    }
}

unsafe extern "C" fn record_message(
    env: *mut c_void,
    status: Status,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: env is the Log that Instance owns until after
    // fmi3FreeInstance; the FMU passes NUL-terminated strings.
    unsafe { log::record(env, None, status, category, message) }
}

/// One instance of the FMU, freed on drop.
pub struct Instance {
    pub c: fmi3Instance,
    lib: Arc<Library>,
    log: Box<Log>,
}

// SAFETY: see fmi2::Instance.
unsafe impl Send for Instance {}

impl Instance {
    #[inline]
    pub fn f(&self) -> &Functions {
        &self.lib.functions
    }

    /// Messages logged so far, and forgets them.
    pub fn take_log(&self) -> Vec<LogMessage> {
        self.log.take()
    }

    /// Enter and Exit Initialization Mode at `start`, no tolerance or stop
    /// time: the worst status.
    pub fn initialize(&self, start: f64) -> Status {
        // SAFETY: a live instance.
        unsafe {
            (self.f().fmi3EnterInitializationMode)(self.c, false, 0.0, start, false, 0.0)
                .max((self.f().fmi3ExitInitializationMode)(self.c))
        }
    }

    pub fn set_float64(&self, vr: &[u32], values: &[f64]) -> Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: both buffers hold vr.len() elements.
        unsafe {
            (self.f().fmi3SetFloat64)(self.c, vr.as_ptr(), vr.len(), values.as_ptr(), values.len())
        }
    }

    pub fn get_float64(&self, vr: &[u32], values: &mut [f64]) -> Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: both buffers hold vr.len() elements.
        unsafe {
            (self.f().fmi3GetFloat64)(
                self.c,
                vr.as_ptr(),
                vr.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        }
    }

    pub fn get_boolean(&self, vr: &[u32], values: &mut [bool]) -> Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: both buffers hold vr.len() elements.
        unsafe {
            (self.f().fmi3GetBoolean)(
                self.c,
                vr.as_ptr(),
                vr.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        }
    }

    /// fmi3DoStep: the status and the flags eventHandlingNeeded,
    /// terminateSimulation, earlyReturn, and lastSuccessfulTime.
    pub fn do_step(&self, t: f64, h: f64) -> (Status, [bool; 3], f64) {
        let mut flags = [false; 3];
        let mut last = f64::NAN;
        let [event, terminate, early] = &mut flags;
        // SAFETY: a live instance and valid pointers to the outputs.
        let s = unsafe {
            (self.f().fmi3DoStep)(self.c, t, h, true, event, terminate, early, &mut last)
        };
        (s, flags, last)
    }

    pub fn reset(&self) -> Status {
        // SAFETY: a live instance.
        unsafe { (self.f().fmi3Reset)(self.c) }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once; its log outlives the call.
        unsafe { (self.f().fmi3FreeInstance)(self.c) };
    }
}
