//! The wheel, the tyre and the inertia load factor through the C API: the single-mass rig bit
//! for bit without a wheel, the two-mass rig against the model core, the refusal of a wheel
//! without a tyre at fmi2ExitInitializationMode.
mod common;

use common::{all_derivatives, all_states, rig_with, set_all_states, Fmu};
use drop_rig::export::*;
use drop_rig::types::*;
use drop_rig::vars::{Var, GUID};
use landing_gear_model::{DropRig, RigParams, Wheel};

#[test]
fn without_a_wheel_the_steps_are_the_single_mass_rigs_bit_for_bit() {
    let f = rig_with(&[]);
    let rig = DropRig::new(RigParams::NOMINAL).unwrap();
    let mut s = rig.initial_state();
    for n in 0..2000 {
        let force = 3000.0 * (f64::from(n) * 0.01).sin().abs();
        assert_eq!(f.set(Var::GearForce, force), fmi2OK);
        assert_eq!(f.step(f64::from(n) * 1e-4, 1e-4), fmi2OK);
        s = rig.step(&s, 1e-4, force, 0.0);
        assert_eq!(
            (f.get(Var::Stroke), f.get(Var::StrokeRate)),
            (-s.z, -s.v),
            "step {n}"
        );
        assert_eq!(f.get(Var::TyreForce), force, "the ground carries the gear");
        assert_eq!(f.get(Var::TyreDeflection), 0.0);
        let load_factor = force / (40.0 * 9.81);
        assert_eq!(f.get(Var::LoadFactor), load_factor);
        assert_eq!(f.get(Var::InertiaLoadFactor), load_factor + 0.0);
        assert_eq!(f.get(Var::GroundLoadFactor), load_factor);
    }
    assert_eq!((f.get(Var::ZWheel), f.get(Var::VWheel)), (0.0, 0.0));
}

#[test]
fn a_wheel_without_a_tyre_is_refused_at_exit_initialization_naming_both() {
    let f = Fmu::new();
    // Either order is accepted while setting.
    assert_eq!(f.set(Var::TyreStiffness, 0.0), fmi2OK);
    assert_eq!(f.set(Var::WheelMass, 1.0), fmi2OK);
    assert_eq!(f.init(), fmi2Error);
    let m = f.last();
    assert!(
        m.raw.contains("tyreStiffness = 0 N/m") && m.raw.contains("wheelMass = 1 kg"),
        "{}",
        m.raw
    );
    // Each parameter's own rule is checked where it is set.
    let f = Fmu::new();
    assert_eq!(f.set(Var::WheelMass, -1.0), fmi2Error);
    assert!(f.last().raw.contains("wheelMass = -1 kg"));
    let f = Fmu::new();
    assert_eq!(f.set(Var::TyreDamping, -1.0), fmi2Error);
    // Without a wheel the tyre is unused and its stiffness free.
    let f = rig_with(&[(Var::TyreStiffness, 0.0)]);
    assert_eq!(f.get(Var::TyreStiffness), 0.0);
}

#[test]
fn the_two_mass_rig_steps_as_the_model_core() {
    let params = [
        (Var::WheelMass, 1.0),
        (Var::TyreDamping, 50.0),
        (Var::LiftFactor, 0.667),
        (Var::DropHeight, 0.01),
    ];
    let f = rig_with(&params);
    let rig = DropRig::with_wheel(
        RigParams {
            lift_factor: 0.667,
            drop_height: 0.01,
            ..RigParams::NOMINAL
        },
        Wheel {
            tyre_damping: 50.0,
            ..Wheel::EXAMPLE
        },
    )
    .unwrap();
    let (mut s, mut w) = (rig.initial_state(), rig.initial_wheel_state());
    let mut loaded = 0.0_f64;
    assert_eq!((f.get(Var::ZWheel), f.get(Var::VWheel)), (0.01, -2.0));
    assert_eq!(f.get(Var::Stroke), 0.0, "both start at the drop height");
    for n in 0..3000 {
        let force = 400.0 * (f64::from(n) * 0.003).sin().max(0.0);
        assert_eq!(f.set(Var::GearForce, force), fmi2OK);
        assert_eq!(f.step(f64::from(n) * 1e-5, 1e-5), fmi2OK);
        (s, w) = (
            rig.step(&s, 1e-5, force, 0.0),
            rig.wheel_step(&w, 1e-5, force, 0.0),
        );
        let o = rig.outputs(&s, &w, force);
        assert_eq!(f.get(Var::Stroke), o.stroke);
        assert_eq!(f.get(Var::StrokeRate), o.stroke_rate);
        assert_eq!(f.get(Var::TyreForce), o.tyre_force);
        assert_eq!(f.get(Var::TyreDeflection), -w.z);
        assert_eq!(f.get(Var::Energy), o.energy);
        loaded = loaded.max(o.tyre_force);
    }
    assert!(loaded > 400.0, "the wheel landed on its tyre: {loaded}");
    // The lift device carries 0.667 of the dropped 41 kg, on the 40 kg carriage.
    let (force, g) = (f.get(Var::GearForce), 9.81);
    let n = f.get(Var::InertiaLoadFactor);
    assert!((n - (force + 0.667 * 41.0 * g) / (40.0 * g)).abs() < 1e-14);
    let ground = f.get(Var::GroundLoadFactor);
    assert!((ground - f.get(Var::TyreForce) / (41.0 * g)).abs() < 1e-14);
}

#[test]
fn model_exchange_has_the_wheels_equation_of_motion() {
    let f = Fmu::try_new("me", GUID, fmi2ModelExchange).0.unwrap();
    assert_eq!(f.set(Var::WheelMass, 2.0), fmi2OK);
    assert_eq!(f.set(Var::TyreDamping, 40.0), fmi2OK);
    assert_eq!(f.set(Var::LiftFactor, 0.5), fmi2OK);
    assert_eq!(f.init(), fmi2OK);
    assert_eq!(all_states(&f), [0.0, -2.0, 0.0, -2.0]);
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2OK);
    let (z, v, zw, vw, force) = (-0.02, -0.5, -0.003, -0.7, 500.0);
    assert_eq!(set_all_states(&f, [z, v, zw, vw]), fmi2OK);
    assert_eq!(f.set(Var::GearForce, force), fmi2OK);
    let tyre = 1.5e5 * 0.003 + 40.0 * 0.7;
    let dx = all_derivatives(&f);
    // The lift device carries half of the dropped 42 kg, on the 40 kg mass; the wheel carries
    // its own weight.
    let lift = 0.5 * 42.0 * 9.81;
    let want = [
        v,
        (force + lift) / 40.0 - 9.81,
        vw,
        (tyre - force) / 2.0 - 9.81,
    ];
    for (got, want) in dx.iter().zip(want) {
        assert!((got - want).abs() < 1e-12, "{dx:?} {want}");
    }
    assert!((f.get(Var::TyreForce) - tyre).abs() < 1e-9);
    assert_eq!(f.get(Var::Stroke), zw - z);
    assert!((f.get(Var::InertiaLoadFactor) - (force + lift) / (40.0 * 9.81)).abs() < 1e-14);
    assert!((f.get(Var::GroundLoadFactor) - tyre / (42.0 * 9.81)).abs() < 1e-12);
    // In the air the tyre carries nothing, and never pulls.
    assert_eq!(set_all_states(&f, [z, v, 0.01, vw]), fmi2OK);
    assert_eq!(f.get(Var::TyreForce), 0.0);
    assert_eq!(set_all_states(&f, [z, v, -1e-4, 5.0]), fmi2OK);
    assert_eq!(f.get(Var::TyreForce), 0.0, "a damper pulling on rebound");
}

/// With the wheel on its damped tyre: every output and state derivative against central
/// differences of the FMU in each known (the states and the input).
#[test]
fn two_mass_directional_derivatives_match_central_differences() {
    let f = Fmu::try_new("me", GUID, fmi2ModelExchange).0.unwrap();
    for (var, value) in [
        (Var::WheelMass, 1.5),
        (Var::TyreDamping, 60.0),
        (Var::LiftFactor, 0.3),
    ] {
        assert_eq!(f.set(var, value), fmi2OK);
    }
    assert_eq!(f.init(), fmi2OK);
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2OK);
    let unknowns = [
        Var::Stroke,
        Var::StrokeRate,
        Var::LoadFactor,
        Var::Energy,
        Var::TyreForce,
        Var::TyreDeflection,
        Var::InertiaLoadFactor,
        Var::GroundLoadFactor,
        Var::DerZ,
        Var::DerV,
        Var::DerZWheel,
        Var::DerVWheel,
    ];
    let (x, force) = ([-0.02, -0.7, -0.004, -0.5], 1500.0);
    let at = |dx: [f64; 4], df: f64| -> Vec<f64> {
        let moved: [f64; 4] = std::array::from_fn(|i| x[i] + dx[i]);
        assert_eq!(set_all_states(&f, moved), fmi2OK);
        assert_eq!(f.set(Var::GearForce, force + df), fmi2OK);
        unknowns.iter().map(|&u| f.get(u)).collect()
    };
    let knowns = [Var::Z, Var::V, Var::ZWheel, Var::VWheel, Var::GearForce];
    for (k, &known) in knowns.iter().enumerate() {
        let h = if known == Var::GearForce { 1e-3 } else { 1e-7 };
        let dx: [f64; 4] = std::array::from_fn(|i| if i == k { h } else { 0.0 });
        let df = if known == Var::GearForce { h } else { 0.0 };
        let (plus, minus) = (at(dx, df), at(dx.map(|d| -d), -df));
        at([0.0; 4], 0.0);
        let got = common::directional(&f, &unknowns, known);
        for i in 0..unknowns.len() {
            let fd = (plus[i] - minus[i]) / (2.0 * h);
            assert!(
                common::close(got[i], fd, 1e-6),
                "d {:?}/d {known:?}: {} vs {fd}",
                unknowns[i],
                got[i]
            );
        }
    }
}

/// fmi2GetRealOutputDerivatives with the wheel on its damped tyre: the rates along the step's
/// trajectory (forward differences over a short step, against the derivative at its start).
#[test]
fn two_mass_output_derivatives_are_the_rates_of_the_trajectory() {
    let f = rig_with(&[
        (Var::WheelMass, 1.0),
        (Var::TyreDamping, 50.0),
        (Var::LiftFactor, 0.4),
    ]);
    // Onto the tyre: 5 ms of fall and compression under a strut force.
    for n in 0..500 {
        assert_eq!(f.set(Var::GearForce, 300.0), fmi2OK);
        assert_eq!(f.step(f64::from(n) * 1e-5, 1e-5), fmi2OK);
    }
    assert!(f.get(Var::TyreForce) > 0.0, "on the tyre");
    let outputs = [
        Var::Stroke,
        Var::StrokeRate,
        Var::Energy,
        Var::TyreForce,
        Var::TyreDeflection,
        Var::GroundLoadFactor,
    ];
    let rate = |var: Var| {
        let (vr, order) = (common::vr(var), 1);
        let mut value = f64::NAN;
        let s = unsafe { fmi2GetRealOutputDerivatives(f.c, &vr, 1, &order, &mut value) };
        assert_eq!(s, fmi2OK, "{var:?}: {:?}", f.take_log());
        value
    };
    let rates: Vec<f64> = outputs.iter().map(|&v| rate(v)).collect();
    let before: Vec<f64> = outputs.iter().map(|&v| f.get(v)).collect();
    // Forward differences: their error is h/2 times the second derivative.
    let h = 1e-8;
    assert_eq!(f.step(5e-3, h), fmi2OK);
    for (i, &var) in outputs.iter().enumerate() {
        let fd = (f.get(var) - before[i]) / h;
        assert!(
            common::close(rates[i], fd, 1e-4),
            "d {var:?}/dt: {} vs {fd}",
            rates[i]
        );
    }
}
