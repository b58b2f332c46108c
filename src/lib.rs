//! Packaging and the main job of the four-bar landing gear FMU:
//! `packaging` zips the `.fmu` files (for the build script and `scripts/dist`);
//! the FMUs are loaded through the importer (crates/importer, `fmi_importer`).
#![deny(unsafe_code)]

pub mod packaging;
pub mod ssp;
pub mod trace;
/// Where the build script put the packaged FMU.
pub const FMU_PATH: &str = env!("FMU_PATH");
/// The folder of the FMI 3.0 FMUs (`target/fmu/fmi3`), written by build.rs.
pub const FMU3_DIR: &str = env!("FMU3_DIR");
