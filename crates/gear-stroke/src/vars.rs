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
    fn lookup_misses_unknown_references_and_types() {
        assert!(lookup_var(VarType::Real, 9999).is_none());
        assert!(lookup_var(VarType::String, Var::Stroke.info().vr).is_none());
        assert!(lookup_var(VarType::Integer, Var::Stroke.info().vr).is_none());
        assert!(lookup_var(VarType::Real, Var::Contact.info().vr).is_none());
    }

    #[test]
    fn discriminants_index_the_table() {
        for (i, v) in VARIABLES.iter().enumerate() {
            assert_eq!(v.var as usize, i, "{}", v.name);
            assert_eq!(v.var.info().name, v.name);
            assert_eq!(lookup_var(v.ty, v.vr), Some(v.var));
        }
    }

    #[test]
    fn log_categories_are_the_layers() {
        let mut declared = Var::LOG_CATEGORIES.to_vec();
        let mut names = fmi2::logging::Category::names();
        declared.sort();
        names.sort();
        assert_eq!(declared, names);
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
