//! The variable table, generated from `modelDescription/modelDescription.xml`
//! by `build.rs`: adding a variable there adds a `Var` variant here, and the
//! exhaustive matches in `model.rs` stop compiling until the model handles it.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarType {
    pub fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    None,
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(&'static str),
}

#[derive(Clone, Copy, Debug)]
pub struct VarInfo {
    pub var: Var,
    pub name: &'static str,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub start: Start,
}

include!(concat!(env!("OUT_DIR"), "/variables.rs"));

impl Var {
    pub fn info(self) -> &'static VarInfo {
        // VARIABLES is generated in declaration order, so the discriminant is the index.
        &VARIABLES[self as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lookup_misses_unknown_references_and_types() {
        assert!(lookup_var(VarType::Real, 9999).is_none());
        assert!(lookup_var(VarType::String, Var::A.info().vr).is_none());
        assert!(lookup_var(VarType::Integer, Var::A.info().vr).is_none());
    }

    #[test]
    fn discriminants_index_the_table() {
        for (i, v) in VARIABLES.iter().enumerate() {
            assert_eq!(v.var as usize, i, "{}", v.name);
            assert_eq!(v.var.info().name, v.name);
            assert_eq!(lookup_var(v.ty, v.vr), Some(v.var));
        }
    }
}
