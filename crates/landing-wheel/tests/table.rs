//! The variable table generated from `modelDescription/LandingWheel.xml`.
use landing_wheel::vars::*;

#[test]
fn the_table_is_sound() {
    fmi_testing::check_variable_table::<Var>();
    assert!(Var::lookup(VarType::Integer, Var::Inertia.info().vr).is_none());
}

#[test]
fn two_continuous_states_and_no_event_indicators() {
    let caps = Var::CAPABILITIES;
    assert_eq!(caps.number_of_continuous_states, 2);
    assert_eq!(caps.number_of_event_indicators, 0);
    assert!(caps.provides_model_exchange && caps.can_interpolate_inputs);
    assert_eq!(Var::NOMINALS, &[100.0, 1.0]);
}

/// The instantiated defaults are the UAV main wheel (`LandingWheel::new` relies on it being
/// valid), at rest, and the inputs' start values a main wheel's share of 40 kg at 20 m/s.
#[test]
fn the_start_values_are_the_uav_main_wheel() {
    use fmi2::Model;
    use landing_gear_model::WheelParams;
    let m = <landing_wheel::LandingWheel as Model>::instantiated();
    let p = WheelParams::UAV_MAIN;
    for (var, value) in [
        (Var::Inertia, p.inertia),
        (Var::RollingRadius, p.rolling_radius),
        (Var::FrictionMax, p.friction_max),
        (Var::SlipStiffness, p.slip_stiffness),
        (Var::CorneringStiffness, p.cornering_stiffness),
        (Var::SlipSpeedFloor, p.slip_speed_floor),
        (Var::BearingDamping, p.bearing_damping),
        (Var::InitialSpin, p.initial_spin),
        // 40 kg × 9.81 m/s² / 2, as written in the XML.
        (Var::VerticalLoad, 196.2),
        (Var::ForwardSpeed, 20.0),
        (Var::SideSpeed, 0.0),
        (Var::Omega, 0.0),
        (Var::Impulse, 0.0),
    ] {
        assert_eq!(m.get_real(var), Some(value), "{var:?}");
    }
}

/// Every min and max of the modelDescription, refused just past it with the layer's one
/// message, accepted at it.
#[test]
fn the_declared_bounds_are_enforced() {
    fmi_testing::check_bounds::<landing_wheel::LandingWheel>(include_str!(
        "../../../modelDescription/LandingWheel.xml"
    ));
}
