//! The in-process host of the layer (`fmi_testing`) on this FMU, and what the
//! gear's tests add to it.
#![allow(dead_code)]

use gear_load::vars::{Var, Variable};
use gear_load::GearLoad;

#[allow(unused_imports)]
pub use fmi_testing::{callbacks, Message};

pub type Fmu = fmi_testing::Fmu<GearLoad>;

pub fn vr(var: Var) -> u32 {
    var.info().vr
}

pub trait Overloaded {
    fn overloaded(&self) -> bool;
}

impl Overloaded for Fmu {
    fn overloaded(&self) -> bool {
        self.boolean(Var::Overloaded)
    }
}
