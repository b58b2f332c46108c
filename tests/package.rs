//! The packaged FMU as users get it: its contents, its exported symbols,
//! its modelDescription against the binary, and the main job.
use fmi_importer::fmi2::{self as host, Fmu};
use landing_gear_md::ModelDescription;
use std::io::Read;
use std::path::Path;
use std::process::Command;

fn fmu_path() -> &'static Path {
    Path::new(fourbar_landing_gear::FMU_PATH)
}

fn entry(name: &str) -> Vec<u8> {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu_path()).unwrap()).unwrap();
    let mut file = archive
        .by_name(name)
        .unwrap_or_else(|_| panic!("the FMU has no {name}"));
    let mut bytes = Vec::new();
    file.read_to_end(&mut bytes).unwrap();
    bytes
}

#[test]
fn the_archive_holds_the_binary_the_description_and_the_documentation() {
    let archive = zip::ZipArchive::new(std::fs::File::open(fmu_path()).unwrap()).unwrap();
    let mut names: Vec<&str> = archive.file_names().collect();
    names.sort();
    assert_eq!(
        names,
        [
            "binaries/linux64/FourBarLandingGear.so",
            "documentation/index.html",
            "documentation/licenses/LICENSE-APACHE.txt",
            "documentation/licenses/LICENSE-MIT.txt",
            "documentation/licenses/license.txt",
            "documentation/load_deflection.png",
            "modelDescription.xml"
        ]
    );
}

/// Every FMU the packaging ships (all of `packaging::FMUS`, not only the first):
/// the licence texts of the repository root, the workspace's version in its
/// modelDescription and on its page, and a bound on every Real parameter.
#[test]
fn every_fmu_carries_the_licences_the_version_and_bounds_on_its_parameters() {
    use packaging::{self, COMMON_FILES, FMUS};
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let fmu_dir = fmu_path().parent().unwrap();
    for fmu in FMUS {
        let id = packaging::model_identifier(root, fmu).unwrap();
        let path = fmu_dir.join(format!("{id}.fmu"));
        let mut archive = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
        let mut read = |name: &str| {
            let mut bytes = Vec::new();
            archive
                .by_name(name)
                .unwrap_or_else(|_| panic!("{id}.fmu has no {name}"))
                .read_to_end(&mut bytes)
                .unwrap();
            bytes
        };
        for (name, source) in COMMON_FILES {
            assert_eq!(
                read(name),
                std::fs::read(root.join(source)).unwrap(),
                "{id}: {name}"
            );
        }
        let xml = String::from_utf8(read("modelDescription.xml")).unwrap();
        assert!(
            xml.contains(&format!("version=\"{}\"", env!("CARGO_PKG_VERSION"))),
            "{id}: the modelDescription's version is not Cargo.toml's"
        );
        let page = String::from_utf8(read("documentation/index.html")).unwrap();
        assert!(
            page.contains(&format!(
                "<td>Version</td><td>{}</td>",
                env!("CARGO_PKG_VERSION")
            )) && page.contains("MIT OR Apache-2.0")
                && page.contains("licenses/LICENSE-MIT.txt")
                && page.contains("10.14716/ijtech.v10i8.3486"),
            "{id}: the page lacks the version, the licence or the paper's DOI"
        );
        let md = ModelDescription::parse(&xml).unwrap();
        for v in &md.variables {
            if v.causality == "parameter" && v.var_type.name() == "Real" {
                assert!(
                    v.min.is_some() || v.max.is_some(),
                    "{id}: the Real parameter {} has no min or max",
                    v.name
                );
            }
        }
    }
}

#[test]
fn the_shared_object_exports_exactly_the_44_fmi2_functions() {
    let dir = std::env::temp_dir().join(format!("fourbar-nm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let so = dir.join("FourBarLandingGear.so");
    std::fs::write(&so, entry("binaries/linux64/FourBarLandingGear.so")).unwrap();
    let out = Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(&so)
        .output()
        .expect("nm (binutils) is installed");
    assert!(out.status.success());
    let mut exported: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().last().map(str::to_string))
        .collect();
    exported.sort();
    // The layer's table, which crates/fmi2/tests/abi.rs checks against the header.
    let mut declared: Vec<String> = fmi2::export::FUNCTIONS
        .iter()
        .map(|s| s.to_string())
        .collect();
    declared.sort();
    assert_eq!(exported, declared);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn the_packaged_description_is_the_source_with_the_derived_guid() {
    let packaged = String::from_utf8(entry("modelDescription.xml")).unwrap();
    let source = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/modelDescription/FourBarLandingGear.xml"
    ))
    .unwrap();
    let packaged = ModelDescription::parse(&packaged).unwrap();
    let source = ModelDescription::parse(&source).unwrap();
    assert_eq!(packaged.variables, source.variables);
    assert_eq!(packaged.guid, source.derived_guid());
    assert_eq!(packaged.co_simulation, source.co_simulation);
}

#[test]
fn the_binary_accepts_the_packaged_guid_and_refuses_another() {
    let fmu = Fmu::load(fmu_path()).unwrap();
    let mut slave = fmu
        .instantiate("a", false)
        .expect("the packaged GUID is the binary's");
    assert_eq!(slave.initialize(), host::OK);
    drop(slave);
    let log = fmu
        .instantiate_with("b", "{not-the-guid}", 1, false)
        .err()
        .expect("a foreign GUID is refused");
    assert!(
        log.iter().any(|m| m.text().contains("does not match")),
        "{log:?}"
    );
}

#[test]
fn the_documentation_lists_every_variable() {
    let html = String::from_utf8(entry("documentation/index.html")).unwrap();
    let md = ModelDescription::parse(&String::from_utf8(entry("modelDescription.xml")).unwrap())
        .unwrap();
    for v in &md.variables {
        assert!(
            html.contains(&format!("<code>{}</code>", v.name)),
            "{} is not documented",
            v.name
        );
    }
    assert!(html.contains(&md.guid));
    assert!(html.contains("<img src=\"load_deflection.png\""));
    assert!(entry("documentation/load_deflection.png").starts_with(b"\x89PNG"));
}

#[test]
fn two_loaded_instances_with_different_parameters_run_side_by_side() {
    let fmu = Fmu::load(fmu_path()).unwrap();
    let mut soft = fmu.instantiate("soft", false).unwrap();
    let mut stiff = fmu.instantiate("stiff", false).unwrap();
    assert_eq!(soft.set_real(&[fmu.vr("k_s")], &[5e4]), host::OK);
    assert_eq!(soft.initialize().max(stiff.initialize()), host::OK);
    let (_, x_soft) = soft.real("deflection");
    let (_, x_stiff) = stiff.real("deflection");
    assert!(x_soft > x_stiff && x_stiff > 0.0, "{x_soft} {x_stiff}");
    let (_, c_soft) = soft.real("capacity");
    let (_, c_stiff) = stiff.real("capacity");
    assert!((c_stiff - 2.0 * c_soft).abs() < 1e-9 * c_stiff);
}

#[test]
fn the_main_job_prints_the_ramp_to_capacity_and_the_overload() {
    let out = Command::new(env!("CARGO_BIN_EXE_fourbar-landing-gear"))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("Supported mass 40 kg: W = 392.400 N"),
        "{text}"
    );
    let rows = text
        .lines()
        .filter(|l| {
            l.split_whitespace()
                .next()
                .is_some_and(|t| t.parse::<f64>().is_ok())
        })
        .count();
    assert_eq!(rows, 22, "{text}");
    assert_eq!(
        text.lines()
            .filter(|l| l.trim_end().ends_with("true"))
            .count(),
        2,
        "the last two rows are overloaded: {text}"
    );
    assert!(text.contains("overload begins: W = "), "{text}");
    assert!(text.contains("is at or above the capacity"), "{text}");
}
