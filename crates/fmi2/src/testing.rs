//! For tests: an in-process host of any model through the
//! layer's functions, with a logger that records what the FMU says, and the
//! random call-sequence harness ([`harness`]) that every FMU's tests run.

use crate::export::*;
use crate::model::Model;
use crate::types::*;
use crate::vars::Variable;
use std::ffi::{c_char, c_void, CStr, CString};
use std::marker::PhantomData;
use std::sync::Mutex;

pub mod harness;

/// What fmi2Instantiate must refuse, with an fmi2Error message naming the reason,
/// for any model: another GUID, an unknown fmuType, an empty instance name; and
/// what it must accept: each interface the modelDescription declares.
pub fn check_instantiation<M: Model>() {
    let refusals = [
        (
            "x",
            "{00000000-0000-0000-0000-000000000000}",
            fmi2CoSimulation,
            "does not match this binary's",
        ),
        ("x", M::Var::GUID, 7, "fmuType 7 is not supported"),
        (
            "",
            M::Var::GUID,
            fmi2CoSimulation,
            "instanceName must be a non-empty string",
        ),
    ];
    for (name, guid, fmu_type, reason) in refusals {
        let (f, log) = Fmu::<M>::try_new(name, guid, fmu_type);
        assert!(
            f.is_none(),
            "instantiated with {name:?}, {guid}, fmuType {fmu_type}"
        );
        assert!(
            log.iter()
                .any(|m| m.status == fmi2Error && m.raw.contains(reason)),
            "{reason}: {log:?}"
        );
    }
    // The refusal of an unknown type names the ones this FMU implements.
    let (_, log) = Fmu::<M>::try_new("x", M::Var::GUID, 7);
    let implemented = if M::Var::CAPABILITIES.provides_model_exchange {
        "fmi2CoSimulation (1) and fmi2ModelExchange (0)"
    } else {
        "fmi2CoSimulation (1) only"
    };
    assert!(
        log.iter().any(|m| m.raw.contains(implemented)),
        "{implemented}: {log:?}"
    );
    assert!(Fmu::<M>::try_new("cs", M::Var::GUID, fmi2CoSimulation)
        .0
        .is_some());
    let me = Fmu::<M>::try_new("me", M::Var::GUID, fmi2ModelExchange)
        .0
        .is_some();
    assert_eq!(
        me,
        M::Var::CAPABILITIES.provides_model_exchange,
        "Model Exchange as declared"
    );
}

/// Every Real unknown of a model's table (its Real outputs and calculated
/// parameters), so that a test over them checks a new output without a list.
pub fn real_unknowns<V: Variable>() -> Vec<V> {
    use crate::vars::{Causality, VarType};
    V::TABLE
        .iter()
        .filter(|v| {
            v.ty == VarType::Real
                && matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter
                )
        })
        .map(|v| v.var)
        .collect()
}

/// What every generated variable table must satisfy, for each model crate's tests:
/// the discriminants index the table, every variable is found by its type and value
/// reference and by nothing else, and the log categories are the layer's.
pub fn check_variable_table<V: Variable>() {
    use crate::vars::VarType;
    let types = [
        VarType::Real,
        VarType::Integer,
        VarType::Boolean,
        VarType::String,
    ];
    for (i, v) in V::TABLE.iter().enumerate() {
        assert_eq!(v.var.index(), i, "{}", v.name);
        assert_eq!(v.var.info().name, v.name);
        assert_eq!(V::lookup(v.ty, v.vr), Some(v.var), "{}", v.name);
        for ty in types.into_iter().filter(|&ty| ty != v.ty) {
            if let Some(other) = V::lookup(ty, v.vr) {
                assert_ne!(other, v.var, "{} found as a {}", v.name, ty.name());
            }
        }
    }
    for ty in types {
        assert_eq!(
            V::lookup(ty, 9999),
            None,
            "value reference 9999 of type {}",
            ty.name()
        );
    }
    let mut declared = V::LOG_CATEGORIES.to_vec();
    let mut layer = crate::logging::Category::names();
    declared.sort();
    layer.sort();
    assert_eq!(
        declared, layer,
        "the modelDescription's LogCategories are the layer's"
    );
}

#[derive(Debug, Clone)]
pub struct Message {
    pub status: fmi2Status,
    pub category: String,
    /// As received: the format string, where '%' arrives as "%%".
    pub raw: String,
}

/// Our logger takes no variadic tail: the FMU never passes variadic arguments,
/// and on the C ABIs we build for that call is sound.
unsafe extern "C" fn record(
    env: *mut c_void,
    _name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    if env.is_null() {
        return;
    }
    let log = unsafe { &*(env as *const Mutex<Vec<Message>>) };
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    if let Ok(mut log) = log.lock() {
        log.push(Message {
            status,
            category: text(category),
            raw: text(message),
        });
    }
}

/// Callbacks whose logger records into `log`, or drops every message (`None`).
pub fn callbacks(log: Option<&Mutex<Vec<Message>>>) -> fmi2CallbackFunctions {
    type Plain = unsafe extern "C" fn(*mut c_void, fmi2String, fmi2Status, fmi2String, fmi2String);
    type Variadic =
        unsafe extern "C" fn(*mut c_void, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    fmi2CallbackFunctions {
        logger: Some(unsafe { std::mem::transmute::<Plain, Variadic>(record) }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log.map_or(std::ptr::null_mut(), |l| {
            l as *const Mutex<Vec<Message>> as *mut c_void
        }),
    }
}

/// An instance of `M`, freed on drop.
pub struct Fmu<M: Model> {
    pub c: fmi2Component,
    pub log: Box<Mutex<Vec<Message>>>,
    model: PhantomData<M>,
}

impl<M: Model> Default for Fmu<M> {
    fn default() -> Self {
        Fmu::new()
    }
}

impl<M: Model> Fmu<M> {
    /// A Co-Simulation instance.
    pub fn new() -> Fmu<M> {
        Fmu::try_new("test", M::Var::GUID, fmi2CoSimulation)
            .0
            .expect("instantiate")
    }

    /// A Model Exchange instance, initialized with the defaults.
    pub fn model_exchange() -> Fmu<M> {
        let f = Fmu::try_new("me", M::Var::GUID, fmi2ModelExchange)
            .0
            .expect("Model Exchange is declared");
        assert_eq!(f.init(), fmi2OK, "{:?}", f.take_log());
        f
    }

    pub fn try_new(name: &str, guid: &str, fmu_type: fmi2Type) -> (Option<Fmu<M>>, Vec<Message>) {
        let log: Box<Mutex<Vec<Message>>> = Box::default();
        let cb = callbacks(Some(&log));
        let name = CString::new(name).unwrap();
        let guid = CString::new(guid).unwrap();
        let c = unsafe {
            fmi2Instantiate::<M>(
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
            let model = PhantomData;
            (Some(Fmu { c, log, model }), messages)
        }
    }

    /// Instantiated, set up and initialized with the defaults.
    pub fn initialized() -> Fmu<M> {
        let f = Fmu::new();
        assert_eq!(f.init(), fmi2OK, "{:?}", f.take_log());
        f
    }

    pub fn init(&self) -> fmi2Status {
        unsafe {
            let s1 = fmi2SetupExperiment::<M>(self.c, 0, 0.0, 0.0, 0, 0.0);
            let s2 = fmi2EnterInitializationMode::<M>(self.c);
            let s3 = fmi2ExitInitializationMode::<M>(self.c);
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

    /// The messages of one category, emptying the log.
    pub fn take_category(&self, category: &str) -> Vec<Message> {
        self.take_log()
            .into_iter()
            .filter(|m| m.category == category)
            .collect()
    }

    pub fn set(&self, var: M::Var, value: f64) -> fmi2Status {
        unsafe { fmi2SetReal::<M>(self.c, &var.info().vr, 1, &value) }
    }

    pub fn set_int(&self, var: M::Var, value: i32) -> fmi2Status {
        unsafe { fmi2SetInteger::<M>(self.c, &var.info().vr, 1, &value) }
    }

    pub fn set_bool(&self, var: M::Var, value: bool) -> fmi2Status {
        let value = if value { fmi2True } else { fmi2False };
        unsafe { fmi2SetBoolean::<M>(self.c, &var.info().vr, 1, &value) }
    }

    /// A Real value, which must be readable.
    pub fn get(&self, var: M::Var) -> f64 {
        let mut v = f64::NAN;
        let s = unsafe { fmi2GetReal::<M>(self.c, &var.info().vr, 1, &mut v) };
        assert!(
            s <= fmi2Warning,
            "fmi2GetReal({var:?}) returned {s}: {:?}",
            self.take_log()
        );
        v
    }

    /// A Boolean value, which must be readable.
    pub fn boolean(&self, var: M::Var) -> bool {
        let mut v = -1;
        let s = unsafe { fmi2GetBoolean::<M>(self.c, &var.info().vr, 1, &mut v) };
        assert!(s <= fmi2Warning, "fmi2GetBoolean({var:?}) returned {s}");
        v == fmi2True
    }

    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { fmi2DoStep::<M>(self.c, t, h, 1) }
    }

    /// A new FMU state, which must be taken.
    pub fn get_state(&self) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            unsafe { fmi2GetFMUstate::<M>(self.c, &mut s) },
            fmi2OK,
            "{:?}",
            self.take_log()
        );
        assert!(!s.is_null());
        s
    }

    pub fn free_state(&self, s: fmi2FMUstate) {
        let mut slot = s;
        assert_eq!(unsafe { fmi2FreeFMUstate::<M>(self.c, &mut slot) }, fmi2OK);
    }

    /// The bytes of an FMU state, which must serialize.
    // The layer reads `s` only after checking that it is a live state of this FMU.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize_state(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0;
        assert_eq!(
            unsafe { fmi2SerializedFMUstateSize::<M>(self.c, s, &mut size) },
            fmi2OK
        );
        let mut bytes = vec![0u8; size];
        assert_eq!(
            unsafe { fmi2SerializeFMUstate::<M>(self.c, s, bytes.as_mut_ptr().cast(), size) },
            fmi2OK
        );
        bytes
    }

    /// fmi2DeSerializeFMUstate of `bytes`: its status and the new state (NULL on error).
    pub fn deserialize_state(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut out: fmi2FMUstate = std::ptr::null_mut();
        let s = unsafe {
            fmi2DeSerializeFMUstate::<M>(self.c, bytes.as_ptr().cast(), bytes.len(), &mut out)
        };
        (s, out)
    }
}

impl<M: Model> Drop for Fmu<M> {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance::<M>(self.c) };
    }
}
