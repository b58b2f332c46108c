//! `DropTestRig.fmu`: the drop-test rig, the smallest airframe for the
//! stroke-driven gear. A rigid mass moves vertically under gravity, the wing's
//! lift and the gear's force (crate `landing-gear-model`, `DropRig`): two
//! continuous states z and v, the gear force in, the stroke and stroke rate out.
//! Safe code: the FMI layer (`fmi2`) holds every `unsafe`, and `export_fmu!`
//! gives this crate its 44 `fmi2*` symbols.
#![deny(unsafe_code)]

pub mod model;
pub mod vars;

pub use fmi2::types;
pub use model::DropTestRig;

/// The instance type behind an `fmi2Component` of this FMU.
pub type Instance = fmi2::instance::Instance<DropTestRig>;

/// The 44 `fmi2*` symbols of the shared library.
pub mod export {
    fmi2::export_fmu!(crate::DropTestRig);
}
