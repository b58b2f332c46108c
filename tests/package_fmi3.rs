//! The FMI 3.0 FMUs as users get them (`target/fmu/fmi3/<Model>.fmu`, build.rs):
//! the layout, and a binary that exports exactly the 75 functions of
//! `fmi3Functions.h` and no fmi2 one.
use landing_gear_md::Fmi3Interface;
use packaging::{Platform3, FMUS};
use std::io::Read;
use std::path::Path;
use std::process::Command;

fn entries(fmu: &Path) -> Vec<(String, Vec<u8>)> {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    (0..archive.len())
        .map(|i| {
            let mut f = archive.by_index(i).unwrap();
            let mut bytes = Vec::new();
            f.read_to_end(&mut bytes).unwrap();
            (f.name().to_string(), bytes)
        })
        .collect()
}

#[test]
fn each_fmi3_fmu_holds_its_binary_description_and_documentation_and_exports_the_75_functions() {
    let platform = Platform3::X86_64Linux;
    let mut declared: Vec<String> = fmi3::export::FUNCTIONS
        .iter()
        .map(|s| s.to_string())
        .collect();
    declared.sort();
    assert_eq!(declared.len(), 75);
    for fmu in FMUS {
        let source = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join(fmu.model_description),
        )
        .unwrap();
        let interface = Fmi3Interface::parse(&source).unwrap();
        let id = &interface.md.model_identifier;
        let path = Path::new(fourbar_landing_gear::FMU3_DIR).join(format!("{id}.fmu"));
        let files = entries(&path);
        let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
        let binary = platform.binary_entry(id);
        assert!(names.contains(&binary.as_str()), "{names:?}");
        assert!(names.contains(&"documentation/index.html"));
        assert!(
            !names.iter().any(|n| n.starts_with("binaries/linux64")),
            "{names:?}"
        );
        let xml = String::from_utf8(
            files
                .iter()
                .find(|(n, _)| n == "modelDescription.xml")
                .unwrap()
                .1
                .clone(),
        )
        .unwrap();
        assert!(xml.contains("fmiVersion=\"3.0\""));
        assert!(xml.contains(&format!(
            "instantiationToken=\"{}\"",
            interface.instantiation_token
        )));

        let dir = std::env::temp_dir().join(format!("fourbar-nm3-{}-{id}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let so = dir.join(format!("{id}.so"));
        std::fs::write(&so, &files.iter().find(|(n, _)| *n == binary).unwrap().1).unwrap();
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
        assert_eq!(exported, declared, "{id}");
        let _ = std::fs::remove_dir_all(dir);
    }
}
