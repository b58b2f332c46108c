//! An instance of the `gear_load` rlib driven through its exported C functions in
//! process, with a logger that drops every message: shared by the fast-path test and the
//! benchmark's replay, which read the instance's internals besides its outputs.
//! Included with `#[path]` (cargo does not build `tests/support/` as a test of its own).

use gear_load::export::*;
use gear_load::types::*;
use gear_load::vars::{Var, Variable, GUID};
use gear_load::Instance;
use std::ffi::{c_void, CString};

unsafe extern "C" fn ignore(
    _env: *mut c_void,
    _name: fmi2String,
    _status: fmi2Status,
    _category: fmi2String,
    _message: fmi2String,
) {
}

/// A Co-Simulation instance, initialized with the defaults; freed on drop.
pub struct InProcessFmu {
    pub c: fmi2Component,
}

impl InProcessFmu {
    pub fn new(name: &str) -> Result<InProcessFmu, String> {
        type Plain =
            unsafe extern "C" fn(*mut c_void, fmi2String, fmi2Status, fmi2String, fmi2String);
        type Variadic =
            unsafe extern "C" fn(*mut c_void, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
        // The FMU passes no variadic arguments; on the C ABIs we build for this call is sound.
        let callbacks = fmi2CallbackFunctions {
            logger: Some(unsafe { std::mem::transmute::<Plain, Variadic>(ignore) }),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        let name = CString::new(name).map_err(|e| e.to_string())?;
        let guid = CString::new(GUID).expect("the GUID has no NUL");
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                fmi2False,
                fmi2False,
            )
        };
        if c.is_null() {
            return Err("in-process fmi2Instantiate failed".into());
        }
        // From here on, dropping `fmu` frees the instance.
        let fmu = InProcessFmu { c };
        let status = unsafe {
            fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0)
                .max(fmi2EnterInitializationMode(c))
                .max(fmi2ExitInitializationMode(c))
        };
        if status != fmi2OK {
            return Err(format!("in-process initialization returned {status}"));
        }
        Ok(fmu)
    }

    pub fn instance(&self) -> &Instance {
        // SAFETY: c is a live instance made by this rlib's fmi2Instantiate.
        unsafe { &*self.c.cast::<Instance>() }
    }

    /// fmi2GetReal of one variable: its status and the value.
    pub fn real(&self, var: Var) -> (fmi2Status, f64) {
        let mut v = f64::NAN;
        let status = unsafe { fmi2GetReal(self.c, &var.info().vr, 1, &mut v) };
        (status, v)
    }
}

impl Drop for InProcessFmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}
