//! The member loads of the load-driven FMU (axialForceBC ... bendingMomentBF) through the C
//! API: their place in the variable table, their values against the model core and against
//! the closed forms of a b = 1.5a gear written from the FMU's own load, spring and angle
//! outputs, the nominal numbers at beta = 120 deg, the eq. 8 law and an overload.
mod common;

use common::{Fmu, Overloaded};
use gear_load::types::*;
use gear_load::vars::{Causality, Var, Variability, Variable};
use landing_gear_model::{ForceLaw, Gear, Members, Params};

const G: f64 = 9.81;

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

/// An initialized instance with `law` and the total load `w` (N): mass 0, load = w.
fn loaded(law: ForceLaw, w: f64) -> Fmu {
    let f = Fmu::new();
    assert_eq!(f.set_int(Var::ForceLaw, law.code()), fmi2OK);
    assert_eq!(f.set(Var::Mass, 0.0), fmi2OK);
    assert_eq!(f.set(Var::Load, w), fmi2OK);
    assert_eq!(f.init(), fmi2OK, "{:?}", f.take_log());
    f
}

#[test]
fn the_eight_outputs_come_last_at_value_references_23_to_30() {
    for (i, (var, name, _)) in MEMBERS.iter().enumerate() {
        let info = var.info();
        assert_eq!(info.name, *name);
        assert_eq!(info.vr, 23 + i as u32, "{name}");
        assert_eq!(info.causality, Causality::Output);
        assert_eq!(info.variability, Variability::Continuous);
    }
    assert_eq!(gear_load::vars::VARIABLES.len(), 30);
    let xml = include_str!("../../../modelDescription/FourBarLandingGear.xml");
    for (i, (_, name, unit)) in MEMBERS.iter().enumerate() {
        let index = 23 + i;
        let declared = format!("<!-- {index} --><ScalarVariable name=\"{name}\"");
        let at = xml.find(&declared).unwrap_or_else(|| panic!("{declared}"));
        assert!(xml[at..].contains(&format!("<Real unit=\"{unit}\"/>")));
        let output = format!(
            "<Unknown index=\"{index}\" dependencies=\"7 8\" dependenciesKind=\"dependent dependent\"/>"
        );
        assert!(xml.contains(&output), "{output}");
    }
}

#[test]
fn the_loads_are_the_free_body_of_the_solved_configuration() {
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        let gear = Gear::new(Params {
            law,
            ..Params::NOMINAL
        })
        .unwrap();
        let f = loaded(law, 0.0);
        let members_of = Members::new(0.2, 0.3);
        let mut t = 0.0;
        for i in 0..=60 {
            // From a pull beyond full extension to beyond the capacity.
            let w = gear.full_extension_load() * 1.2
                + (1.1 * gear.capacity() - 1.2 * gear.full_extension_load()) * f64::from(i) / 60.0;
            assert_eq!(f.set(Var::Load, w), fmi2OK);
            assert_eq!(f.step(t, 0.01), fmi2OK);
            t += 0.01;
            let expected = members_of
                .at(f.get(Var::Alpha), f.get(Var::SpringForce))
                .to_array();
            assert_eq!(members(&f), expected, "{law:?} W = {w}");
        }
    }
}

/// For b = 1.5a under the exact law, from the FMU's own outputs (W = verticalLoad, T =
/// springForce, L = springLength, alpha): BC = AD = -W / sin(alpha), pin C = pin A = |BC|,
/// pin B = pin D = T a cos(alpha) / L, both moments (a/2) W cos(alpha).
#[test]
fn the_closed_forms_of_a_gear_with_e_above_f() {
    let a = 0.2;
    for w in [200.0, 40.0 * G, 1608.82, 3000.0, 3500.0] {
        let f = loaded(ForceLaw::Exact, w);
        let (alpha, tension, l) = (
            f.get(Var::Alpha),
            f.get(Var::SpringForce),
            f.get(Var::SpringLength),
        );
        let [bc, ad, pin_a, pin_b, pin_c, pin_d, m_de, m_bf] = members(&f);
        let close = |mine: f64, theirs: f64, what: &str| {
            assert!(
                (mine - theirs).abs() <= 1e-9 * theirs.abs().max(w),
                "W = {w}: {what}: {mine} vs {theirs}"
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
fn the_nominal_numbers_at_beta_120_deg() {
    // The load that holds the nominal gear at beta = 120 deg, from the model core's law.
    let w = Gear::new(Params::NOMINAL)
        .unwrap()
        .load_at(60.0_f64.to_radians());
    let f = loaded(ForceLaw::Exact, w);
    assert!((f.get(Var::Beta).to_degrees() - 120.0).abs() <= 1e-9);
    assert!((f.get(Var::VerticalLoad) - 1608.82).abs() <= 0.005);
    assert!((f.get(Var::SpringForce) - 2457.51).abs() <= 0.005);
    let [bc, ad, pin_a, pin_b, pin_c, pin_d, m_de, m_bf] = members(&f);
    for (value, printed) in [
        (bc, -1857.71),
        (ad, -1857.71),
        (pin_a, 1857.71),
        (pin_c, 1857.71),
        (pin_b, 928.85),
        (pin_d, 928.85),
        (m_de, 80.44),
        (m_bf, 80.44),
    ] {
        assert!((value - printed).abs() <= 0.005, "{value} vs {printed}");
    }
}

#[test]
fn under_eq8_the_links_carry_the_spring_not_the_papers_load() {
    // Eq. 8's W is half the load that balances its spring (b = 1.5a): the links carry the
    // spring's T, so BC = -2 W / sin(alpha) at eq. 8's equilibrium.
    let w = 1000.0;
    let f = loaded(ForceLaw::Paper, w);
    let alpha = f.get(Var::Alpha);
    let bc = f.get(Var::AxialForceBC);
    assert!(
        (bc + 2.0 * w / alpha.sin()).abs() <= 1e-9 * bc.abs(),
        "{bc}"
    );
}

#[test]
fn an_overload_holds_the_loads_of_the_snap_through() {
    let gear = Gear::new(Params::NOMINAL).unwrap();
    let f = loaded(ForceLaw::Exact, 1.5 * gear.capacity());
    assert!(f.overloaded());
    let peak = gear.at_capacity();
    let expected = Members::new(0.2, 0.3).at(peak.alpha, peak.spring_force);
    let [bc, .., pin_d, m_de, _] = members(&f);
    assert!((bc - expected.axial_force_bc).abs() <= 1e-9 * bc.abs());
    assert!((pin_d - expected.pin_force_d).abs() <= 1e-9 * pin_d);
    assert!((m_de - expected.bending_moment_de).abs() <= 1e-9 * m_de);
    // The free body carries the capacity, not the load asked for.
    assert!((expected.pin_load - gear.capacity()).abs() <= 1e-9 * gear.capacity());
}
