//! FMU states through the C API: a rolled-back step repeats exactly, serialized
//! states restore in another instance, and bytes whose payload breaks a rule
//! are refused with the rule, even with a valid checksum.
mod common;

use common::{rig_with, set_force_rate, set_states, states, Fmu};
use drop_rig::export::*;
use drop_rig::types::*;
use drop_rig::vars::{Var, GUID};

const READ: [Var; 7] = [
    Var::Z,
    Var::V,
    Var::GearForce,
    Var::Stroke,
    Var::StrokeRate,
    Var::LoadFactor,
    Var::Energy,
];

fn values(f: &Fmu) -> Vec<f64> {
    READ.iter().map(|&v| f.get(v)).collect()
}

/// A few steps under a force with a slope, then `n` more; returns the values after each.
fn run(f: &Fmu, t0: f64, n: u32) -> Vec<Vec<f64>> {
    (0..n)
        .map(|k| {
            assert_eq!(f.step(t0 + f64::from(k) * 1e-3, 1e-3), fmi2OK);
            values(f)
        })
        .collect()
}

#[test]
fn a_rolled_back_run_repeats_exactly() {
    let f = rig_with(&[(Var::DropHeight, 0.01)]);
    assert_eq!(f.set(Var::GearForce, 300.0), fmi2OK);
    assert_eq!(set_force_rate(&f, 4000.0), fmi2OK);
    run(&f, 0.0, 5);
    let saved = f.get_state();
    let first = run(&f, 5e-3, 20);
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, saved) }, fmi2OK);
    assert_eq!(
        f.get(Var::GearForce),
        300.0 + 4000.0 * 5e-3,
        "the input and its slope too"
    );
    let again = run(&f, 5e-3, 20);
    assert_eq!(first, again, "bit for bit, with the clock rolled back");
    f.free_state(saved);
}

#[test]
fn serialized_states_restore_in_another_instance() {
    let a = rig_with(&[
        (Var::Mass, 55.0),
        (Var::LiftFactor, 0.3),
        (Var::SinkSpeed, 1.7),
    ]);
    assert_eq!(a.set(Var::GearForce, 900.0), fmi2OK);
    assert_eq!(set_force_rate(&a, -2500.0), fmi2OK);
    run(&a, 0.0, 7);
    let s = a.get_state();
    let bytes = a.serialize_state(s);
    let b = Fmu::new();
    let (status, restored) = b.deserialize_state(&bytes);
    assert_eq!(status, fmi2OK, "{:?}", b.take_log());
    assert_eq!(unsafe { fmi2SetFMUstate(b.c, restored) }, fmi2OK);
    assert_eq!(values(&b), values(&a));
    for var in [Var::Mass, Var::LiftFactor, Var::SinkSpeed] {
        assert_eq!(b.get(var), a.get(var), "{var:?}");
    }
    assert_eq!(run(&b, 7e-3, 10), run(&a, 7e-3, 10), "the same future");
    a.free_state(s);
    b.free_state(restored);
}

#[test]
fn model_exchange_states_round_trip() {
    let f = Fmu::try_new("me", GUID, fmi2ModelExchange).0.unwrap();
    assert_eq!(f.init(), fmi2OK);
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2OK);
    assert_eq!(set_states(&f, [-0.02, 0.6]), fmi2OK);
    let saved = f.get_state();
    let bytes = f.serialize_state(saved);
    f.free_state(saved);
    assert_eq!(set_states(&f, [0.5, 0.5]), fmi2OK);
    let (status, restored) = f.deserialize_state(&bytes);
    assert_eq!(status, fmi2OK);
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, restored) }, fmi2OK);
    assert_eq!(states(&f), [-0.02, 0.6]);
    // A Model Exchange state means nothing to a Co-Simulation instance.
    let cs = Fmu::initialized();
    let (status, other) = cs.deserialize_state(&bytes);
    assert_eq!(status, fmi2OK, "the bytes are sound");
    assert_eq!(unsafe { fmi2SetFMUstate(cs.c, other) }, fmi2Error);
    assert!(cs.last().raw.contains("Model Exchange instance"));
    f.free_state(restored);
    cs.free_state(other);
}

/// Overwrites payload field `field` (0 mass, 1 g, 2 liftFactor, 3 sinkSpeed, 4 dropHeight,
/// 5 gearForce, 6 wheelMass, 7 tyreStiffness, 8 tyreDamping, 9 z, 10 v, 11 zWheel, 12 vWheel,
/// 13 d(gearForce)/dt: all the layer's) and re-seals the frame's checksum, as a
/// forger would.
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
    let same = forge(&bytes, 0, 40.0);
    assert_eq!(same, bytes);
    let cases = [
        (0, -1.0, "mass = -1 kg is below its minimum 2.2250738585072014e-308: it must be positive"),
        (4, -0.5, "dropHeight = -0.5 m is below its minimum 0"),
        (9, f64::NAN, "the serialized x[0] = NaN is not finite"),
        (
            13,
            f64::INFINITY,
            "the serialized d(gearForce)/dt is refused: the derivative of gearForce = inf is not a finite number",
        ),
        (10, 1e200, "energy = inf, not a finite number"),
        (
            6,
            -1.0,
            "wheelMass = -1 kg is below its minimum 0",
        ),
        (12, f64::NAN, "the serialized x[3] = NaN is not finite"),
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
    newer[10] = 4;
    let g = Fmu::initialized();
    assert_eq!(g.deserialize_state(&newer).0, fmi2Error);
    assert!(g.last().raw.contains("version 3.4 is not supported"));
    f.free_state(s);
}

/// Round trips in both interfaces; corrupt, truncated, foreign, empty and forged bytes.
#[test]
fn the_layers_fmu_state_checks_hold() {
    fmi_testing::check_fmu_states::<drop_rig::DropTestRig>();
}
