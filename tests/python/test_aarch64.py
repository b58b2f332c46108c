"""aarch64 Linux (the flight computer of many UAVs), proven on this x86_64
machine: scripts/aarch64-trace cross-builds the landing gear's cdylib and the
C-API tracers (src/bin/fmu-trace.rs, src/bin/fmu-trace3.rs) for aarch64 with
glibc 2.17 and runs them under qemu-aarch64: the FMI 2.0 tracer on that binary,
the FMI 3.0 tracer on the aarch64-linux binary of each target/dist/fmi3 FMU.
Each trace must agree with the x86_64 tracer on the x86_64 binary
(target/release/fmu-trace on target/fmu, target/release/fmu-trace3 on the
x86_64-linux binary of the same dist FMU) to 1e-12 relative, as win64's does
(test_dist.py, test_dist_fmi3.py).

Without the outputs of scripts/aarch64-trace the tests skip with the reason;
with CI=true that is a failure.
"""

import zipfile
from pathlib import Path

import pytest
from conftest import REPO
from test_dist import DIST, FMI2_FUNCTIONS, _missing, assert_glibc_2_17, assert_traces_agree, elf_exports, run
from test_fmi3 import MODELS

OUT = REPO / "target" / "aarch64-linux"
FMU = OUT / "FourBarLandingGear.fmu"
TRACE = OUT / "trace.txt"
HOST_FMU = REPO / "target" / "fmu" / "FourBarLandingGear.fmu"
TRACE_X86_64 = REPO / "target" / "release" / "fmu-trace"
TRACE3_X86_64 = REPO / "target" / "release" / "fmu-trace3"
EM_AARCH64 = 183


@pytest.fixture(scope="module")
def aarch64_so(tmp_path_factory) -> Path:
    if not FMU.is_file():
        _missing(f"{FMU} not found: run scripts/aarch64-trace")
    path = tmp_path_factory.mktemp("aarch64") / "FourBarLandingGear.so"
    with zipfile.ZipFile(FMU) as z:
        path.write_bytes(z.read("binaries/linux64/FourBarLandingGear.so"))
    return path


def is_aarch64_elf(so: Path) -> bool:
    header = so.read_bytes()[:20]
    return header[:4] == b"\x7fELF" and header[4] == 2 and int.from_bytes(header[18:20], "little") == EM_AARCH64


def test_the_binary_is_an_aarch64_shared_object_for_glibc_2_17(aarch64_so):
    assert is_aarch64_elf(aarch64_so), "not a 64-bit aarch64 ELF file"
    assert_glibc_2_17(aarch64_so)


def test_the_binary_exports_exactly_the_44_fmi2_functions(aarch64_so):
    assert elf_exports(aarch64_so) == FMI2_FUNCTIONS


def test_the_aarch64_c_api_trace_under_qemu_agrees_with_x86_64():
    if not TRACE.is_file():
        _missing(f"{TRACE} not found: run scripts/aarch64-trace")
    if not TRACE_X86_64.is_file():
        pytest.fail(f"{TRACE_X86_64} not found: run `cargo run --release` first", pytrace=False)
    assert_traces_agree(TRACE.read_text(), run([TRACE_X86_64, HOST_FMU]), names=("aarch64", "x86_64"))


@pytest.mark.parametrize("model", MODELS)
def test_the_aarch64_fmi3_c_api_trace_under_qemu_agrees_with_x86_64(model):
    """fmu-trace3 under qemu-aarch64 on the dist FMU's aarch64-linux binary,
    against fmu-trace3 here on its x86_64-linux binary."""
    fmu = DIST / "fmi3" / f"{model}.fmu"
    trace = OUT / "fmi3" / f"{model}.trace.txt"
    for path, how in ((fmu, "scripts/dist"), (trace, "scripts/aarch64-trace")):
        if not path.is_file():
            _missing(f"{path} not found: run {how}")
    if not TRACE3_X86_64.is_file():
        pytest.fail(f"{TRACE3_X86_64} not found: run `cargo run --release` first", pytrace=False)
    assert_traces_agree(trace.read_text(), run([TRACE3_X86_64, fmu]), names=("aarch64", "x86_64"))
