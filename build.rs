//! Packaging: builds the model crate (`crates/gear-load`) as a release cdylib and
//! zips `target/fmu/FourBarLandingGear.fmu`.
//!
//! A cdylib's own build script runs before the library exists, so the
//! packaging lives in this separate package, whose build script runs cargo
//! once more for `gear-load` with its own target directory
//! (`target/fmu-build`, so the outer build's lock is never waited on). The
//! FMU is always the release build: the tests test what users get.
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

fn main() {
    let root =
        PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    for watched in [
        "crates/fmi2",
        "crates/gear-load",
        "crates/model",
        "crates/md",
        "modelDescription",
        "docs/figures/fmu_load_deflection.png",
        "Cargo.toml",
        "Cargo.lock",
    ] {
        println!("cargo:rerun-if-changed={}", root.join(watched).display());
    }
    println!("cargo:rerun-if-env-changed=CARGO_TARGET_DIR");
    let target_dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let (platform, lib_prefix, lib_ext) = platform();

    let library = build_library(&root, &target_dir.join("fmu-build"), lib_prefix, lib_ext);
    let source = read(&root.join("modelDescription/FourBarLandingGear.xml"));
    let xml = landing_gear_md::render(&source)
        .unwrap_or_else(|e| fail(&format!("modelDescription/FourBarLandingGear.xml: {e}")));
    let md =
        landing_gear_md::ModelDescription::parse(&source).unwrap_or_else(|e| fail(&e.to_string()));
    let docs = documentation(
        &read(&root.join("modelDescription/documentation/index.html")),
        &md,
    );

    let figure = root.join("docs/figures/fmu_load_deflection.png");
    let id = &md.model_identifier;
    let fmu_dir = target_dir.join("fmu");
    std::fs::create_dir_all(&fmu_dir)
        .unwrap_or_else(|e| fail(&format!("cannot create {}: {e}", fmu_dir.display())));
    let fmu = fmu_dir.join(format!("{id}.fmu"));
    let entries = [
        ("modelDescription.xml".to_string(), xml.into_bytes()),
        (
            format!("binaries/{platform}/{id}.{lib_ext}"),
            std::fs::read(&library)
                .unwrap_or_else(|e| fail(&format!("cannot read {}: {e}", library.display()))),
        ),
        ("documentation/index.html".to_string(), docs.into_bytes()),
        // Figure 3 of docs/validation.md (scripts/report), in its compact form.
        (
            "documentation/load_deflection.png".to_string(),
            std::fs::read(&figure)
                .unwrap_or_else(|e| fail(&format!("cannot read {}: {e}", figure.display()))),
        ),
    ];
    write_zip(&fmu, &entries);
    println!("cargo:rustc-env=FMU_PATH={}", fmu.display());
    println!("cargo:rustc-env=FMU_LIBRARY={}", library.display());
}

fn fail(message: &str) -> ! {
    panic!("packaging the FMU: {message}")
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| fail(&format!("cannot read {}: {e}", path.display())))
}

/// The FMI platform folder and shared-library naming of the target.
fn platform() -> (&'static str, &'static str, &'static str) {
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    let arch = std::env::var("CARGO_CFG_TARGET_ARCH").unwrap_or_default();
    match (os.as_str(), arch.as_str()) {
        ("linux", "x86_64") => ("linux64", "lib", "so"),
        ("linux", "x86") => ("linux32", "lib", "so"),
        ("macos", "x86_64") | ("macos", "aarch64") => ("darwin64", "lib", "dylib"),
        ("windows", "x86_64") => ("win64", "", "dll"),
        _ => fail(&format!("no FMI 2.0 platform folder for {os}/{arch}")),
    }
}

fn build_library(root: &Path, target_dir: &Path, prefix: &str, ext: &str) -> PathBuf {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.args([
        "build",
        "--release",
        "-p",
        "gear-load",
        "--lib",
        "--manifest-path",
    ])
    .arg(root.join("Cargo.toml"))
    .arg("--target-dir")
    .arg(target_dir);
    // The outer build's settings are for the outer crate, not the FMU.
    for var in [
        "CARGO_TARGET_DIR",
        "CARGO_ENCODED_RUSTFLAGS",
        "RUSTC_WORKSPACE_WRAPPER",
        "CARGO_PRIMARY_PACKAGE",
        "CARGO_BUILD_TARGET",
    ] {
        cmd.env_remove(var);
    }
    let output = cmd
        .output()
        .unwrap_or_else(|e| fail(&format!("cannot run cargo: {e}")));
    if !output.status.success() {
        fail(&format!(
            "building crates/gear-load failed:\n{}",
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    target_dir
        .join("release")
        .join(format!("{prefix}gear_load.{ext}"))
}

/// documentation/index.html: the hand-written page with the variable table
/// generated from the modelDescription, so the two always agree.
fn documentation(template: &str, md: &landing_gear_md::ModelDescription) -> String {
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
        fail("modelDescription/documentation/index.html has no <!-- VARIABLES --> marker");
    }
    template
        .replace("<!-- VARIABLES -->", &rows)
        .replace("@GUID@", &md.derived_guid())
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Deterministic archive: fixed timestamps, fixed order.
fn write_zip(path: &Path, entries: &[(String, Vec<u8>)]) {
    let tmp = path.with_extension("fmu.tmp");
    let file = std::fs::File::create(&tmp)
        .unwrap_or_else(|e| fail(&format!("cannot create {}: {e}", tmp.display())));
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options)
            .unwrap_or_else(|e| fail(&format!("zip {name}: {e}")));
        zip.write_all(bytes)
            .unwrap_or_else(|e| fail(&format!("zip {name}: {e}")));
    }
    zip.finish().unwrap_or_else(|e| fail(&format!("zip: {e}")));
    std::fs::rename(&tmp, path)
        .unwrap_or_else(|e| fail(&format!("cannot move the FMU into place: {e}")));
}
