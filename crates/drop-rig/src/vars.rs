//! The variable table, generated from `modelDescription/DropTestRig.xml` by
//! `build.rs`: adding a variable there adds a `Var` variant here, and the
//! exhaustive matches in `model.rs` stop compiling until the model handles it.

pub use fmi2::vars::{Causality, Start, VarInfo, VarType, Variability, Variable};

include!(concat!(env!("OUT_DIR"), "/variables.rs"));

/// The GUID of this FMU's interface (a hash of the variable table).
pub const GUID: &str = <Var as Variable>::GUID;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_sound() {
        fmi2::testing::check_variable_table::<Var>();
        assert!(Var::lookup(VarType::Integer, Var::Mass.info().vr).is_none());
    }

    #[test]
    fn two_continuous_states_and_no_event_indicators() {
        let caps = Var::CAPABILITIES;
        assert_eq!(caps.number_of_continuous_states, 2);
        assert_eq!(caps.number_of_event_indicators, 0);
        assert!(caps.provides_model_exchange && caps.can_interpolate_inputs);
    }
}
