//! Packaging of the FMUs the project ships: the list of them, the FMI
//! platform folders, and the zip of one `.fmu` from its modelDescription,
//! documentation and one binary per platform.
//!
//! Shared by the root build script (`build.rs`, a build-dependency: the
//! host-only FMUs in `target/fmu/`) and `src/bin/package.rs` (`scripts/dist`:
//! every platform, in `target/dist/`), so both write the same archive, and the
//! SSP files of the drop tests (written through the importer's SSP model,
//! `fmi_importer::ssp`).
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
const SHARED_SOURCES: &[&str] = &["crates/fmi2", "crates/fmi3", "crates/model", "crates/md"];

/// The version every FMU declares (the `version` attribute of its
/// modelDescription and the Version row of its page): the workspace's version
/// in Cargo.toml, so the FMUs follow every release.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// What a modelDescription source and a page template hold in place of the version.
const VERSION_PLACEHOLDER: &str = "@VERSION@";

/// Files every FMU carries, whatever its FMI version: (path inside the FMU,
/// source file). The licence texts go in `documentation/licenses/`, FMI 3.0's
/// folder for them (the same folder in 2.0), with `license.txt` as the entry
/// point that FMI 3.0 names.
pub const COMMON_FILES: &[(&str, &str)] = &[
    ("documentation/licenses/license.txt", "LICENSE"),
    ("documentation/licenses/LICENSE-MIT.txt", "LICENSE-MIT"),
    (
        "documentation/licenses/LICENSE-APACHE.txt",
        "LICENSE-APACHE",
    ),
];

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
    FmuSource {
        package: "landing-wheel",
        library: "landing_wheel",
        model_description: "modelDescription/LandingWheel.xml",
        documentation: "modelDescription/documentation/LandingWheel.html",
        files: &[],
        sources: &["crates/landing-wheel"],
    },
];

/// The cargo feature of every FMU crate that makes its FMI 3.0 build (the 75
/// fmi3 exports instead of the 44 fmi2 ones): one binary exports one version.
pub const FMI3_FEATURE: &str = "fmi3";

impl FmuSource {
    /// Everything the FMU is built from, for the build script's rerun-if-changed.
    pub fn watched(&self) -> Vec<&'static str> {
        let mut watched = SHARED_SOURCES.to_vec();
        watched.extend(self.sources);
        watched.extend([self.model_description, self.documentation]);
        watched.extend(self.files.iter().chain(COMMON_FILES).map(|(_, file)| *file));
        watched
    }
}

/// `DropTest.ssp`: the drop test as an SSP file, the stroke-driven gear under the
/// drop-test rig: 40 kg at 2 m/s with no lift on the nominal gear without damper,
/// 0 to 0.3 s, and OMSimulator's fixed-step master at 1e-4 s (the step the stop
/// stiffness k_stop = 1e7 N/m needs under 40 kg: see docs/model.md).
pub fn drop_test(fmu_dir: &Path, out_dir: &Path) -> Result<PathBuf, String> {
    drop_test_ssp(
        fmu_dir,
        out_dir,
        DropTestSsp {
            name: "DropTest",
            description: "A 40 kg drop test of the four-bar landing gear: DropTestRig on FourBarLandingGearStroke",
            gear: &[],
            rig: &[],
            step_size: 1e-4,
        },
    )
}

/// `DropTestTwoMass.ssp`: the two-mass drop test, the gear as a strut (strutOnly =
/// true) between the 40 kg mass and the example wheel of docs/model.md (1 kg on a
/// 1.5e5 N/m tyre), 2 m/s, no lift, 0 to 0.3 s at 1e-5 s: the wheel hanging on the
/// top-out stop (k_stop = 1e7 N/m) rings against the 40 kg at sqrt(k_stop (1/m1 + 1/m2)) =
/// 3202 rad/s, and omega h = 0.032.
pub fn drop_test_two_mass(fmu_dir: &Path, out_dir: &Path) -> Result<PathBuf, String> {
    use fmi_importer::ssp::Value;
    drop_test_ssp(
        fmu_dir,
        out_dir,
        DropTestSsp {
            name: "DropTestTwoMass",
            description: "A two-mass drop test of the four-bar landing gear: the 40 kg DropTestRig on FourBarLandingGearStroke as a strut (strutOnly) and a 1 kg wheel on a 1.5e5 N/m tyre",
            gear: &[("strutOnly", Value::Boolean(true))],
            rig: &[
                ("wheelMass", Value::Real(1.0)),
                ("tyreStiffness", Value::Real(1.5e5)),
                ("tyreDamping", Value::Real(0.0)),
            ],
            step_size: 1e-5,
        },
    )
}

/// What one drop-test SSP adds to the common bindings.
struct DropTestSsp<'a> {
    name: &'a str,
    description: &'a str,
    gear: &'a [(&'a str, fmi_importer::ssp::Value)],
    rig: &'a [(&'a str, fmi_importer::ssp::Value)],
    step_size: f64,
}

fn drop_test_ssp(fmu_dir: &Path, out_dir: &Path, spec: DropTestSsp) -> Result<PathBuf, String> {
    use fmi_importer::ssp::{resource, Component, Connection, SystemStructure, Value};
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
    let mut gear_parameters = vec![
        ("a", Value::Real(0.2)),
        ("b", Value::Real(0.3)),
        ("L0", Value::Real(0.24)),
        ("k_s", Value::Real(1e5)),
        ("c_d", Value::Real(0.0)),
    ];
    gear_parameters.extend_from_slice(spec.gear);
    let mut rig_parameters = vec![
        ("mass", Value::Real(40.0)),
        ("sinkSpeed", Value::Real(2.0)),
        ("liftFactor", Value::Real(0.0)),
    ];
    rig_parameters.extend_from_slice(spec.rig);
    let own = |parameters: Vec<(&str, Value)>| {
        parameters
            .into_iter()
            .map(|(name, value)| (name.to_string(), value))
            .collect()
    };
    let connection = |from: (&str, &str), to: (&str, &str)| Connection {
        from: (from.0.into(), from.1.into()),
        to: (to.0.into(), to.1.into()),
    };
    let system = SystemStructure {
        name: spec.name.into(),
        description: spec.description.into(),
        components: vec![
            Component {
                name: "rig".into(),
                source: resource(&rig),
                parameters: own(rig_parameters),
            },
            Component {
                name: "gear".into(),
                source: resource(&gear),
                parameters: own(gear_parameters),
            },
        ],
        connections: vec![
            connection(("rig", "stroke"), ("gear", "stroke")),
            connection(("rig", "strokeRate"), ("gear", "strokeRate")),
            connection(("gear", "force"), ("rig", "gearForce")),
        ],
        start_time: 0.0,
        stop_time: 0.3,
        step_size: spec.step_size,
    };
    let ssd = system.to_ssd(&[&rig, &gear])?;
    let entries = vec![
        ("SystemStructure.ssd".to_string(), ssd.into_bytes()),
        (resource(&rig), rig_fmu),
        (resource(&gear), gear_fmu),
    ];
    std::fs::create_dir_all(out_dir)
        .map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    let path = out_dir.join(format!("{}.ssp", spec.name));
    write_zip(&path, &entries)?;
    Ok(path)
}

pub use fmi_importer::platform::{Platform, Platform3};

/// The path of an FMU's binary inside the archive.
pub fn binary_entry(platform: Platform, model_identifier: &str) -> String {
    platform.binary_entry(model_identifier)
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
    let xml = with_version(&xml, fmu.model_description)?;
    let md = landing_gear_md::ModelDescription::parse(&source)
        .map_err(|e| format!("{}: {e}", fmu.model_description))?;
    let docs = documentation(
        &read_text(&root.join(fmu.documentation))?,
        fmu.documentation,
        &md,
        &md.derived_guid(),
    )?;
    let id = &md.model_identifier;
    let libraries = binaries
        .iter()
        .map(|(platform, library)| (binary_entry(*platform, id), library.clone()));
    write_fmu(root, fmu, id, xml, libraries.collect(), docs, out_dir)
}

/// Zips `<out_dir>/<id>.fmu` of either FMI version: the modelDescription, the
/// binaries (entry name, bytes), the page, the FMU's own files and the licence
/// texts that every FMU carries.
fn write_fmu(
    root: &Path,
    fmu: &FmuSource,
    id: &str,
    xml: String,
    binaries: Vec<(String, Vec<u8>)>,
    docs: String,
    out_dir: &Path,
) -> Result<PathBuf, String> {
    let mut entries = vec![("modelDescription.xml".to_string(), xml.into_bytes())];
    entries.extend(binaries);
    entries.push(("documentation/index.html".to_string(), docs.into_bytes()));
    for (name, file) in fmu.files.iter().chain(COMMON_FILES) {
        entries.push((name.to_string(), read_bytes(&root.join(file))?));
    }
    std::fs::create_dir_all(out_dir)
        .map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    let path = out_dir.join(format!("{id}.fmu"));
    write_zip(&path, &entries)?;
    Ok(path)
}

/// The rendered modelDescription with its `version="@VERSION@"` filled in.
fn with_version(xml: &str, source_name: &str) -> Result<String, String> {
    let attribute = format!("version=\"{VERSION_PLACEHOLDER}\"");
    if xml.matches(&attribute).count() != 1 {
        return Err(format!(
            "{source_name}: the fmiModelDescription element must say {attribute} once (the packaging fills in Cargo.toml's version)"
        ));
    }
    Ok(xml.replace(&attribute, &format!("version=\"{VERSION}\"")))
}

/// The FMI 3.0 modelDescription.xml of an FMU (rendered from its declaration,
/// never kept in a file).
pub fn model_description_fmi3(root: &Path, fmu: &FmuSource) -> Result<String, String> {
    let source = read_text(&root.join(fmu.model_description))?;
    let xml = landing_gear_md::render_fmi3(&source)
        .map_err(|e| format!("{}: {e}", fmu.model_description))?;
    with_version(&xml, fmu.model_description)
}

/// Zips the FMI 3.0 FMU `<out_dir>/<modelIdentifier>.fmu`: the rendered FMI 3.0
/// modelDescription.xml, `binaries/<arch>-<sys>/<modelIdentifier>.<so|dll|dylib>`
/// for each given binary (the bytes of one cdylib per platform), and the
/// documentation. Returns the path of the written FMU.
pub fn package_fmi3(
    root: &Path,
    fmu: &FmuSource,
    binaries: &[(Platform3, Vec<u8>)],
    out_dir: &Path,
) -> Result<PathBuf, String> {
    let source = read_text(&root.join(fmu.model_description))?;
    let interface = landing_gear_md::Fmi3Interface::parse(&source)
        .map_err(|e| format!("{}: {e}", fmu.model_description))?;
    let xml = model_description_fmi3(root, fmu)?;
    let docs = documentation(
        &read_text(&root.join(fmu.documentation))?,
        fmu.documentation,
        &interface.md,
        &interface.instantiation_token,
    )?;
    let id = &interface.md.model_identifier;
    let mut libraries = Vec::new();
    for (i, (platform, library)) in binaries.iter().enumerate() {
        if binaries[..i].iter().any(|(p, _)| p == platform) {
            return Err(format!("{} is given twice", platform.folder()));
        }
        libraries.push((platform.binary_entry(id), library.clone()));
    }
    write_fmu(root, fmu, id, xml, libraries, docs, out_dir)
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
    token: &str,
) -> Result<String, String> {
    let mut rows = String::new();
    for v in &md.variables {
        let unit = match (&v.unit, &v.display_unit) {
            (Some(u), Some(d)) => format!("{u} (shown in {d})"),
            (Some(u), None) => u.clone(),
            _ => "-".into(),
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            v.name,
            v.var_type.name(),
            v.causality,
            v.variability,
            unit,
            v.start.as_deref().unwrap_or(""),
            escape(&bounds(v.min.as_deref(), v.max.as_deref())),
            escape(&v.description)
        ));
    }
    if !template.contains("<!-- VARIABLES -->") {
        return Err(format!("{template_name} has no <!-- VARIABLES --> marker"));
    }
    if !template.contains(VERSION_PLACEHOLDER) {
        return Err(format!(
            "{template_name} has no {VERSION_PLACEHOLDER} for the FMU's version"
        ));
    }
    Ok(template
        .replace("<!-- VARIABLES -->", &rows)
        .replace("@GUID@", token)
        .replace(VERSION_PLACEHOLDER, VERSION))
}

/// The smallest positive normal number: the `min` of a strictly positive
/// parameter, since FMI has no exclusive bound.
pub const POSITIVE_MIN: &str = "2.2250738585072014e-308";

/// A variable's min and max as a reader says them: `> 0` for [`POSITIVE_MIN`].
pub fn bounds(min: Option<&str>, max: Option<&str>) -> String {
    match (min, max) {
        (Some(POSITIVE_MIN), None) => "> 0".into(),
        (Some(lo), Some(hi)) => format!("{lo} to {hi}"),
        (Some(lo), None) => format!(">= {lo}"),
        (None, Some(hi)) => format!("<= {hi}"),
        (None, None) => String::new(),
    }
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
mod fmi3_tests {
    use super::*;
    use std::io::Read;

    /// The repository (this crate is crates/packaging).
    fn root() -> &'static Path {
        Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
    }

    fn entries(fmu: &Path) -> Vec<(String, Vec<u8>)> {
        let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
        (0..zip.len())
            .map(|i| {
                let mut file = zip.by_index(i).unwrap();
                let mut bytes = Vec::new();
                file.read_to_end(&mut bytes).unwrap();
                (file.name().to_string(), bytes)
            })
            .collect()
    }

    #[test]
    fn an_fmi3_fmu_has_one_folder_per_architecture_and_the_fmi3_description() {
        let out = std::env::temp_dir().join(format!("fmi3-package-{}", std::process::id()));
        let binaries: Vec<(Platform3, Vec<u8>)> = Platform3::ALL
            .iter()
            .map(|&p| (p, format!("dummy {}", p.folder()).into_bytes()))
            .collect();
        for fmu in FMUS {
            let path = package_fmi3(root(), fmu, &binaries, &out).unwrap();
            let id = model_identifier(root(), fmu).unwrap();
            assert_eq!(path, out.join(format!("{id}.fmu")));
            let entries = entries(&path);
            let names: Vec<&str> = entries.iter().map(|(n, _)| n.as_str()).collect();
            let mut expected = vec!["modelDescription.xml".to_string()];
            for (folder, ext) in [
                ("x86_64-linux", "so"),
                ("aarch64-linux", "so"),
                ("x86_64-windows", "dll"),
                ("x86_64-darwin", "dylib"),
                ("aarch64-darwin", "dylib"),
            ] {
                expected.push(format!("binaries/{folder}/{id}.{ext}"));
            }
            expected.push("documentation/index.html".into());
            let extra = fmu.files.iter().chain(COMMON_FILES);
            expected.extend(extra.map(|(name, _)| name.to_string()));
            assert_eq!(names, expected);
            for (platform, bytes) in &binaries {
                let entry = entries
                    .iter()
                    .find(|(n, _)| *n == platform.binary_entry(&id));
                assert_eq!(&entry.unwrap().1, bytes);
            }
            let xml = String::from_utf8(entries[0].1.clone()).unwrap();
            assert!(xml.contains("fmiVersion=\"3.0\""), "{id}");
            assert_eq!(xml, model_description_fmi3(root(), fmu).unwrap());
            let docs = entries
                .iter()
                .find(|(n, _)| n == "documentation/index.html");
            let docs = String::from_utf8(docs.unwrap().1.clone());
            let token = landing_gear_md::Fmi3Interface::parse(
                &std::fs::read_to_string(root().join(fmu.model_description)).unwrap(),
            )
            .unwrap()
            .instantiation_token;
            assert!(
                docs.unwrap().contains(&token),
                "{id}: the page shows the token"
            );
        }
        let twice = [binaries[0].clone(), binaries[0].clone()];
        assert!(package_fmi3(root(), &FMUS[0], &twice, &out)
            .unwrap_err()
            .contains("x86_64-linux is given twice"));
        std::fs::remove_dir_all(&out).unwrap();
    }

    #[test]
    fn fmi3_platforms_of_the_rust_targets() {
        for p in Platform3::ALL {
            assert_eq!(Platform3::of_target(p.target()), Some(p));
            assert_eq!(Platform3::from_folder(p.folder()), Some(p));
        }
        assert_eq!(
            Platform3::of_target("aarch64-unknown-linux-gnu.2.17"),
            Some(Platform3::Aarch64Linux)
        );
        assert_eq!(Platform3::of_target("universal2-apple-darwin"), None);
        assert_eq!(
            Platform3::X86_64Windows.cargo_file("gear_load"),
            "gear_load.dll"
        );
        assert_eq!(
            Platform3::Aarch64Linux.cargo_file("gear_load"),
            "libgear_load.so"
        );
    }

    /// FMI 3.0 descriptions are generated, never kept: no tracked source is one.
    #[test]
    fn no_fmi3_model_description_is_kept_in_the_repository() {
        let mut stack = vec![root().to_path_buf()];
        while let Some(dir) = stack.pop() {
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                let name = path.file_name().unwrap().to_string_lossy();
                if path.is_dir() {
                    if !name.starts_with('.') && name != "target" {
                        stack.push(path);
                    }
                } else if name.ends_with(".xml") {
                    let text = std::fs::read_to_string(&path).unwrap_or_default();
                    assert!(
                        !text.contains("fmiVersion=\"3"),
                        "{} is an FMI 3.0 modelDescription: generate it with landing_gear_md::render_fmi3",
                        path.display()
                    );
                }
            }
        }
    }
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
