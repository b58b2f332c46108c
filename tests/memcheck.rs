//! The C-API driver under valgrind memcheck: zero errors, zero definite or
//! indirect leaks. Runs when valgrind is installed (scripts/system-deps
//! installs it where it can); says so when it is not, and fails under CI=true.
use std::process::Command;

#[test]
fn the_c_api_driver_is_clean_under_valgrind_memcheck() {
    if Command::new("valgrind").arg("--version").output().is_err() {
        assert_ne!(
            std::env::var("CI").as_deref(),
            Ok("true"),
            "CI=true and valgrind is not installed (scripts/system-deps installs it)"
        );
        eprintln!("valgrind is not installed: memcheck skipped (scripts/system-deps installs it)");
        return;
    }
    let out = Command::new("valgrind")
        .args([
            "--tool=memcheck",
            "--error-exitcode=99",
            "--leak-check=full",
            "--errors-for-leak-kinds=definite,indirect",
            "--show-leak-kinds=definite,indirect",
        ])
        .arg(env!("CARGO_BIN_EXE_memcheck-driver"))
        .output()
        .expect("run valgrind");
    let report = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "memcheck failed:\n{report}\n{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(report.contains("ERROR SUMMARY: 0 errors"), "{report}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("memcheck-driver: done"));
}
