"""The distribution FMUs (target/dist/, from scripts/dist): each holds the
binaries of linux64, win64 and darwin64, and each binary is what an importer
on that platform can load.

- linux64: glibc symbol versions at most 2.17, the 44 FMI functions exported.
  (test_dist_fmi3.py: the same for the FMI 3.0 FMUs of target/dist/fmi3/.)
  (scripts/test also runs the fmpy tests on this FMU: FMU_DIR=target/dist.)
- win64: exactly the 44 FMI functions exported, only Windows system DLLs
  imported; run under wine, the C-API trace (src/bin/fmu-trace.rs compiled for
  Windows) and fmpy's win64 remoting agree with linux64 to 1e-12 relative.
- darwin64 cannot run here: x86_64 and arm64 slices, the 44 exports, only
  macOS system libraries, install name @rpath/<modelIdentifier>.dylib.

Without target/dist (or the wine set-up of tests/win64/setup) the tests skip
with the reason; with CI=true that is a failure.
"""

import os
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import fmpy
import macho
import numpy as np
import pytest
from conftest import REPO

DIST = REPO / "target" / "dist"
LANDING_GEAR = DIST / "FourBarLandingGear.fmu"
# The standard's header, as fmpy ships it: the functions an FMI 2.0 binary exports.
FMI2_HEADER = Path(fmpy.__file__).parent / "c-code" / "fmi2Functions.h"
FMI2_FUNCTIONS = sorted(re.findall(r"FMI2_Export\s+fmi2\w+TYPE\s+(fmi2\w+);", FMI2_HEADER.read_text()))
# And FMI 3.0's (test_dist_fmi3.py, test_aarch64.py).
FMI3_HEADER = FMI2_HEADER.with_name("fmi3Functions.h")
FMI3_FUNCTIONS = sorted(re.findall(r"FMI3_Export\s+fmi3\w+TYPE\s+(fmi3\w+);", FMI3_HEADER.read_text()))
RTOL = 1e-12  # the platforms' math libraries differ in the last bits

WINE = REPO / "target" / "wine"
WINE64 = WINE / "bin" / "wine64"
TRACE_LINUX = REPO / "target" / "release" / "fmu-trace"
TRACE_WIN64 = REPO / "target" / "dist-build" / "win64" / "x86_64-pc-windows-gnu" / "release" / "fmu-trace.exe"

# DLLs that come with every 64-bit Windows (System32). msvcrt.dll is the
# system's own C runtime, which mingw-w64 links against; api-ms-win-* are
# Windows' API sets.
WINDOWS_SYSTEM_DLLS = {
    "kernel32.dll",
    "ntdll.dll",
    "msvcrt.dll",
    "bcrypt.dll",
    "bcryptprimitives.dll",
    "advapi32.dll",
    "userenv.dll",
    "ws2_32.dll",
}
# zig's Mach-O linker ignores rustc's exported-symbols list (ziglang/zig#24662),
# so besides the FMI functions the dylib exports the linker's header symbols and
# two of the Rust runtime's. macOS's two-level namespace keeps them from clashing
# with another library's.
DARWIN_TOOLCHAIN_EXPORTS = re.compile(
    r"__mh_dylib_header|___dso_handle|_rust_eh_personality|__RNvNtCs\w+_3std9panicking11EMPTY_PANIC"
)


def _missing(what: str):
    if os.environ.get("CI") == "true":
        pytest.fail(f"{what} (CI=true: nothing may be skipped)", pytrace=False)
    pytest.skip(what)


def dist_fmus():
    return sorted(DIST.glob("*.fmu")) or [LANDING_GEAR]


@pytest.fixture(params=dist_fmus(), ids=lambda p: p.stem)
def dist_fmu(request) -> Path:
    if not request.param.is_file():
        _missing(f"{request.param} not found: run scripts/dist")
    return request.param


@pytest.fixture(scope="module")
def landing_gear() -> Path:
    if not LANDING_GEAR.is_file():
        _missing(f"{LANDING_GEAR} not found: run scripts/dist")
    return LANDING_GEAR


def binary(fmu: Path, platform: str, tmp_path: Path) -> Path:
    """The FMU's binary for `platform`, extracted into tmp_path."""
    identifier = fmpy.read_model_description(str(fmu)).coSimulation.modelIdentifier
    ext = {"linux64": "so", "win64": "dll", "darwin64": "dylib"}[platform]
    name = f"binaries/{platform}/{identifier}.{ext}"
    with zipfile.ZipFile(fmu) as z:
        assert name in z.namelist(), f"{fmu.name} has no {name}"
        path = tmp_path / f"{identifier}.{ext}"
        path.write_bytes(z.read(name))
    return path


def run(args) -> str:
    proc = subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, f"{' '.join(map(str, args))} failed ({proc.returncode}):\n{proc.stderr}"
    return proc.stdout


def test_every_platform_is_packaged_and_the_fmu_stays_small(dist_fmu):
    with zipfile.ZipFile(dist_fmu) as z:
        folders = sorted({n.split("/")[1] for n in z.namelist() if n.startswith("binaries/")})
    assert folders == ["darwin64", "linux64", "win64"]
    assert dist_fmu.stat().st_size < 2_000_000, f"{dist_fmu.name} is {dist_fmu.stat().st_size} bytes"


# --------------------------------------------------------------------------
# linux64


def assert_glibc_2_17(so: Path):
    """The shared object needs no glibc symbol version above 2.17 (readelf
    reads the ELF files of every architecture)."""
    versions = {tuple(map(int, v.split("."))) for v in re.findall(r"GLIBC_([0-9.]+)", run(["readelf", "-V", "-W", so]))}
    assert versions, "readelf -V shows no GLIBC_ symbol versions"
    assert max(versions) <= (2, 17), f"needs GLIBC_{'.'.join(map(str, max(versions)))}"


def elf_exports(so: Path):
    """The functions and data a shared object of any architecture exports (readelf --dyn-syms)."""
    exported = []
    for line in run(["readelf", "--dyn-syms", "-W", so]).splitlines():
        fields = line.split()
        # Num: Value Size Type Bind Vis Ndx Name
        if len(fields) == 8 and fields[4] == "GLOBAL" and fields[6] != "UND":
            exported.append(fields[7].split("@")[0])
    return sorted(exported)


def test_linux64_needs_at_most_glibc_2_17(dist_fmu, tmp_path):
    assert_glibc_2_17(binary(dist_fmu, "linux64", tmp_path))


def test_linux64_exports_exactly_the_44_fmi2_functions(dist_fmu, tmp_path):
    so = binary(dist_fmu, "linux64", tmp_path)
    exported = sorted(line.split()[-1] for line in run(["nm", "-D", "--defined-only", so]).splitlines() if line.strip())
    assert exported == FMI2_FUNCTIONS


# --------------------------------------------------------------------------
# win64: the binary


def pe_exports_and_imports(dll: Path):
    """(exported names, imported DLLs) from `objdump -p`."""
    text = run(["objdump", "-p", dll])
    imports = sorted(re.findall(r"DLL Name: (\S+)", text))
    table = text.split("[Ordinal/Name Pointer] Table", 1)
    assert len(table) == 2, "objdump -p shows no export name table"
    exports = []
    for line in table[1].splitlines()[1:]:
        m = re.match(r"\s*\[\s*\d+\]\s+(\S+)", line)
        if not m:
            break
        exports.append(m.group(1))
    return sorted(exports), imports


def test_win64_exports_exactly_the_44_fmi2_functions(dist_fmu, tmp_path):
    exports, _ = pe_exports_and_imports(binary(dist_fmu, "win64", tmp_path))
    assert exports == FMI2_FUNCTIONS


def test_win64_imports_only_windows_system_dlls(dist_fmu, tmp_path):
    _, imports = pe_exports_and_imports(binary(dist_fmu, "win64", tmp_path))
    assert imports, "objdump -p shows no imported DLLs"
    foreign = [d for d in imports if d.lower() not in WINDOWS_SYSTEM_DLLS and not d.lower().startswith("api-ms-win-")]
    assert foreign == [], f"imports DLLs that Windows does not have: {foreign} (all: {imports})"


# --------------------------------------------------------------------------
# darwin64 (checked, not run)


def test_darwin64_is_a_universal_dylib_of_system_libraries_and_the_fmi2_functions(dist_fmu, tmp_path):
    dylib = binary(dist_fmu, "darwin64", tmp_path)
    identifier = dylib.stem
    slices = macho.read(dylib.read_bytes())
    assert sorted(s.arch for s in slices) == ["arm64", "x86_64"]
    for s in slices:
        assert s.file_type == macho.MH_DYLIB, f"{s.arch}: file type {s.file_type}, not a dylib"
        assert s.install_name == f"@rpath/{identifier}.dylib", f"{s.arch}: install name {s.install_name}"
        foreign = [d for d in s.dylibs if not (d.startswith("/usr/lib/libSystem") or d.startswith("/System/"))]
        assert s.dylibs and foreign == [], f"{s.arch}: loads {s.dylibs}"
        fmi2 = sorted(e[1:] for e in s.exports if e.startswith("_fmi2"))
        assert fmi2 == FMI2_FUNCTIONS, f"{s.arch}: FMI exports differ"
        others = [e for e in s.exports if not e.startswith("_fmi2") and not DARWIN_TOOLCHAIN_EXPORTS.fullmatch(e)]
        assert others == [], f"{s.arch}: exports more than the FMI functions: {others[:10]} ({len(others)})"


# --------------------------------------------------------------------------
# win64 under wine, against linux64


def wine_environment(*programs: Path) -> dict:
    """The environment for wine: the prefix of tests/win64/setup, headless;
    `programs` are the Windows programs the test runs (built by the set-up)."""
    for path in (WINE64, *programs, WINE / "prefix" / "drive_c" / "windows" / "system32" / "bcryptprimitives.dll"):
        if not path.exists():
            _missing(f"{path} not found: run tests/win64/setup (after scripts/dist)")
    env = dict(os.environ, WINEPREFIX=str(WINE / "prefix"), WINEDEBUG="-all", WINEDLLOVERRIDES="mscoree,mshtml=")
    env["PATH"] = f"{WINE64.parent}{os.pathsep}{env['PATH']}"  # fmpy's remoting runs `wine64`
    env.pop("DISPLAY", None)
    return env


@pytest.fixture(scope="module")
def wine_env(landing_gear):
    return wine_environment(TRACE_WIN64)


def run_under_wine(program: Path, fmu: Path, env: dict) -> str:
    """The standard output of a Windows program run under wine on `fmu`."""
    proc = subprocess.run(
        [str(WINE64), str(program), windows_path(fmu)],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert proc.returncode == 0, f"{program.name} under wine failed ({proc.returncode}):\n{proc.stderr}"
    return proc.stdout


def windows_path(path: Path) -> str:
    """The path as a Windows program under wine sees it (drive Z: is /)."""
    return "Z:" + str(path).replace("/", "\\")


def parse_trace(text: str):
    """fmu-trace lines -> [(label, status, values)]; values are floats, or
    the text itself where it is not numeric."""
    rows = []
    for line in text.replace("\r", "").splitlines():
        label, status, *values = line.split(",")
        try:
            rows.append((label, status, [float(v) for v in values]))
        except ValueError:
            rows.append((label, status, values))
    return rows


def column_scales(rows):
    """Largest magnitude per (label family, column): the absolute floor of the
    comparison for values that pass through zero (a family is a label without
    its step number, e.g. cs_step_12 -> cs_step)."""
    scales = {}
    for label, _, values in rows:
        family = re.sub(r"_\d+$", "", label)
        for j, v in enumerate(values):
            if isinstance(v, float):
                key = (family, j)
                scales[key] = max(scales.get(key, 0.0), abs(v))
    return scales


def assert_close(label, actual, expected, scale, rtol=RTOL, names=("win64", "linux64")):
    actual, expected = np.asarray(actual, dtype=float), np.asarray(expected, dtype=float)
    assert actual.shape == expected.shape, f"{label}: {actual.shape} values vs {expected.shape}"
    tol = rtol * np.abs(expected) + rtol * np.asarray(scale)
    same = (actual == expected) | (np.abs(actual - expected) <= tol)
    bad = np.nonzero(~same)[0]
    assert len(bad) == 0, (
        f"{label}: columns {bad.tolist()}: {names[0]} {actual[bad].tolist()} vs {names[1]} {expected[bad].tolist()}"
    )


def assert_traces_agree(actual: str, expected: str, names=("win64", "linux64")):
    """Two traces of the same scenario (fmu-trace, fmu-trace3): the same calls,
    statuses and log messages, line by line, and every value within RTOL
    (relative, with the column's largest magnitude as the floor)."""
    actual, expected = parse_trace(actual), parse_trace(expected)
    assert len(expected) > 100, "the trace is too short to prove anything"
    calls = [r[:2] for r in actual], [r[:2] for r in expected]
    differ = next((i for i, (a, x) in enumerate(zip(*calls)) if a != x), min(map(len, calls)))
    assert calls[0] == calls[1], (
        f"the calls, their statuses or the log messages differ from line {differ + 1}: "
        f"{names[0]} {calls[0][differ : differ + 1]} vs {names[1]} {calls[1][differ : differ + 1]}"
    )
    scales = column_scales(expected)
    for (label, _, a), (_, _, x) in zip(actual, expected):
        if x and isinstance(x[0], str):
            assert a == x, f"{label}: {a} vs {x}"
            continue
        family = re.sub(r"_\d+$", "", label)
        assert_close(label, a, x, [scales[(family, j)] for j in range(len(x))], names=names)


def test_win64_c_api_trace_under_wine_agrees_with_linux64(landing_gear, wine_env):
    if not TRACE_LINUX.is_file():
        pytest.fail(f"{TRACE_LINUX} not found: run `cargo run --release` first", pytrace=False)
    assert_traces_agree(run_under_wine(TRACE_WIN64, landing_gear, wine_env), run([TRACE_LINUX, landing_gear]))


# One fmpy simulation per Python process (a hang can be timed out). For win64
# it is fmpy's remoting: its Linux client (remoting/linux64/client_tcp.so)
# loaded as the FMU's library talks over TCP to its server_tcp.exe, which
# runs the FMU's win64 DLL under wine. The script starts the server itself:
# started by the client, the server polls a lock file that wine lets it open
# while the client holds it, and so stops after about half a second, leaving
# the client waiting forever. A library named client_tcp expects a server
# started externally.
SIMULATE = r"""
import os, shutil, subprocess, sys
import fmpy, numpy as np
from fmpy.simulation import instantiate_fmu
fmu, fmi_type, platform, out = sys.argv[1:5]
times = np.array([0.0, 0.6, 1.0])
# 40 kg and a load ramp through the capacity and back below it.
signal = np.array([(t, 40.0, w) for t, w in zip(times, [0.0, 4200.0, 1000.0])],
                  dtype=[("time", np.float64), ("mass", np.float64), ("load", np.float64)])
md = fmpy.read_model_description(fmu)
unzipdir = fmpy.extract(fmu)
errors = []
def logger(env, name, status, category, message):
    if status > 1:
        errors.append(message)
server, library = None, None
if platform == "win64":
    remoting = os.path.join(os.path.dirname(fmpy.__file__), "remoting")
    dll = os.path.join(unzipdir, "binaries", "win64", md.coSimulation.modelIdentifier + ".dll")
    server = subprocess.Popen(["wine64", os.path.join(remoting, "win64", "server_tcp.exe"),
                               "Z:" + dll.replace("/", "\\")], stdout=subprocess.DEVNULL)
    library = os.path.join(remoting, "linux64", "client_tcp.so")
try:
    instance = instantiate_fmu(unzipdir, md, fmi_type, logger=logger, library_path=library)
    result = fmpy.simulate_fmu(unzipdir, fmi_type=fmi_type, model_description=md, fmu_instance=instance,
                               stop_time=1.0, output_interval=0.02, input=signal,
                               output=[v.name for v in md.modelVariables if v.causality == "output"])
    instance.freeInstance()
finally:
    if server:
        server.kill()
    shutil.rmtree(unzipdir, ignore_errors=True)
assert not errors, errors
np.save(out, result)
"""


def simulate(fmu: Path, fmi_type: str, platform: str, env: dict, out: Path) -> np.ndarray:
    proc = subprocess.run(
        [sys.executable, "-c", SIMULATE, str(fmu), fmi_type, platform, str(out)],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert proc.returncode == 0, f"fmpy ({fmi_type}, {platform}) failed:\n{proc.stderr[-3000:]}"
    return np.load(out)


@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_fmpy_win64_remoting_under_wine_agrees_with_linux64(fmi_type, landing_gear, wine_env, tmp_path):
    win64 = simulate(landing_gear, fmi_type, "win64", wine_env, tmp_path / "win64.npy")
    linux = simulate(landing_gear, fmi_type, "linux64", wine_env, tmp_path / "linux64.npy")
    assert len(win64) == len(linux) > 40
    assert win64["overloaded"].any() and not win64["overloaded"][-1], "the ramp must cross the capacity and come back"
    for name in linux.dtype.names:
        scale = np.max(np.abs(linux[name].astype(float)))
        assert_close(f"{fmi_type} {name}", win64[name], linux[name], scale)
