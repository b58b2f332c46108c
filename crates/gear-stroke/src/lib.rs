//! `FourBarLandingGearStroke.fmu`: the four-bar landing gear driven by its
//! stroke, the force element an airframe model couples to. The stroke and its
//! rate go in; the vertical force, its partial derivatives (stiffness, damping)
//! and the linkage configuration come out, in closed form (crate
//! `landing-gear-model`, `StrokeGear`). Safe code: the FMI layer (`fmi2`) holds
//! every `unsafe`, and `export_fmu!` gives this crate its 44 `fmi2*` symbols.
#![deny(unsafe_code)]

pub mod model;
pub mod vars;

pub use fmi2::types;
pub use model::GearStroke;

/// The instance type behind an `fmi2Component` of this FMU.
pub type Instance = fmi2::instance::Instance<GearStroke>;

/// The 44 `fmi2*` symbols of the shared library.
pub mod export {
    fmi2::export_fmu!(crate::GearStroke);
}
