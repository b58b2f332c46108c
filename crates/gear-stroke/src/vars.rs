//! The variable table, generated from `modelDescription/FourBarLandingGearStroke.xml`
//! by `build.rs`: adding a variable there adds a `Var` variant here, and the
//! exhaustive matches in `model.rs` stop compiling until the model handles it.

pub use fmi2::vars::{Causality, Start, VarInfo, VarType, Variability, Variable};

include!(concat!(env!("OUT_DIR"), "/variables.rs"));

/// The GUID of this FMU's interface (a hash of the variable table).
pub const GUID: &str = <Var as Variable>::GUID;

/// The variable of type `ty` with value reference `vr`, if there is one.
pub fn lookup_var(ty: VarType, vr: u32) -> Option<Var> {
    Var::lookup(ty, vr)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_sound() {
        fmi2::testing::check_variable_table::<Var>();
        assert!(lookup_var(VarType::String, Var::Stroke.info().vr).is_none());
        assert!(lookup_var(VarType::Real, Var::Contact.info().vr).is_none());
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
            ]
        );
        let caps = Var::CAPABILITIES;
        assert!(caps.provides_model_exchange);
        assert_eq!(caps.number_of_event_indicators, 3);
        assert_eq!(caps.number_of_continuous_states, 0);
        assert_eq!(Var::MODEL_IDENTIFIER, "FourBarLandingGearStroke");
        for (var, variability) in [
            (Var::KS, Variability::Tunable),
            (Var::CD, Variability::Tunable),
            (Var::KStop, Variability::Fixed),
            (Var::A, Variability::Fixed),
        ] {
            assert_eq!(var.info().variability, variability, "{var:?}");
        }
    }
}
