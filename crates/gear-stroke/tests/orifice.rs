//! The orifice damper and the rebound factor through the C API: damperLaw, c_q and
//! reboundFactor set, read, refused and tuned, every output the model core's, and an FMU state
//! that carries them.
mod common;

use common::{event_indicators, vr, Fmu, Shape};
use gear_stroke::export::*;
use gear_stroke::types::*;
use gear_stroke::vars::Var;
use landing_gear_model::{DamperLaw, StrokeOutputs};
use landing_gear_test_support::SplitMix64;

const ORIFICE: Shape = Shape {
    damper_law: DamperLaw::Orifice,
    c_q: 2500.0,
    rebound_factor: 3.0,
    ..Shape::NOMINAL
};

fn outputs(f: &Fmu) -> StrokeOutputs {
    StrokeOutputs {
        force: f.get(Var::Force),
        stiffness: f.get(Var::Stiffness),
        damping: f.get(Var::Damping),
        alpha: f.get(Var::Alpha),
        beta: f.get(Var::Beta),
        theta3: f.get(Var::Theta3),
        theta4: f.get(Var::Theta4),
        height: f.get(Var::Height),
        spring_length: f.get(Var::SpringLength),
        spring_force: f.get(Var::SpringForce),
        damper_force: f.get(Var::DamperForce),
        contact: f.boolean(Var::Contact),
        snap_through: f.boolean(Var::SnapThrough),
        bottomed: f.boolean(Var::Bottomed),
    }
}

fn integer(f: &Fmu, var: Var) -> (fmi2Status, i32) {
    let mut v = -1;
    let s = unsafe { fmi2GetInteger(f.c, &vr(var), 1, &mut v) };
    (s, v)
}

#[test]
fn the_defaults_are_the_linear_damper_alike_both_ways() {
    let f = Fmu::initialized();
    assert_eq!(integer(&f, Var::DamperLaw), (fmi2OK, 1));
    assert_eq!((f.get(Var::CQ), f.get(Var::ReboundFactor)), (0.0, 1.0));
}

#[test]
fn every_output_is_the_model_cores_under_the_orifice_law() {
    let mut rng = SplitMix64::new(1154);
    for shape in [
        ORIFICE,
        Shape {
            a: 0.2,
            b: 0.4,
            l0: 0.35,
            law: landing_gear_model::ForceLaw::Paper,
            ..ORIFICE
        },
        Shape {
            c_d: 2000.0,
            rebound_factor: 4.0,
            ..Shape::NOMINAL
        },
    ] {
        let f = shape.cs();
        assert_eq!(integer(&f, Var::DamperLaw).1, shape.damper_law.code());
        let gear = shape.gear();
        let mut t = 0.0;
        for _ in 0..500 {
            let x = rng.uniform(-0.05, 1.05) * gear.travel();
            let v = rng.uniform(-4.0, 4.0);
            assert_eq!(f.set(Var::Stroke, x), fmi2OK);
            assert_eq!(f.set(Var::StrokeRate, v), fmi2OK);
            assert_eq!(f.step(t, 1e-3), fmi2OK);
            t += 1e-3;
            assert_eq!(outputs(&f), gear.evaluate(x, v), "x = {x}, v = {v}");
        }
    }
}

#[test]
fn negative_or_absurd_damper_parameters_are_refused_with_their_bounds() {
    for (var, value, words) in [
        (
            Var::CQ,
            -1.0,
            "fmi2SetReal: c_q = -1 N.s2/m2 is below its minimum 0",
        ),
        (
            Var::ReboundFactor,
            -0.5,
            "fmi2SetReal: reboundFactor = -0.5 is below its minimum 0",
        ),
        (
            Var::ReboundFactor,
            3000.0,
            "fmi2SetReal: reboundFactor = 3000 is above its maximum 100",
        ),
        (
            Var::CQ,
            f64::INFINITY,
            "fmi2SetReal: c_q = inf is not a finite number",
        ),
    ] {
        // Before initialization and, tunable, after it: refused, the old value kept.
        for initialized in [false, true] {
            let f = if initialized {
                ORIFICE.cs()
            } else {
                let f = Fmu::new();
                ORIFICE.set_on(&f);
                f
            };
            assert_eq!(f.set(var, value), fmi2Error, "{var:?} = {value}");
            let m = f.last();
            assert!(m.raw.starts_with(words), "{}", m.raw);
            assert_eq!(m.category, "logStatusError");
            if initialized {
                let kept = if var == Var::CQ { 2500.0 } else { 3.0 };
                assert_eq!(f.get(var), kept);
            }
        }
    }
    let f = Fmu::new();
    assert_eq!(f.set_int(Var::DamperLaw, 3), fmi2Error);
    assert!(f
        .last()
        .raw
        .contains("damperLaw = 3 must be 1 (linear, c_d dL/dt) or 2 (orifice"));
    // The bounds themselves are valid.
    for factor in [0.0, 100.0] {
        let f = Fmu::new();
        assert_eq!(f.set(Var::ReboundFactor, factor), fmi2OK);
        assert_eq!(f.init(), fmi2OK);
    }
}

#[test]
fn damper_law_is_fixed_and_the_coefficients_tune() {
    let f = ORIFICE.cs();
    assert_eq!(f.set_int(Var::DamperLaw, 1), fmi2Error);
    assert!(f.last().raw.contains("damperLaw is a fixed parameter"));
    let f = ORIFICE.cs();
    let (x, v) = (0.08, -0.9);
    f.set(Var::Stroke, x);
    f.set(Var::StrokeRate, v);
    assert_eq!(f.set(Var::CQ, 1800.0), fmi2OK);
    assert_eq!(f.set(Var::ReboundFactor, 6.0), fmi2OK);
    assert_eq!(f.step(0.0, 1e-3), fmi2OK);
    let tuned = Shape {
        c_q: 1800.0,
        rebound_factor: 6.0,
        ..ORIFICE
    };
    assert_eq!(outputs(&f), tuned.gear().evaluate(x, v));
}

#[test]
fn an_fmu_state_carries_the_damper() {
    let f = ORIFICE.cs();
    f.set(Var::Stroke, 0.1);
    f.set(Var::StrokeRate, -0.7);
    assert_eq!(f.step(0.0, 1e-3), fmi2OK);
    let want = outputs(&f);
    let bytes = f.serialize_state(f.get_state());
    // Into a default (linear) instance: the orifice and its coefficients come back with it.
    let other = Fmu::initialized();
    let (s, state) = other.deserialize_state(&bytes);
    assert_eq!(s, fmi2OK, "{:?}", other.take_log());
    assert_eq!(unsafe { fmi2SetFMUstate(other.c, state) }, fmi2OK);
    assert_eq!(integer(&other, Var::DamperLaw).1, 2);
    assert_eq!(
        (other.get(Var::CQ), other.get(Var::ReboundFactor)),
        (2500.0, 3.0)
    );
    assert_eq!(outputs(&other), want);
}

#[test]
fn model_exchange_sees_the_orifice_lift_off() {
    // The fourth indicator is W with the orifice's pull: it crosses 0 where a fast rebound
    // lifts the massless wheel off at a positive stroke.
    let f = ORIFICE.me();
    let gear = ORIFICE.gear();
    unsafe { fmi2EnterContinuousTimeMode(f.c) };
    let x = 0.02;
    f.set(Var::Stroke, x);
    for v in [-0.5, -1.0, -2.0, -4.0] {
        f.set(Var::StrokeRate, v);
        let z = event_indicators(&f);
        let w = gear.linkage_force(x, v);
        let band = 1e-12 * gear.capacity();
        assert!(
            (z[3] - w).abs() <= band * 1.001 + 1e-12 * w.abs(),
            "{} vs {w}",
            z[3]
        );
    }
    assert!(gear.linkage_force(x, -0.5) > 0.0 && gear.linkage_force(x, -4.0) < 0.0);
}
