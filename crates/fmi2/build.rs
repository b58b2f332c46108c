//! Generates the variable table of the layer's test model (`tests/mock/Mock.xml`),
//! through the same generator as every model crate's.
use std::path::PathBuf;

fn main() {
    let manifest =
        PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let source = manifest.join("tests/mock/Mock.xml");
    println!("cargo:rerun-if-changed={}", source.display());
    let xml = std::fs::read_to_string(&source)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", source.display()));
    let md = landing_gear_md::ModelDescription::parse(&xml)
        .unwrap_or_else(|e| panic!("{}: {e}", source.display()));
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"))
        .join("mock_variables.rs");
    std::fs::write(&out, landing_gear_md::generate_rust(&md))
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", out.display()));
}
