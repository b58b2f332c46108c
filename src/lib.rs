//! Packaging and host side of the four-bar landing gear FMU: `host` loads
//! the packaged `.fmu` through its C API, as an importer would.

pub mod host;

/// Where the build script put the packaged FMU.
pub const FMU_PATH: &str = env!("FMU_PATH");
