//! FMU states through the C API: roll back, serialize, and refuse bytes
//! that are not a state of this FMU.
mod common;

use common::Fmu;
use fmi_testing::{forged, hidden_offset, state_offset};
use gear_load::export::*;
use gear_load::types::*;
use gear_load::vars::Var;
use std::ptr;

#[test]
fn a_rolled_back_step_is_repeated_exactly() {
    let f = Fmu::initialized();
    f.set(Var::Load, 800.0);
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    let saved = f.get_state();
    let x1 = f.get(Var::Deflection);
    f.set(Var::Load, 2500.0);
    assert_eq!(f.step(0.1, 0.1), fmi2OK);
    assert_ne!(f.get(Var::Deflection), x1);
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, saved) }, fmi2OK);
    assert_eq!(f.get(Var::Deflection), x1);
    assert_eq!(f.get(Var::Load), 800.0);
    assert_eq!(f.step(0.1, 0.1), fmi2OK, "the clock is rolled back too");
    // Overwriting a state in place, then freeing it.
    let mut slot = saved;
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut slot) }, fmi2OK);
    assert_eq!(slot, saved);
    assert_eq!(unsafe { fmi2FreeFMUstate(f.c, &mut slot) }, fmi2OK);
    assert!(slot.is_null());
}

#[test]
fn a_state_saved_before_an_error_brings_the_instance_back() {
    let f = Fmu::initialized();
    let saved = f.get_state();
    assert_eq!(f.set(Var::Mass, f64::NAN), fmi2Error);
    assert_eq!(f.step(0.0, 0.1), fmi2Error, "in the Error state");
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, saved) }, fmi2OK);
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    let mut slot = saved;
    unsafe { fmi2FreeFMUstate(f.c, &mut slot) };
}

#[test]
fn serialized_states_restore_in_another_instance() {
    let a = Fmu::initialized();
    a.set(Var::Load, 1234.0);
    a.set(Var::KS, 1.5e5);
    assert_eq!(a.step(0.0, 0.5), fmi2OK);
    let s = a.get_state();
    let bytes = a.serialize_state(s);
    let b = Fmu::new();
    let mut restored: fmi2FMUstate = ptr::null_mut();
    assert_eq!(
        unsafe { fmi2DeSerializeFMUstate(b.c, bytes.as_ptr().cast(), bytes.len(), &mut restored) },
        fmi2OK
    );
    assert_eq!(unsafe { fmi2SetFMUstate(b.c, restored) }, fmi2OK);
    for var in [
        Var::Deflection,
        Var::Stiffness,
        Var::Capacity,
        Var::KS,
        Var::Load,
    ] {
        assert_eq!(b.get(var), a.get(var), "{var:?}");
    }
    assert_eq!(b.step(0.5, 0.5), fmi2OK);
    let (mut s1, mut s2) = (s, restored);
    unsafe {
        fmi2FreeFMUstate(a.c, &mut s1);
        fmi2FreeFMUstate(b.c, &mut s2);
    }
}

#[test]
fn the_layers_fmu_state_checks_hold() {
    fmi_testing::check_fmu_states::<gear_load::GearLoad>();
}

/// A payload with a valid frame and checksum but values the API would refuse:
/// each refused, with the reason.
#[test]
fn a_forged_payload_with_a_valid_checksum_is_refused_with_the_reason() {
    let f = Fmu::initialized();
    f.set(Var::Load, 800.0);
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    let s = f.get_state();
    let bytes = f.serialize_state(s);
    f.free_state(s);
    let (mass, hidden) = (state_offset(Var::Mass), hidden_offset::<Var>());
    let put =
        |at: usize, x: f64| forged(&bytes, |b| b[at..at + 8].copy_from_slice(&x.to_le_bytes()));
    // The layer's d(mass)/dt and d(load)/dt, then the hidden state: flags, cos^2, sin^2.
    let (d_mass, flags, cos2) = (hidden - 16, hidden, hidden + 4);
    let cases = [
        (put(mass, -1.0), "the serialized mass is refused: mass = -1 kg is below its minimum 0"),
        (
            put(d_mass, f64::NAN),
            "the serialized d(mass)/dt is refused: the derivative of mass = NaN is not a finite number",
        ),
        (put(cos2, 2.0), "the warm start cos^2 = 2"),
        (forged(&bytes, |b| b[flags] |= 8), "unknown flags 0x9"),
    ];
    for (input, words) in cases {
        let g = Fmu::initialized();
        let (status, out) = g.deserialize_state(&input);
        assert_eq!(status, fmi2Error, "accepted: {words}");
        assert!(out.is_null());
        let m = g.last();
        assert!(m.raw.contains(words), "{words}: {}", m.raw);
    }
    // Another valid warm start is no lie about the outputs: they are solved again
    // from it, the equilibrium at the same load to the solver's tolerance.
    let (c2, s2) = (0.3, 0.7);
    let other = forged(&bytes, |b| {
        b[cos2..cos2 + 8].copy_from_slice(&f64::to_le_bytes(c2));
        b[cos2 + 8..cos2 + 16].copy_from_slice(&f64::to_le_bytes(s2));
    });
    let g = Fmu::initialized();
    let (status, out) = g.deserialize_state(&other);
    assert_eq!(status, fmi2OK, "{:?}", g.take_log());
    assert_eq!(unsafe { fmi2SetFMUstate(g.c, out) }, fmi2OK);
    let (x, y) = (g.get(Var::Deflection), f.get(Var::Deflection));
    assert!((x - y).abs() <= 1e-9 * y.abs(), "{x} vs {y}");
    g.free_state(out);
    // The forging itself is sound: the same bytes resealed are accepted.
    let g = Fmu::initialized();
    let (status, out) = g.deserialize_state(&forged(&bytes, |_| {}));
    assert_eq!(status, fmi2OK, "{:?}", g.take_log());
    g.free_state(out);
}

fn model_exchange() -> Fmu {
    let f = Fmu::try_new("me", gear_load::vars::GUID, fmi2ModelExchange)
        .0
        .expect("Model Exchange is declared");
    assert_eq!(f.init(), fmi2OK);
    f
}

/// Every state machine state a Model Exchange instance passes through, serialized
/// and restored in another instance: the decoder knows them all.
#[test]
fn model_exchange_states_round_trip_in_event_and_continuous_time_mode() {
    let a = model_exchange();
    a.set(Var::Load, 900.0);
    let in_event_mode = a.get_state();
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(a.c) }, fmi2OK);
    a.set(Var::Load, 1500.0);
    let in_continuous_time = a.get_state();
    for (saved, load) in [(in_event_mode, 900.0), (in_continuous_time, 1500.0)] {
        let bytes = a.serialize_state(saved);
        let b = model_exchange();
        let (s, restored) = b.deserialize_state(&bytes);
        assert_eq!(s, fmi2OK, "{:?}", b.take_log());
        assert_eq!(unsafe { fmi2SetFMUstate(b.c, restored) }, fmi2OK);
        assert_eq!(b.get(Var::Load), load);
        assert_eq!(
            b.serialize_state(restored),
            bytes,
            "the round trip keeps every byte"
        );
        let mut slot = restored;
        unsafe { fmi2FreeFMUstate(b.c, &mut slot) };
    }
    // Restored into continuous-time mode, the instance takes continuous-time calls.
    let b = model_exchange();
    let (_, restored) = b.deserialize_state(&a.serialize_state(in_continuous_time));
    assert_eq!(unsafe { fmi2SetFMUstate(b.c, restored) }, fmi2OK);
    assert_eq!(unsafe { fmi2SetTime(b.c, 0.5) }, fmi2OK);
    let mut enter = fmi2True;
    let mut terminate = fmi2True;
    assert_eq!(
        unsafe { fmi2CompletedIntegratorStep(b.c, fmi2True, &mut enter, &mut terminate) },
        fmi2OK
    );
    for (f, s) in [
        (&a, in_event_mode),
        (&a, in_continuous_time),
        (&b, restored),
    ] {
        let mut slot = s;
        unsafe { fmi2FreeFMUstate(f.c, &mut slot) };
    }
}

#[test]
fn a_state_of_the_other_interface_is_refused() {
    let cs = Fmu::initialized();
    assert_eq!(cs.step(0.0, 0.1), fmi2OK);
    let cs_state = cs.get_state();
    let me = model_exchange();
    let me_state = me.get_state();
    for (f, foreign, words) in [
        (
            &me,
            cs_state,
            "taken from a Co-Simulation instance; this instance is Model Exchange",
        ),
        (
            &cs,
            me_state,
            "taken from a Model Exchange instance; this instance is Co-Simulation",
        ),
    ] {
        // In memory and through bytes alike.
        let bytes = f.serialize_state(foreign);
        let (s, decoded) = f.deserialize_state(&bytes);
        assert_eq!(s, fmi2OK, "the bytes themselves are sound");
        for state in [foreign, decoded] {
            let g = if std::ptr::eq(f, &me) {
                model_exchange()
            } else {
                Fmu::initialized()
            };
            assert_eq!(unsafe { fmi2SetFMUstate(g.c, state) }, fmi2Error);
            assert!(g.last().raw.contains(words));
        }
        let mut slot = decoded;
        unsafe { fmi2FreeFMUstate(f.c, &mut slot) };
    }
    let (mut a, mut b) = (cs_state, me_state);
    unsafe {
        fmi2FreeFMUstate(cs.c, &mut a);
        fmi2FreeFMUstate(me.c, &mut b);
    }
}
