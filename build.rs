//! Packaging: builds every FMU crate listed in `crates/packaging`
//! (`crates/gear-load`, `crates/gear-stroke`, `crates/drop-rig`, `crates/landing-wheel`) as a release
//! cdylib for this machine, zips `target/fmu/<modelIdentifier>.fmu` with that
//! one binary, and the drop tests' SSP files `target/ssp/DropTest.ssp` and
//! `target/ssp/DropTestTwoMass.ssp`; then the FMI 3.0 build of the same crates
//! (feature `fmi3`, its own target directory `target/fmu-build-fmi3`) into
//! `target/fmu/fmi3/<modelIdentifier>.fmu`.
//!
//! A cdylib's own build script runs before the library exists, so the
//! packaging lives in this separate package, whose build script runs cargo
//! once more for the FMU crates with their own target directory
//! (`target/fmu-build`, so the outer build's lock is never waited on). The
//! FMU is always the release build: the tests test what users get.
//! `scripts/dist` packages every platform with the same code
//! (`src/bin/package.rs`).
use packaging::{Platform, Platform3, FMI3_FEATURE, FMUS};
use std::path::{Path, PathBuf};
use std::process::Command;

fn main() {
    let root =
        PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    // crates/packaging and the importer are build-dependencies: cargo reruns
    // this script when they change.
    let mut watched = vec!["Cargo.toml", "Cargo.lock"];
    for fmu in FMUS {
        watched.extend(fmu.watched());
    }
    for path in watched {
        println!("cargo:rerun-if-changed={}", root.join(path).display());
    }
    println!("cargo:rerun-if-env-changed=CARGO_TARGET_DIR");
    let target_dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    // The inner cargo builds for the machine it runs on (no --target), also
    // when this package is cross-compiled (the win64 test driver).
    let host = std::env::var("HOST").expect("cargo sets HOST");
    let platform = Platform::of_target(&host)
        .unwrap_or_else(|| fail(&format!("no FMI 2.0 platform folder for {host}")));

    let build_dir = target_dir.join("fmu-build");
    build_libraries(&root, &build_dir, &[]);
    let fmu_dir = target_dir.join("fmu");
    for (i, fmu) in FMUS.iter().enumerate() {
        let library = build_dir
            .join("release")
            .join(platform.cargo_file(fmu.library));
        let binary = packaging::read_bytes(&library).unwrap_or_else(|e| fail(&e));
        let path = packaging::package(&root, fmu, &[(platform, binary)], &fmu_dir)
            .unwrap_or_else(|e| fail(&e));
        // The first FMU is the landing gear that src/ loads and the tests test.
        if i == 0 {
            println!("cargo:rustc-env=FMU_PATH={}", path.display());
            println!("cargo:rustc-env=FMU_LIBRARY={}", library.display());
        }
    }
    let ssp = packaging::drop_test(&fmu_dir, &target_dir.join("ssp")).unwrap_or_else(|e| fail(&e));
    println!("cargo:rustc-env=SSP_PATH={}", ssp.display());
    packaging::drop_test_two_mass(&fmu_dir, &target_dir.join("ssp")).unwrap_or_else(|e| fail(&e));

    let platform3 = Platform3::of_target(&host)
        .unwrap_or_else(|| fail(&format!("no FMI 3.0 platform folder for {host}")));
    let build_dir = target_dir.join("fmu-build-fmi3");
    let features: Vec<String> = FMUS
        .iter()
        .map(|fmu| format!("{}/{FMI3_FEATURE}", fmu.package))
        .collect();
    build_libraries(&root, &build_dir, &["--features", &features.join(",")]);
    for fmu in FMUS {
        let library = build_dir
            .join("release")
            .join(platform3.cargo_file(fmu.library));
        let binary = packaging::read_bytes(&library).unwrap_or_else(|e| fail(&e));
        packaging::package_fmi3(&root, fmu, &[(platform3, binary)], &fmu_dir.join("fmi3"))
            .unwrap_or_else(|e| fail(&e));
    }
    println!(
        "cargo:rustc-env=FMU3_DIR={}",
        fmu_dir.join("fmi3").display()
    );
    println!(
        "cargo:rustc-env=FMU3_LIBRARY_DIR={}",
        build_dir.join("release").display()
    );
}

fn fail(message: &str) -> ! {
    panic!("packaging the FMU: {message}")
}

fn build_libraries(root: &Path, target_dir: &Path, extra: &[&str]) {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.args(["build", "--release", "--lib"]);
    for fmu in FMUS {
        cmd.args(["-p", fmu.package]);
    }
    cmd.args(extra)
        .arg("--manifest-path")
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
            "building the FMU crates failed:\n{}",
            String::from_utf8_lossy(&output.stderr)
        ));
    }
}
