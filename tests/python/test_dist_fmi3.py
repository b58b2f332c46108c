"""The FMI 3.0 distribution FMUs (target/dist/fmi3/, from scripts/dist): each
holds the binaries of x86_64-linux, aarch64-linux, x86_64-windows,
x86_64-darwin and aarch64-darwin.

- x86_64-linux and aarch64-linux: glibc symbol versions at most 2.17, exactly
  the 75 FMI 3.0 functions exported (test_aarch64.py runs the aarch64 one
  under qemu-user).
- x86_64-windows: exactly the 75 functions exported, only Windows system DLLs
  imported; run under wine, the FMI 3.0 C-API trace (src/bin/fmu-trace3.rs
  compiled for Windows) agrees with x86_64-linux's to 1e-12 relative.

Without target/dist/fmi3 (or the wine set-up of tests/win64/setup) the tests
skip with the reason; with CI=true that is a failure.
"""

import zipfile
from pathlib import Path

import pytest
from conftest import REPO
from test_dist import (
    DIST,
    FMI3_FUNCTIONS,
    RTOL,
    WINDOWS_SYSTEM_DLLS,
    _missing,
    assert_glibc_2_17,
    assert_traces_agree,
    elf_exports,
    pe_exports_and_imports,
    run,
    run_under_wine,
    wine_environment,
)
from test_fmi3 import MODELS

DIST3 = DIST / "fmi3"
PLATFORMS = ["aarch64-darwin", "aarch64-linux", "x86_64-darwin", "x86_64-linux", "x86_64-windows"]
EXTENSIONS = {"linux": "so", "windows": "dll", "darwin": "dylib"}
TRACE3_LINUX = REPO / "target" / "release" / "fmu-trace3"
TRACE3_WINDOWS = REPO / "target" / "dist-build" / "win64" / "x86_64-pc-windows-gnu" / "release" / "fmu-trace3.exe"


@pytest.fixture(params=MODELS)
def dist_fmu3(request) -> Path:
    path = DIST3 / f"{request.param}.fmu"
    if not path.is_file():
        _missing(f"{path} not found: run scripts/dist")
    return path


def binary3(fmu: Path, platform: str, tmp_path: Path) -> Path:
    """The FMU's binary in binaries/<platform>, extracted into tmp_path (the
    modelIdentifier is the file's stem, as scripts/dist packages it)."""
    name = f"binaries/{platform}/{fmu.stem}.{EXTENSIONS[platform.split('-')[1]]}"
    with zipfile.ZipFile(fmu) as z:
        assert name in z.namelist(), f"{fmu.name} has no {name}"
        path = tmp_path / platform / Path(name).name
        path.parent.mkdir()
        path.write_bytes(z.read(name))
    return path


def linux_trace3(fmu: Path) -> str:
    if not TRACE3_LINUX.is_file():
        pytest.fail(f"{TRACE3_LINUX} not found: run `cargo run --release` first", pytrace=False)
    return run([TRACE3_LINUX, fmu])


def test_the_75_fmi3_functions_come_from_the_header():
    assert len(FMI3_FUNCTIONS) == len(set(FMI3_FUNCTIONS)) == 75


def test_every_fmi3_platform_is_packaged(dist_fmu3):
    with zipfile.ZipFile(dist_fmu3) as z:
        folders = sorted({n.split("/")[1] for n in z.namelist() if n.startswith("binaries/")})
    assert folders == PLATFORMS


@pytest.mark.parametrize("platform", ["x86_64-linux", "aarch64-linux"])
def test_linux_needs_at_most_glibc_2_17_and_exports_exactly_the_75_fmi3_functions(dist_fmu3, platform, tmp_path):
    so = binary3(dist_fmu3, platform, tmp_path)
    assert_glibc_2_17(so)
    assert elf_exports(so) == FMI3_FUNCTIONS


def test_x86_64_windows_exports_the_75_fmi3_functions_and_imports_only_system_dlls(dist_fmu3, tmp_path):
    exports, imports = pe_exports_and_imports(binary3(dist_fmu3, "x86_64-windows", tmp_path))
    assert exports == FMI3_FUNCTIONS
    assert imports, "objdump -p shows no imported DLLs"
    foreign = [d for d in imports if d.lower() not in WINDOWS_SYSTEM_DLLS and not d.lower().startswith("api-ms-win-")]
    assert foreign == [], f"imports DLLs that Windows does not have: {foreign} (all: {imports})"


def test_x86_64_windows_c_api_trace_under_wine_agrees_with_x86_64_linux(dist_fmu3):
    env = wine_environment(TRACE3_WINDOWS)
    windows = run_under_wine(TRACE3_WINDOWS, dist_fmu3, env)
    assert_traces_agree(windows, linux_trace3(dist_fmu3), names=("x86_64-windows", "x86_64-linux"))


def test_the_trace_comparison_fails_on_a_difference_above_the_tolerance():
    """The comparison the platform tests rely on: one value of a real trace
    moved by 100 RTOL is caught, as is a changed status."""
    fmu = DIST3 / "FourBarLandingGear.fmu"
    if not fmu.is_file():
        _missing(f"{fmu} not found: run scripts/dist")
    trace = linux_trace3(fmu)
    assert_traces_agree(trace, trace)
    lines = trace.splitlines()
    i = next(i for i, line in enumerate(lines) if line.startswith("cs_step_30,"))
    label, status, first, *rest = lines[i].split(",")
    moved = [*lines[:i], ",".join([label, status, repr(float(first) * (1 + 100 * RTOL)), *rest]), *lines[i + 1 :]]
    with pytest.raises(AssertionError, match="cs_step_30"):
        assert_traces_agree("\n".join(moved), trace)
    failed = [*lines[:i], ",".join([label, "3", first, *rest]), *lines[i + 1 :]]
    with pytest.raises(AssertionError, match="statuses"):
        assert_traces_agree("\n".join(failed), trace)
