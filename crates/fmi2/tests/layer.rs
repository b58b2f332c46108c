//! The layer's behaviour on its test model, through the exported symbols: the
//! state machine, conditions told once per episode, continuous states, the
//! FMU-state frame, the panic guard.
mod mock;

use fmi2::types::*;
use fmi_testing::Fmu;
use mock::export::*;
use mock::{Mock, Var};
use std::ptr;

type F = Fmu<Mock>;

fn vr(var: Var) -> u32 {
    use fmi2::vars::Variable;
    var.info().vr
}

#[test]
fn the_generated_table_of_the_mock_is_sound() {
    fmi_testing::check_variable_table::<Var>();
}

#[test]
fn calls_out_of_their_states_are_refused_with_the_state_named() {
    let f = F::new();
    assert_eq!(f.step(0.0, 0.1), fmi2Error);
    assert!(f
        .last()
        .raw
        .contains("fmi2DoStep: illegal call sequence in state Instantiated"));
    let f = F::initialized();
    assert_eq!(unsafe { fmi2SetTime(f.c, 1.0) }, fmi2Error);
    assert!(f.last().raw.contains("belongs to the other interface"));
    assert_eq!(
        unsafe { fmi2CancelStep(f.c) },
        fmi2Error,
        "in the Error state now"
    );
    let f = F::initialized();
    assert_eq!(unsafe { fmi2CancelStep(f.c) }, fmi2Error);
    assert!(f.last().raw.contains("fmi2DoStep is synchronous"));
    // An error moves to the Error state: outputs readable, steps refused, reset works.
    assert_eq!(f.get(Var::Y), 0.0);
    assert_eq!(f.step(0.0, 0.1), fmi2Error);
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
    assert_eq!(f.init(), fmi2OK);
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
}

#[test]
fn a_fixed_parameter_is_refused_after_initialization_and_a_tunable_one_is_not() {
    let f = F::initialized();
    assert_eq!(f.set_int(Var::Mode, 2), fmi2Error);
    assert!(f.last().raw.contains("mode is a fixed parameter"));
    let f = F::initialized();
    assert_eq!(f.set(Var::K, 3.0), fmi2OK);
    assert_eq!(f.set(Var::Y, 3.0), fmi2Error);
    assert!(f.last().raw.contains("y is an output and cannot be set"));
}

#[test]
fn a_condition_is_told_once_where_it_begins_and_once_where_it_ends() {
    let f = F::initialized();
    f.set(Var::U, 1.0); // y = 2 u + x = 2
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    let log = f.take_log();
    assert_eq!(log.len(), 1, "{log:?}");
    assert_eq!(
        (log[0].status, log[0].category.as_str()),
        (fmi2Warning, "logEvents")
    );
    assert!(
        log[0].raw.starts_with("fmi2DoStep: t = 0.1 s: high begins"),
        "{}",
        log[0].raw
    );
    for i in 1..5 {
        assert_eq!(f.step(0.1 * f64::from(i), 0.1), fmi2OK);
    }
    assert!(f.take_log().is_empty(), "nothing new while it holds");
    f.set(Var::U, -1.0);
    assert_eq!(f.step(0.5, 0.1), fmi2OK);
    let log = f.take_log();
    assert_eq!(log.len(), 1, "{log:?}");
    assert_eq!(
        (log[0].status, log[0].category.as_str()),
        (fmi2OK, "logEvents")
    );
    assert!(log[0].raw.contains("high ends"), "{}", log[0].raw);
}

#[test]
fn a_model_that_asks_for_warnings_gets_them_at_every_reporting_call() {
    let f = F::new();
    f.set_bool(Var::Loud, true);
    f.set(Var::U, 1.0);
    assert_eq!(f.init(), fmi2Warning);
    for i in 0..3 {
        assert_eq!(f.step(0.1 * f64::from(i), 0.1), fmi2Warning);
        let m = f.last();
        assert_eq!(
            (m.status, m.category.as_str()),
            (fmi2Warning, "logStatusWarning")
        );
    }
}

#[test]
fn model_exchange_latches_conditions_between_events_and_reports_at_them() {
    let f = F::model_exchange();
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2OK);
    f.set(Var::U, 1.0);
    let mut z = [f64::NAN];
    assert_eq!(
        unsafe { fmi2GetEventIndicators(f.c, z.as_mut_ptr(), 1) },
        fmi2OK
    );
    assert_eq!(z[0], -1.0, "y = 2 is past the indicator's zero");
    assert!(
        !f.boolean(Var::High),
        "continuous-time mode: the flag waits for the event"
    );
    assert!(f.take_log().is_empty());
    assert_eq!(unsafe { fmi2EnterEventMode(f.c) }, fmi2OK);
    assert!(
        !f.boolean(Var::High),
        "event mode: the flag waits for fmi2NewDiscreteStates"
    );
    let mut info: fmi2EventInfo = unsafe { std::mem::zeroed() };
    assert_eq!(unsafe { fmi2NewDiscreteStates(f.c, &mut info) }, fmi2OK);
    assert!(f.boolean(Var::High));
    assert!(f.last().raw.contains("high begins"));
    // The state: x' = u - x, set and read back.
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2OK);
    assert_eq!(
        unsafe { fmi2SetContinuousStates(f.c, [0.25].as_ptr(), 1) },
        fmi2OK
    );
    let (mut x, mut dx, mut nominal) = ([0.0], [0.0], [0.0]);
    unsafe {
        assert_eq!(fmi2GetContinuousStates(f.c, x.as_mut_ptr(), 1), fmi2OK);
        assert_eq!(fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 1), fmi2OK);
        assert_eq!(
            fmi2GetNominalsOfContinuousStates(f.c, nominal.as_mut_ptr(), 1),
            fmi2OK
        );
    }
    assert_eq!((x[0], dx[0], nominal[0]), (0.25, 0.75, 1.0));
    assert_eq!(f.get(Var::Y), 2.25);
    assert_eq!(
        unsafe { fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 2) },
        fmi2Error
    );
    assert!(f
        .last()
        .raw
        .contains("nx = 2, but this model has 1 continuous states"));
    assert_eq!(
        unsafe { fmi2SetContinuousStates(f.c, [f64::NAN].as_ptr(), 1) },
        fmi2Error
    );
}

#[test]
fn co_simulation_steps_the_state_with_the_models_integrator() {
    let f = F::initialized();
    f.set(Var::U, 0.5);
    assert_eq!(f.step(0.0, 1.0), fmi2OK);
    let x = 0.5 * (1.0 - (-1.0f64).exp());
    assert!((f.get(Var::X) - x).abs() < 1e-15);
    assert!((f.get(Var::Y) - (1.0 + x)).abs() < 1e-15);
}

#[test]
fn fmu_states_round_trip_in_every_mode_and_refuse_the_other_interface() {
    let cs = F::initialized();
    cs.set(Var::U, 1.0);
    assert_eq!(cs.step(0.0, 0.5), fmi2OK);
    let me = F::model_exchange();
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(me.c) }, fmi2OK);
    for (f, ours, theirs) in [
        (&cs, "Co-Simulation", "Model Exchange"),
        (&me, "Model Exchange", "Co-Simulation"),
    ] {
        let s = f.get_state();
        let bytes = f.serialize_state(s);
        let mut back = ptr::null_mut();
        assert_eq!(
            unsafe { fmi2DeSerializeFMUstate(f.c, bytes.as_ptr().cast(), bytes.len(), &mut back) },
            fmi2OK,
            "{:?}",
            f.take_log()
        );
        assert_eq!(f.serialize_state(back), bytes);
        assert_eq!(unsafe { fmi2SetFMUstate(f.c, back) }, fmi2OK);
        let other = if ours == "Model Exchange" {
            F::initialized()
        } else {
            F::model_exchange()
        };
        assert_eq!(unsafe { fmi2SetFMUstate(other.c, back) }, fmi2Error);
        let m = other.last();
        assert!(
            m.raw.contains(&format!(
                "taken from a {ours} instance; this instance is {theirs}"
            )),
            "{}",
            m.raw
        );
        for mut p in [s, back] {
            unsafe { fmi2FreeFMUstate(f.c, &mut p) };
        }
    }
    // Restored into continuous-time mode, the instance takes continuous-time calls.
    assert_eq!(unsafe { fmi2SetTime(me.c, 0.5) }, fmi2OK);
}

#[test]
fn every_bit_flip_and_truncation_of_a_serialized_state_is_refused() {
    let f = F::initialized();
    let s = f.get_state();
    let bytes = f.serialize_state(s);
    for i in 0..bytes.len() {
        for bit in 0..8 {
            let mut b = bytes.clone();
            b[i] ^= 1 << bit;
            let mut out = ptr::null_mut();
            let g = F::initialized();
            assert_eq!(
                unsafe { fmi2DeSerializeFMUstate(g.c, b.as_ptr().cast(), b.len(), &mut out) },
                fmi2Error,
                "flip of bit {bit} in byte {i} accepted"
            );
        }
    }
    for n in 0..bytes.len() {
        let mut out = ptr::null_mut();
        let g = F::initialized();
        assert_eq!(
            unsafe { fmi2DeSerializeFMUstate(g.c, bytes.as_ptr().cast(), n, &mut out) },
            fmi2Error,
            "truncation to {n} accepted"
        );
    }
    let mut p = s;
    unsafe { fmi2FreeFMUstate(f.c, &mut p) };
}

#[test]
fn a_panic_is_caught_reported_as_fatal_and_the_instance_refuses_further_work() {
    let f = F::initialized();
    assert_eq!(f.set(Var::U, 13.0), fmi2OK);
    let mut y = 0.0;
    assert_eq!(
        unsafe { fmi2GetReal(f.c, &vr(Var::Y), 1, &mut y) },
        fmi2Fatal
    );
    let m = f.last();
    assert_eq!(m.status, fmi2Fatal);
    assert!(
        m.raw.contains("internal error") && m.raw.contains("100%%"),
        "{}",
        m.raw
    );
    assert_eq!(f.step(0.0, 0.1), fmi2Error);
    assert!(f
        .last()
        .raw
        .contains("illegal call sequence in state Fatal"));
}

#[test]
fn instantiation_refuses_a_wrong_guid_type_or_name_with_the_reason() {
    fmi_testing::check_instantiation::<Mock>();
}

#[test]
fn fmu_states_round_trip_and_refuse_what_the_setters_refuse() {
    fmi_testing::check_fmu_states::<Mock>();
}

#[test]
fn the_call_checks_hold() {
    fmi_testing::check_calls::<Mock>();
}
