//! FMU states through the C API: roll back, serialize, restore in another instance, and refuse
//! bytes that are not a state this FMU could have reached, even with a valid checksum.
mod common;

use common::{flags, Fmu, Shape};
use fmi_testing::{hidden_offset, state_offset};
use gear_stroke::export::*;
use gear_stroke::types::*;
use gear_stroke::vars::Var;

const OUTPUTS: [Var; 11] = [
    Var::Force,
    Var::Stiffness,
    Var::Damping,
    Var::Alpha,
    Var::Beta,
    Var::Theta3,
    Var::Theta4,
    Var::Height,
    Var::SpringLength,
    Var::SpringForce,
    Var::DamperForce,
];

/// `bytes` with the f64 at byte `at` replaced, and the checksum made valid again: bytes a
/// master could not have produced through the API, but whose frame is sound.
fn forged(bytes: &[u8], at: usize, value: f64) -> Vec<u8> {
    fmi_testing::forged(bytes, |b| {
        b[at..at + 8].copy_from_slice(&value.to_le_bytes())
    })
}

#[test]
fn a_rolled_back_step_is_repeated_exactly() {
    let f = Shape {
        c_d: 1000.0,
        ..Shape::NOMINAL
    }
    .cs();
    f.set(Var::Stroke, 0.1);
    f.set(Var::StrokeRate, 0.5);
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    f.take_log();
    let saved = f.get_state();
    let before: Vec<f64> = OUTPUTS.iter().map(|&v| f.get(v)).collect();
    f.set(Var::Stroke, 0.3);
    assert_eq!(f.step(0.1, 0.1), fmi2OK);
    assert!(f.last().raw.contains("snap-through begins"));
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, saved) }, fmi2OK);
    let after: Vec<f64> = OUTPUTS.iter().map(|&v| f.get(v)).collect();
    assert_eq!(after, before);
    assert_eq!(flags(&f), [true, false, false]);
    assert_eq!(f.step(0.1, 0.1), fmi2OK, "the clock is rolled back too");
    assert!(
        f.take_log().is_empty(),
        "the host heard of contact before the save"
    );
    // The snap-through is told again when the rolled-back run reaches it again.
    f.set(Var::Stroke, 0.3);
    assert_eq!(f.step(0.2, 0.1), fmi2OK);
    assert!(f.last().raw.contains("snap-through begins"));
    f.free_state(saved);
}

#[test]
fn serialized_states_restore_in_another_instance_byte_for_byte() {
    let shape = Shape {
        c_d: 2500.0,
        ..Shape::NOMINAL
    };
    let refs = [common::vr(Var::Stroke)];
    let a = shape.cs();
    a.set(Var::KS, 1.5e5);
    a.set(Var::Stroke, 0.25);
    a.set(Var::StrokeRate, -0.3);
    assert_eq!(
        unsafe { fmi2SetRealInputDerivatives(a.c, refs.as_ptr(), 1, [1].as_ptr(), [0.2].as_ptr()) },
        fmi2OK
    );
    assert_eq!(a.step(0.0, 0.5), fmi2OK);
    let s = a.get_state();
    let bytes = a.serialize_state(s);
    let b = Fmu::new();
    let (status, restored) = b.deserialize_state(&bytes);
    assert_eq!(status, fmi2OK, "{:?}", b.take_log());
    assert_eq!(unsafe { fmi2SetFMUstate(b.c, restored) }, fmi2OK);
    for var in OUTPUTS.into_iter().chain([
        Var::KS,
        Var::CD,
        Var::Stroke,
        Var::StrokeRate,
        Var::Capacity,
        Var::StrokeAtCapacity,
        Var::Travel,
    ]) {
        assert_eq!(b.get(var), a.get(var), "{var:?}");
    }
    assert_eq!(flags(&b), flags(&a));
    assert_eq!(
        b.serialize_state(restored),
        bytes,
        "the round trip keeps every byte"
    );
    // The input derivative came along: both continue alike.
    assert_eq!(a.step(0.5, 0.5), fmi2OK);
    assert_eq!(b.step(0.5, 0.5), fmi2OK);
    assert_eq!(b.get(Var::Stroke), a.get(Var::Stroke));
    assert_eq!(b.get(Var::Force), a.get(Var::Force));
    a.free_state(s);
    b.free_state(restored);
}

/// Round trips in both interfaces; corrupt, truncated, foreign, empty and forged bytes.
#[test]
fn the_layers_fmu_state_checks_hold() {
    fmi_testing::check_fmu_states::<gear_stroke::GearStroke>();
}

#[test]
fn a_forged_payload_with_a_valid_checksum_is_refused() {
    let f = Fmu::initialized();
    f.set(Var::Stroke, 0.1);
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    let s = f.get_state();
    let bytes = f.serialize_state(s);
    // The untouched bytes, re-checksummed, are fine: the forgery itself is sound.
    let same = forged(&bytes, state_offset(Var::Stroke), 0.1);
    assert_eq!(same, bytes);
    // The layer's part (parameters, inputs, their derivatives), then the model's: flags.
    let (hidden, at) = (hidden_offset::<Var>(), state_offset::<Var>);
    let flag_bits = fmi_testing::forged(&bytes, |b| b[hidden] |= 8);
    for (input, words) in [
        (forged(&bytes, at(Var::KS), -1.0), "the serialized k_s is refused: k_s = -1 N/m is below its minimum 2.2250738585072014e-308: it must be positive"),
        (forged(&bytes, at(Var::CD), f64::NAN), "c_d = NaN is not a finite number"),
        (
            forged(&bytes, at(Var::Stroke), f64::INFINITY),
            "stroke = inf is not a finite number",
        ),
        (forged(&bytes, at(Var::L0), 0.4), "L0 = 0.4 m must be less than b + a/2"),
        (
            forged(&bytes, hidden - 16, f64::NAN),
            "the serialized d(stroke)/dt is refused: the derivative of stroke = NaN is not a finite number",
        ),
        (flag_bits, "unknown flags 0x9"),
    ] {
        let g = Fmu::initialized();
        let (status, out) = g.deserialize_state(&input);
        assert_eq!(status, fmi2Error, "{words}");
        assert!(out.is_null());
        let m = g.last();
        assert!(m.raw.contains(words), "{words}: {}", m.raw);
    }
    // The outputs are not in the bytes: restored, they are the gear's at the
    // restored stroke, bit for bit.
    let g = Fmu::initialized();
    let (status, out) = g.deserialize_state(&bytes);
    assert_eq!(status, fmi2OK);
    assert_eq!(unsafe { fmi2SetFMUstate(g.c, out) }, fmi2OK);
    assert_eq!(g.get(Var::Force).to_bits(), f.get(Var::Force).to_bits());
    g.free_state(out);
    f.free_state(s);
}

#[test]
fn model_exchange_states_round_trip_and_the_other_interface_is_refused() {
    let a = Shape::NOMINAL.me();
    a.set(Var::Stroke, 0.2);
    assert!(
        a.get(Var::Force) > 0.0,
        "in event mode: contact and snap-through are told"
    );
    let in_event_mode = a.get_state();
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(a.c) }, fmi2OK);
    a.set(Var::Stroke, 0.6);
    assert!(
        a.get(Var::Force) > 0.0,
        "computed in continuous time, not yet told"
    );
    let in_continuous_time = a.get_state();
    for (saved, stroke) in [(in_event_mode, 0.2), (in_continuous_time, 0.6)] {
        let bytes = a.serialize_state(saved);
        let b = Shape::NOMINAL.me();
        let (s, restored) = b.deserialize_state(&bytes);
        assert_eq!(s, fmi2OK, "{:?}", b.take_log());
        assert_eq!(unsafe { fmi2SetFMUstate(b.c, restored) }, fmi2OK);
        assert_eq!(b.get(Var::Stroke), stroke);
        assert_eq!(b.serialize_state(restored), bytes);
        b.free_state(restored);
    }
    // The latched flags come along: in continuous time the host still reads those of the event.
    let b = Shape::NOMINAL.me();
    let (_, restored) = b.deserialize_state(&a.serialize_state(in_continuous_time));
    assert_eq!(unsafe { fmi2SetFMUstate(b.c, restored) }, fmi2OK);
    assert_eq!(flags(&b), [true, true, false]);
    assert_eq!(unsafe { fmi2EnterEventMode(b.c) }, fmi2OK);
    assert_eq!(common::new_discrete_states(&b), fmi2OK);
    assert_eq!(flags(&b), [true, true, true]);
    let cs = Fmu::initialized();
    let (s, foreign) = cs.deserialize_state(&a.serialize_state(in_event_mode));
    assert_eq!(s, fmi2OK, "the bytes themselves are sound");
    assert_eq!(unsafe { fmi2SetFMUstate(cs.c, foreign) }, fmi2Error);
    assert!(cs
        .last()
        .raw
        .contains("taken from a Model Exchange instance"));
    cs.free_state(foreign);
    b.free_state(restored);
    a.free_state(in_event_mode);
    a.free_state(in_continuous_time);
}
