//! The FMI 3.0 C API for the models of the `fmi-core` crate's version-neutral core: the core's
//! [`fmi_core::instance::Instance`] (variable table, operations, FMU-state frame,
//! logger) behind FMI 3.0's functions, state machine and C types. A model
//! crate invokes [`export_fmu3!`] instead of `fmi2::export_fmu!` in its FMI 3.0
//! build (one binary exports one version).
//!
//! - `types`: the C types of `fmi3PlatformTypes.h` and `fmi3FunctionTypes.h`;
//! - `calls`: FMI 3.0's states and [`calls::Call`], generated from the table;
//! - `export`: the table of the 75 `fmi3*` functions (`fmi3_functions!`), their
//!   generic bodies and `export_fmu3!`;
//! - `values`: time and event indicators as variables, Int64 enumerations, the adjoint.
#![deny(unsafe_code)]
#![deny(unsafe_op_in_unsafe_fn)]

pub mod calls;
#[allow(unsafe_code)]
pub mod export;
pub mod types;
pub mod values;
