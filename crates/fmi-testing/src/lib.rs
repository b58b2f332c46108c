//! For tests (a dev-dependency only, never shipped): an in-process host of any model
//! through the fmi2 layer's functions, with a logger that records what the FMU says, and the
//! random call-sequence harness ([`harness`]) that every FMU's tests run.

use fmi2::export::*;
use fmi2::model::Model;
use fmi2::types::*;
use fmi2::vars::Variable;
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

/// What the layer answers for any model, through its functions: fmi2DoStep's
/// argument checks and variable steps, calls out of their state named with the state, NULL and foreign
/// instances, unknown value references and NULL arrays, status queries, the other
/// interface's calls, and debug logging by category with '%' escaped.
pub fn check_calls<M: Model>() {
    use fmi2::vars::VarType;
    let refused = |f: &Fmu<M>, status: fmi2Status, words: &str| {
        assert_eq!(status, fmi2Error, "{words}");
        let m = f.last();
        assert!(m.raw.contains(words), "{words}: {}", m.raw);
        assert_eq!(m.category, "logStatusError");
    };
    for (t, h, words) in [
        (0.5, 0.01, "is not the instance's time"),
        (0.0, 0.0, "must be positive"),
        (0.0, -1.0, "must be positive"),
        (f64::NAN, 0.1, "must be finite"),
    ] {
        let f = Fmu::<M>::initialized();
        refused(&f, f.step(t, h), words);
    }
    let f = Fmu::<M>::new();
    unsafe {
        assert_eq!(fmi2SetupExperiment::<M>(f.c, 0, 0.0, 0.0, 1, 0.05), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode::<M>(f.c), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode::<M>(f.c), fmi2OK);
    }
    assert_eq!(f.step(0.0, 0.05), fmi2OK);
    refused(&f, f.step(0.05, 0.05), "stopTime");

    // Variable steps, where declared, and the time reached as fmi2LastSuccessfulTime.
    if M::Var::CAPABILITIES.can_handle_variable_communication_step_size {
        let f = Fmu::<M>::initialized();
        let mut t = 0.0;
        for h in [1e-4, 3e-3, 0.02, 1e-5] {
            assert_eq!(f.step(t, h), fmi2OK, "a step of {h} s: {:?}", f.take_log());
            t += h;
        }
        let mut time = 0.0;
        let s = unsafe { fmi2GetRealStatus::<M>(f.c, fmi2LastSuccessfulTime, &mut time) };
        assert_eq!(s, fmi2OK);
        assert!((time - t).abs() <= 1e-15 * t, "{time} s, not {t} s");
    }

    // Out of state: named with the state; after an error, reset brings it back.
    let f = Fmu::<M>::new();
    refused(
        &f,
        f.step(0.0, 0.1),
        "fmi2DoStep: illegal call sequence in state Instantiated",
    );
    let s = unsafe { fmi2EnterInitializationMode::<M>(f.c) };
    refused(
        &f,
        s,
        "fmi2EnterInitializationMode: illegal call sequence in state Error",
    );
    assert_eq!(unsafe { fmi2Reset::<M>(f.c) }, fmi2OK);
    assert_eq!(f.init(), fmi2OK);
    let s = unsafe { fmi2ExitInitializationMode::<M>(f.c) };
    refused(&f, s, "illegal call sequence in state StepComplete");
    let f = Fmu::<M>::initialized();
    assert_eq!(unsafe { fmi2Terminate::<M>(f.c) }, fmi2OK);
    refused(&f, f.step(0.0, 0.1), "state Terminated");
    let f = Fmu::<M>::initialized();
    refused(
        &f,
        unsafe { fmi2CancelStep::<M>(f.c) },
        "no step is in progress to cancel",
    );
    let f = Fmu::<M>::initialized();
    let s = unsafe { fmi2SetTime::<M>(f.c, 0.0) };
    refused(&f, s, "belongs to the other interface");

    // NULL and foreign instances.
    let mut v = 0.0;
    let mut garbage = [0u64; 64];
    for c in [std::ptr::null_mut(), garbage.as_mut_ptr().cast()] {
        unsafe {
            assert_eq!(fmi2DoStep::<M>(c, 0.0, 0.1, 0), fmi2Error);
            assert_eq!(fmi2GetReal::<M>(c, &1, 1, &mut v), fmi2Error);
            assert_eq!(fmi2Reset::<M>(c), fmi2Error);
            fmi2FreeInstance::<M>(c);
        }
    }

    // Value references and arrays.
    let real = M::Var::TABLE
        .iter()
        .find(|v| v.ty == VarType::Real)
        .expect("a Real");
    let f = Fmu::<M>::initialized();
    let s = unsafe { fmi2GetReal::<M>(f.c, &999_999, 1, &mut v) };
    refused(&f, s, "no Real variable has value reference 999999");
    let f = Fmu::<M>::initialized();
    let s = unsafe { fmi2GetReal::<M>(f.c, std::ptr::null(), 3, &mut v) };
    refused(&f, s, "argument vr is NULL");
    let f = Fmu::<M>::initialized();
    let s = unsafe { fmi2SetReal::<M>(f.c, &real.vr, 1, std::ptr::null()) };
    refused(&f, s, "argument value is NULL");
    let f = Fmu::<M>::initialized();
    let empty = unsafe { fmi2GetReal::<M>(f.c, std::ptr::null(), 0, std::ptr::null_mut()) };
    assert_eq!(
        empty, fmi2OK,
        "nvr = 0 with NULL arrays is a valid empty request"
    );
    let mut text: fmi2String = std::ptr::null();
    let s = unsafe { fmi2GetString::<M>(f.c, &real.vr, 1, &mut text) };
    refused(&f, s, "no String variable");
    let f = Fmu::<M>::initialized();
    let mut i = 0;
    let s = unsafe { fmi2GetInteger::<M>(f.c, &real.vr, 1, &mut i) };
    refused(&f, s, "no Integer variable");

    // Status queries answer or discard, and a discard leaves the instance usable.
    let f = Fmu::<M>::initialized();
    assert_eq!(f.step(0.0, 0.25), fmi2OK);
    let (mut status, mut b, mut i) = (99, 7, 0);
    unsafe {
        assert_eq!(
            fmi2GetStatus::<M>(f.c, fmi2DoStepStatus, &mut status),
            fmi2OK
        );
        assert_eq!(
            fmi2GetBooleanStatus::<M>(f.c, fmi2Terminated, &mut b),
            fmi2OK
        );
        let s = fmi2GetIntegerStatus::<M>(f.c, fmi2DoStepStatus, &mut i);
        assert_eq!(s, fmi2Discard);
    }
    assert_eq!((status, b), (fmi2OK, fmi2False));
    assert_eq!(f.step(0.25, 0.25), fmi2OK);

    // Debug logging: every call traced when on; only the listed categories; '%' as "%%".
    let f = Fmu::<M>::initialized();
    let on = unsafe { fmi2SetDebugLogging::<M>(f.c, fmi2True, 0, std::ptr::null()) };
    assert_eq!(on, fmi2OK);
    f.take_log();
    f.get(real.var);
    let log = f.take_log();
    assert!(
        log.iter()
            .any(|m| m.category == "logCalls" && m.raw == "fmi2GetReal"),
        "{log:?}"
    );
    let only_calls = [c"logCalls".as_ptr()];
    let s = unsafe { fmi2SetDebugLogging::<M>(f.c, fmi2True, 1, only_calls.as_ptr()) };
    assert_eq!(s, fmi2OK);
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    let log = f.take_log();
    assert!(
        !log.is_empty() && log.iter().all(|m| m.category == "logCalls"),
        "{log:?}"
    );
    let odd = [c"100%".as_ptr()];
    let all = unsafe { fmi2SetDebugLogging::<M>(f.c, fmi2True, 0, std::ptr::null()) };
    assert_eq!(all, fmi2OK);
    f.take_log();
    let s = unsafe { fmi2SetDebugLogging::<M>(f.c, fmi2True, 1, odd.as_ptr()) };
    assert_eq!(s, fmi2Warning);
    let log = f.take_log();
    let m = log
        .iter()
        .find(|m| m.status == fmi2Warning)
        .expect("the warning is logged");
    assert!(
        m.raw.contains("\"100%%\""),
        "a literal % is sent as %%: {}",
        m.raw
    );
    assert!(!m.raw.replace("%%", "").contains('%'));
}

/// The layer enforces every `min` and `max` of the modelDescription `xml` (read here
/// by the XML reader, not from the generated table): for each Real parameter and
/// input that declares one, the nearest value below the minimum (above the maximum)
/// is refused by fmi2SetReal with fmi2Error and the one message naming the bound, and
/// the bounds themselves are accepted.
pub fn check_bounds<M: Model>(xml: &str) {
    use fmi2::model::num;
    let md = landing_gear_md::ModelDescription::parse(xml).expect("the modelDescription parses");
    let mut checked = 0;
    for v in md.variables.iter().filter(|v| {
        v.var_type == landing_gear_md::VarType::Real
            && matches!(v.causality.as_str(), "parameter" | "input")
            && (v.min.is_some() || v.max.is_some())
    }) {
        let var = M::Var::lookup(fmi2::vars::VarType::Real, v.value_reference)
            .unwrap_or_else(|| panic!("{} is in the variable table", v.name));
        let unit = match v.unit.as_deref() {
            None | Some("1") => String::new(),
            Some(u) => format!(" {u}"),
        };
        let sides = [
            (v.min.as_deref(), "below its minimum", -1.0),
            (v.max.as_deref(), "above its maximum", 1.0),
        ];
        for (bound, side, direction) in sides {
            let Some(text) = bound else { continue };
            let bound: f64 = text.parse().expect("a bound is a number");
            let past = next_after(bound, direction);
            let positive = if bound == f64::MIN_POSITIVE {
                ": it must be positive"
            } else {
                ""
            };
            let expected = format!(
                "fmi2SetReal: {} = {}{unit} is {side} {text}{positive}",
                v.name,
                num(past)
            );
            let f = Fmu::<M>::new();
            assert_eq!(f.set(var, past), fmi2Error, "{expected}");
            let m = f.last();
            assert_eq!(m.raw, expected);
            assert_eq!(m.category, "logStatusError");
            // The bound itself passes the layer. A model may still refuse it for its
            // physics, never for the bound: the least positive normal as an inertia
            // makes der(omega) overflow, which is a refusal of its own.
            let f = Fmu::<M>::new();
            if f.set(var, bound) != fmi2OK {
                let m = f.last().raw;
                assert!(
                    m.ends_with("not a finite number") && !m.contains(side),
                    "{} = {text} (its bound) is refused: {m}",
                    v.name
                );
            }
            checked += 1;
        }
    }
    assert!(checked > 0, "the modelDescription declares no bound");
}

/// The next float from `x` toward the sign of `direction`.
fn next_after(x: f64, direction: f64) -> f64 {
    let bits = x.to_bits();
    let next = match (x == 0.0, direction > 0.0, x > 0.0) {
        (true, true, _) => 1,
        (true, false, _) => (-0.0f64).to_bits() | 1,
        (false, up, positive) if up == positive => bits + 1,
        _ => bits - 1,
    };
    f64::from_bits(next)
}

/// Every Real unknown of a model's table (its Real outputs and calculated
/// parameters), so that a test over them checks a new output without a list.
pub fn real_unknowns<V: Variable>() -> Vec<V> {
    use fmi2::vars::{Causality, VarType};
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
    use fmi2::vars::VarType;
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
    let mut layer = fmi2::logging::Category::names();
    declared.sort();
    layer.sort();
    assert_eq!(
        declared, layer,
        "the modelDescription's LogCategories are the layer's"
    );
}

/// Where `var` sits in the payload of a serialized FMU state (see `fmustate`).
pub fn state_offset<V: Variable>(var: V) -> usize {
    let mut at = fmi2::fmustate::HEADER;
    for v in V::TABLE.iter().filter(|v| fmi2::fmustate::in_state(v)) {
        if v.var == var {
            return at;
        }
        at += if v.ty == fmi2::vars::VarType::Real {
            8
        } else {
            4
        };
    }
    panic!("{var:?} is not in an FMU state");
}

/// Where the continuous states begin in a serialized FMU state: after the values.
pub fn states_offset<V: Variable>() -> usize {
    let last = V::TABLE.iter().rev().find(|v| fmi2::fmustate::in_state(v));
    last.map_or(fmi2::fmustate::HEADER, |v| {
        state_offset(v.var)
            + if v.ty == fmi2::vars::VarType::Real {
                8
            } else {
                4
            }
    })
}

/// Where the model's hidden state begins in a serialized FMU state: after the
/// layer's values, continuous states and input derivatives.
pub fn hidden_offset<V: Variable>() -> usize {
    let rates = fmi2::inputs::real_inputs::<V>().count();
    states_offset::<V>() + 8 * (V::CAPABILITIES.number_of_continuous_states + rates)
}

/// `bytes` with `edit` applied and the checksum made right: a forged state that
/// only the checks of the values can refuse.
pub fn forged(bytes: &[u8], edit: impl FnOnce(&mut Vec<u8>)) -> Vec<u8> {
    let mut b = bytes.to_vec();
    edit(&mut b);
    fmi2::fmustate::reseal(&mut b);
    b
}

/// What every FMU's states must do: round trip byte for byte in each interface;
/// refuse corrupt, truncated, foreign and empty bytes, and a forged payload (valid
/// frame and checksum) with a parameter, input or state that the setters refuse,
/// each with a message; refuse a freed or foreign FMUstate pointer.
pub fn check_fmu_states<M: Model>() {
    let f = Fmu::<M>::initialized();
    let mut instances = vec![f];
    if M::Var::CAPABILITIES.provides_model_exchange {
        instances.push(Fmu::<M>::model_exchange());
    }
    for f in &instances {
        let s = f.get_state();
        let bytes = f.serialize_state(s);
        let (status, back) = f.deserialize_state(&bytes);
        assert_eq!(status, fmi2OK, "{:?}", f.take_log());
        assert_eq!(
            f.serialize_state(back),
            bytes,
            "the round trip keeps every byte"
        );
        assert_eq!(unsafe { fmi2SetFMUstate::<M>(f.c, back) }, fmi2OK);
        f.free_state(back);
        f.free_state(s);
    }
    let f = &instances[0];
    // Every parameter and input is readable, so that the layer can write it (a variable
    // added to the table but not to the model fails here).
    for v in M::Var::TABLE.iter().filter(|v| fmi2::fmustate::in_state(v)) {
        if v.ty == fmi2::vars::VarType::Real {
            assert!(f.get(v.var).is_finite(), "{} is not readable", v.name);
        }
    }
    let s = f.get_state();
    let bytes = f.serialize_state(s);
    f.free_state(s);
    let mut flipped = bytes.clone();
    flipped[fmi2::fmustate::HEADER] ^= 0x10;
    let mut refusals: Vec<(Vec<u8>, String)> = vec![
        (bytes[..bytes.len() - 1].to_vec(), "truncated".into()),
        (flipped, "checksum".into()),
        (
            b"PK\x03\x04not a state at all".to_vec(),
            "wrong magic".into(),
        ),
        (Vec::new(), "empty".into()),
    ];
    for v in M::Var::TABLE.iter().filter(|v| fmi2::fmustate::in_state(v)) {
        if v.ty == fmi2::vars::VarType::Real {
            let at = state_offset(v.var);
            let nan = forged(&bytes, |b| {
                b[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes())
            });
            refusals.push((nan, format!("the serialized {} is refused", v.name)));
        }
    }
    let nx = M::Var::CAPABILITIES.number_of_continuous_states;
    let inf_at = |at: usize| {
        forged(&bytes, |b| {
            b[at..at + 8].copy_from_slice(&f64::INFINITY.to_le_bytes())
        })
    };
    for i in 0..nx {
        let inf = inf_at(states_offset::<M::Var>() + 8 * i);
        refusals.push((inf, format!("the serialized x[{i}] = inf is not finite")));
    }
    for (j, v) in fmi2::inputs::real_inputs::<M::Var>().enumerate() {
        let inf = inf_at(states_offset::<M::Var>() + 8 * (nx + j));
        refusals.push((inf, format!("the serialized d({})/dt is refused", v.name)));
    }
    for (input, words) in refusals {
        let g = Fmu::<M>::initialized();
        let (status, out) = g.deserialize_state(&input);
        assert_eq!(status, fmi2Error, "accepted: {words}");
        assert!(out.is_null());
        let m = g.last();
        assert!(m.raw.contains(&words), "{words}: {}", m.raw);
    }
    let mut junk = [0u64; 64];
    for p in [junk.as_mut_ptr().cast(), std::ptr::null_mut()] {
        let g = Fmu::<M>::initialized();
        assert_eq!(unsafe { fmi2SetFMUstate::<M>(g.c, p) }, fmi2Error);
        assert!(g.last().raw.contains("FMUstate"));
    }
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
