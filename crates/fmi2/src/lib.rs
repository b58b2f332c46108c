//! The FMI 2.0 C API (Model Exchange and Co-Simulation) for models written in
//! safe Rust on the version-neutral core (`fmi-core`): a model implements
//! [`model::Model`] and invokes [`export_fmu!`] once; the layer owns the rest.
//!
//! - `types`: the C types of the standard header, and the check that its status
//!   codes are the core's;
//! - `calls`: FMI 2.0's [`calls::Call`], generated from the table, and the state
//!   check (the states are the core's);
//! - `status`: fmi2GetStatus and friends;
//! - `export`: the table of the 44 `fmi2*` functions, their generic bodies, and
//!   `export_fmu!`, which generates the exported shims from the table.
//!
//! The core's modules and macros are re-exported under their names here
//! (`fmi2::model`, `fmi2::vars`, `fmi2::output_map!`, ...), so a model crate
//! needs this crate alone. `unsafe` code lives in `export` only.
#![deny(unsafe_code)]
#![deny(unsafe_op_in_unsafe_fn)]

pub mod calls;
#[allow(unsafe_code)]
pub mod export;
pub mod status;
pub mod types;

pub use fmi_core::{declare_calls, field_map, output_map, param_map};
pub use fmi_core::{fmustate, inputs, instance, logging, model, vars};
pub use fmi_core::{Model, ModelError, Outcome};
