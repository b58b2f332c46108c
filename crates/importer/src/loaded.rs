//! An FMU loaded from its `.fmu`, of either FMI version: its unpacked folder,
//! modelDescription and binary ([`crate::fmi2::Fmu`], [`crate::fmi3::Fmu`]).
use crate::unpack::Unpacked;
use landing_gear_md::ModelDescription;
use std::path::Path;
use std::sync::Arc;

/// Reads a modelDescription.xml of FMI version `version` (the interfaces'
/// modelIdentifier given; else the error `no_interface`).
pub(crate) fn read(
    xml: &str,
    version: &str,
    no_interface: &str,
) -> Result<ModelDescription, String> {
    let md = ModelDescription::read(xml).map_err(|e| format!("modelDescription.xml: {e}"))?;
    if md.fmi_version != version {
        return Err(format!(
            "modelDescription.xml: fmiVersion is {:?}, not {version}",
            md.fmi_version
        ));
    }
    if md.model_identifier.is_empty() {
        return Err(no_interface.to_string());
    }
    Ok(md)
}

pub struct Loaded<L> {
    pub library: Arc<L>,
    pub md: ModelDescription,
    // Removed after the library is closed (fields drop in order).
    unpacked: Unpacked,
}

impl<L> std::ops::Deref for Loaded<L> {
    type Target = L;
    fn deref(&self) -> &L {
        &self.library
    }
}

impl<L> Loaded<L> {
    /// Unpacks `path` into a fresh temporary folder, reads its
    /// modelDescription with `read` and opens its binary with `open` (given
    /// the folder and the modelDescription).
    pub(crate) fn unpack_and_open(
        path: &Path,
        read: impl FnOnce(&str) -> Result<ModelDescription, String>,
        open: impl FnOnce(&Path, &ModelDescription) -> Result<L, String>,
    ) -> Result<Loaded<L>, String> {
        let unpacked = Unpacked::fmu(path)?;
        let md = read(&unpacked.model_description)?;
        let library = open(&unpacked.dir, &md)?;
        Ok(Loaded {
            library: Arc::new(library),
            md,
            unpacked,
        })
    }

    /// The folder the FMU is unpacked in.
    pub fn dir(&self) -> &Path {
        &self.unpacked.dir
    }

    /// The value reference of the variable `name` in the modelDescription.
    pub fn value_reference(&self, name: &str) -> Option<u32> {
        self.md.variable(name).map(|v| v.value_reference)
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.value_reference(name)
            .unwrap_or_else(|| panic!("the FMU has no variable {name}"))
    }
}
