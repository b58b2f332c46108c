//! The exported C functions called in-process, as a host calls them: the
//! instantiation, the initial values of the coupling signals, the parameter
//! checks and their messages, and the outputs against formulas written here.
mod common;

use common::{close, rig_with, Fmu};
use drop_rig::export::*;
use drop_rig::types::*;
use drop_rig::vars::{Start, Var, GUID, VARIABLES};

#[test]
fn instantiate_refuses_what_it_cannot_run_and_says_why() {
    fmi_testing::check_instantiation::<drop_rig::DropTestRig>();
}

#[test]
fn the_defaults_are_the_nominal_drop_at_touchdown() {
    let f = Fmu::initialized();
    for v in VARIABLES {
        if let Start::Real(x) = v.start {
            assert_eq!(f.get(v.var), x, "{}", v.name);
        }
    }
    assert_eq!(
        (
            f.get(Var::Mass),
            f.get(Var::SinkSpeed),
            f.get(Var::DropHeight)
        ),
        (40.0, 2.0, 0.0)
    );
    assert_eq!(f.get(Var::Stroke), 0.0);
    assert_eq!(f.get(Var::StrokeRate), 2.0);
    assert_eq!(f.get(Var::Energy), 0.5 * 40.0 * 4.0);
}

/// The gear FMU reads stroke and strokeRate from the first communication point on, and
/// OMSimulator already in initialization mode: they must be z(0) = dropHeight and
/// v(0) = -sinkSpeed there, after parameters set before or inside initialization mode.
#[test]
fn the_coupling_signals_start_right_in_initialization_mode_and_after() {
    let f = Fmu::new();
    assert_eq!(f.set(Var::DropHeight, 0.05), fmi2OK);
    unsafe {
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), fmi2OK);
    }
    assert_eq!(f.get(Var::Stroke), -0.05);
    assert_eq!(f.get(Var::StrokeRate), 2.0);
    // A parameter set inside initialization mode moves the initial state with it.
    assert_eq!(f.set(Var::SinkSpeed, 3.5), fmi2OK);
    assert_eq!(f.set(Var::DropHeight, 0.02), fmi2OK);
    assert_eq!(
        (f.get(Var::Z), f.get(Var::V)),
        (0.02, -3.5),
        "z(0) = dropHeight, v(0) = -sinkSpeed"
    );
    assert_eq!(f.get(Var::Stroke), -0.02);
    assert_eq!(f.get(Var::StrokeRate), 3.5);
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, fmi2OK);
    assert_eq!(f.get(Var::Stroke), -0.02);
    assert_eq!(f.get(Var::StrokeRate), 3.5);
    // The gear force does not feed through to the coupling signals.
    assert_eq!(f.set(Var::GearForce, 5000.0), fmi2OK);
    assert_eq!(f.get(Var::Stroke), -0.02);
    assert_eq!(f.get(Var::StrokeRate), 3.5);

    // Model Exchange: the states an integrator starts from.
    let f = Fmu::try_new("me", GUID, fmi2ModelExchange).0.unwrap();
    assert_eq!(f.set(Var::DropHeight, 0.1), fmi2OK);
    assert_eq!(f.set(Var::SinkSpeed, 1.0), fmi2OK);
    unsafe {
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), fmi2OK);
    }
    assert_eq!(common::states(&f), [0.1, -1.0]);
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, fmi2OK);
    assert_eq!(common::states(&f), [0.1, -1.0]);
    assert_eq!(f.get(Var::Stroke), -0.1);
}

#[test]
fn invalid_parameters_are_refused_with_the_rule_and_change_nothing() {
    let cases: [(Var, f64, &str); 8] = [
        (
            Var::Mass,
            0.0,
            "mass = 0 kg is below its minimum 2.2250738585072014e-308: it must be positive",
        ),
        (
            Var::Mass,
            -40.0,
            "mass = -40 kg is below its minimum 2.2250738585072014e-308: it must be positive",
        ),
        (
            Var::G,
            0.0,
            "g = 0 m/s2 is below its minimum 2.2250738585072014e-308: it must be positive",
        ),
        (
            Var::DropHeight,
            -0.1,
            "dropHeight = -0.1 m is below its minimum 0",
        ),
        (
            Var::SinkSpeed,
            f64::NAN,
            "sinkSpeed = NaN is not a finite number",
        ),
        (
            Var::LiftFactor,
            f64::INFINITY,
            "liftFactor = inf is not a finite number",
        ),
        (
            Var::GearForce,
            f64::NAN,
            "gearForce = NaN is not a finite number",
        ),
        (Var::Stroke, 0.1, "stroke is an output and cannot be set"),
    ];
    for (var, value, words) in cases {
        let f = Fmu::new();
        assert_eq!(f.set(var, value), fmi2Error, "{var:?} = {value}");
        let m = f.last();
        assert!(m.raw.contains(words), "{words}: {}", m.raw);
        assert_eq!(m.category, "logStatusError");
    }
    // Refused: the value before stays (readable in the Error state).
    let f = Fmu::initialized();
    assert_eq!(f.set(Var::GearForce, 100.0), fmi2OK);
    assert_eq!(f.set(Var::GearForce, f64::NAN), fmi2Error);
    assert_eq!(f.get(Var::GearForce), 100.0);
}

#[test]
fn values_whose_outputs_would_overflow_are_refused() {
    // Legal one by one, but gearForce / (m g) overflows: no infinity ever reaches the host.
    let f = rig_with(&[(Var::Mass, 1e-300)]);
    assert_eq!(f.set(Var::GearForce, 1e300), fmi2Error);
    let m = f.last();
    assert!(
        m.raw.contains("gearForce = 1e300 is out of range") && m.raw.contains("inf"),
        "{}",
        m.raw
    );
    assert_eq!(f.get(Var::GearForce), 0.0);
    let f = Fmu::new();
    assert_eq!(
        f.set(Var::Mass, 1e308),
        fmi2Error,
        "the energy m v0^2/2 overflows"
    );
    assert!(f.last().raw.contains("energy"));
}

#[test]
fn fixed_parameters_are_refused_after_initialization() {
    for var in [
        Var::Mass,
        Var::G,
        Var::LiftFactor,
        Var::SinkSpeed,
        Var::DropHeight,
    ] {
        let f = Fmu::initialized();
        assert_eq!(f.set(var, 1.0), fmi2Error, "{var:?}");
        assert!(f.last().raw.contains("is a fixed parameter"), "{var:?}");
    }
    let f = Fmu::initialized();
    assert_eq!(f.set(Var::Z, 1.0), fmi2Error);
    assert!(f
        .last()
        .raw
        .contains("z is a local variable and cannot be set"));
}

#[test]
fn load_factor_and_energy_follow_their_definitions() {
    let (m, g, lambda, v0, d) = (12.0, 9.5, 0.25, 3.0, 0.04);
    let f = rig_with(&[
        (Var::Mass, m),
        (Var::G, g),
        (Var::LiftFactor, lambda),
        (Var::SinkSpeed, v0),
        (Var::DropHeight, d),
    ]);
    for force in [0.0, 150.0, -20.0, 4321.0] {
        assert_eq!(f.set(Var::GearForce, force), fmi2OK);
        assert!(close(f.get(Var::LoadFactor), force / (m * g), 1e-15));
        assert!(close(
            f.get(Var::Energy),
            0.5 * m * v0 * v0 + m * g * (1.0 - lambda) * d,
            1e-15
        ));
    }
    // After a step: the energy at the new state, computed here from z and v as read.
    assert_eq!(f.step(0.0, 0.01), fmi2OK);
    let (z, v) = (f.get(Var::Z), f.get(Var::V));
    assert!(close(
        f.get(Var::Energy),
        0.5 * m * v * v + m * g * (1.0 - lambda) * z,
        1e-15
    ));
    assert_eq!(f.get(Var::Stroke), -z);
    assert_eq!(f.get(Var::StrokeRate), -v);
}

#[test]
fn a_step_that_overflows_is_refused_and_keeps_the_states() {
    let f = rig_with(&[(Var::Mass, 1e-3)]);
    assert_eq!(f.set(Var::GearForce, 1e300), fmi2OK, "finite on its own");
    let z = f.get(Var::Z);
    assert_eq!(f.step(0.0, 0.1), fmi2Error);
    let m = f.last();
    assert!(m.raw.contains("overflows"), "{}", m.raw);
    assert_eq!(f.get(Var::Z), z, "states unchanged");
    assert!(f.get(Var::Energy).is_finite());
}

/// fmi2DoStep's arguments and variable steps, states, NULL and foreign instances,
/// value references, status queries, debug logging: the layer's, for this FMU.
#[test]
fn the_layers_call_checks_hold() {
    fmi_testing::check_calls::<drop_rig::DropTestRig>();
}
