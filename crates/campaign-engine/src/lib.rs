//! The compiled master of landing campaigns: the FMI 2.0 Co-Simulation FMUs of
//! an SSP system through their C API (`fmi`) and the SSP (`ssp`), both the
//! importer's (crates/importer), a fixed-step Gauss-Seidel zero-order-hold loop
//! (`master`) and the landing's figures (`metrics`). The Python extension
//! module (crates/campaign-py) wraps it.
#![deny(unsafe_code)]

pub mod fmi;
pub mod master;
pub mod metrics;
pub mod ssp;

pub use master::{Options, Outcome, System};
