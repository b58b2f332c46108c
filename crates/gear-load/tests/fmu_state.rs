//! FMU states through the C API: roll back, serialize, and refuse bytes
//! that are not a state of this FMU.
mod common;

use common::Fmu;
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
fn corrupt_truncated_foreign_or_empty_bytes_are_refused_with_a_reason() {
    let f = Fmu::initialized();
    let s = f.get_state();
    let bytes = f.serialize_state(s);
    let mut flipped = bytes.clone();
    flipped[60] ^= 0x10;
    let cases: [(&[u8], &str); 4] = [
        (&bytes[..bytes.len() - 1], "truncated"),
        (&flipped, "checksum"),
        (b"PK\x03\x04not a state at all", "wrong magic"),
        (&[], "empty"),
    ];
    for (input, words) in cases {
        let g = Fmu::initialized();
        let mut out: fmi2FMUstate = ptr::null_mut();
        assert_eq!(
            unsafe { fmi2DeSerializeFMUstate(g.c, input.as_ptr().cast(), input.len(), &mut out) },
            fmi2Error
        );
        assert!(out.is_null());
        let m = g.last();
        assert!(m.raw.contains(words), "{words}: {}", m.raw);
    }
    let g = Fmu::initialized();
    let mut out: fmi2FMUstate = ptr::null_mut();
    assert_eq!(
        unsafe { fmi2DeSerializeFMUstate(g.c, ptr::null(), 10, &mut out) },
        fmi2Error
    );
    let mut small = [0u8; 8];
    let g = Fmu::initialized();
    assert_eq!(
        unsafe { fmi2SerializeFMUstate(g.c, s, small.as_mut_ptr().cast(), small.len()) },
        fmi2Error
    );
    assert!(g.last().raw.contains("too small"));
    let mut slot = s;
    unsafe { fmi2FreeFMUstate(f.c, &mut slot) };
}

#[test]
fn a_freed_or_foreign_state_pointer_is_refused() {
    let f = Fmu::initialized();
    let mut s = f.get_state();
    assert_eq!(unsafe { fmi2FreeFMUstate(f.c, &mut s) }, fmi2OK);
    let mut junk = [0u64; 64];
    for p in [junk.as_mut_ptr().cast(), ptr::null_mut()] {
        let g = Fmu::initialized();
        assert_eq!(unsafe { fmi2SetFMUstate(g.c, p) }, fmi2Error);
        assert!(g.last().raw.contains("FMUstate"));
    }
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
