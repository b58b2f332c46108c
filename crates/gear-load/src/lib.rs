//! `FourBarLandingGear.fmu`: the four-bar landing gear driven by its load. A
//! mass and an extra load go in; the equilibrium deflection, the link angles,
//! the spring and the tangent stiffness come out (crate `landing-gear-model`
//! solves it). Safe code: the FMI layer (`fmi2`) holds every `unsafe`, and
//! `export_fmu!` gives this crate its 44 `fmi2*` symbols.
#![deny(unsafe_code)]

pub mod model;
pub mod vars;

pub use fmi2::types;
pub use model::GearLoad;

/// The instance type behind an `fmi2Component` of this FMU.
pub type Instance = fmi2::instance::Instance<GearLoad>;

/// The 44 `fmi2*` symbols of the shared library.
pub mod export {
    fmi2::export_fmu!(crate::GearLoad);
}
