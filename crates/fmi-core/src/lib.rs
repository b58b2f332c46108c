//! The version-neutral core of the FMI layer, for models written in safe Rust:
//! a model implements [`model::Model`]; the ABI crates (`fmi2`, `fmi3`) put an
//! [`instance::Instance`] behind their version's C functions.
//!
//! - `status`: the status codes both versions share;
//! - `vars`: what a variable table is (each model generates its own from its
//!   modelDescription source);
//! - `calls`: the state machine's states, and `declare_calls!`, which generates a
//!   version's `Call` from its table of functions;
//! - `model`: the trait a model implements, and `output_map!`, `field_map!`, `param_map!`;
//! - `inputs`: the Real inputs' derivatives, which the layer keeps for every model;
//! - `instance`: the state machine and the operations (safe);
//! - `fmustate`: FMU states and their versioned, checksummed frame;
//! - `logging`: the host's logger (either version's callback) with log categories;
//! - `boundary`: the pointer and argument checks and the status of a result,
//!   which every version's exports share.
//!
//! `unsafe` code lives in `boundary` and `logging` only: the boundary with the host.
#![deny(unsafe_code)]
#![deny(unsafe_op_in_unsafe_fn)]

#[allow(unsafe_code)]
pub mod boundary;
pub mod calls;
pub mod fmustate;
pub mod inputs;
pub mod instance;
#[allow(unsafe_code)]
pub mod logging;
pub mod model;
pub mod status;
pub mod vars;

pub use model::{Model, ModelError, Outcome};
