//! The variable table, generated from `modelDescription/FourBarLandingGear.xml`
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
        assert!(lookup_var(VarType::String, Var::A.info().vr).is_none());
        assert!(lookup_var(VarType::Integer, Var::A.info().vr).is_none());
    }
}
