//! Generates the variable table from the modelDescription source, so the
//! code compiles against exactly the interface the packaged XML declares.
use std::path::PathBuf;

fn main() {
    let manifest =
        PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let source = manifest.join("../../modelDescription/FourBarLandingGearStroke.xml");
    println!("cargo:rerun-if-changed={}", source.display());
    let xml = std::fs::read_to_string(&source)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", source.display()));
    let md = landing_gear_md::ModelDescription::parse(&xml)
        .unwrap_or_else(|e| panic!("{}: {e}", source.display()));
    let out =
        PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("variables.rs");
    std::fs::write(&out, landing_gear_md::generate_rust(&md))
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", out.display()));
}
