//! The landing master (campaigns, certify, the drop tests, the reports): the
//! FMI 2.0 Co-Simulation FMUs of an SSP system through their C API (`fmi`) and the
//! SSP (`ssp`), both the importer's (crates/importer), a fixed-step Gauss-Seidel zero-order-hold loop (`master`),
//! every figure of a landing (`metrics`), and the gear units of an airframe
//! landing stepped in one call per airframe step (`units`). The Python extension
//! module (crates/campaign-py) wraps it.
#![deny(unsafe_code)]

pub mod component;
pub mod fmi;
pub mod master;
pub mod metrics;
pub mod ssp;
pub mod units;

pub use master::{Options, Outcome, System};
