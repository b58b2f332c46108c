//! Packages every FMU the project ships (`packaging::FMUS`) with one binary
//! per platform, and `DropTest.ssp` and `DropTestTwoMass.ssp` with them: `scripts/dist` runs it after the
//! cross builds.
//!
//! ```text
//! package --out DIR linux64=LIBDIR win64=LIBDIR darwin64=LIBDIR,LIBDIR
//! package --fmi3-out DIR x86_64-linux=LIBDIR aarch64-linux=LIBDIR x86_64-windows=LIBDIR
//!         x86_64-darwin=LIBDIR aarch64-darwin=LIBDIR   (the FMI 3.0 FMUs, one
//!         single-architecture binary per platform, from the `fmi3` builds)
//! package --list      (per FMU: its cargo package and modelIdentifier)
//! package --fmi3-model-descriptions DIR   (DIR/<modelIdentifier>.xml: each FMU's
//!                                          FMI 3.0 modelDescription, rendered)
//! ```
//!
//! LIBDIR is the folder where cargo put that platform's cdylibs (e.g.
//! `target/dist-build/win64/x86_64-pc-windows-gnu/release`). Several
//! folders for darwin64 (x86_64 and arm64) become one universal binary.
//! Every platform is required: a distribution never ships fewer.
#![deny(unsafe_code)]
use packaging::{self, Platform, Platform3, FMUS};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const USAGE: &str =
    "usage: package --out DIR linux64=LIBDIR win64=LIBDIR darwin64=LIBDIR[,LIBDIR...] | package --fmi3-out DIR x86_64-linux=LIBDIR aarch64-linux=LIBDIR x86_64-windows=LIBDIR x86_64-darwin=LIBDIR aarch64-darwin=LIBDIR | package --list | package --fmi3-model-descriptions DIR";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("--list") if args.len() == 1 => list(),
        Some("--out") if args.len() >= 2 => package_all(Path::new(&args[1]), &args[2..]),
        Some("--fmi3-out") if args.len() >= 2 => package_fmi3(Path::new(&args[1]), &args[2..]),
        Some("--fmi3-model-descriptions") if args.len() == 2 => {
            fmi3_model_descriptions(Path::new(&args[1]))
        }
        _ => Err(USAGE.to_string()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("package: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The repository root: this binary is built from it.
fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn list() -> Result<(), String> {
    for fmu in FMUS {
        println!(
            "{} {}",
            fmu.package,
            packaging::model_identifier(root(), fmu)?
        );
    }
    Ok(())
}

fn fmi3_model_descriptions(out_dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(out_dir)
        .map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    for fmu in FMUS {
        let xml = packaging::model_description_fmi3(root(), fmu)?;
        let path = out_dir.join(format!("{}.xml", packaging::model_identifier(root(), fmu)?));
        std::fs::write(&path, xml).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        println!("package: wrote {}", path.display());
    }
    Ok(())
}

fn package_all(out_dir: &Path, platform_args: &[String]) -> Result<(), String> {
    let mut dirs: Vec<(Platform, Vec<PathBuf>)> = Vec::new();
    for arg in platform_args {
        let (name, list) = arg
            .split_once('=')
            .ok_or_else(|| format!("{arg}: expected PLATFORM=LIBDIR\n{USAGE}"))?;
        let platform = Platform::from_folder(name)
            .ok_or_else(|| format!("{name} is not one of linux64, win64, darwin64"))?;
        if dirs.iter().any(|(p, _)| *p == platform) {
            return Err(format!("{name} is given twice"));
        }
        let list: Vec<PathBuf> = list.split(',').map(PathBuf::from).collect();
        if list.len() > 1 && platform != Platform::Darwin64 {
            return Err(format!(
                "{name}: one LIBDIR only (universal binaries are for darwin64)"
            ));
        }
        dirs.push((platform, list));
    }
    for platform in Platform::ALL {
        if !dirs.iter().any(|(p, _)| *p == platform) {
            return Err(format!(
                "no {} libraries given: a distribution has every platform\n{USAGE}",
                platform.folder()
            ));
        }
    }
    for fmu in FMUS {
        let mut binaries = Vec::new();
        for (platform, list) in &dirs {
            let mut slices = Vec::new();
            for dir in list {
                let file = dir.join(platform.cargo_file(fmu.library));
                if !file.is_file() {
                    return Err(format!(
                        "the {} library of {} is missing: {}",
                        platform.folder(),
                        fmu.package,
                        file.display()
                    ));
                }
                slices.push(packaging::read_bytes(&file)?);
            }
            let binary = if slices.len() == 1 {
                slices.pop().expect("one slice")
            } else {
                packaging::universal_binary(&slices)?
            };
            binaries.push((*platform, binary));
        }
        binaries.sort_by_key(|(p, _)| Platform::ALL.iter().position(|q| q == p));
        let path = packaging::package(root(), fmu, &binaries, out_dir)?;
        println!("package: wrote {}", path.display());
    }
    // The drop tests with these all-platform FMUs.
    for ssp in [
        packaging::drop_test(out_dir, out_dir)?,
        packaging::drop_test_two_mass(out_dir, out_dir)?,
    ] {
        println!("package: wrote {}", ssp.display());
    }
    Ok(())
}

fn package_fmi3(out_dir: &Path, platform_args: &[String]) -> Result<(), String> {
    let mut dirs: Vec<(Platform3, PathBuf)> = Vec::new();
    for arg in platform_args {
        let (name, dir) = arg
            .split_once('=')
            .ok_or_else(|| format!("{arg}: expected PLATFORM=LIBDIR\n{USAGE}"))?;
        let platform = Platform3::from_folder(name).ok_or_else(|| {
            format!("{name} is not an FMI 3.0 platform folder (x86_64-linux, aarch64-linux, x86_64-windows, x86_64-darwin, aarch64-darwin)")
        })?;
        if dirs.iter().any(|(p, _)| *p == platform) {
            return Err(format!("{name} is given twice"));
        }
        dirs.push((platform, PathBuf::from(dir)));
    }
    if let Some(missing) = Platform3::ALL
        .iter()
        .find(|p| !dirs.iter().any(|(q, _)| q == *p))
    {
        return Err(format!(
            "no {} libraries given: a distribution has every platform\n{USAGE}",
            missing.folder()
        ));
    }
    dirs.sort_by_key(|(p, _)| Platform3::ALL.iter().position(|q| q == p));
    for fmu in FMUS {
        let mut binaries = Vec::new();
        for (platform, dir) in &dirs {
            let file = dir.join(platform.cargo_file(fmu.library));
            if !file.is_file() {
                return Err(format!(
                    "the {} library of {} is missing: {}",
                    platform.folder(),
                    fmu.package,
                    file.display()
                ));
            }
            binaries.push((*platform, packaging::read_bytes(&file)?));
        }
        let path = packaging::package_fmi3(root(), fmu, &binaries, out_dir)?;
        println!("package: wrote {}", path.display());
    }
    Ok(())
}
