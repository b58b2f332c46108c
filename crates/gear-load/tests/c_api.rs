//! The exported C functions called in-process, as a host calls them: the
//! state machine, every class of bad input, logging, and the model's
//! answers checked against the model core.
mod common;

use common::{vr, Fmu, Overloaded};
use gear_load::export::*;
use gear_load::types::*;
use gear_load::vars::{Var, GUID, VARIABLES};
use landing_gear_model::{Gear, Params};
use std::ptr;

const G: f64 = 9.81;

fn nominal() -> Gear {
    Gear::new(Params::NOMINAL).unwrap()
}

fn assert_close(a: f64, b: f64, rel: f64, what: &str) {
    assert!(
        (a - b).abs() <= rel * b.abs().max(1e-12),
        "{what}: {a} vs {b}"
    );
}

#[test]
fn instantiate_refuses_what_it_cannot_run_and_says_why() {
    fmi_testing::check_instantiation::<gear_load::GearLoad>();
    // No callbacks, or no logger: nobody to tell, so NULL and no crash.
    let name = c"x".as_ptr();
    let guid = std::ffi::CString::new(GUID).unwrap();
    assert!(unsafe {
        fmi2Instantiate(
            name,
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            ptr::null(),
            0,
            0,
        )
    }
    .is_null());
    let no_logger = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    };
    assert!(unsafe {
        fmi2Instantiate(
            name,
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &no_logger,
            0,
            0,
        )
    }
    .is_null());
    let log = Box::default();
    let cb = common::callbacks(Some(&log));
    assert!(unsafe {
        fmi2Instantiate(name, fmi2CoSimulation, ptr::null(), ptr::null(), &cb, 0, 0)
    }
    .is_null());
    assert!(log.lock().unwrap()[0].raw.contains("fmuGUID"));
}

#[test]
fn outputs_are_consistent_right_after_initialization() {
    let f = Fmu::initialized();
    let gear = nominal();
    let sol = gear.solve(40.0 * G, None).unwrap();
    assert_close(f.get(Var::VerticalLoad), 40.0 * G, 1e-15, "verticalLoad");
    assert_close(
        f.get(Var::Deflection),
        sol.state.deflection,
        1e-12,
        "deflection",
    );
    assert_close(f.get(Var::Beta), sol.state.beta, 1e-12, "beta");
    assert_close(f.get(Var::Theta3), sol.state.theta3, 1e-12, "theta3");
    assert_close(f.get(Var::Theta4), sol.state.theta4, 1e-12, "theta4");
    assert_close(
        f.get(Var::SpringForce),
        sol.state.spring_force,
        1e-12,
        "springForce",
    );
    assert_close(
        f.get(Var::Stiffness),
        sol.state.stiffness,
        1e-12,
        "stiffness",
    );
    assert_close(f.get(Var::Capacity), gear.capacity(), 1e-15, "capacity");
    assert!(!f.overloaded());
    // Parameters read back as their start values.
    for v in VARIABLES {
        if let gear_load::vars::Start::Real(x) = v.start {
            assert_eq!(f.get(v.var), x, "{}", v.name);
        }
    }
}

#[test]
fn steps_follow_the_load_and_the_clock() {
    let f = Fmu::initialized();
    let gear = nominal();
    let mut t = 0.0;
    for i in 0..50 {
        let load = 40.0 * i as f64;
        assert_eq!(f.set(Var::Load, load), fmi2OK);
        assert_eq!(f.step(t, 0.01), fmi2OK);
        t += 0.01;
        let sol = gear.solve(40.0 * G + load, None).unwrap();
        assert_close(
            f.get(Var::Deflection),
            sol.state.deflection,
            1e-12,
            "deflection",
        );
        assert_close(f.get(Var::Height), sol.state.height, 1e-12, "height");
    }
    let mut time = 0.0;
    assert_eq!(
        unsafe { fmi2GetRealStatus(f.c, fmi2LastSuccessfulTime, &mut time) },
        fmi2OK
    );
    assert_close(time, t, 1e-12, "time");
}

#[test]
fn non_finite_or_negative_inputs_are_errors_and_outputs_keep_their_values() {
    for (var, value, words) in [
        (Var::Mass, f64::NAN, "mass = NaN"),
        (Var::Load, f64::INFINITY, "load = inf"),
        (Var::Mass, -1.0, "fmi2SetReal: mass = -1 kg is below its minimum 0"),
        (Var::KS, 0.0, "fmi2SetReal: k_s = 0 N/m is below its minimum 2.2250738585072014e-308: it must be positive"),
    ] {
        let f = Fmu::initialized();
        let before = f.get(Var::Deflection);
        assert_eq!(f.set(var, value), fmi2Error, "{words}");
        let m = f.last();
        assert!(m.raw.contains(words), "{} does not say {words}", m.raw);
        assert_eq!(f.get(Var::Deflection), before);
        assert_eq!(f.get(Var::Mass), 40.0);
    }
}

#[test]
fn a_vector_set_is_all_or_nothing() {
    let f = Fmu::initialized();
    let refs = [vr(Var::Load), vr(Var::Mass)];
    assert_eq!(
        unsafe { fmi2SetReal(f.c, refs.as_ptr(), 2, [100.0, f64::NAN].as_ptr()) },
        fmi2Error
    );
    assert_eq!(f.get(Var::Load), 0.0);
}

#[test]
fn overload_holds_the_peak_and_is_told_once_per_episode() {
    let f = Fmu::initialized();
    let gear = nominal();
    let peak = gear.at_capacity();
    assert_eq!(f.set(Var::Load, 2.0 * gear.capacity()), fmi2OK);
    assert_eq!(
        f.step(0.0, 0.1),
        fmi2OK,
        "an overload does not stop a master"
    );
    let log = f.take_log();
    assert_eq!(log.len(), 1, "{log:?}");
    let m = &log[0];
    // Logged as a warning, so hosts that show only warnings show it; the call is fmi2OK.
    assert_eq!((m.status, m.category.as_str()), (fmi2Warning, "logEvents"));
    assert!(m.raw.contains("overload begins"), "{}", m.raw);
    assert!(m.raw.contains("t = 0.1 s"), "{}", m.raw);
    assert!(m.raw.contains("is at or above the capacity"), "{}", m.raw);
    assert!(
        m.raw.contains(&format!("{:.6}", gear.capacity())),
        "{}",
        m.raw
    );
    assert!(f.overloaded());
    assert_close(
        f.get(Var::LoadRatio),
        2.0 + 40.0 * G / gear.capacity(),
        1e-12,
        "loadRatio",
    );
    assert_close(f.get(Var::Alpha), peak.alpha, 1e-12, "alpha at the peak");
    assert_close(
        f.get(Var::SpringLength),
        peak.spring_length,
        1e-12,
        "L at the peak",
    );
    assert!(f.get(Var::VerticalLoad) > gear.capacity());
    // Still overloaded at the next steps: nothing new to say.
    for i in 1..5 {
        assert_eq!(f.step(0.1 * f64::from(i), 0.1), fmi2OK);
    }
    assert!(f.take_log().is_empty(), "one message per episode");
    assert_eq!(f.set(Var::Load, 0.0), fmi2OK);
    assert_eq!(f.step(0.5, 0.1), fmi2OK);
    let log = f.take_log();
    assert_eq!(log.len(), 1, "{log:?}");
    assert_eq!(
        (log[0].status, log[0].category.as_str()),
        (fmi2OK, "logEvents")
    );
    assert!(log[0].raw.contains("overload ends"), "{}", log[0].raw);
    assert!(!f.overloaded());
    assert_eq!(f.step(0.6, 0.1), fmi2OK);
    assert!(f.take_log().is_empty());
    assert_close(
        f.get(Var::Deflection),
        gear.solve(40.0 * G, None).unwrap().state.deflection,
        1e-12,
        "recovered",
    );
}

#[test]
fn warn_on_overload_gives_a_warning_at_every_overloaded_step() {
    let f = Fmu::new();
    assert_eq!(f.set_bool(Var::WarnOnOverload, true), fmi2OK);
    let gear = nominal();
    assert_eq!(f.set(Var::Load, 2.0 * gear.capacity()), fmi2OK);
    assert_eq!(f.init(), fmi2Warning, "overloaded from the start");
    for i in 0..3 {
        assert_eq!(f.step(0.1 * f64::from(i), 0.1), fmi2Warning);
        let m = f.last();
        assert_eq!(
            (m.status, m.category.as_str()),
            (fmi2Warning, "logStatusWarning")
        );
        assert!(m.raw.contains("overloaded: W = "), "{}", m.raw);
    }
    // Tunable: switched off, the episode goes on silently.
    assert_eq!(f.set_bool(Var::WarnOnOverload, false), fmi2OK);
    assert_eq!(f.step(0.3, 0.1), fmi2OK);
    assert!(f.take_log().is_empty());
    assert_eq!(f.set(Var::Load, 0.0), fmi2OK);
    assert_eq!(f.step(0.4, 0.1), fmi2OK);
    assert!(f.last().raw.contains("overload ends"));
    // An output cannot be set.
    assert_eq!(f.set_bool(Var::Overloaded, true), fmi2Error);
    assert!(f.last().raw.contains("overloaded is an output"));
}

#[test]
fn an_overload_at_initialization_is_not_a_failure() {
    let f = Fmu::new();
    assert_eq!(f.set(Var::Load, 4000.0), fmi2OK);
    assert_eq!(f.init(), fmi2OK);
    assert!(f.overloaded());
    let log = f.take_category("logEvents");
    assert_eq!(log.len(), 1, "{log:?}");
    assert!(
        log[0]
            .raw
            .starts_with("fmi2ExitInitializationMode: t = 0 s: overload begins"),
        "{}",
        log[0].raw
    );
}

#[test]
fn a_pull_beyond_full_extension_holds_alpha_90_degrees() {
    let f = Fmu::initialized();
    let gear = nominal();
    assert_eq!(
        f.set(
            Var::Load,
            -40.0 * G + 2.0 * gear.full_extension_load() - 1.0
        ),
        fmi2OK
    );
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    assert!(f.last().raw.contains("full extension"));
    assert!(f.overloaded());
    assert_close(
        f.get(Var::Alpha),
        std::f64::consts::FRAC_PI_2,
        1e-15,
        "alpha",
    );
}

#[test]
fn parameters_are_checked_at_initialization_with_the_bound_named() {
    let f = Fmu::new();
    assert_eq!(f.set(Var::L0, 0.5), fmi2OK);
    assert_eq!(f.init(), fmi2Error);
    let m = f.last();
    assert!(
        m.raw.starts_with("fmi2ExitInitializationMode: L0 = 0.5"),
        "{}",
        m.raw
    );
    assert!(m.raw.contains("b + a/2"), "{}", m.raw);
    let f = Fmu::new();
    assert_eq!(f.set_int(Var::ForceLaw, 3), fmi2Error);
    assert!(f.last().raw.contains("forceLaw = 3"));
}

#[test]
fn fixed_parameters_and_outputs_cannot_be_set_after_initialization() {
    let f = Fmu::initialized();
    assert_eq!(f.set(Var::A, 0.25), fmi2Error);
    assert!(f.last().raw.contains("a is a fixed parameter"));
    let f = Fmu::initialized();
    assert_eq!(f.set(Var::Deflection, 0.0), fmi2Error);
    assert!(f
        .last()
        .raw
        .contains("deflection is an output and cannot be set"));
    let f = Fmu::initialized();
    assert_eq!(f.set(Var::Capacity, 1.0), fmi2Error);
    assert!(f.last().raw.contains("capacity is a calculated parameter"));
    let f = Fmu::initialized();
    assert_eq!(f.set_int(Var::ForceLaw, 2), fmi2Error);
    let f = Fmu::initialized();
    let t = fmi2True;
    assert_eq!(
        unsafe { fmi2SetBoolean(f.c, &vr(Var::Overloaded), 1, &t) },
        fmi2Error
    );
}

#[test]
fn tunable_k_s_rescales_the_gear_during_the_run() {
    let f = Fmu::initialized();
    let c0 = f.get(Var::Capacity);
    assert_eq!(f.set(Var::KS, 2e5), fmi2OK);
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    assert_close(f.get(Var::Capacity), 2.0 * c0, 1e-12, "capacity ∝ k_s");
    let gear = Gear::new(Params {
        k_s: 2e5,
        ..Params::NOMINAL
    })
    .unwrap();
    assert_close(
        f.get(Var::Deflection),
        gear.solve(40.0 * G, None).unwrap().state.deflection,
        1e-12,
        "deflection",
    );
}

#[test]
fn the_layers_call_checks_hold() {
    fmi_testing::check_calls::<gear_load::GearLoad>();
}

#[test]
fn force_law_is_the_integer() {
    let f = Fmu::initialized();
    let mut i = 0;
    assert_eq!(
        unsafe { fmi2GetInteger(f.c, &vr(Var::ForceLaw), 1, &mut i) },
        fmi2OK
    );
    assert_eq!(i, 1);
}

#[test]
fn debug_logging_categories_are_honoured_and_percent_is_escaped() {
    let f = Fmu::initialized();
    assert_eq!(f.set_bool(Var::WarnOnOverload, true), fmi2OK);
    let cats = [c"logStatusWarning".as_ptr()];
    assert_eq!(
        unsafe { fmi2SetDebugLogging(f.c, fmi2False, 1, cats.as_ptr()) },
        fmi2OK
    );
    f.set(Var::Load, 1e6);
    assert_eq!(
        f.step(0.0, 0.1),
        fmi2Warning,
        "the status is still a warning"
    );
    assert!(f.take_log().is_empty(), "but the warning category is off");

    assert_eq!(
        unsafe { fmi2SetDebugLogging(f.c, fmi2True, 0, ptr::null()) },
        fmi2OK
    );
    assert_eq!(f.step(0.1, 0.1), fmi2Warning);
    let log = f.take_log();
    assert!(
        log.iter()
            .any(|m| m.category == "logCalls" && m.raw.starts_with("fmi2DoStep(")),
        "{log:?}"
    );
    assert!(
        log.iter().any(|m| m.category == "logStatusWarning"),
        "{log:?}"
    );
    assert!(f.get(Var::Deflection) > 0.0);
    let log = f.take_log();
    assert!(
        log.iter()
            .any(|m| m.category == "logCalls" && m.raw == "fmi2GetReal"),
        "every call is traced: {log:?}"
    );

    // On for a list: exactly the listed categories.
    let only_calls = [c"logCalls".as_ptr()];
    assert_eq!(
        unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, only_calls.as_ptr()) },
        fmi2OK
    );
    assert_eq!(f.step(0.2, 0.1), fmi2Warning);
    let log = f.take_log();
    assert!(
        !log.is_empty() && log.iter().all(|m| m.category == "logCalls"),
        "{log:?}"
    );

    assert_eq!(
        unsafe { fmi2SetDebugLogging(f.c, fmi2True, 0, ptr::null()) },
        fmi2OK
    );
    f.take_log();
    let odd = [c"100%".as_ptr()];
    assert_eq!(
        unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, odd.as_ptr()) },
        fmi2Warning
    );
    let m = f
        .take_log()
        .into_iter()
        .find(|m| m.status == fmi2Warning)
        .expect("the warning is logged");
    assert!(
        m.raw.contains("\"100%%\""),
        "a literal % is sent as %%: {}",
        m.raw
    );
    assert!(!m.raw.replace("%%", "").contains('%'));
}

#[test]
fn reset_returns_to_the_instantiated_defaults() {
    let f = Fmu::initialized();
    let d0 = f.get(Var::Deflection);
    f.set(Var::Load, 500.0);
    f.set(Var::KS, 3e5);
    f.step(0.0, 0.1);
    assert_ne!(f.get(Var::Deflection), d0);
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
    assert_eq!(f.init(), fmi2OK);
    assert_eq!(f.get(Var::Deflection), d0);
    assert_eq!(f.get(Var::KS), 1e5);
    assert_eq!(f.get(Var::Load), 0.0);
}

#[test]
fn outputs_follow_inputs_set_before_reading_direct_feedthrough() {
    let f = Fmu::initialized();
    f.set(Var::Mass, 80.0);
    assert_close(f.get(Var::VerticalLoad), 80.0 * G, 1e-15, "verticalLoad");
    let gear = nominal();
    assert_close(
        f.get(Var::Deflection),
        gear.solve(80.0 * G, None).unwrap().state.deflection,
        1e-12,
        "deflection",
    );
}

#[test]
fn paper_law_is_selectable_and_halves_the_load() {
    let f = Fmu::new();
    assert_eq!(f.set_int(Var::ForceLaw, 2), fmi2OK);
    assert_eq!(f.init(), fmi2OK);
    let exact = Fmu::initialized();
    assert_close(
        f.get(Var::Capacity),
        0.5 * exact.get(Var::Capacity),
        1e-12,
        "capacity",
    );
}

#[test]
fn instances_are_independent_across_threads() {
    let handles: Vec<_> = (0..4)
        .map(|k| {
            std::thread::spawn(move || {
                let f = Fmu::new();
                let k_s = 1e5 * (1.0 + k as f64);
                f.set(Var::KS, k_s);
                assert_eq!(f.init(), fmi2OK);
                let gear = Gear::new(Params {
                    k_s,
                    ..Params::NOMINAL
                })
                .unwrap();
                for i in 0..200 {
                    let load = (i % 50) as f64 * 20.0;
                    f.set(Var::Load, load);
                    assert_eq!(f.step(i as f64 * 0.01, 0.01), fmi2OK);
                    let want = gear.solve(40.0 * G + load, None).unwrap().state.deflection;
                    assert_close(f.get(Var::Deflection), want, 1e-12, "deflection");
                }
            })
        })
        .collect();
    for h in handles {
        h.join().unwrap();
    }
}

fn me_instance() -> Fmu {
    let f = Fmu::try_new("me", GUID, fmi2ModelExchange)
        .0
        .expect("Model Exchange is declared");
    assert_eq!(f.init(), fmi2OK);
    f
}

fn new_discrete_states(f: &Fmu) -> fmi2Status {
    let mut info: fmi2EventInfo = unsafe { std::mem::zeroed() };
    info.newDiscreteStatesNeeded = fmi2True;
    let s = unsafe { fmi2NewDiscreteStates(f.c, &mut info) };
    assert_eq!(info.newDiscreteStatesNeeded, fmi2False);
    assert_eq!(info.nextEventTimeDefined, fmi2False);
    s
}

fn event_indicators(f: &Fmu) -> [f64; 2] {
    let mut z = [f64::NAN; 2];
    assert!(unsafe { fmi2GetEventIndicators(f.c, z.as_mut_ptr(), 2) } <= fmi2Warning);
    z
}

#[test]
fn model_exchange_runs_the_same_gear_with_overload_as_a_state_event() {
    let f = me_instance();
    let gear = nominal();
    assert_eq!(new_discrete_states(&f), fmi2OK);
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2OK);
    let mut enter = 7;
    let mut terminate = 7;
    for (i, load) in [0.0, 500.0, 1500.0].into_iter().enumerate() {
        assert_eq!(unsafe { fmi2SetTime(f.c, i as f64 * 0.1) }, fmi2OK);
        assert_eq!(f.set(Var::Load, load), fmi2OK);
        let want = gear.solve(40.0 * G + load, None).unwrap().state;
        assert_close(f.get(Var::Deflection), want.deflection, 1e-12, "deflection");
        let z = event_indicators(&f);
        assert_close(z[0], gear.capacity() - 40.0 * G - load, 1e-12, "z0");
        assert!(z[1] > 0.0);
        assert_eq!(
            unsafe { fmi2CompletedIntegratorStep(f.c, 1, &mut enter, &mut terminate) },
            fmi2OK
        );
        assert_eq!((enter, terminate), (fmi2False, fmi2False));
    }
    // No states: nx = 0 works, anything else is refused.
    assert_eq!(
        unsafe { fmi2GetDerivatives(f.c, ptr::null_mut(), 0) },
        fmi2OK
    );
    assert_eq!(
        unsafe { fmi2GetContinuousStates(f.c, ptr::null_mut(), 0) },
        fmi2OK
    );
    // Past the capacity: the indicator changes sign, the discrete output waits for the event.
    f.set(Var::Load, 2.0 * gear.capacity());
    assert!(event_indicators(&f)[0] < 0.0);
    assert!(
        !f.overloaded(),
        "a discrete output changes only at an event"
    );
    assert_eq!(unsafe { fmi2EnterEventMode(f.c) }, fmi2OK);
    new_discrete_states(&f);
    assert!(f.overloaded());
    assert_eq!(
        f.step(0.0, 0.1),
        fmi2Error,
        "fmi2DoStep is Co-Simulation only"
    );
    assert!(f.last().raw.contains("other interface"));
}

#[test]
fn model_exchange_refuses_states_and_wrong_indicator_counts() {
    let f = me_instance();
    let mut x = [0.0; 1];
    assert_eq!(
        unsafe { fmi2GetDerivatives(f.c, x.as_mut_ptr(), 1) },
        fmi2Error
    );
    assert!(f.last().raw.contains("no continuous states"));
    let f = me_instance();
    assert_eq!(
        unsafe { fmi2GetEventIndicators(f.c, x.as_mut_ptr(), 1) },
        fmi2Error
    );
    assert!(f.last().raw.contains("2 event indicators"));
    let f = me_instance();
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2OK);
    assert_eq!(
        unsafe { fmi2NewDiscreteStates(f.c, ptr::null_mut()) },
        fmi2Error
    );
    assert!(f
        .last()
        .raw
        .contains("illegal call sequence in state ContinuousTimeMode"));
    let f = me_instance();
    assert_eq!(unsafe { fmi2SetTime(f.c, f64::NAN) }, fmi2Error);
    let f = me_instance();
    assert_eq!(unsafe { fmi2Terminate(f.c) }, fmi2OK);
}

#[test]
fn a_load_exactly_at_capacity_is_the_limit_in_both_interfaces() {
    let gear = nominal();
    let exactly = gear.capacity() - 40.0 * G;
    assert_eq!(
        40.0 * G + exactly,
        gear.capacity(),
        "the test needs W == capacity to the bit"
    );
    let f = Fmu::initialized();
    f.set(Var::Load, exactly);
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    assert!(f.overloaded());
    assert_close(
        f.get(Var::Alpha),
        gear.alpha_peak(),
        1e-12,
        "alpha at the peak",
    );
    // Model Exchange: z0 = 0 is the overloaded side of the indicator, at the event.
    let me = me_instance();
    new_discrete_states(&me);
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(me.c) }, fmi2OK);
    me.set(Var::Load, exactly);
    assert_eq!(event_indicators(&me)[0], 0.0);
    assert_eq!(unsafe { fmi2EnterEventMode(me.c) }, fmi2OK);
    new_discrete_states(&me);
    assert!(me.overloaded());
}
