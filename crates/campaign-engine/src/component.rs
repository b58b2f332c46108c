//! One FMU as the landing master and the gear units use it: its
//! modelDescription, its loaded binary and its resources, instances with the
//! status categories logged, parameters set by their type, and an instance's
//! messages as one line for an error.

use crate::fmi::{self, Instance, Library, Status};
use fmi_importer::md::{ModelDescription, VarType, Variable};
use std::fs;
use std::io::Cursor;
use std::path::Path;
use std::sync::Arc;

/// The categories every instance logs (the master adds logEvents on request).
pub const LOG_CATEGORIES: [&str; 3] = ["logStatusWarning", "logStatusError", "logStatusFatal"];

/// One unpacked FMU: its modelDescription and its loaded binary.
pub struct Fmu {
    pub md: ModelDescription,
    lib: Arc<Library>,
    resource_uri: String,
}

impl Fmu {
    /// The FMU unpacked in `dir`, whose modelDescription is `md`: its binary loaded.
    pub fn load(dir: &Path, md: ModelDescription) -> Result<Fmu, String> {
        let lib = Arc::new(Library::open(&fmi::binary(dir, &md.model_identifier))?);
        Ok(Fmu {
            resource_uri: fmi::file_uri(&dir.join("resources")),
            md,
            lib,
        })
    }

    /// Unpacks the .fmu at `path` into `dir` (a fresh folder per process) and
    /// loads its binary.
    pub fn open(path: &Path, dir: &Path) -> Result<Fmu, String> {
        let bytes = fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let _ = fs::remove_dir_all(dir);
        fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        fmi_importer::unpack::extract(Cursor::new(bytes), dir).map_err(|e| {
            format!(
                "cannot extract {} into {}: {e}",
                path.display(),
                dir.display()
            )
        })?;
        let text = fmi_importer::unpack::model_description(dir)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let md = ModelDescription::read(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        Fmu::load(dir, md)
    }

    /// A Co-Simulation instance logging [`LOG_CATEGORIES`], and the status of
    /// its fmi2SetDebugLogging.
    pub fn instantiate(&self, name: &str) -> Result<(Instance, Status), String> {
        let mut inst = Instance::new(
            Arc::clone(&self.lib),
            name,
            &self.md.guid,
            &self.resource_uri,
        )?;
        let status = inst.set_debug_logging(&LOG_CATEGORIES);
        Ok((inst, status))
    }
}

/// Sets the parameter `v` of `inst` to `value` by its type: a Real as it is,
/// an Integer that is a whole number, a Boolean that is 0 or 1. Err (`what`
/// first): a value its type cannot take, before any call.
pub fn set_parameter(
    inst: &mut Instance,
    v: &Variable,
    value: f64,
    what: &str,
) -> Result<Status, String> {
    let vr = [v.value_reference];
    Ok(match v.var_type {
        VarType::Real => inst.set_real(&vr, &[value]),
        VarType::Integer => {
            if value.fract() != 0.0 || value.abs() > i32::MAX as f64 {
                return Err(format!("{what}: not an integer"));
            }
            inst.set_integer(&vr, &[value as i32])
        }
        VarType::Boolean => {
            if value != 0.0 && value != 1.0 {
                return Err(format!("{what}: a Boolean is 0 or 1"));
            }
            inst.set_boolean(&vr, &[value as i32])
        }
        VarType::String => return Err(format!("{what}: String parameters are not supported")),
    })
}

/// The texts of the messages `inst` logged since the last take whose status
/// is `min` or worse, joined by "; " (the others are dropped).
pub fn take_texts(inst: &mut Instance, min: Status) -> String {
    let texts: Vec<String> = inst
        .take_messages()
        .into_iter()
        .filter(|m| m.0 >= min)
        .map(|m| m.2)
        .collect();
    texts.join("; ")
}
