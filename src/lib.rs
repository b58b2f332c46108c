//! What the root package's binaries share: where the build script put the
//! packaged FMUs, and the line format of the C-API traces. The packaging is
//! crates/packaging, the importer crates/importer (`fmi_importer`).
#![deny(unsafe_code)]

pub mod trace;
/// Where the build script put the packaged FMU.
pub const FMU_PATH: &str = env!("FMU_PATH");
/// The folder of the FMI 3.0 FMUs (`target/fmu/fmi3`), written by build.rs.
pub const FMU3_DIR: &str = env!("FMU3_DIR");
