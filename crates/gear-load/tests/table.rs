//! The variable table generated from `modelDescription/FourBarLandingGear.xml`.
use gear_load::vars::*;

#[test]
fn the_table_is_sound() {
    fmi_testing::check_variable_table::<Var>();
    assert!(Var::lookup(VarType::String, Var::A.info().vr).is_none());
    assert!(Var::lookup(VarType::Integer, Var::A.info().vr).is_none());
}

/// Every min and max of the modelDescription, refused just past it with the layer's one
/// message, accepted at it.
#[test]
fn the_declared_bounds_are_enforced() {
    fmi_testing::check_bounds::<gear_load::GearLoad>(include_str!(
        "../../../modelDescription/FourBarLandingGear.xml"
    ));
}
