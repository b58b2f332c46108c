//! FMU states through the C API: a rolled-back step repeats exactly, serialized
//! states restore in another instance, and bytes whose payload breaks a rule
//! are refused with the rule, even with a valid checksum.
mod common;

use common::{set_rate, set_states, states, wheel_with, Fmu};
use landing_wheel::export::*;
use landing_wheel::types::*;
use landing_wheel::vars::{Var, GUID};

const READ: [Var; 8] = [
    Var::Omega,
    Var::Impulse,
    Var::VerticalLoad,
    Var::ForwardSpeed,
    Var::DragForce,
    Var::SideForce,
    Var::Slip,
    Var::DragImpulse,
];

fn values(f: &Fmu) -> Vec<f64> {
    READ.iter().map(|&v| f.get(v)).collect()
}

/// `n` steps of 2 ms from `t0`; returns the values after each.
fn run(f: &Fmu, t0: f64, n: u32) -> Vec<Vec<f64>> {
    (0..n)
        .map(|k| {
            assert_eq!(f.step(t0 + f64::from(k) * 2e-3, 2e-3), fmi2OK);
            values(f)
        })
        .collect()
}

#[test]
fn a_rolled_back_spin_up_repeats_exactly() {
    let f = wheel_with(&[(Var::BearingDamping, 1e-4), (Var::SideSpeed, 0.7)]);
    assert_eq!(set_rate(&f, Var::VerticalLoad, 3000.0), fmi2OK);
    assert_eq!(set_rate(&f, Var::ForwardSpeed, -5.0), fmi2OK);
    run(&f, 0.0, 5);
    let saved = f.get_state();
    let first = run(&f, 1e-2, 20);
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, saved) }, fmi2OK);
    assert_eq!(
        f.get(Var::VerticalLoad),
        196.2 + 3000.0 * 1e-2,
        "the input and its slope too"
    );
    let again = run(&f, 1e-2, 20);
    assert_eq!(first, again, "bit for bit, with the clock rolled back");
    f.free_state(saved);
}

#[test]
fn serialized_states_restore_in_another_instance() {
    let a = wheel_with(&[
        (Var::Inertia, 6e-3),
        (Var::InitialSpin, 40.0),
        (Var::VerticalLoad, 350.0),
        (Var::ForwardSpeed, 28.0),
    ]);
    assert_eq!(set_rate(&a, Var::SideSpeed, 2.0), fmi2OK);
    run(&a, 0.0, 7);
    let s = a.get_state();
    let bytes = a.serialize_state(s);
    let b = Fmu::new();
    let (status, restored) = b.deserialize_state(&bytes);
    assert_eq!(status, fmi2OK, "{:?}", b.take_log());
    assert_eq!(unsafe { fmi2SetFMUstate(b.c, restored) }, fmi2OK);
    assert_eq!(values(&b), values(&a));
    for var in [Var::Inertia, Var::InitialSpin] {
        assert_eq!(b.get(var), a.get(var), "{var:?}");
    }
    assert_eq!(run(&b, 14e-3, 10), run(&a, 14e-3, 10), "the same future");
    a.free_state(s);
    b.free_state(restored);
}

#[test]
fn model_exchange_states_round_trip() {
    let f = Fmu::try_new("me", GUID, fmi2ModelExchange).0.unwrap();
    assert_eq!(f.init(), fmi2OK);
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2OK);
    assert_eq!(set_states(&f, [120.0, -2.5]), fmi2OK);
    let saved = f.get_state();
    let bytes = f.serialize_state(saved);
    f.free_state(saved);
    assert_eq!(set_states(&f, [5.0, 0.0]), fmi2OK);
    let (status, restored) = f.deserialize_state(&bytes);
    assert_eq!(status, fmi2OK);
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, restored) }, fmi2OK);
    assert_eq!(states(&f), [120.0, -2.5]);
    // A Model Exchange state means nothing to a Co-Simulation instance.
    let cs = Fmu::initialized();
    let (status, other) = cs.deserialize_state(&bytes);
    assert_eq!(status, fmi2OK, "the bytes are sound");
    assert_eq!(unsafe { fmi2SetFMUstate(cs.c, other) }, fmi2Error);
    assert!(cs.last().raw.contains("Model Exchange instance"));
    f.free_state(restored);
    cs.free_state(other);
}

/// Overwrites payload field `field` (0 inertia, 1 rollingRadius, 2 frictionMax,
/// 3 slipStiffness, 4 corneringStiffness, 5 slipSpeedFloor, 6 bearingDamping,
/// 7 initialSpin, 8 verticalLoad, 9 forwardSpeed, 10 sideSpeed, 11 omega, 12 impulse,
/// 13-15 the inputs' derivatives: all the layer's) and re-seals the frame's checksum,
/// as a forger would.
fn forge(bytes: &[u8], field: usize, value: f64) -> Vec<u8> {
    let at = fmi2::fmustate::HEADER + 8 * field;
    fmi_testing::forged(bytes, |b| {
        b[at..at + 8].copy_from_slice(&value.to_le_bytes())
    })
}

#[test]
fn a_payload_that_breaks_a_rule_is_refused_with_the_rule() {
    let f = Fmu::initialized();
    let s = f.get_state();
    let bytes = f.serialize_state(s);
    // The forge itself is sound: an untouched field gives back an accepted state.
    assert_eq!(forge(&bytes, 0, 4e-3), bytes);
    let cases = [
        (0, -1.0, "inertia = -1 kg.m2 is below its minimum 2.2250738585072014e-308: it must be positive"),
        (
            6,
            -0.5,
            "bearingDamping = -0.5 N.m.s/rad is below its minimum 0",
        ),
        (7, -3.0, "initialSpin = -3 rad/s is below its minimum 0"),
        (11, f64::NAN, "the serialized x[0] = NaN is not finite"),
        (12, f64::INFINITY, "the serialized x[1] = inf is not finite"),
        (
            13,
            f64::INFINITY,
            "the serialized d(verticalLoad)/dt is refused: the derivative of verticalLoad = inf is not a finite number",
        ),
        // Finite alone, but the spin's derivative overflows: 1e308 N on the 0.1 m wheel.
        (
            8,
            1e308,
            "verticalLoad = 1e308 is out of range: it would make der(omega) = inf",
        ),
    ];
    for (field, value, words) in cases {
        let g = Fmu::initialized();
        let (status, out) = g.deserialize_state(&forge(&bytes, field, value));
        assert_eq!(status, fmi2Error, "field {field} = {value}");
        assert!(out.is_null());
        let m = g.last();
        assert!(m.raw.contains(words), "{words}: {}", m.raw);
    }
    // Another payload version: refused before any value is read.
    let mut newer = bytes.clone();
    newer[10] = 2;
    let g = Fmu::initialized();
    assert_eq!(g.deserialize_state(&newer).0, fmi2Error);
    assert!(
        g.last().raw.contains("is not supported"),
        "{}",
        g.last().raw
    );
    f.free_state(s);
}

/// Round trips in both interfaces; corrupt, truncated, foreign, empty and forged bytes.
#[test]
fn the_layers_fmu_state_checks_hold() {
    fmi_testing::check_fmu_states::<landing_wheel::LandingWheel>();
}
