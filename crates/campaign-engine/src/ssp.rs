//! The SSP files the master reads: the importer's SSP model (crates/importer).
pub use fmi_importer::ssp::{
    open, Bound, Component, Connection, SystemStructure, UnpackedFmu, Value,
};
