//! The FMI 3.0 C API of FourBarLandingGearStroke, in process (`common`).
mod common;

use common::{check_member_loads_declared, Fmu3, Kind3};
use fmi3::export::*;
use fmi3::types::*;
use gear_stroke::vars::{Var, Variable};
use gear_stroke::GearStroke;
use landing_gear_model::{StrokeGear, StrokeParams};

fmi3_tests!(gear_stroke::GearStroke);

type Gear3 = Fmu3<GearStroke>;
type Gear2 = fmi_testing::Fmu<GearStroke>;

fn vr(var: Var) -> u32 {
    var.info().vr
}

fn set_int64(f: &Gear3, var: Var, value: i64) -> fmi3Status {
    unsafe { fmi3SetInt64::<GearStroke>(f.c, &vr(var), 1, &value, 1) }
}

/// The orifice damper, 3 times stiffer on rebound, on both versions' instances.
fn orifice_pair() -> (Gear3, Gear2) {
    let f3 = Gear3::new(Kind3::Cs);
    let f2 = Gear2::new();
    assert_eq!(set_int64(&f3, Var::DamperLaw, 2), fmi3OK);
    assert_eq!(f2.set_int(Var::DamperLaw, 2), 0);
    for (var, value) in [(Var::CQ, 2500.0), (Var::ReboundFactor, 3.0)] {
        assert_eq!(f3.set(vr(var), value), fmi3OK);
        assert_eq!(f2.set(var, value), 0);
    }
    assert_eq!(f3.init(), fmi3OK, "{:?}", f3.take_log());
    assert_eq!(f2.init(), 0);
    (f3, f2)
}

#[test]
fn the_orifice_gear_equals_its_fmi2_twin_bit_for_bit() {
    let (f3, f2) = orifice_pair();
    let mut law = -1_i64;
    let s = unsafe { fmi3GetInt64::<GearStroke>(f3.c, &vr(Var::DamperLaw), 1, &mut law, 1) };
    assert_eq!((s, law), (fmi3OK, 2));
    let outputs: Vec<u32> = [
        Var::Force,
        Var::Stiffness,
        Var::Damping,
        Var::DamperForce,
        Var::SpringForce,
        Var::Alpha,
    ]
    .map(vr)
    .to_vec();
    let mut rng = landing_gear_test_support::SplitMix64::new(1154);
    let (mut t, h) = (0.0, 1e-3);
    let mut rebounds = 0;
    for _ in 0..500 {
        let (x, v) = (rng.uniform(-0.02, 0.6), rng.uniform(-3.0, 3.0));
        rebounds += usize::from(v < 0.0 && x > 0.0);
        for (var, value) in [(Var::Stroke, x), (Var::StrokeRate, v)] {
            assert_eq!(f3.set(vr(var), value), fmi3OK);
            assert_eq!(f2.set(var, value), 0);
        }
        assert_eq!(f3.step(t, h).0, fmi3OK);
        assert_eq!(f2.step(t, h), 0);
        t += h;
        let three = f3.get(&outputs).1;
        let two: Vec<f64> = outputs
            .iter()
            .map(|&r| f2.get(Var::lookup(fmi_core::vars::VarType::Real, r).unwrap()))
            .collect();
        assert_eq!(
            three.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            two.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            "x = {x}, v = {v}"
        );
    }
    assert!(rebounds > 100);
}

#[test]
fn damper_law_is_an_enumeration_and_bad_values_are_refused() {
    let f = Gear3::initialized(Kind3::Cs);
    let mut i32_value = 0;
    let s = unsafe { fmi3GetInt32::<GearStroke>(f.c, &vr(Var::DamperLaw), 1, &mut i32_value, 1) };
    assert_eq!(s, fmi3Error);
    let m = f.last();
    assert!(m.text.contains("fmi3GetInt64"), "{}", m.text);
    let f = Gear3::new(Kind3::Cs);
    assert_eq!(set_int64(&f, Var::DamperLaw, 3), fmi3Error);
    assert!(f.last().text.contains("damperLaw = 3 must be 1 (linear"));
    // Each error ends the instance (Terminated): a new one for each refusal.
    let f = Gear3::new(Kind3::Cs);
    assert_eq!(f.set(vr(Var::CQ), -2.0), fmi3Error);
    let m = f.last();
    assert!(
        m.text
            .contains("fmi3SetFloat64: c_q = -2 N.s2/m2 is below its minimum 0"),
        "{}",
        m.text
    );
}

/// The member loads are Float64 outputs of the FMI 3.0 interface, at value references 28 to
/// 35, depending on stroke and strokeRate, and read through fmi3GetFloat64 they are the model
/// core's free body at the stroke.
#[test]
fn the_member_loads_as_fmi3_outputs() {
    check_member_loads_declared(
        include_str!("../../../modelDescription/FourBarLandingGearStroke.xml"),
        28,
        "8 9",
    );
    let f = Fmu3::<GearStroke>::initialized(Kind3::Cs);
    let gear = StrokeGear::new(StrokeParams::NOMINAL).unwrap();
    let vrs: Vec<u32> = (28..36).collect();
    let mut t = 0.0;
    for (x, rate) in [(0.05, 0.0), (0.2, 0.0), (0.6, 0.0), (-0.01, 0.0)] {
        assert_eq!(f.set(Var::Stroke.info().vr, x), fmi3OK);
        assert_eq!(f.set(Var::StrokeRate.info().vr, rate), fmi3OK);
        assert_eq!(f.step(t, 1e-3).0, fmi3OK);
        t += 1e-3;
        let (s, values) = f.get(&vrs);
        assert_eq!(s, fmi3OK);
        let o = gear.evaluate(x, rate);
        assert_eq!(values, gear.member_loads(x, &o).to_array(), "x = {x}");
    }
}
