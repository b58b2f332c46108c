//! FMI 2.0 Co-Simulation interface of the four-bar landing gear.
//!
//! - `types`: the C types of the standard header;
//! - `vars`: the variable table, generated from `modelDescription/`;
//! - `model`: the landing gear behind the variables (safe);
//! - `instance`: the state machine and the operations (safe);
//! - `fmustate`: FMU states and their versioned, checksummed bytes;
//! - `logging`: the host's logger with log categories;
//! - `export`: the 44 `fmi2*` symbols, the only `unsafe` code.
#![deny(unsafe_op_in_unsafe_fn)]

pub mod export;
pub mod fmustate;
pub mod instance;
pub mod logging;
pub mod model;
pub mod types;
pub mod vars;
