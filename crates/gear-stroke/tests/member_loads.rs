//! The member loads of the stroke-driven FMU (axialForceBC ... bendingMomentBF) through the C
//! API: their place in the variable table, their values against the model core and against
//! the closed forms of a b = 1.5a gear written from the FMU's own force, spring force and
//! angle outputs, the regimes (off the ground, lift-off, the stop, the strut's top-out) and
//! the refusal of a load that overflows.
mod common;

use common::{Fmu, Shape};
use gear_stroke::types::*;
use gear_stroke::vars::{Causality, Var, Variability, Variable};
use landing_gear_model::{DamperLaw, ForceLaw, StrokeGear};

const MEMBERS: [(Var, &str, &str); 8] = [
    (Var::AxialForceBC, "axialForceBC", "N"),
    (Var::AxialForceAD, "axialForceAD", "N"),
    (Var::PinForceA, "pinForceA", "N"),
    (Var::PinForceB, "pinForceB", "N"),
    (Var::PinForceC, "pinForceC", "N"),
    (Var::PinForceD, "pinForceD", "N"),
    (Var::BendingMomentDE, "bendingMomentDE", "N.m"),
    (Var::BendingMomentBF, "bendingMomentBF", "N.m"),
];

fn members(f: &Fmu) -> [f64; 8] {
    MEMBERS.map(|(v, _, _)| f.get(v))
}

#[test]
fn the_eight_outputs_follow_strut_only_at_value_references_28_to_35() {
    for (i, (var, name, _)) in MEMBERS.iter().enumerate() {
        let info = var.info();
        assert_eq!(info.name, *name);
        assert_eq!(info.vr, 28 + i as u32, "{name}");
        assert_eq!(info.causality, Causality::Output);
        assert_eq!(info.variability, Variability::Continuous);
    }
    let xml = include_str!("../../../modelDescription/FourBarLandingGearStroke.xml");
    for (i, (_, name, unit)) in MEMBERS.iter().enumerate() {
        let index = 28 + i;
        let declared = format!("<!-- {index} --><ScalarVariable name=\"{name}\"");
        assert!(xml.contains(&declared), "{declared}");
        let at = xml.find(&declared).unwrap();
        assert!(xml[at..].contains(&format!("<Real unit=\"{unit}\"/>")));
        let output = format!(
            "<Unknown index=\"{index}\" dependencies=\"8 9\" dependenciesKind=\"dependent dependent\"/>"
        );
        assert!(xml.contains(&output), "{output}");
    }
}

#[test]
fn the_loads_are_the_model_cores_over_the_stroke() {
    for shape in [
        Shape {
            c_d: 2500.0,
            ..Shape::NOMINAL
        },
        Shape {
            a: 0.2,
            b: 0.4,
            l0: 0.35,
            law: ForceLaw::Paper,
            c_d: 800.0,
            ..Shape::NOMINAL
        },
        Shape {
            damper_law: DamperLaw::Orifice,
            c_q: 2500.0,
            rebound_factor: 3.0,
            ..Shape::NOMINAL
        },
    ] {
        for strut in [false, true] {
            let f = Fmu::new();
            shape.set_on(&f);
            assert_eq!(f.set_bool(Var::StrutOnly, strut), fmi2OK);
            assert_eq!(f.init(), fmi2OK);
            let gear = shape.gear().with_strut_only(strut);
            let travel = gear.travel();
            let mut t = 0.0;
            for i in 0..=100 {
                let x = -0.01 + (travel + 0.03) * f64::from(i) / 100.0;
                let rate = if i % 3 == 0 { -2.0 } else { 0.5 };
                assert_eq!(f.set(Var::Stroke, x), fmi2OK);
                assert_eq!(f.set(Var::StrokeRate, rate), fmi2OK);
                assert_eq!(f.step(t, 1e-3), fmi2OK);
                t += 1e-3;
                let o = gear.evaluate(x, rate);
                assert_eq!(
                    members(&f),
                    gear.member_loads(x, &o).to_array(),
                    "{shape:?} strut {strut} x = {x}"
                );
            }
        }
    }
}

/// For b = 1.5a under the exact law, from the FMU's own outputs: W = force, T = springForce +
/// damperForce, L = springLength, alpha: BC = AD = -W / sin(alpha), pin C = pin A = |BC|,
/// pin B = pin D = T a cos(alpha) / L, and both moments (a/2) W cos(alpha).
#[test]
fn the_closed_forms_of_a_gear_with_e_above_f() {
    let shape = Shape {
        c_d: 1500.0,
        ..Shape::NOMINAL
    };
    let f = shape.cs();
    let a = 0.2;
    let mut t = 0.0;
    for (x, rate) in [
        (0.02, 0.8),
        (0.07, 0.0),
        (0.15, -0.3),
        (0.3, 0.2),
        (0.5, 0.4),
    ] {
        assert_eq!(f.set(Var::Stroke, x), fmi2OK);
        assert_eq!(f.set(Var::StrokeRate, rate), fmi2OK);
        assert_eq!(f.step(t, 1e-3), fmi2OK);
        t += 1e-3;
        let (w, alpha, l) = (
            f.get(Var::Force),
            f.get(Var::Alpha),
            f.get(Var::SpringLength),
        );
        let tension = f.get(Var::SpringForce) + f.get(Var::DamperForce);
        assert!(w > 0.0, "in contact at {x}");
        let [bc, ad, pin_a, pin_b, pin_c, pin_d, m_de, m_bf] = members(&f);
        let close = |mine: f64, theirs: f64, what: &str| {
            assert!(
                (mine - theirs).abs() <= 1e-9 * theirs.abs().max(w),
                "x = {x}: {what}: {mine} vs {theirs}"
            )
        };
        close(bc, -w / alpha.sin(), "BC");
        close(ad, -w / alpha.sin(), "AD");
        close(pin_a, w / alpha.sin(), "pin A");
        close(pin_c, w / alpha.sin(), "pin C");
        close(pin_b, tension * a * alpha.cos() / l, "pin B");
        close(pin_d, tension * a * alpha.cos() / l, "pin D");
        close(m_de, a / 2.0 * w * alpha.cos(), "M DE");
        close(m_bf, a / 2.0 * w * alpha.cos(), "M BF");
    }
}

#[test]
fn off_the_ground_nothing_is_loaded_and_on_the_stop_the_frozen_spring_is() {
    let f = Shape::NOMINAL.cs();
    assert_eq!(f.set(Var::Stroke, -0.01), fmi2OK);
    assert_eq!(f.step(0.0, 1e-3), fmi2OK);
    assert_eq!(members(&f), [0.0; 8]);
    // Beyond the travel the links lie flat (alpha = 0) under the frozen spring tension
    // k_s (b + a/2 - L0) = 16 kN; the stop acts between E and F: no moment, BC and AD carry
    // -2b T / (3L) = -8 kN whatever the stroke on the stop.
    for (i, x) in [0.56, 0.6].into_iter().enumerate() {
        assert_eq!(f.set(Var::Stroke, x), fmi2OK);
        assert_eq!(f.step(1e-3 * (i + 1) as f64, 1e-3), fmi2OK);
        assert!(f.boolean(Var::Bottomed));
        let [bc, ad, .., m_de, m_bf] = members(&f);
        assert!(
            (bc + 8000.0).abs() <= 1e-9 * 8000.0 && bc == ad,
            "{bc} {ad}"
        );
        assert_eq!([m_de, m_bf], [0.0, 0.0]);
    }
}

#[test]
fn a_damper_lifting_the_wheel_off_still_loads_the_links() {
    // On rebound faster than the spring extends, the massless wheel lifts off (force 0), but
    // springForce + damperForce < 0 is what the links carry: they follow it.
    let f = Shape {
        c_d: 5000.0,
        ..Shape::NOMINAL
    }
    .cs();
    assert_eq!(f.set(Var::Stroke, 0.05), fmi2OK);
    assert_eq!(f.set(Var::StrokeRate, -5.0), fmi2OK);
    assert_eq!(f.step(0.0, 1e-3), fmi2OK);
    assert_eq!(f.get(Var::Force), 0.0);
    assert!(!f.boolean(Var::Contact));
    let tension = f.get(Var::SpringForce) + f.get(Var::DamperForce);
    assert!(tension < 0.0);
    let (alpha, l) = (f.get(Var::Alpha), f.get(Var::SpringLength));
    let pin_d = f.get(Var::PinForceD);
    assert!((pin_d - tension.abs() * 0.2 * alpha.cos() / l).abs() <= 1e-9 * pin_d);
    assert!(f.get(Var::AxialForceBC) > 0.0, "the links pulled: tension");
}

#[test]
fn the_struts_top_out_stop_is_the_solid_coil() {
    // Below stroke = 0 the strut's force k_stop x pulls the wheel through the closed coil:
    // the free body at the unloaded angle carries it between E and F, so BC = -W / sin(alpha).
    let f = Fmu::new();
    Shape::NOMINAL.set_on(&f);
    assert_eq!(f.set_bool(Var::StrutOnly, true), fmi2OK);
    assert_eq!(f.init(), fmi2OK);
    assert_eq!(f.set(Var::Stroke, -2e-4), fmi2OK);
    assert_eq!(f.step(0.0, 1e-3), fmi2OK);
    let (w, alpha) = (f.get(Var::Force), f.get(Var::Alpha));
    assert_eq!(w, -2000.0);
    assert_eq!(f.get(Var::SpringForce), 0.0);
    let bc = f.get(Var::AxialForceBC);
    assert!((bc + w / alpha.sin()).abs() <= 1e-9 * bc.abs(), "{bc}");
    assert!(bc > 0.0, "the pull stretches BC");
}

#[test]
fn a_load_that_overflows_is_refused_by_name() {
    // A gear 1000 times the nominal one: its bending moments are the force times lengths of
    // hundreds of metres. A damper force that keeps every cached output finite overflows them.
    let shape = Shape {
        a: 200.0,
        b: 300.0,
        l0: 240.0,
        law: ForceLaw::Exact,
        c_d: 1.0,
        ..Shape::NOMINAL
    };
    let gear: StrokeGear = shape.gear();
    let x = 0.3 * gear.travel();
    let largest = |v: &[f64]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let finite = |rate: f64| {
        let o = gear.evaluate(x, rate);
        largest(&[o.force, o.stiffness, o.damper_force]) < f64::MAX
    };
    // The largest rate whose cached outputs stay finite, to a factor 2.
    let mut rate = f64::MAX;
    while !finite(rate) {
        rate /= 2.0;
    }
    let o = gear.evaluate(x, rate);
    assert!(
        !gear.member_loads(x, &o).is_finite(),
        "the case overflows: {o:?}"
    );
    let f = shape.cs();
    assert_eq!(f.set(Var::Stroke, x), fmi2OK);
    assert_eq!(f.set(Var::StrokeRate, rate), fmi2OK);
    assert_eq!(f.step(0.0, 1e-3), fmi2OK, "{:?}", f.take_log());
    assert!(f.get(Var::Force).is_finite());
    let overflowing = MEMBERS
        .iter()
        .find(|(v, _, _)| {
            let vr = v.info().vr;
            let mut value = f64::NAN;
            let s = unsafe { gear_stroke::export::fmi2GetReal(f.c, &vr, 1, &mut value) };
            s != fmi2OK
        })
        .expect("a member load overflows");
    let m = f.last();
    assert_eq!(m.status, fmi2Error);
    assert!(
        m.raw.contains(overflowing.1) && m.raw.contains("the member loads overflow"),
        "{}",
        m.raw
    );
}
