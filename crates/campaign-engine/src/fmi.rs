//! FMI 2.0 Co-Simulation through the C API: the importer's loader
//! (crates/importer), under the names the master uses.
pub use fmi_importer::fmi2::{
    binary, status_name, Component, Instance, Library, Status, FATAL, OK, WARNING,
};
pub use fmi_importer::unpack::file_uri;
