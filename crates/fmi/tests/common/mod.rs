//! An in-process host for the exported functions: a logger that records
//! messages, and helpers that keep the tests about behaviour.
#![allow(dead_code)]

use landing_gear_fmi::export::*;
use landing_gear_fmi::types::*;
use landing_gear_fmi::vars::{Var, GUID};
use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::Mutex;

#[derive(Debug, Clone)]
pub struct Message {
    pub status: fmi2Status,
    pub category: String,
    /// As received: the format string, where '%' arrives as "%%".
    pub raw: String,
}

/// Our logger takes no variadic tail: the FMU never passes variadic
/// arguments, and on the C ABIs we build for that call is sound.
unsafe extern "C" fn record(
    env: *mut c_void,
    _name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    let log = unsafe { &*(env as *const Mutex<Vec<Message>>) };
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    log.lock().unwrap().push(Message {
        status,
        category: text(category),
        raw: text(message),
    });
}

pub fn callbacks(log: &Mutex<Vec<Message>>) -> fmi2CallbackFunctions {
    type Plain = unsafe extern "C" fn(*mut c_void, fmi2String, fmi2Status, fmi2String, fmi2String);
    type Variadic =
        unsafe extern "C" fn(*mut c_void, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    fmi2CallbackFunctions {
        logger: Some(unsafe { std::mem::transmute::<Plain, Variadic>(record) }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const _ as *mut c_void,
    }
}

pub struct Fmu {
    pub c: fmi2Component,
    pub log: Box<Mutex<Vec<Message>>>,
}

pub fn vr(var: Var) -> u32 {
    var.info().vr
}

impl Fmu {
    pub fn new() -> Fmu {
        Fmu::try_new("test", GUID, fmi2CoSimulation)
            .0
            .expect("instantiate")
    }

    pub fn try_new(name: &str, guid: &str, fmu_type: fmi2Type) -> (Option<Fmu>, Vec<Message>) {
        let log: Box<Mutex<Vec<Message>>> = Box::default();
        let cb = callbacks(&log);
        let name = CString::new(name).unwrap();
        let guid = CString::new(guid).unwrap();
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                std::ptr::null(),
                &cb,
                0,
                0,
            )
        };
        let messages = log.lock().unwrap().clone();
        if c.is_null() {
            (None, messages)
        } else {
            (Some(Fmu { c, log }), messages)
        }
    }

    /// Instantiated, set up and initialized with the defaults.
    pub fn initialized() -> Fmu {
        let f = Fmu::new();
        assert_eq!(f.init(), fmi2OK, "{:?}", f.take_log());
        f
    }

    pub fn init(&self) -> fmi2Status {
        unsafe {
            let s1 = fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0);
            let s2 = fmi2EnterInitializationMode(self.c);
            let s3 = fmi2ExitInitializationMode(self.c);
            s1.max(s2).max(s3)
        }
    }

    pub fn take_log(&self) -> Vec<Message> {
        std::mem::take(&mut *self.log.lock().unwrap())
    }

    /// The last message, which must exist.
    pub fn last(&self) -> Message {
        self.take_log().pop().expect("a message was logged")
    }

    pub fn set(&self, var: Var, value: f64) -> fmi2Status {
        unsafe { fmi2SetReal(self.c, &vr(var), 1, &value) }
    }

    pub fn set_int(&self, var: Var, value: i32) -> fmi2Status {
        unsafe { fmi2SetInteger(self.c, &vr(var), 1, &value) }
    }

    pub fn get(&self, var: Var) -> f64 {
        let mut v = f64::NAN;
        let s = unsafe { fmi2GetReal(self.c, &vr(var), 1, &mut v) };
        assert!(
            s <= fmi2Warning,
            "fmi2GetReal({:?}) returned {s}: {:?}",
            var,
            self.take_log()
        );
        v
    }

    pub fn set_bool(&self, var: Var, value: bool) -> fmi2Status {
        let value = if value { fmi2True } else { fmi2False };
        unsafe { fmi2SetBoolean(self.c, &vr(var), 1, &value) }
    }

    /// The messages of one category, emptying the log.
    pub fn take_category(&self, category: &str) -> Vec<Message> {
        self.take_log()
            .into_iter()
            .filter(|m| m.category == category)
            .collect()
    }

    pub fn overloaded(&self) -> bool {
        let mut v = -1;
        let s = unsafe { fmi2GetBoolean(self.c, &vr(Var::Overloaded), 1, &mut v) };
        assert!(s <= fmi2Warning);
        v == fmi2True
    }

    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { fmi2DoStep(self.c, t, h, 1) }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}
