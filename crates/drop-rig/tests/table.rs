//! The variable table generated from `modelDescription/DropTestRig.xml`.
use drop_rig::vars::*;

#[test]
fn the_table_is_sound() {
    fmi_testing::check_variable_table::<Var>();
    assert!(Var::lookup(VarType::Integer, Var::Mass.info().vr).is_none());
}

#[test]
fn four_continuous_states_and_no_event_indicators() {
    let caps = Var::CAPABILITIES;
    assert_eq!(caps.number_of_continuous_states, 4);
    assert_eq!(caps.number_of_event_indicators, 0);
    assert!(caps.provides_model_exchange && caps.can_interpolate_inputs);
}

/// The instantiated defaults are valid (`DropTestRig::new` relies on it) and the nominal drop.
#[test]
fn the_start_values_are_the_nominal_drop() {
    use fmi2::Model;
    use landing_gear_model::RigParams;
    let m = <drop_rig::DropTestRig as Model>::instantiated();
    let p = RigParams::NOMINAL;
    for (var, value) in [
        (Var::Mass, p.mass),
        (Var::G, p.g),
        (Var::LiftFactor, p.lift_factor),
        (Var::SinkSpeed, p.sink_speed),
        (Var::DropHeight, p.drop_height),
        (Var::Z, 0.0),
        (Var::V, -2.0),
        (Var::GearForce, 0.0),
    ] {
        assert_eq!(m.get_real(var), Some(value), "{var:?}");
    }
}

/// Every min and max of the modelDescription, refused just past it with the layer's one
/// message, accepted at it.
#[test]
fn the_declared_bounds_are_enforced() {
    fmi_testing::check_bounds::<drop_rig::DropTestRig>(include_str!(
        "../../../modelDescription/DropTestRig.xml"
    ));
}
