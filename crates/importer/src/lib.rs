//! The importer side of the FMUs: one loader for FMI 2.0 ([`fmi2`]) and FMI
//! 3.0 ([`fmi3`]) over the platform's dynamic loader ([`library`]), with the
//! entry points generated from the layers' tables of functions; the
//! modelDescription read into landing_gear_md's tree; the FMU archives
//! ([`unpack`]) and the platforms' binary folders ([`platform`]).
#![deny(unsafe_code)]

#[allow(unsafe_code)]
pub mod fmi2;
#[allow(unsafe_code)]
pub mod fmi3;
#[allow(unsafe_code)]
pub mod library;
pub mod loaded;
#[allow(unsafe_code)]
pub mod log;
pub mod platform;
pub mod ssp;
pub mod unpack;

pub use landing_gear_md as md;
pub use log::LogMessage;
