//! The dependencies that `modelDescription/LandingWheel.xml` declares in its
//! ModelStructure, against what the FMU does: each one is checked by moving the
//! knowns, at points where the slip is measured against |forwardSpeed| and where
//! it is measured against slipSpeedFloor.
mod common;

use common::{directional, me_with, set_states, Fmu};
use landing_wheel::export::*;
use landing_wheel::types::*;
use landing_wheel::vars::{Var, GUID, VARIABLES};
use quick_xml::events::Event;
use quick_xml::Reader;
use std::collections::BTreeMap;

const SOURCE: &str = include_str!("../../../modelDescription/LandingWheel.xml");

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

/// An ME instance with a bearing, at the states (omega, impulse) and the inputs.
fn me_at(x: [f64; 2], load: f64, forward: f64, side: f64) -> Fmu {
    let f = me_with(&[(Var::BearingDamping, 2e-4)]);
    assert_eq!(set_states(&f, x), fmi2OK);
    for (var, value) in [
        (Var::VerticalLoad, load),
        (Var::ForwardSpeed, forward),
        (Var::SideSpeed, side),
    ] {
        assert_eq!(f.set(var, value), fmi2OK);
    }
    f
}

/// Each declared dependency moves its unknown at a point of one of the two modes (the
/// slip against |forwardSpeed| and against slipSpeedFloor), none moves it without being
/// declared, and a dependency declared constant has the same factor at the two points of
/// each mode.
#[test]
fn outputs_and_derivatives_depend_on_exactly_the_declared_knowns() {
    let lists = model_structure();
    let knowns = [
        Var::VerticalLoad,
        Var::ForwardSpeed,
        Var::SideSpeed,
        Var::Omega,
        Var::Impulse,
    ];
    let modes = [
        (
            me_at([60.0, -1.5], 300.0, 18.0, 1.2),
            me_at([170.0, -4.0], 120.0, 22.0, -0.6),
        ),
        (
            me_at([0.3, -0.2], 300.0, 0.04, 1.2),
            me_at([-0.2, -0.1], 150.0, -0.06, 0.3),
        ),
    ];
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
                        let varies = moves.iter().any(|&(da, db)| da != db);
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
    assert_eq!(checked, 8 * 5, "six outputs and two derivatives");
    // No force feeds back into the vertical loop: nothing depends on the impulse but itself.
    for u in lists["Outputs"].iter().chain(&lists["Derivatives"]) {
        if u.var != Var::DragImpulse {
            assert!(!u.dependencies.contains(&Var::Impulse), "{:?}", u.var);
        }
    }
}

/// In initialization mode: the unknowns that change when one parameter or input is moved
/// by 10 % on a fresh instance, with |forwardSpeed| above or below slipSpeedFloor.
fn moved_by(known: Var, unknowns: &[Var], forward: f64) -> Vec<Var> {
    let base = [
        (Var::Inertia, 5e-3),
        (Var::RollingRadius, 0.11),
        (Var::FrictionMax, 0.75),
        (Var::SlipStiffness, 9.0),
        (Var::CorneringStiffness, 7.0),
        (Var::SlipSpeedFloor, 0.2),
        (Var::BearingDamping, 2e-4),
        (Var::InitialSpin, 40.0),
        (Var::VerticalLoad, 220.0),
        (Var::ForwardSpeed, forward),
        (Var::SideSpeed, 0.8),
    ];
    let read = |moved: Option<Var>| -> Vec<f64> {
        let f = Fmu::try_new("me", GUID, fmi2ModelExchange).0.unwrap();
        for (var, value) in base {
            let value = if Some(var) == moved {
                value * 1.1
            } else {
                value
            };
            assert_eq!(f.set(var, value), fmi2OK, "{var:?}");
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
fn initial_unknowns_depend_on_exactly_the_declared_parameters_and_inputs() {
    let initial = &model_structure()["InitialUnknowns"];
    let unknowns: Vec<Var> = initial.iter().map(|u| u.var).collect();
    assert_eq!(
        unknowns.len(),
        10,
        "the two states, their derivatives and the six outputs"
    );
    for known in [
        Var::Inertia,
        Var::RollingRadius,
        Var::FrictionMax,
        Var::SlipStiffness,
        Var::CorneringStiffness,
        Var::SlipSpeedFloor,
        Var::BearingDamping,
        Var::InitialSpin,
        Var::VerticalLoad,
        Var::ForwardSpeed,
        Var::SideSpeed,
    ] {
        let (fast, slow) = (
            moved_by(known, &unknowns, 12.0),
            moved_by(known, &unknowns, 0.05),
        );
        let moved: Vec<Var> = unknowns
            .iter()
            .copied()
            .filter(|u| fast.contains(u) || slow.contains(u))
            .collect();
        let declared: Vec<Var> = initial
            .iter()
            .filter(|u| u.dependencies.contains(&known))
            .map(|u| u.var)
            .collect();
        assert_eq!(moved, declared, "what {known:?} moves at initialization");
    }
}
