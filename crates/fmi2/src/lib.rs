//! A generic FMI 2.0 layer (Model Exchange and Co-Simulation) for models
//! written in safe Rust: a model implements [`model::Model`] and invokes
//! [`export_fmu!`] once; the layer owns the rest.
//!
//! - `types`: the C types of the standard header;
//! - `vars`: what a variable table is (each model generates its own from its
//!   modelDescription source);
//! - `calls`: the state machine (states, and the calls generated from the table);
//! - `model`: the trait a model implements;
//! - `inputs`: the Real inputs' derivatives, which the layer keeps for every model;
//! - `instance`: the state machine and the operations (safe);
//! - `fmustate`: FMU states and their versioned, checksummed frame;
//! - `logging`: the host's logger with log categories;
//! - `export`: the table of the 44 `fmi2*` functions, their generic bodies, and
//!   `export_fmu!`, which generates the exported shims from the table.
//!
//! `unsafe` code lives in `export` and `logging` only: the boundary with the host.
#![deny(unsafe_code)]
#![deny(unsafe_op_in_unsafe_fn)]

pub mod calls;
#[allow(unsafe_code)]
pub mod export;
pub mod fmustate;
pub mod inputs;
pub mod instance;
#[allow(unsafe_code)]
pub mod logging;
pub mod model;
pub mod types;
pub mod vars;

pub use model::{Model, ModelError, Outcome};
