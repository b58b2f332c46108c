//! Packaging of the FMUs the project ships: the list of them, the FMI
//! platform folders, and the zip of one `.fmu` from its modelDescription,
//! documentation and one binary per platform.
//!
//! Shared by the root build script (`build.rs` includes this file with
//! `#[path]`: the host-only FMUs in `target/fmu/`) and `src/bin/package.rs`
//! (`scripts/dist`: every platform, in `target/dist/`), so both write the
//! same archive, and the SSP file of the drop test (`ssp.rs`). It uses only std,
//! zip and landing-gear-md.
use std::io::Write;
use std::path::{Path, PathBuf};

/// One FMU the project ships: the cdylib crate that implements it and the
/// files packaged with it (paths relative to the repository root).
pub struct FmuSource {
    /// Cargo package of the cdylib (`cargo build -p`).
    pub package: &'static str,
    /// Its library name: the file stem cargo gives the cdylib.
    pub library: &'static str,
    /// The modelDescription source (rendered with the derived GUID).
    pub model_description: &'static str,
    /// The documentation page template (gets the variable table and the GUID).
    pub documentation: &'static str,
    /// Other files: (path inside the FMU, source file).
    pub files: &'static [(&'static str, &'static str)],
    /// What the build depends on, for the build script's rerun-if-changed.
    pub sources: &'static [&'static str],
}

/// The crates every FMU is built from, besides its own.
const SHARED_SOURCES: &[&str] = &["crates/fmi2", "crates/model", "crates/md"];

/// Every FMU the project ships. Another FMU is one more entry here. The first
/// is the landing gear that the main job (`src/main.rs`) loads.
pub const FMUS: &[FmuSource] = &[
    FmuSource {
        package: "gear-load",
        library: "gear_load",
        model_description: "modelDescription/FourBarLandingGear.xml",
        documentation: "modelDescription/documentation/index.html",
        // Figure 3 of docs/validation.md (scripts/report), in its compact form.
        files: &[(
            "documentation/load_deflection.png",
            "docs/figures/fmu_load_deflection.png",
        )],
        sources: &["crates/gear-load"],
    },
    FmuSource {
        package: "gear-stroke",
        library: "gear_stroke",
        model_description: "modelDescription/FourBarLandingGearStroke.xml",
        documentation: "modelDescription/documentation/FourBarLandingGearStroke.html",
        files: &[],
        sources: &["crates/gear-stroke"],
    },
    FmuSource {
        package: "drop-rig",
        library: "drop_rig",
        model_description: "modelDescription/DropTestRig.xml",
        documentation: "modelDescription/documentation/DropTestRig.html",
        files: &[],
        sources: &["crates/drop-rig"],
    },
];

impl FmuSource {
    /// Everything the FMU is built from, for the build script's rerun-if-changed.
    pub fn watched(&self) -> Vec<&'static str> {
        let mut watched = SHARED_SOURCES.to_vec();
        watched.extend(self.sources);
        watched.extend([self.model_description, self.documentation]);
        watched.extend(self.files.iter().map(|(_, file)| *file));
        watched
    }
}

/// `DropTest.ssp`: the drop test as an SSP file, the stroke-driven gear under the
/// drop-test rig: 40 kg at 2 m/s with no lift on the nominal gear without damper,
/// 0 to 0.3 s, and OMSimulator's fixed-step master at 1e-4 s (the step the stop
/// stiffness k_stop = 1e7 N/m needs under 40 kg: see docs/model.md).
pub fn drop_test(fmu_dir: &Path, out_dir: &Path) -> Result<PathBuf, String> {
    use crate::ssp::{Component, Connection, System, Value};
    let read = |id: &str| -> Result<(landing_gear_md::ModelDescription, Vec<u8>), String> {
        let fmu = fmu_dir.join(format!("{id}.fmu"));
        let bytes = read_bytes(&fmu)?;
        let mut zip = zip::ZipArchive::new(std::io::Cursor::new(&bytes))
            .map_err(|e| format!("{}: {e}", fmu.display()))?;
        let mut xml = String::new();
        std::io::Read::read_to_string(
            &mut zip
                .by_name("modelDescription.xml")
                .map_err(|e| format!("{}: {e}", fmu.display()))?,
            &mut xml,
        )
        .map_err(|e| format!("{}: {e}", fmu.display()))?;
        let md = landing_gear_md::ModelDescription::parse(&xml)
            .map_err(|e| format!("{}: {e}", fmu.display()))?;
        Ok((md, bytes))
    };
    let (gear, gear_fmu) = read("FourBarLandingGearStroke")?;
    let (rig, rig_fmu) = read("DropTestRig")?;
    let gear_parameters = [
        ("a", Value::Real(0.2)),
        ("b", Value::Real(0.3)),
        ("L0", Value::Real(0.24)),
        ("k_s", Value::Real(1e5)),
        ("c_d", Value::Real(0.0)),
    ];
    let rig_parameters = [
        ("mass", Value::Real(40.0)),
        ("sinkSpeed", Value::Real(2.0)),
        ("liftFactor", Value::Real(0.0)),
    ];
    let components = [
        Component {
            name: "rig",
            md: &rig,
            parameters: &rig_parameters,
        },
        Component {
            name: "gear",
            md: &gear,
            parameters: &gear_parameters,
        },
    ];
    let connections = [
        Connection {
            from: ("rig", "stroke"),
            to: ("gear", "stroke"),
        },
        Connection {
            from: ("rig", "strokeRate"),
            to: ("gear", "strokeRate"),
        },
        Connection {
            from: ("gear", "force"),
            to: ("rig", "gearForce"),
        },
    ];
    let ssd = crate::ssp::system_structure(&System {
        name: "DropTest",
        description: "A 40 kg drop test of the four-bar landing gear: DropTestRig on FourBarLandingGearStroke",
        components: &components,
        connections: &connections,
        start_time: 0.0,
        stop_time: 0.3,
        step_size: 1e-4,
    })?;
    let entries = vec![
        ("SystemStructure.ssd".to_string(), ssd.into_bytes()),
        (crate::ssp::resource(&rig), rig_fmu),
        (crate::ssp::resource(&gear), gear_fmu),
    ];
    std::fs::create_dir_all(out_dir)
        .map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    let path = out_dir.join("DropTest.ssp");
    write_zip(&path, &entries)?;
    Ok(path)
}

/// An FMI 2.0 platform: its folder under `binaries/` and how a cdylib is
/// named there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Platform {
    Linux64,
    Win64,
    Darwin64,
}

impl Platform {
    pub const ALL: [Platform; 3] = [Platform::Linux64, Platform::Win64, Platform::Darwin64];

    /// The folder name under `binaries/`.
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Darwin64 => "darwin64",
        }
    }

    pub fn from_folder(name: &str) -> Option<Platform> {
        Platform::ALL.into_iter().find(|p| p.folder() == name)
    }

    /// The platform of a Rust target triple (x86_64-unknown-linux-gnu, ...).
    pub fn of_target(triple: &str) -> Option<Platform> {
        let arch = triple.split('-').next().unwrap_or("");
        if triple.contains("-linux-") && arch == "x86_64" {
            Some(Platform::Linux64)
        } else if triple.contains("-windows-") && arch == "x86_64" {
            Some(Platform::Win64)
        } else if triple.contains("-apple-darwin") {
            Some(Platform::Darwin64)
        } else {
            None
        }
    }

    pub fn extension(self) -> &'static str {
        match self {
            Platform::Linux64 => "so",
            Platform::Win64 => "dll",
            Platform::Darwin64 => "dylib",
        }
    }

    /// The file cargo writes for the cdylib `library`.
    pub fn cargo_file(self, library: &str) -> String {
        let prefix = if self == Platform::Win64 { "" } else { "lib" };
        format!("{prefix}{library}.{}", self.extension())
    }
}

/// The path of an FMU's binary inside the archive.
pub fn binary_entry(platform: Platform, model_identifier: &str) -> String {
    format!(
        "binaries/{}/{model_identifier}.{}",
        platform.folder(),
        platform.extension()
    )
}

/// The modelIdentifier of an FMU: the name of its `.fmu` and its binaries.
pub fn model_identifier(root: &Path, fmu: &FmuSource) -> Result<String, String> {
    let source = read_text(&root.join(fmu.model_description))?;
    let md = landing_gear_md::ModelDescription::parse(&source)
        .map_err(|e| format!("{}: {e}", fmu.model_description))?;
    Ok(md.model_identifier)
}

/// Zips `<out_dir>/<modelIdentifier>.fmu` from the FMU's sources under
/// `root` and one binary per platform (the bytes of the cdylib).
/// Returns the path of the written FMU.
pub fn package(
    root: &Path,
    fmu: &FmuSource,
    binaries: &[(Platform, Vec<u8>)],
    out_dir: &Path,
) -> Result<PathBuf, String> {
    let source = read_text(&root.join(fmu.model_description))?;
    let xml =
        landing_gear_md::render(&source).map_err(|e| format!("{}: {e}", fmu.model_description))?;
    let md = landing_gear_md::ModelDescription::parse(&source)
        .map_err(|e| format!("{}: {e}", fmu.model_description))?;
    let docs = documentation(
        &read_text(&root.join(fmu.documentation))?,
        fmu.documentation,
        &md,
    )?;
    let id = &md.model_identifier;

    let mut entries = vec![("modelDescription.xml".to_string(), xml.into_bytes())];
    for (platform, library) in binaries {
        entries.push((binary_entry(*platform, id), library.clone()));
    }
    entries.push(("documentation/index.html".to_string(), docs.into_bytes()));
    for (name, file) in fmu.files {
        entries.push((name.to_string(), read_bytes(&root.join(file))?));
    }

    std::fs::create_dir_all(out_dir)
        .map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    let path = out_dir.join(format!("{id}.fmu"));
    write_zip(&path, &entries)?;
    Ok(path)
}

fn read_text(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

pub fn read_bytes(path: &Path) -> Result<Vec<u8>, String> {
    std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

/// documentation/index.html: the hand-written page with the variable table
/// generated from the modelDescription, so the two always agree.
fn documentation(
    template: &str,
    template_name: &str,
    md: &landing_gear_md::ModelDescription,
) -> Result<String, String> {
    let mut rows = String::new();
    for v in &md.variables {
        let unit = match (&v.unit, &v.display_unit) {
            (Some(u), Some(d)) => format!("{u} (shown in {d})"),
            (Some(u), None) => u.clone(),
            _ => "-".into(),
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            v.name,
            v.var_type.name(),
            v.causality,
            v.variability,
            unit,
            v.start.as_deref().unwrap_or(""),
            escape(&v.description)
        ));
    }
    if !template.contains("<!-- VARIABLES -->") {
        return Err(format!("{template_name} has no <!-- VARIABLES --> marker"));
    }
    Ok(template
        .replace("<!-- VARIABLES -->", &rows)
        .replace("@GUID@", &md.derived_guid()))
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Deterministic archive: fixed timestamps, fixed order. Written next to
/// `path` and moved into place, so a failed run leaves no partial FMU.
fn write_zip(path: &Path, entries: &[(String, Vec<u8>)]) -> Result<(), String> {
    let tmp = path.with_extension("part");
    let file =
        std::fs::File::create(&tmp).map_err(|e| format!("cannot create {}: {e}", tmp.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options)
            .and_then(|()| zip.write_all(bytes).map_err(Into::into))
            .map_err(|e| format!("zip {name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("zip: {e}"))?;
    std::fs::rename(&tmp, path)
        .map_err(|e| format!("cannot move {} into place: {e}", path.display()))
}

/// A universal ("fat") Mach-O file of single-architecture slices, as
/// `lipo -create` writes it: a big-endian header listing each slice's CPU
/// type and place, then the slices at 16 KiB boundaries (arm64's page size).
pub fn universal_binary(slices: &[Vec<u8>]) -> Result<Vec<u8>, String> {
    const FAT_MAGIC: u32 = 0xcafe_babe;
    const MH_MAGIC_64: u32 = 0xfeed_facf;
    const ALIGN_LOG2: u32 = 14;
    let align = 1usize << ALIGN_LOG2;
    let mut out = Vec::new();
    out.extend(FAT_MAGIC.to_be_bytes());
    out.extend((slices.len() as u32).to_be_bytes());
    let mut offset = (8 + 20 * slices.len()).next_multiple_of(align);
    let mut cpu_types = Vec::new();
    for slice in slices {
        // mach_header_64: magic, cputype, cpusubtype, ... (little-endian).
        let word = |at: usize| u32::from_le_bytes(slice[at..at + 4].try_into().expect("4 bytes"));
        if slice.len() < 32 || word(0) != MH_MAGIC_64 {
            return Err("a slice of the universal binary is not a 64-bit Mach-O file".into());
        }
        let (cpu_type, cpu_subtype) = (word(4), word(8));
        if cpu_types.contains(&cpu_type) {
            return Err(format!("two slices have the CPU type {cpu_type:#x}"));
        }
        cpu_types.push(cpu_type);
        let too_large = |_| "the universal binary would be larger than 4 GiB".to_string();
        let start = u32::try_from(offset).map_err(too_large)?;
        let size = u32::try_from(slice.len()).map_err(too_large)?;
        for field in [cpu_type, cpu_subtype, start, size, ALIGN_LOG2] {
            out.extend(field.to_be_bytes());
        }
        offset = (offset + slice.len()).next_multiple_of(align);
    }
    for slice in slices {
        out.resize(out.len().next_multiple_of(align), 0);
        out.extend_from_slice(slice);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::universal_binary;

    /// A stand-in for a thin Mach-O file: its header's magic and CPU type.
    fn slice(cpu_type: u32, cpu_subtype: u32, len: usize) -> Vec<u8> {
        let mut bytes = vec![0xab; len];
        bytes[..4].copy_from_slice(&0xfeed_facf_u32.to_le_bytes());
        bytes[4..8].copy_from_slice(&cpu_type.to_le_bytes());
        bytes[8..12].copy_from_slice(&cpu_subtype.to_le_bytes());
        bytes
    }

    fn be(bytes: &[u8], at: usize) -> u32 {
        u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap())
    }

    #[test]
    fn a_universal_binary_lists_each_slice_at_a_16_kib_boundary() {
        let (x86_64, arm64) = (slice(0x0100_0007, 3, 100), slice(0x0100_000c, 0, 20_000));
        let fat = universal_binary(&[x86_64.clone(), arm64.clone()]).unwrap();
        assert_eq!((be(&fat, 0), be(&fat, 4)), (0xcafe_babe, 2));
        // fat_arch: cputype, cpusubtype, offset, size, align (log2)
        let arches: Vec<[u32; 5]> = (0..2)
            .map(|i| std::array::from_fn(|k| be(&fat, 8 + 20 * i + 4 * k)))
            .collect();
        assert_eq!(arches[0], [0x0100_0007, 3, 16384, 100, 14]);
        assert_eq!(arches[1], [0x0100_000c, 0, 32768, 20_000, 14]);
        assert_eq!(&fat[16384..16484], &x86_64[..]);
        assert_eq!(&fat[32768..], &arm64[..]);
    }

    #[test]
    fn a_universal_binary_takes_only_distinct_64_bit_mach_o_slices() {
        let arm64 = slice(0x0100_000c, 0, 64);
        assert!(universal_binary(&[arm64.clone(), arm64.clone()]).is_err());
        assert!(
            universal_binary(&[arm64, b"\x7fELF not a Mach-O file at all....".to_vec()]).is_err()
        );
    }
}
