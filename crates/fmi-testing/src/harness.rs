//! Random call sequences through the layer's C functions, in process, for any
//! model: wrong states, unknown value references, NULL arrays, NaN, inf, huge
//! and tiny values, parameters at the wrong time, corrupt state bytes. For
//! every call: no panic escapes (never fmi2Fatal), the status is the one the
//! standard requires where it is determined, every error is explained in the
//! log, outputs stay finite, and after each sequence the instance still resets
//! and runs.
//!
//! `FMU_FUZZ_SEQUENCES` and `FMU_FUZZ_SEED` set the run; a failure prints the
//! seed, the sequence number and its calls.

use super::Fmu;
use fmi2::export::*;
use fmi2::model::Model;
use fmi2::types::*;
use fmi2::vars::{Start, VarInfo, VarType, Variable};
use landing_gear_test_support::SplitMix64;
use std::marker::PhantomData;
use std::ptr;

/// The standard's state machine written down independently of the FMU's
/// table, per state: which calls may come.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum S {
    Instantiated,
    Init,
    StepComplete,
    Event,
    Continuous,
    Terminated,
    Error,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum C {
    Setup,
    EnterInit,
    ExitInit,
    DoStep,
    SetReal,
    GetReal,
    SetInteger,
    SetBoolean,
    GetBoolean,
    Terminate,
    Reset,
    GetState,
    SetState,
    Serialize,
    Deserialize,
    Directional,
    DebugLogging,
    SetTime,
    EnterEvent,
    NewDiscrete,
    EnterContinuous,
    EventIndicators,
    Completed,
    Derivatives,
    Status,
    Cancel,
    InputDerivatives,
    OutputDerivatives,
    GetStates,
    SetStates,
}

const ALL: [C; 30] = [
    C::Setup,
    C::EnterInit,
    C::ExitInit,
    C::DoStep,
    C::SetReal,
    C::GetReal,
    C::SetInteger,
    C::SetBoolean,
    C::GetBoolean,
    C::Terminate,
    C::Reset,
    C::GetState,
    C::SetState,
    C::Serialize,
    C::Deserialize,
    C::Directional,
    C::DebugLogging,
    C::SetTime,
    C::EnterEvent,
    C::NewDiscrete,
    C::EnterContinuous,
    C::EventIndicators,
    C::Completed,
    C::Derivatives,
    C::Status,
    C::Cancel,
    C::InputDerivatives,
    C::OutputDerivatives,
    C::GetStates,
    C::SetStates,
];

fn allowed(cs: bool, state: S, call: C) -> bool {
    use C::*;
    // Calls allowed where another one is (FMI 2.0, section 3.2.3).
    let call = match call {
        SetBoolean => SetInteger,
        GetStates => Derivatives,
        other => other,
    };
    let me_only = matches!(
        call,
        SetTime
            | EnterEvent
            | NewDiscrete
            | EnterContinuous
            | EventIndicators
            | Completed
            | Derivatives
            | SetStates
    );
    let cs_only = matches!(
        call,
        DoStep | Status | Cancel | InputDerivatives | OutputDerivatives
    );
    if (cs && me_only) || (!cs && cs_only) {
        return false;
    }
    match state {
        S::Instantiated => matches!(
            call,
            Setup
                | EnterInit
                | SetReal
                | SetInteger
                | Reset
                | GetState
                | SetState
                | Serialize
                | Deserialize
                | DebugLogging
                | InputDerivatives
        ),
        S::Init => matches!(
            call,
            ExitInit
                | SetReal
                | GetReal
                | SetInteger
                | GetBoolean
                | Reset
                | GetState
                | SetState
                | Serialize
                | Deserialize
                | Directional
                | DebugLogging
                | EventIndicators
                | Derivatives
                | InputDerivatives
        ),
        S::StepComplete => matches!(
            call,
            DoStep
                | SetReal
                | GetReal
                | SetInteger
                | GetBoolean
                | Terminate
                | Reset
                | GetState
                | SetState
                | Serialize
                | Deserialize
                | Directional
                | DebugLogging
                | Status
                | InputDerivatives
                | OutputDerivatives
        ),
        S::Event => matches!(
            call,
            SetReal
                | GetReal
                | SetInteger
                | GetBoolean
                | Terminate
                | Reset
                | GetState
                | SetState
                | Serialize
                | Deserialize
                | Directional
                | DebugLogging
                | SetTime
                | EnterEvent
                | NewDiscrete
                | EnterContinuous
                | EventIndicators
                | Derivatives
        ),
        S::Continuous => matches!(
            call,
            SetReal
                | GetReal
                | GetBoolean
                | SetInteger
                | Terminate
                | Reset
                | GetState
                | SetState
                | Serialize
                | Deserialize
                | Directional
                | DebugLogging
                | SetTime
                | EnterEvent
                | EventIndicators
                | Completed
                | Derivatives
                | SetStates
        ),
        S::Terminated => matches!(
            call,
            GetReal
                | GetBoolean
                | Reset
                | GetState
                | SetState
                | Serialize
                | Deserialize
                | Directional
                | DebugLogging
                | EventIndicators
                | Derivatives
                | Status
                | OutputDerivatives
        ),
        S::Error => matches!(
            call,
            GetReal
                | GetBoolean
                | Reset
                | GetState
                | SetState
                | Serialize
                | Deserialize
                | Directional
                | DebugLogging
                | EventIndicators
                | Derivatives
                | OutputDerivatives
        ),
    }
}

/// The harness's draws beyond the shared generator's.
struct Draw<M: Model> {
    rng: SplitMix64,
    model: PhantomData<M>,
}

impl<M: Model> Draw<M> {
    fn below(&mut self, n: usize) -> usize {
        self.rng.below(n)
    }
    fn chance(&mut self, p: f64) -> bool {
        self.rng.chance(p)
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.rng.uniform(lo, hi)
    }
    fn next_u64(&mut self) -> u64 {
        self.rng.next_u64()
    }

    /// Plausible values most of the time, hostile ones often enough.
    fn value(&mut self, typical: f64) -> f64 {
        match self.below(12) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => 1e300,
            4 => 1e-300,
            5 => -typical,
            6 => 0.0,
            _ => typical * self.uniform(0.0, 2.0),
        }
    }

    /// A value reference of the table, or one it does not have.
    fn vr(&mut self) -> u32 {
        if self.chance(0.1) {
            self.below(1000) as u32 + 5000
        } else {
            M::Var::TABLE[self.below(M::Var::TABLE.len())].vr
        }
    }

    /// A variable of type `ty`, if the model has one.
    fn var_of(&mut self, ty: VarType) -> Option<&'static VarInfo<M::Var>> {
        let of_type: Vec<_> = M::Var::TABLE.iter().filter(|v| v.ty == ty).collect();
        (!of_type.is_empty()).then(|| of_type[self.below(of_type.len())])
    }
}

/// The size of a value: its start value where it has one (a load, a length).
fn typical<M: Model>(vr: u32) -> f64 {
    match M::Var::lookup(VarType::Real, vr).map(|v| v.info().start) {
        Some(Start::Real(x)) if x != 0.0 => x.abs(),
        _ => 1.0,
    }
}

struct Sequence {
    seed: u64,
    index: u64,
    calls: Vec<String>,
}

impl Sequence {
    fn fail(&self, what: String) -> ! {
        panic!(
            "harness failure (FMU_FUZZ_SEED={} sequence {}): {what}\ncalls:\n  {}",
            self.seed,
            self.index,
            self.calls.join("\n  ")
        );
    }
}

fn is_finite_all(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
}

/// One random sequence on a fresh instance; returns how many calls it made.
fn run_sequence<M: Model>(seed: u64, index: u64) -> usize {
    let mut rng = Draw::<M> {
        rng: SplitMix64::new(seed ^ index.wrapping_mul(0xd1b5_4a32_d192_ed03)),
        model: PhantomData,
    };
    let caps = M::Var::CAPABILITIES;
    let cs = !caps.provides_model_exchange || rng.chance(0.7);
    let (fmu, _) = Fmu::<M>::try_new(
        "fuzz",
        M::Var::GUID,
        if cs {
            fmi2CoSimulation
        } else {
            fmi2ModelExchange
        },
    );
    let f = fmu.expect("a valid instantiation succeeds");
    let mut seq = Sequence {
        seed,
        index,
        calls: Vec::new(),
    };
    let mut state = S::Instantiated;
    let mut time = 0.0;
    let mut snapshots: Vec<(fmi2FMUstate, S, f64)> = Vec::new();
    let calls = 5 + rng.below(40);
    for _ in 0..calls {
        let call = ALL[rng.below(ALL.len())];
        let legal = allowed(cs, state, call);
        let mut determined_error = false;
        // Good arguments of a call that has no other reason to fail (an uncorrupted state).
        let mut must_succeed = false;
        let mut note = String::new();
        let status = unsafe {
            match call {
                C::Setup => {
                    let start = if rng.chance(0.9) { 0.0 } else { rng.value(1.0) };
                    let stop = rng.value(10.0);
                    let stop_defined = rng.chance(0.3);
                    note = format!("start={start} stop={stop} defined={stop_defined}");
                    determined_error = !start.is_finite()
                        || (stop_defined && !(stop.is_finite() && stop >= start));
                    let s = fmi2SetupExperiment::<M>(f.c, 0, 0.0, start, stop_defined as i32, stop);
                    if s <= fmi2Warning {
                        time = start;
                    }
                    s
                }
                C::EnterInit => fmi2EnterInitializationMode::<M>(f.c),
                C::ExitInit => fmi2ExitInitializationMode::<M>(f.c),
                C::DoStep => {
                    let t = if rng.chance(0.85) {
                        time
                    } else {
                        rng.value(1.0)
                    };
                    let h = if rng.chance(0.85) {
                        rng.uniform(1e-4, 0.1)
                    } else {
                        rng.value(0.01)
                    };
                    note = format!("t={t} h={h} (instance time {time})");
                    determined_error = !(h.is_finite() && h > 0.0 && t.is_finite())
                        || (t - time).abs() > 1e-9 * time.abs().max(1.0);
                    let s = fmi2DoStep::<M>(f.c, t, h, 0);
                    if s <= fmi2Warning {
                        time = t + h;
                    }
                    s
                }
                C::SetReal => {
                    let n = rng.below(4);
                    let refs: Vec<u32> = (0..n).map(|_| rng.vr()).collect();
                    let values: Vec<f64> =
                        refs.iter().map(|&r| rng.value(typical::<M>(r))).collect();
                    note = format!("{refs:?} = {values:?}");
                    determined_error = values.iter().any(|v| !v.is_finite())
                        || refs
                            .iter()
                            .any(|&r| M::Var::lookup(VarType::Real, r).is_none());
                    if rng.chance(0.05) && n > 0 {
                        determined_error = true;
                        note.push_str(" (NULL values)");
                        fmi2SetReal::<M>(f.c, refs.as_ptr(), n, ptr::null())
                    } else {
                        fmi2SetReal::<M>(f.c, refs.as_ptr(), n, values.as_ptr())
                    }
                }
                C::GetReal => {
                    let n = rng.below(6);
                    let refs: Vec<u32> = (0..n).map(|_| rng.vr()).collect();
                    let mut values = vec![0.0; n];
                    note = format!("{refs:?}");
                    let null = rng.chance(0.05) && n > 0;
                    let s = fmi2GetReal::<M>(
                        f.c,
                        refs.as_ptr(),
                        n,
                        if null {
                            ptr::null_mut()
                        } else {
                            values.as_mut_ptr()
                        },
                    );
                    determined_error = null;
                    if s <= fmi2Warning && !is_finite_all(&values) {
                        seq.fail(format!(
                            "fmi2GetReal{refs:?} returned non-finite values {values:?}"
                        ));
                    }
                    s
                }
                C::SetInteger => {
                    let Some(var) = rng.var_of(VarType::Integer) else {
                        seq.calls
                            .push("SetInteger skipped (no Integer variable)".into());
                        continue;
                    };
                    let value = rng.below(4) as i32;
                    note = format!("{} = {value}", var.name);
                    fmi2SetInteger::<M>(f.c, &var.vr, 1, &value)
                }
                C::SetBoolean => {
                    let Some(var) = rng.var_of(VarType::Boolean) else {
                        seq.calls
                            .push("SetBoolean skipped (no Boolean variable)".into());
                        continue;
                    };
                    let value = rng.below(3) as i32;
                    note = format!("{} = {value}", var.name);
                    fmi2SetBoolean::<M>(f.c, &var.vr, 1, &value)
                }
                C::GetBoolean => {
                    let Some(var) = rng.var_of(VarType::Boolean) else {
                        seq.calls
                            .push("GetBoolean skipped (no Boolean variable)".into());
                        continue;
                    };
                    let mut v = 5;
                    let s = fmi2GetBoolean::<M>(f.c, &var.vr, 1, &mut v);
                    if s <= fmi2Warning && v != fmi2True && v != fmi2False {
                        seq.fail(format!("{} = {v}", var.name));
                    }
                    s
                }
                C::Terminate => fmi2Terminate::<M>(f.c),
                C::Reset => fmi2Reset::<M>(f.c),
                C::GetState => {
                    let mut p: fmi2FMUstate = ptr::null_mut();
                    let s = fmi2GetFMUstate::<M>(f.c, &mut p);
                    if s <= fmi2Warning {
                        snapshots.push((p, state, time));
                    }
                    s
                }
                C::SetState => {
                    if let Some(&(p, st, t)) = snapshots.get(rng.below(snapshots.len().max(1))) {
                        let s = fmi2SetFMUstate::<M>(f.c, p);
                        if s <= fmi2Warning {
                            // Restoring brings back the saved state machine state too.
                            state = st;
                            time = t;
                            seq.calls.push(format!("SetState -> {state:?}"));
                            continue;
                        }
                        s
                    } else {
                        determined_error = true;
                        fmi2SetFMUstate::<M>(f.c, ptr::null_mut())
                    }
                }
                C::Serialize | C::Deserialize => {
                    let Some(&(p, st, t)) = snapshots.last() else {
                        seq.calls.push(format!("{call:?} skipped (no state)"));
                        continue;
                    };
                    let mut size = 0;
                    let s = fmi2SerializedFMUstateSize::<M>(f.c, p, &mut size);
                    if s > fmi2Warning {
                        s
                    } else {
                        let mut bytes = vec![0u8; size];
                        let s = fmi2SerializeFMUstate::<M>(f.c, p, bytes.as_mut_ptr().cast(), size);
                        if s > fmi2Warning || call == C::Serialize {
                            s
                        } else {
                            let corrupt = rng.chance(0.5);
                            if corrupt {
                                match rng.below(3) {
                                    0 => bytes.truncate(rng.below(size)),
                                    1 => {
                                        let i = rng.below(size);
                                        bytes[i] ^= 1 << rng.below(8);
                                    }
                                    _ => {
                                        bytes = (0..rng.below(300))
                                            .map(|_| rng.next_u64() as u8)
                                            .collect()
                                    }
                                }
                            }
                            let mut out: fmi2FMUstate = ptr::null_mut();
                            note = format!("corrupt={corrupt} len={}", bytes.len());
                            determined_error = corrupt;
                            must_succeed = !corrupt;
                            let s = fmi2DeSerializeFMUstate::<M>(
                                f.c,
                                bytes.as_ptr().cast(),
                                bytes.len(),
                                &mut out,
                            );
                            if s <= fmi2Warning {
                                snapshots.push((out, st, t));
                            }
                            s
                        }
                    }
                }
                C::Directional => {
                    let unknown = [rng.vr()];
                    let known = [rng.vr()];
                    let seed_value = [rng.value(1.0)];
                    let mut out = [0.0];
                    let s = fmi2GetDirectionalDerivative::<M>(
                        f.c,
                        unknown.as_ptr(),
                        1,
                        known.as_ptr(),
                        1,
                        seed_value.as_ptr(),
                        out.as_mut_ptr(),
                    );
                    if s <= fmi2Warning && !out[0].is_finite() {
                        seq.fail(format!("non-finite directional derivative {out:?}"));
                    }
                    s
                }
                C::DebugLogging => {
                    let names = [
                        c"logAll".as_ptr(),
                        c"logCalls".as_ptr(),
                        c"no%such".as_ptr(),
                    ];
                    let n = rng.below(4);
                    fmi2SetDebugLogging::<M>(f.c, rng.below(2) as i32, n, names.as_ptr())
                }
                C::SetTime => {
                    let t = if rng.chance(0.9) {
                        time + 0.01
                    } else {
                        rng.value(1.0)
                    };
                    determined_error = !t.is_finite();
                    let s = fmi2SetTime::<M>(f.c, t);
                    if s <= fmi2Warning {
                        time = t;
                    }
                    s
                }
                C::EnterEvent => fmi2EnterEventMode::<M>(f.c),
                C::NewDiscrete => {
                    let mut info: fmi2EventInfo = std::mem::zeroed();
                    fmi2NewDiscreteStates::<M>(f.c, &mut info)
                }
                C::EnterContinuous => fmi2EnterContinuousTimeMode::<M>(f.c),
                C::EventIndicators => {
                    let declared = caps.number_of_event_indicators;
                    let ni = if rng.chance(0.8) {
                        declared
                    } else {
                        rng.below(declared + 2)
                    };
                    let mut z = vec![0.0; ni];
                    let s = fmi2GetEventIndicators::<M>(f.c, z.as_mut_ptr(), ni);
                    determined_error = ni != declared;
                    if s <= fmi2Warning && !is_finite_all(&z) {
                        seq.fail(format!("non-finite event indicators {z:?}"));
                    }
                    s
                }
                C::Completed => {
                    let (mut a, mut b) = (7, 7);
                    fmi2CompletedIntegratorStep::<M>(f.c, 1, &mut a, &mut b)
                }
                C::Derivatives | C::GetStates => {
                    let declared = caps.number_of_continuous_states;
                    let nx = if rng.chance(0.8) {
                        declared
                    } else {
                        rng.below(declared + 3)
                    };
                    let mut x = vec![f64::NAN; nx];
                    determined_error = nx != declared;
                    let s = if call == C::Derivatives {
                        fmi2GetDerivatives::<M>(f.c, x.as_mut_ptr(), nx)
                    } else {
                        fmi2GetContinuousStates::<M>(f.c, x.as_mut_ptr(), nx)
                    };
                    if s <= fmi2Warning && !is_finite_all(&x) {
                        seq.fail(format!("non-finite {call:?} {x:?}"));
                    }
                    s
                }
                C::SetStates => {
                    let declared = caps.number_of_continuous_states;
                    let nx = if rng.chance(0.8) {
                        declared
                    } else {
                        rng.below(declared + 3)
                    };
                    let x: Vec<f64> = (0..nx).map(|_| rng.value(1.0)).collect();
                    note = format!("{x:?}");
                    determined_error = nx != declared || !is_finite_all(&x);
                    fmi2SetContinuousStates::<M>(f.c, x.as_ptr(), nx)
                }
                C::Status => {
                    let mut v = 0.0;
                    fmi2GetRealStatus::<M>(f.c, fmi2LastSuccessfulTime, &mut v)
                }
                C::Cancel => fmi2CancelStep::<M>(f.c),
                C::InputDerivatives => {
                    let r = [rng.vr()];
                    let order = [if rng.chance(0.8) {
                        1
                    } else {
                        rng.below(4) as i32
                    }];
                    let v = [rng.value(10.0)];
                    fmi2SetRealInputDerivatives::<M>(f.c, r.as_ptr(), 1, order.as_ptr(), v.as_ptr())
                }
                C::OutputDerivatives => {
                    let r = [rng.vr()];
                    let order = [1];
                    let mut v = [0.0];
                    let s = fmi2GetRealOutputDerivatives::<M>(
                        f.c,
                        r.as_ptr(),
                        1,
                        order.as_ptr(),
                        v.as_mut_ptr(),
                    );
                    if s <= fmi2Warning && !v[0].is_finite() {
                        seq.fail(format!("non-finite output derivative {v:?}"));
                    }
                    s
                }
            }
        };
        seq.calls
            .push(format!("{call:?}({note}) in {state:?} -> {status}"));
        let log = f.take_log();
        if status >= fmi2Fatal {
            seq.fail(format!(
                "{call:?} returned {status}: a panic or worse reached the host ({log:?})"
            ));
        }
        if !legal && status != fmi2Error {
            seq.fail(format!(
                "{call:?} in {state:?} is illegal but returned {status}"
            ));
        }
        // Calls that cannot fail where they are allowed, given good arguments:
        // they catch a state table that is too permissive.
        let cannot_fail = matches!(
            call,
            C::Setup
                | C::EnterInit
                | C::Terminate
                | C::Reset
                | C::EnterEvent
                | C::EnterContinuous
                | C::Completed
                | C::Status
                | C::GetState
                | C::SetTime
                | C::DebugLogging
        );
        if legal && cannot_fail && !determined_error && status > fmi2Warning {
            seq.fail(format!(
                "{call:?} in {state:?} with good arguments returned {status}: {log:?}"
            ));
        }
        if legal && must_succeed && status > fmi2Warning {
            seq.fail(format!(
                "{call:?} in {state:?} refused an uncorrupted argument with {status}: {log:?}"
            ));
        }
        if legal && determined_error && status != fmi2Error {
            seq.fail(format!(
                "{call:?} with bad arguments returned {status}, not fmi2Error"
            ));
        }
        for m in &log {
            if m.raw.is_empty() || m.raw.replace("%%", "").contains('%') {
                seq.fail(format!("badly formed log message {m:?}"));
            }
        }
        if status == fmi2Error {
            if !log
                .iter()
                .any(|m| m.status == fmi2Error && !m.raw.is_empty())
            {
                seq.fail(format!("{call:?} returned fmi2Error without saying why"));
            }
            state = S::Error;
            continue;
        }
        if status == fmi2Warning && !log.iter().any(|m| m.status == fmi2Warning) {
            // Warnings are on by default, so the host must hear them, unless logging was switched off.
            if seq.calls.iter().all(|c| !c.starts_with("DebugLogging")) {
                seq.fail(format!("{call:?} returned fmi2Warning without a message"));
            }
        }
        if status <= fmi2Warning {
            state = match (call, state) {
                (C::EnterInit, _) => S::Init,
                (C::ExitInit, _) if cs => S::StepComplete,
                (C::ExitInit, _) => S::Event,
                (C::Terminate, _) => S::Terminated,
                (C::Reset, _) => {
                    time = 0.0;
                    S::Instantiated
                }
                (C::EnterEvent, _) => S::Event,
                (C::EnterContinuous, _) => S::Continuous,
                (_, s) => s,
            };
        }
    }
    // Still usable: reset, run the defaults, read finite outputs.
    unsafe {
        for (p, _, _) in snapshots.drain(..) {
            let mut p = p;
            fmi2FreeFMUstate::<M>(f.c, &mut p);
        }
        if fmi2Reset::<M>(f.c) != fmi2OK {
            seq.fail("fmi2Reset after the sequence failed".into());
        }
    }
    if f.init() != fmi2OK {
        seq.fail(format!(
            "initialization after reset failed: {:?}",
            f.take_log()
        ));
    }
    let refs: Vec<u32> = M::Var::TABLE
        .iter()
        .filter(|v| v.ty == VarType::Real)
        .map(|v| v.vr)
        .collect();
    let mut values = vec![f64::NAN; refs.len()];
    if unsafe { fmi2GetReal::<M>(f.c, refs.as_ptr(), refs.len(), values.as_mut_ptr()) } != fmi2OK
        || !is_finite_all(&values)
    {
        seq.fail(format!("outputs after reset: {values:?}"));
    }
    calls
}

/// Runs `sequences` random sequences (or `FMU_FUZZ_SEQUENCES`) on fresh
/// instances of `M`, on two threads; panics with the seed on the first failure.
pub fn run<M: Model>(sequences: u64) {
    let seed: u64 = std::env::var("FMU_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5eed_1a9d_6ea2);
    let sequences = std::env::var("FMU_FUZZ_SEQUENCES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(sequences);
    // Two threads: instances are independent, and the run is twice as fast.
    let half = sequences / 2;
    let worker = move |range: std::ops::Range<u64>| {
        move || range.map(|i| run_sequence::<M>(seed, i)).sum::<usize>()
    };
    let a = std::thread::spawn(worker(0..half));
    let b = std::thread::spawn(worker(half..sequences));
    let calls = a.join().expect("harness thread") + b.join().expect("harness thread");
    eprintln!("harness: {sequences} sequences, {calls} calls, seed {seed}");
    assert!(calls as u64 >= 5 * sequences);
}
