//! The dependencies that `modelDescription/DropTestRig.xml` declares in its
//! ModelStructure, against what the FMU does. Masters build their loop graphs
//! from them (OMSimulator reports an algebraic loop through the gear if stroke
//! is said to depend on gearForce), so each one is checked by moving the knowns.
mod common;

use common::{directional, set_all_states, Fmu};
use drop_rig::export::*;
use drop_rig::types::*;
use drop_rig::vars::{Var, GUID, VARIABLES};
use quick_xml::events::Event;
use quick_xml::Reader;
use std::collections::BTreeMap;

const SOURCE: &str = include_str!("../../../modelDescription/DropTestRig.xml");

/// One `<Unknown>`: the variable, what it depends on, and how.
#[derive(Debug)]
struct Unknown {
    var: Var,
    dependencies: Vec<Var>,
    kinds: Vec<String>,
}

/// The Unknowns of each ModelStructure list, by list name.
fn model_structure() -> BTreeMap<String, Vec<Unknown>> {
    // The n-th ScalarVariable (1-based) is VARIABLES[n - 1]: the table keeps declaration order.
    let by_index = |i: &str| VARIABLES[i.parse::<usize>().unwrap() - 1].var;
    let mut lists: BTreeMap<String, Vec<Unknown>> = BTreeMap::new();
    let mut list = String::new();
    let mut reader = Reader::from_str(SOURCE);
    loop {
        match reader.read_event().unwrap() {
            Event::Start(e) => list = String::from_utf8_lossy(e.name().as_ref()).into_owned(),
            Event::Empty(e) if e.name().as_ref() == b"Unknown" => {
                let mut attrs = BTreeMap::new();
                for a in e.attributes() {
                    let a = a.unwrap();
                    attrs.insert(
                        String::from_utf8_lossy(a.key.as_ref()).into_owned(),
                        a.unescape_value().unwrap().into_owned(),
                    );
                }
                let words = |key: &str| -> Vec<String> {
                    attrs
                        .get(key)
                        .expect("every Unknown declares its dependencies")
                        .split_whitespace()
                        .map(String::from)
                        .collect()
                };
                lists.entry(list.clone()).or_default().push(Unknown {
                    var: by_index(&attrs["index"]),
                    dependencies: words("dependencies").iter().map(|i| by_index(i)).collect(),
                    kinds: attrs
                        .get("dependenciesKind")
                        .map(|_| words("dependenciesKind"))
                        .unwrap_or_default(),
                });
            }
            Event::Eof => break,
            _ => {}
        }
    }
    lists
}

/// An ME instance at the states x (z, v, zWheel, vWheel) and gear force, without a wheel or
/// with the example wheel on a damped tyre.
fn me_at(wheel: bool, x: [f64; 4], force: f64) -> Fmu {
    let f = Fmu::try_new("me", GUID, fmi2ModelExchange).0.unwrap();
    assert_eq!(f.set(Var::LiftFactor, 0.2), fmi2OK);
    if wheel {
        assert_eq!(f.set(Var::WheelMass, 1.0), fmi2OK);
        assert_eq!(f.set(Var::TyreDamping, 50.0), fmi2OK);
    }
    assert_eq!(f.init(), fmi2OK);
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2OK);
    assert_eq!(set_all_states(&f, x), fmi2OK);
    assert_eq!(f.set(Var::GearForce, force), fmi2OK);
    f
}

/// Each declared dependency moves its unknown in one of the two modes (without and with a
/// wheel), none moves it in either without being declared, and a dependency declared constant
/// or fixed has the same factor at two points of a mode where it moves.
#[test]
fn outputs_and_derivatives_depend_on_exactly_the_declared_knowns() {
    let lists = model_structure();
    let knowns = [Var::GearForce, Var::Z, Var::V, Var::ZWheel, Var::VWheel];
    // Two points per mode; with the wheel, the tyre pressed at the first and in the air at
    // the second.
    let points = |wheel| {
        (
            me_at(wheel, [-0.03, -1.1, -0.002, -0.4], 700.0),
            me_at(wheel, [0.02, 0.4, 0.05, 0.3], 150.0),
        )
    };
    let modes = [points(false), points(true)];
    let mut checked = 0;
    for name in ["Outputs", "Derivatives"] {
        for u in &lists[name] {
            assert_eq!(u.kinds.len(), u.dependencies.len(), "{:?}", u.var);
            for &known in &knowns {
                let moves: Vec<(f64, f64)> = modes
                    .iter()
                    .map(|(a, b)| {
                        (
                            directional(a, &[u.var], known)[0],
                            directional(b, &[u.var], known)[0],
                        )
                    })
                    .collect();
                let moved = moves.iter().any(|&(da, db)| da != 0.0 || db != 0.0);
                match u.dependencies.iter().position(|&d| d == known) {
                    None => assert!(
                        !moved,
                        "{:?} moves with {known:?} but does not list it",
                        u.var
                    ),
                    Some(i) => {
                        assert!(
                            moved,
                            "{:?} lists {known:?} but does not move with it",
                            u.var
                        );
                        let kind = u.kinds[i].as_str();
                        let varies = moves
                            .iter()
                            .any(|&(da, db)| da != db && da != 0.0 && db != 0.0)
                            || moves.iter().any(|&(da, db)| (da == 0.0) != (db == 0.0));
                        assert_eq!(
                            kind == "dependent",
                            varies,
                            "{:?} on {known:?}: declared {kind}, factors {moves:?}",
                            u.var
                        );
                    }
                }
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 12 * 5, "eight outputs and four derivatives");
    // The coupling signals: no direct feedthrough from the gear's force.
    let outputs = &lists["Outputs"];
    for u in outputs
        .iter()
        .filter(|u| matches!(u.var, Var::Stroke | Var::StrokeRate))
    {
        assert!(!u.dependencies.contains(&Var::GearForce));
    }
}

/// In initialization mode: the unknowns that change when one parameter or the input is
/// moved on a fresh instance, without a wheel or with one.
fn moved_by(known: Var, unknowns: &[Var], wheel: bool) -> Vec<Var> {
    let base = [
        (Var::Mass, 40.0),
        (Var::G, 9.81),
        (Var::LiftFactor, 0.2),
        (Var::SinkSpeed, 2.0),
        (Var::DropHeight, 0.03),
        (Var::GearForce, 300.0),
        (Var::WheelMass, if wheel { 1.0 } else { 0.0 }),
        (Var::TyreStiffness, 1.5e5),
        (Var::TyreDamping, 50.0),
    ];
    let read = |moved: Option<Var>| -> Vec<f64> {
        let f = Fmu::try_new("me", GUID, fmi2ModelExchange).0.unwrap();
        for (var, value) in base {
            let value = if Some(var) == moved {
                value * 1.1
            } else {
                value
            };
            assert_eq!(f.set(var, value), fmi2OK);
        }
        unsafe {
            assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(f.c), fmi2OK);
        }
        unknowns.iter().map(|&u| f.get(u)).collect()
    };
    let (before, after) = (read(None), read(Some(known)));
    unknowns
        .iter()
        .zip(before.iter().zip(&after))
        .filter(|(_, (x, y))| x != y)
        .map(|(&u, _)| u)
        .collect()
}

#[test]
fn initial_unknowns_depend_on_exactly_the_declared_parameters_and_input() {
    let initial = &model_structure()["InitialUnknowns"];
    let unknowns: Vec<Var> = initial.iter().map(|u| u.var).collect();
    assert_eq!(
        unknowns.len(),
        16,
        "the four states, their derivatives and the eight outputs"
    );
    for known in [
        Var::Mass,
        Var::G,
        Var::LiftFactor,
        Var::SinkSpeed,
        Var::DropHeight,
        Var::GearForce,
        Var::WheelMass,
        Var::TyreStiffness,
        Var::TyreDamping,
    ] {
        let (without, with) = (
            moved_by(known, &unknowns, false),
            moved_by(known, &unknowns, true),
        );
        let moved: Vec<Var> = unknowns
            .iter()
            .copied()
            .filter(|u| without.contains(u) || with.contains(u))
            .collect();
        let declared: Vec<Var> = initial
            .iter()
            .filter(|u| u.dependencies.contains(&known))
            .map(|u| u.var)
            .collect();
        assert_eq!(moved, declared, "what {known:?} moves at initialization");
    }
}
