//! The checks every FMI 3.0 FMU runs in process, through the generic bodies of
//! the fmi3 table (what the `#[no_mangle]` shims forward to): instantiation,
//! the state machine and its refusals, FMU states, directional and adjoint
//! derivatives, output derivatives, the FMI 2.0 twin bit for bit, and the
//! random call-sequence harness. Oracles: the FMI 2.0 API of the same model
//! (`fmi_testing::Fmu`), central finite differences, and the standard's
//! state machine written down here, apart from the table.
#![allow(dead_code)]

pub mod harness;

use fmi3::export::*;
use fmi3::types::*;
use fmi_core::model::Model;
use fmi_core::vars::{Causality, Start, VarInfo, VarType, Variable};
use fmi_testing::Fmu;
// The renderer's value reference of `time`, which the layer must answer to.
pub use landing_gear_md::fmi3::TIME_VALUE_REFERENCE as TIME;
use std::cell::RefCell;
use std::ffi::{c_char, c_void, CStr, CString};
use std::marker::PhantomData;
use std::ptr;

#[derive(Debug, Clone)]
pub struct Message {
    pub status: fmi3Status,
    pub category: String,
    pub text: String,
}

type Log = RefCell<Vec<Message>>;

thread_local! {
    /// Texts that name an FMI 2.0 call or status: an FMI 3.0 host must read its own.
    static NAMES_FMI2: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

unsafe extern "C" fn record(
    env: *mut c_void,
    status: u32,
    category: *const c_char,
    text: *const c_char,
) {
    let log = unsafe { &*(env as *const Log) };
    let s = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    if s(text).contains("fmi2") {
        NAMES_FMI2.with(|n| n.borrow_mut().push(s(text)));
    }
    log.borrow_mut().push(Message {
        status,
        category: s(category),
        text: s(text),
    });
}

/// An FMI 3.0 instance of `M`, freed on drop.
pub struct Fmu3<M: Model> {
    pub c: fmi3Instance,
    pub log: Box<Log>,
    pub kind: Kind3,
    model: PhantomData<M>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind3 {
    Me,
    Cs,
}

pub fn token<M: Model>() -> &'static str {
    M::Var::INSTANTIATION_TOKEN
}

impl<M: Model> Fmu3<M> {
    pub fn try_new(
        kind: Kind3,
        name: &str,
        token: &str,
        event_mode: bool,
    ) -> (Option<Fmu3<M>>, Vec<Message>) {
        let log: Box<Log> = Box::default();
        let env = &*log as *const Log as *mut c_void;
        let (name, token) = (CString::new(name).unwrap(), CString::new(token).unwrap());
        let cb: fmi3LogMessageCallback = Some(record);
        let c = unsafe {
            match kind {
                Kind3::Me => fmi3InstantiateModelExchange::<M>(
                    name.as_ptr(),
                    token.as_ptr(),
                    ptr::null(),
                    false,
                    false,
                    env,
                    cb,
                ),
                Kind3::Cs => fmi3InstantiateCoSimulation::<M>(
                    name.as_ptr(),
                    token.as_ptr(),
                    ptr::null(),
                    false,
                    false,
                    event_mode,
                    false,
                    ptr::null(),
                    0,
                    env,
                    cb,
                    None,
                ),
            }
        };
        let messages = log.borrow().clone();
        if c.is_null() {
            (None, messages)
        } else {
            (
                Some(Fmu3 {
                    c,
                    log,
                    kind,
                    model: PhantomData,
                }),
                messages,
            )
        }
    }

    pub fn new(kind: Kind3) -> Fmu3<M> {
        Fmu3::try_new(kind, "test", token::<M>(), false)
            .0
            .expect("instantiate")
    }

    pub fn initialized(kind: Kind3) -> Fmu3<M> {
        let f = Fmu3::new(kind);
        assert_eq!(f.init(), fmi3OK, "{:?}", f.take_log());
        f
    }

    pub fn init(&self) -> fmi3Status {
        unsafe {
            let a = fmi3EnterInitializationMode::<M>(self.c, false, 0.0, 0.0, false, 0.0);
            a.max(fmi3ExitInitializationMode::<M>(self.c))
        }
    }

    pub fn take_log(&self) -> Vec<Message> {
        std::mem::take(&mut *self.log.borrow_mut())
    }

    /// The last message, which must exist.
    pub fn last(&self) -> Message {
        self.take_log().pop().expect("a message was logged")
    }

    pub fn get(&self, vr: &[u32]) -> (fmi3Status, Vec<f64>) {
        let mut v = vec![f64::NAN; vr.len()];
        let s =
            unsafe { fmi3GetFloat64::<M>(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr(), v.len()) };
        (s, v)
    }

    pub fn set(&self, vr: u32, value: f64) -> fmi3Status {
        unsafe { fmi3SetFloat64::<M>(self.c, &vr, 1, &value, 1) }
    }

    pub fn booleans(&self, vr: &[u32]) -> (fmi3Status, Vec<bool>) {
        let mut v = vec![false; vr.len()];
        let s =
            unsafe { fmi3GetBoolean::<M>(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr(), v.len()) };
        (s, v)
    }

    /// fmi3DoStep: the status and lastSuccessfulTime.
    pub fn step(&self, t: f64, h: f64) -> (fmi3Status, f64) {
        let (mut a, mut b, mut c, mut last) = (true, true, true, f64::NAN);
        let s = unsafe { fmi3DoStep::<M>(self.c, t, h, false, &mut a, &mut b, &mut c, &mut last) };
        if s <= fmi3Warning {
            assert!(
                !a && !b && !c,
                "no event, stop or early return is ever asked for"
            );
        }
        (s, last)
    }

    pub fn indicators(&self) -> (fmi3Status, Vec<f64>) {
        let mut z = vec![f64::NAN; M::Var::CAPABILITIES.number_of_event_indicators];
        let s = unsafe { fmi3GetEventIndicators::<M>(self.c, z.as_mut_ptr(), z.len()) };
        (s, z)
    }

    pub fn derivatives(&self) -> (fmi3Status, Vec<f64>) {
        let mut dx = vec![f64::NAN; M::Var::CAPABILITIES.number_of_continuous_states];
        let s =
            unsafe { fmi3GetContinuousStateDerivatives::<M>(self.c, dx.as_mut_ptr(), dx.len()) };
        (s, dx)
    }

    pub fn serialize(&self) -> Vec<u8> {
        let mut s: fmi3FMUState = ptr::null_mut();
        let mut n = 0;
        unsafe {
            assert_eq!(fmi3GetFMUState::<M>(self.c, &mut s), fmi3OK);
            assert_eq!(fmi3SerializedFMUStateSize::<M>(self.c, s, &mut n), fmi3OK);
            let mut bytes = vec![0; n];
            assert_eq!(
                fmi3SerializeFMUState::<M>(self.c, s, bytes.as_mut_ptr(), n),
                fmi3OK
            );
            assert_eq!(fmi3FreeFMUState::<M>(self.c, &mut s), fmi3OK);
            bytes
        }
    }

    /// Deserializes into a new state and sets it: the status of the first failing call.
    pub fn restore(&self, bytes: &[u8]) -> fmi3Status {
        let mut s: fmi3FMUState = ptr::null_mut();
        unsafe {
            let status = fmi3DeserializeFMUState::<M>(self.c, bytes.as_ptr(), bytes.len(), &mut s);
            if status != fmi3OK {
                assert!(s.is_null());
                return status;
            }
            let status = fmi3SetFMUState::<M>(self.c, s);
            fmi3FreeFMUState::<M>(self.c, &mut s);
            status
        }
    }
}

impl<M: Model> Drop for Fmu3<M> {
    fn drop(&mut self) {
        unsafe { fmi3FreeInstance::<M>(self.c) };
        let named = NAMES_FMI2.with(|n| std::mem::take(&mut *n.borrow_mut()));
        if !std::thread::panicking() {
            assert!(
                named.is_empty(),
                "FMI 3.0 log texts name FMI 2.0: {named:?}"
            );
        }
    }
}

/// The Real and Boolean variables of the table, and what FMI 3.0 adds: time
/// and the event indicators.
pub fn reals<M: Model>() -> Vec<&'static VarInfo<M::Var>> {
    M::Var::TABLE
        .iter()
        .filter(|v| v.ty == VarType::Real)
        .collect()
}

pub fn real_vrs<M: Model>() -> Vec<u32> {
    reals::<M>().iter().map(|v| v.vr).collect()
}

pub fn boolean_vrs<M: Model>() -> Vec<u32> {
    M::Var::TABLE
        .iter()
        .filter(|v| v.ty == VarType::Boolean)
        .map(|v| v.vr)
        .collect()
}

pub fn inputs<M: Model>() -> Vec<&'static VarInfo<M::Var>> {
    reals::<M>()
        .into_iter()
        .filter(|v| v.causality == Causality::Input)
        .collect()
}

/// A random input value: around the start value, or log-uniform from 1e-3 to 1e5.
pub fn random_input(
    v: &VarInfo<impl Copy>,
    rng: &mut landing_gear_test_support::SplitMix64,
) -> f64 {
    match v.start {
        Start::Real(x) if x != 0.0 => x * rng.uniform(0.5, 3.0),
        _ => 10f64.powf(rng.uniform(-3.0, 5.0)),
    }
}

fn contains(log: &[Message], status: fmi3Status, words: &str) -> bool {
    log.iter()
        .any(|m| m.status == status && m.text.contains(words))
}

/// fmi3Instantiate*: the refusals name their reason, the acceptances work.
pub fn check_instantiation<M: Model>() {
    let me = M::Var::CAPABILITIES.provides_model_exchange;
    assert!(!token::<M>().is_empty());
    let (f, log) = Fmu3::<M>::try_new(Kind3::Cs, "x", M::Var::GUID, false);
    assert!(
        f.is_none() && contains(&log, fmi3Error, "instantiationToken"),
        "{log:?}"
    );
    let (f, log) = Fmu3::<M>::try_new(Kind3::Cs, "", token::<M>(), false);
    assert!(
        f.is_none() && contains(&log, fmi3Error, "instanceName"),
        "{log:?}"
    );
    let (f, log) = Fmu3::<M>::try_new(Kind3::Cs, "x", token::<M>(), true);
    assert!(
        f.is_none() && contains(&log, fmi3Error, "hasEventMode"),
        "{log:?}"
    );
    let (f, log) = Fmu3::<M>::try_new(Kind3::Me, "x", token::<M>(), false);
    assert_eq!(f.is_some(), me, "{log:?}");
    assert!(Fmu3::<M>::try_new(Kind3::Cs, "x", token::<M>(), false)
        .0
        .is_some());
    let log: Box<Log> = Box::default();
    let name = CString::new("se").unwrap();
    let t = CString::new(token::<M>()).unwrap();
    let c = unsafe {
        fmi3InstantiateScheduledExecution::<M>(
            name.as_ptr(),
            t.as_ptr(),
            ptr::null(),
            false,
            false,
            &*log as *const Log as *mut c_void,
            Some(record),
            None,
            None,
            None,
        )
    };
    assert!(c.is_null() && contains(&log.borrow(), fmi3Error, "Scheduled Execution"));
    // No logger: still a refusal, and nothing is called.
    let c = unsafe {
        fmi3InstantiateCoSimulation::<M>(
            name.as_ptr(),
            name.as_ptr(),
            ptr::null(),
            false,
            false,
            false,
            false,
            ptr::null(),
            0,
            ptr::null_mut(),
            None,
            None,
        )
    };
    assert!(c.is_null());
    assert_eq!(
        unsafe { CStr::from_ptr(fmi3GetVersion::<M>()) }.to_str(),
        Ok("3.0")
    );
}

/// The Co-Simulation and Model Exchange paths through the states, the calls
/// out of state, and the refusals that name their capability.
pub fn check_state_machine<M: Model>() {
    let f = Fmu3::<M>::new(Kind3::Cs);
    let (s, _) = f.step(0.0, 1e-3);
    assert_eq!(s, fmi3Error);
    assert!(f.last().text.contains("illegal call sequence"));
    // The error leaves the instance where only diagnostics, reset and free work.
    assert_eq!(
        unsafe { fmi3EnterInitializationMode::<M>(f.c, false, 0.0, 0.0, false, 0.0) },
        fmi3Error
    );
    assert_eq!(unsafe { fmi3Reset::<M>(f.c) }, fmi3OK);
    assert_eq!(f.init(), fmi3OK, "{:?}", f.take_log());
    let (s, last) = f.step(0.0, 1e-3);
    assert!(
        s <= fmi3Warning && last == 1e-3,
        "{s} {last} {:?}",
        f.take_log()
    );
    // time is a variable: read it, never set it.
    assert_eq!(f.get(&[TIME]), (fmi3OK, vec![1e-3]));
    assert_eq!(f.set(TIME, 5.0), fmi3Error);
    assert!(f.last().text.contains("independent"));
    let f = Fmu3::<M>::initialized(Kind3::Cs);
    f.step(0.0, 1e-3);
    // A step that does not start at the instance's time: Error, lastSuccessfulTime stays.
    assert_eq!(f.step(0.5, 1e-3), (fmi3Error, 1e-3));
    type Refused = fn(fmi3Instance) -> fmi3Status;
    let refusals: [(&str, Refused, &str); 6] = [
        (
            "EnterEventMode",
            |c| unsafe { fmi3EnterEventMode::<M>(c) },
            "hasEventMode",
        ),
        (
            "GetClock",
            |c| unsafe { fmi3GetClock::<M>(c, &1, 1, &mut false) },
            "clocks",
        ),
        (
            "EnterConfigurationMode",
            |c| unsafe { fmi3EnterConfigurationMode::<M>(c) },
            "structural parameters",
        ),
        (
            "EvaluateDiscreteStates",
            |c| unsafe { fmi3EvaluateDiscreteStates::<M>(c) },
            "providesEvaluateDiscreteStates",
        ),
        (
            "ActivateModelPartition",
            |c| unsafe { fmi3ActivateModelPartition::<M>(c, 1, 0.0) },
            "Scheduled Execution",
        ),
        (
            "GetFloat32",
            |c| unsafe { fmi3GetFloat32::<M>(c, &1, 1, &mut 0.0, 1) },
            "Float32",
        ),
    ];
    for (name, call, words) in refusals {
        let g = Fmu3::<M>::initialized(Kind3::Cs);
        assert_eq!(call(g.c), fmi3Error, "{name}");
        let text = g.last().text;
        assert!(text.contains(words), "{name}: {text}");
    }
    // nValues must match the value references.
    let g = Fmu3::<M>::initialized(Kind3::Cs);
    let vr = real_vrs::<M>();
    let mut v = vec![0.0; vr.len() + 1];
    assert_eq!(
        unsafe { fmi3GetFloat64::<M>(g.c, vr.as_ptr(), vr.len(), v.as_mut_ptr(), v.len()) },
        fmi3Error
    );
    assert!(g.last().text.contains("nValues"));
    // The Model Exchange path.
    if !M::Var::CAPABILITIES.provides_model_exchange {
        return;
    }
    let m = Fmu3::<M>::initialized(Kind3::Me);
    let (s, z) = m.indicators();
    assert!(s <= fmi3Warning && z.iter().all(|z| z.is_finite()));
    // fmi3GetFloat64 on the indicators' value references: the same values.
    assert_eq!(m.get(M::Var::EVENT_INDICATORS).1, z);
    let (mut a, mut b, mut c, mut d, mut e, mut t) = (true, true, true, true, true, 1.0);
    let s = unsafe {
        fmi3UpdateDiscreteStates::<M>(m.c, &mut a, &mut b, &mut c, &mut d, &mut e, &mut t)
    };
    assert!(s <= fmi3Warning && !(a || b || c || d || e));
    let other = Fmu3::<M>::initialized(Kind3::Me);
    assert_eq!(
        other.step(0.0, 1e-3).0,
        fmi3Error,
        "no fmi3DoStep in Model Exchange"
    );
    assert!(other.last().text.contains("Co-Simulation only"));
    assert_eq!(unsafe { fmi3EnterContinuousTimeMode::<M>(m.c) }, fmi3OK);
    assert_eq!(unsafe { fmi3SetTime::<M>(m.c, 0.25) }, fmi3OK);
    assert_eq!(m.get(&[TIME]).1, vec![0.25]);
    let (mut enter, mut stop) = (true, true);
    assert_eq!(
        unsafe { fmi3CompletedIntegratorStep::<M>(m.c, true, &mut enter, &mut stop) },
        fmi3OK
    );
    assert!(!enter && !stop);
    let (mut nz, mut nx) = (99, 99);
    unsafe {
        assert_eq!(fmi3GetNumberOfEventIndicators::<M>(m.c, &mut nz), fmi3OK);
        assert_eq!(fmi3GetNumberOfContinuousStates::<M>(m.c, &mut nx), fmi3OK);
    }
    assert_eq!(
        (nz, nx),
        (
            M::Var::EVENT_INDICATORS.len(),
            M::Var::CAPABILITIES.number_of_continuous_states
        )
    );
    assert_eq!(unsafe { fmi3EnterEventMode::<M>(m.c) }, fmi3OK);
    assert_eq!(unsafe { fmi3Terminate::<M>(m.c) }, fmi3OK);
    assert_eq!(
        unsafe { fmi3Terminate::<M>(m.c) },
        fmi3Error,
        "Terminate twice"
    );
}

/// FMU states: a round trip restores every output, the bytes survive
/// serialization unchanged, forged and foreign bytes are refused.
pub fn check_fmu_states<M: Model>() {
    let mut rng = landing_gear_test_support::SplitMix64::new(3);
    let f = Fmu3::<M>::initialized(Kind3::Cs);
    let vrs = real_vrs::<M>();
    let bytes = f.serialize();
    let before = f.get(&vrs);
    for v in inputs::<M>() {
        f.set(v.vr, random_input(v, &mut rng));
    }
    f.step(0.0, 1e-3);
    assert_ne!(f.get(&vrs), before);
    assert_eq!(f.restore(&bytes), fmi3OK, "{:?}", f.take_log());
    assert_eq!(f.get(&vrs), before);
    assert_eq!(f.serialize(), bytes, "the round trip keeps every byte");
    let mut flipped = bytes.clone();
    flipped[fmi_core::fmustate::HEADER] ^= 0x10;
    // The FMI 2.0 twin's bytes carry the GUID, not this interface's token.
    let twin = Fmu::<M>::initialized();
    let s = twin.get_state();
    let fmi2_bytes = twin.serialize_state(s);
    twin.free_state(s);
    for (input, words) in [
        (flipped, "checksum"),
        (bytes[..bytes.len() - 1].to_vec(), "truncated"),
        (fmi2_bytes, "another interface"),
        (Vec::new(), "empty"),
    ] {
        let g = Fmu3::<M>::initialized(Kind3::Cs);
        assert_eq!(g.restore(&input), fmi3Error, "accepted: {words}");
        let m = g.last();
        assert!(m.text.contains(words), "{words}: {}", m.text);
    }
    if M::Var::CAPABILITIES.provides_model_exchange {
        let m = Fmu3::<M>::initialized(Kind3::Me);
        assert_eq!(
            m.restore(&bytes),
            fmi3Error,
            "a Co-Simulation state in Model Exchange"
        );
        assert!(m.last().text.contains("Co-Simulation"));
    }
}

/// Directional derivatives against central differences of fmi3GetFloat64, and
/// the adjoint as their transpose: v . (J w) = (J^T v) . w.
pub fn check_derivatives<M: Model>(rel_tol: f64) {
    let f = Fmu3::<M>::initialized(Kind3::Cs);
    let knowns: Vec<&VarInfo<M::Var>> = inputs::<M>();
    let unknowns: Vec<u32> = reals::<M>()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.vr)
        .collect();
    if knowns.is_empty() || unknowns.is_empty() {
        return;
    }
    let mut rng = landing_gear_test_support::SplitMix64::new(11);
    // A point away from the start (a load of 0 N sits on a kink of no interest).
    for v in &knowns {
        let x = random_input(v, &mut rng).min(1e3);
        assert_eq!(f.set(v.vr, x), fmi3OK);
    }
    let point: Vec<f64> = knowns.iter().map(|v| f.get(&[v.vr]).1[0]).collect();
    let kvr: Vec<u32> = knowns.iter().map(|v| v.vr).collect();
    let (nu, nk) = (unknowns.len(), kvr.len());
    let mut jac = vec![vec![0.0; nk]; nu];
    for (j, &k) in kvr.iter().enumerate() {
        let mut col = vec![f64::NAN; nu];
        let s = unsafe {
            fmi3GetDirectionalDerivative::<M>(
                f.c,
                unknowns.as_ptr(),
                nu,
                &k,
                1,
                &1.0,
                1,
                col.as_mut_ptr(),
                nu,
            )
        };
        assert!(s <= fmi3Warning, "{:?}", f.take_log());
        // Central differences.
        let h = 1e-6 * point[j].abs().max(1e-3);
        f.set(k, point[j] + h);
        let up = f.get(&unknowns).1;
        f.set(k, point[j] - h);
        let down = f.get(&unknowns).1;
        f.set(k, point[j]);
        for i in 0..nu {
            let fd = (up[i] - down[i]) / (2.0 * h);
            let scale = fd.abs().max(col[i].abs()).max(1e-9);
            assert!(
                (fd - col[i]).abs() <= rel_tol * scale + 1e-9,
                "d{}/d{}: directional {} vs finite difference {fd}",
                unknowns[i],
                k,
                col[i]
            );
            jac[i][j] = col[i];
        }
    }
    for _ in 0..5 {
        let v: Vec<f64> = (0..nu).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let w: Vec<f64> = (0..nk).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let mut jw = vec![0.0; nu];
        let mut jtv = vec![0.0; nk];
        unsafe {
            assert!(
                fmi3GetDirectionalDerivative::<M>(
                    f.c,
                    unknowns.as_ptr(),
                    nu,
                    kvr.as_ptr(),
                    nk,
                    w.as_ptr(),
                    nk,
                    jw.as_mut_ptr(),
                    nu
                ) <= fmi3Warning
            );
            assert!(
                fmi3GetAdjointDerivative::<M>(
                    f.c,
                    unknowns.as_ptr(),
                    nu,
                    kvr.as_ptr(),
                    nk,
                    v.as_ptr(),
                    nu,
                    jtv.as_mut_ptr(),
                    nk
                ) <= fmi3Warning
            );
        }
        let lhs: f64 = v.iter().zip(&jw).map(|(a, b)| a * b).sum();
        let rhs: f64 = jtv.iter().zip(&w).map(|(a, b)| a * b).sum();
        assert!(
            (lhs - rhs).abs() <= 1e-12 * lhs.abs().max(rhs.abs()).max(1e-300),
            "{lhs} vs {rhs}"
        );
        // And J^T v against the matrix of the finite-difference-checked columns.
        for (j, x) in jtv.iter().enumerate() {
            let expected: f64 = (0..nu).map(|i| jac[i][j] * v[i]).sum();
            assert!((x - expected).abs() <= 1e-12 * expected.abs().max(1.0));
        }
    }
    // Sizes that do not match are refused with both numbers.
    let mut out = [0.0; 1];
    let s = unsafe {
        fmi3GetAdjointDerivative::<M>(
            f.c,
            unknowns.as_ptr(),
            nu,
            kvr.as_ptr(),
            nk,
            out.as_ptr(),
            1,
            out.as_mut_ptr(),
            1,
        )
    };
    assert_eq!(s, fmi3Error);
}

/// Through the same inputs, every Real and Boolean of the FMI 3.0 instance
/// equals the FMI 2.0 twin's bit for bit, step by step (Co-Simulation), and in
/// Model Exchange the event indicators and derivatives; output derivatives too.
pub fn check_twin<M: Model>(steps: usize) {
    let mut rng = landing_gear_test_support::SplitMix64::new(2026);
    let f3 = Fmu3::<M>::initialized(Kind3::Cs);
    let f2 = Fmu::<M>::initialized();
    let vrs = real_vrs::<M>();
    let bools = boolean_vrs::<M>();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let get2 = |vr: &[u32]| {
        let mut v = vec![f64::NAN; vr.len()];
        let s =
            unsafe { fmi2::export::fmi2GetReal::<M>(f2.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        (s, v)
    };
    let (mut t, h) = (0.0, 1e-3);
    let mut compared = 0;
    for step in 0..steps {
        for v in inputs::<M>() {
            let x = random_input(v, &mut rng);
            assert_eq!(f3.set(v.vr, x), unsafe {
                fmi2::export::fmi2SetReal::<M>(f2.c, &v.vr, 1, &x)
            });
        }
        let (s3, last) = f3.step(t, h);
        let s2 = f2.step(t, h);
        assert_eq!(s3, s2, "step {step}: {:?}", f3.take_log());
        if s3 > fmi3Warning {
            break;
        }
        t = last;
        let (a, b) = (f3.get(&vrs), get2(&vrs));
        assert_eq!(a.0, b.0);
        assert_eq!(bits(&a.1), bits(&b.1), "step {step}");
        assert!(a.1.iter().all(|x| x.is_finite()));
        compared += 1;
        for &vr in &bools {
            let mut b2 = 0;
            unsafe { fmi2::export::fmi2GetBoolean::<M>(f2.c, &vr, 1, &mut b2) };
            assert_eq!(f3.booleans(&[vr]).1[0], b2 != 0);
        }
        if M::Var::CAPABILITIES.max_output_derivative_order >= 1 {
            let outs: Vec<u32> = reals::<M>()
                .iter()
                .filter(|v| v.causality == Causality::Output)
                .map(|v| v.vr)
                .collect();
            let orders = vec![1; outs.len()];
            let (mut d3, mut d2) = (vec![0.0; outs.len()], vec![0.0; outs.len()]);
            let s3 = unsafe {
                fmi3GetOutputDerivatives::<M>(
                    f3.c,
                    outs.as_ptr(),
                    outs.len(),
                    orders.as_ptr(),
                    d3.as_mut_ptr(),
                    d3.len(),
                )
            };
            let s2 = unsafe {
                fmi2::export::fmi2GetRealOutputDerivatives::<M>(
                    f2.c,
                    outs.as_ptr(),
                    outs.len(),
                    orders.as_ptr(),
                    d2.as_mut_ptr(),
                )
            };
            assert_eq!(
                (s3, bits(&d3)),
                (s2, bits(&d2)),
                "output derivatives, step {step}"
            );
        }
    }
    assert_eq!(
        compared, steps,
        "every step compared (the random inputs stay in range)"
    );
    if M::Var::CAPABILITIES.max_output_derivative_order >= 1 {
        let (vr, two, mut d) = (vrs[0], [2], [0.0]);
        let s =
            unsafe { fmi3GetOutputDerivatives::<M>(f3.c, &vr, 1, two.as_ptr(), d.as_mut_ptr(), 1) };
        assert_eq!(s, fmi3Error);
        assert!(f3.last().text.contains("maxOutputDerivativeOrder"));
    }
    check_twin_me::<M>(steps)
}

fn check_twin_me<M: Model>(steps: usize) {
    if !M::Var::CAPABILITIES.provides_model_exchange {
        return;
    }
    let mut rng = landing_gear_test_support::SplitMix64::new(7);
    let f3 = Fmu3::<M>::initialized(Kind3::Me);
    let f2 = Fmu::<M>::model_exchange();
    let nx = M::Var::CAPABILITIES.number_of_continuous_states;
    let nz = M::Var::CAPABILITIES.number_of_event_indicators;
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    unsafe {
        assert_eq!(
            fmi3EnterContinuousTimeMode::<M>(f3.c),
            fmi2::export::fmi2EnterContinuousTimeMode::<M>(f2.c)
        );
        for i in 0..steps {
            let t = i as f64 * 1e-3;
            assert_eq!(
                fmi3SetTime::<M>(f3.c, t),
                fmi2::export::fmi2SetTime::<M>(f2.c, t)
            );
            for v in inputs::<M>() {
                let x = random_input(v, &mut rng);
                assert_eq!(
                    f3.set(v.vr, x),
                    fmi2::export::fmi2SetReal::<M>(f2.c, &v.vr, 1, &x)
                );
            }
            let (s3, z3) = f3.indicators();
            let mut z2 = vec![f64::NAN; nz];
            let s2 = fmi2::export::fmi2GetEventIndicators::<M>(f2.c, z2.as_mut_ptr(), nz);
            assert_eq!((s3, bits(&z3)), (s2, bits(&z2)), "indicators at {t}");
            let (s3, d3) = f3.derivatives();
            let mut d2 = vec![f64::NAN; nx];
            let s2 = fmi2::export::fmi2GetDerivatives::<M>(f2.c, d2.as_mut_ptr(), nx);
            assert_eq!((s3, bits(&d3)), (s2, bits(&d2)), "derivatives at {t}");
        }
    }
}

/// The FMI 3.0 checks every FMU runs, as `#[test]`s of the calling file: one
/// line per FMU instead of a copy of the list.
#[macro_export]
macro_rules! fmi3_tests {
    ($model:ty) => {
        #[test]
        fn instantiation() {
            common::check_instantiation::<$model>();
        }

        #[test]
        fn state_machine_and_refusals() {
            common::check_state_machine::<$model>();
        }

        #[test]
        fn fmu_states() {
            common::check_fmu_states::<$model>();
        }

        #[test]
        fn directional_and_adjoint_derivatives() {
            common::check_derivatives::<$model>(1e-5);
        }

        #[test]
        fn every_output_equals_the_fmi2_twin_bit_for_bit() {
            common::check_twin::<$model>(500);
        }

        #[test]
        fn random_call_sequences() {
            common::harness::run::<$model>(100_000);
        }
    };
}

/// The eight member-load outputs of both gear FMUs, in value-reference order.
pub const MEMBERS: [&str; 8] = [
    "axialForceBC",
    "axialForceAD",
    "pinForceA",
    "pinForceB",
    "pinForceC",
    "pinForceD",
    "bendingMomentDE",
    "bendingMomentBF",
];

/// The FMI 3.0 rendering of a gear's modelDescription `source` declares the member loads as
/// Float64 outputs at `first_vr`.., in N (the bending moments in N.m), each an Output
/// depending on `dependencies`.
pub fn check_member_loads_declared(source: &str, first_vr: u32, dependencies: &str) {
    let xml = landing_gear_md::fmi3::render_fmi3(source).unwrap();
    for (i, name) in MEMBERS.iter().enumerate() {
        let vr = first_vr + i as u32;
        let unit = if i >= 6 { "N.m" } else { "N" };
        let declared = format!("<Float64 name=\"{name}\" valueReference=\"{vr}\"");
        let at = xml.find(&declared).unwrap_or_else(|| panic!("{declared}"));
        let end = at + xml[at..].find("/>").unwrap();
        let element = &xml[at..end];
        assert!(element.contains("causality=\"output\""), "{element}");
        assert!(element.contains(&format!("unit=\"{unit}\"")), "{element}");
        let output = format!("<Output valueReference=\"{vr}\" dependencies=\"{dependencies}\"");
        assert!(xml.contains(&output), "{output}");
    }
}
