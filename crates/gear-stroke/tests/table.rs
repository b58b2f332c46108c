//! The variable table generated from `modelDescription/FourBarLandingGearStroke.xml`.
use gear_stroke::vars::*;

#[test]
fn the_table_is_sound() {
    fmi_testing::check_variable_table::<Var>();
    assert!(Var::lookup(VarType::String, Var::Stroke.info().vr).is_none());
    assert!(Var::lookup(VarType::Real, Var::Contact.info().vr).is_none());
}

#[test]
fn the_interface_is_the_issues() {
    let names: Vec<&str> = VARIABLES.iter().map(|v| v.name).collect();
    assert_eq!(
        names,
        [
            "a",
            "b",
            "L0",
            "k_s",
            "c_d",
            "k_stop",
            "forceLaw",
            "stroke",
            "strokeRate",
            "force",
            "stiffness",
            "damping",
            "alpha",
            "beta",
            "theta3",
            "theta4",
            "height",
            "springLength",
            "springForce",
            "damperForce",
            "contact",
            "snapThrough",
            "bottomed",
            "capacity",
            "strokeAtCapacity",
            "travel",
            "strutOnly",
            "damperLaw",
            "c_q",
            "reboundFactor",
            "axialForceBC",
            "axialForceAD",
            "pinForceA",
            "pinForceB",
            "pinForceC",
            "pinForceD",
            "bendingMomentDE",
            "bendingMomentBF",
        ]
    );
    let caps = Var::CAPABILITIES;
    assert!(caps.provides_model_exchange);
    assert_eq!(caps.number_of_event_indicators, 4);
    assert_eq!(caps.number_of_continuous_states, 0);
    assert_eq!(Var::MODEL_IDENTIFIER, "FourBarLandingGearStroke");
    for (var, variability) in [
        (Var::KS, Variability::Tunable),
        (Var::CD, Variability::Tunable),
        (Var::KStop, Variability::Fixed),
        (Var::A, Variability::Fixed),
        (Var::DamperLaw, Variability::Fixed),
        (Var::CQ, Variability::Tunable),
        (Var::ReboundFactor, Variability::Tunable),
    ] {
        assert_eq!(var.info().variability, variability, "{var:?}");
    }
    // The value references of issue 19's damper.
    let vrs = [Var::DamperLaw, Var::CQ, Var::ReboundFactor].map(|v| v.info().vr);
    assert_eq!(vrs, [40, 41, 42]);
    assert_eq!(Var::DamperLaw.info().ty, VarType::Integer);
}

/// Every min and max of the modelDescription, refused just past it with the layer's one
/// message, accepted at it.
#[test]
fn the_declared_bounds_are_enforced() {
    fmi_testing::check_bounds::<gear_stroke::GearStroke>(include_str!(
        "../../../modelDescription/FourBarLandingGearStroke.xml"
    ));
}
