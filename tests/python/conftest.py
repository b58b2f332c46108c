"""Shared fixtures for the fmpy tests of the packaged FourBarLandingGear FMU.

The FMU (target/fmu/FourBarLandingGear.fmu) and the reference binary
(target/release/fourbar-landing-gear) both come from `cargo run --release`;
the tests never build anything themselves.

Expected values come from `fourbar-landing-gear reference`, which cold-solves
the equilibrium with the Rust model core for each total load W, independently
of the FMI layer (its instance state, warm starts and value references).
"""

import ctypes
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
# The folder of the FMU under test: target/fmu (`cargo run --release`, this
# machine's binary) unless FMU_DIR names another, e.g. target/dist (scripts/dist).
FMU_PATH = REPO / os.environ.get("FMU_DIR", "target/fmu") / "FourBarLandingGear.fmu"
REFERENCE_BIN = REPO / "target" / "release" / "fourbar-landing-gear"

# Real outputs, in the reference CSV's column order.
REAL_OUTPUTS = (
    "verticalLoad",
    "deflection",
    "height",
    "alpha",
    "beta",
    "theta3",
    "theta4",
    "springLength",
    "springForce",
    "stiffness",
)
OUTPUTS = REAL_OUTPUTS + ("overloaded",)

# Parameters that the reference binary accepts (as --NAME VALUE).
REFERENCE_PARAMETERS = ("a", "b", "L0", "k_s", "forceLaw")

# Agreement asked of the FMU: relative 1e-9, with an absolute floor of 1e-9
# times the variable's scale (values near zero, e.g. stiffness at the peak).
RTOL = 1e-9


def _require(path: Path, what: str) -> Path:
    if not path.is_file():
        pytest.fail(
            f"{what} not found at {path}: run `cargo run --release` (or, for "
            f"target/dist, scripts/dist) at the repository root ({REPO}) first",
            pytrace=False,
        )
    return path


@pytest.fixture(scope="session")
def fmu_path() -> str:
    return str(_require(FMU_PATH, "the packaged FMU"))


@pytest.fixture(scope="session")
def reference_bin() -> str:
    return str(_require(REFERENCE_BIN, "the reference binary"))


@pytest.fixture(scope="session")
def model_description(fmu_path):
    import fmpy

    return fmpy.read_model_description(fmu_path)


@pytest.fixture(scope="session")
def unzipped(fmu_path, tmp_path_factory) -> str:
    """The FMU extracted once for all FMU2Slave tests of the session."""
    import fmpy

    return fmpy.extract(fmu_path, unzipdir=str(tmp_path_factory.mktemp("fmu")))


@pytest.fixture(scope="session")
def vr(model_description) -> dict:
    """Variable name -> value reference, from the model description."""
    return {v.name: v.valueReference for v in model_description.modelVariables}


class Reference:
    """Runs `fourbar-landing-gear reference` and parses its CSV."""

    def __init__(self, binary: str):
        self.binary = binary
        self._capacity = {}

    def __call__(self, loads, **params) -> np.ndarray:
        """Reference equilibria for the total loads W (N) with the given
        parameters (a, b, L0, k_s, forceLaw; the others are defaults).
        Returns a structured array with the reference's columns."""
        args = [self.binary, "reference"]
        for name, value in params.items():
            if name not in REFERENCE_PARAMETERS:
                raise ValueError(f"the reference binary does not take {name}")
            args += [f"--{name}", repr(int(value) if name == "forceLaw" else float(value))]
        stdin = "".join(f"{float(w)!r}\n" for w in np.atleast_1d(loads))
        proc = subprocess.run(args, input=stdin, capture_output=True, text=True, timeout=60)
        if proc.returncode != 0:
            pytest.fail(f"{' '.join(args)} failed ({proc.returncode}): {proc.stderr.strip()}", pytrace=False)
        lines = proc.stdout.strip().splitlines()
        header = lines[0].split(",")
        assert header == list(OUTPUTS) + ["capacity"], f"unexpected reference header {header}"
        dtype = [(n, np.bool_ if n == "overloaded" else np.float64) for n in header]
        rows = []
        for line in lines[1:]:
            cells = line.split(",")
            rows.append(tuple(bool(int(c)) if n == "overloaded" else float(c) for n, c in zip(header, cells)))
        return np.array(rows, dtype=dtype)

    def capacity(self, **params) -> float:
        key = tuple(sorted(params.items()))
        if key not in self._capacity:
            self._capacity[key] = float(self([0.0], **params)["capacity"][0])
        return self._capacity[key]


@pytest.fixture(scope="session")
def reference(reference_bin) -> Reference:
    return Reference(reference_bin)


def reference_params(params: dict) -> dict:
    """The subset of FMU parameters that the reference binary takes."""
    return {k: v for k, v in params.items() if k in REFERENCE_PARAMETERS}


def assert_matches_reference(actual, expected, label, scale=None, rtol=RTOL):
    """Compares FMU outputs (mapping or structured array; name -> values) with
    reference rows element-wise: |actual - expected| <= rtol*|expected| +
    rtol*scale, where scale is the variable's largest magnitude over `scale`
    (default: over `expected`). overloaded must agree exactly."""
    scale = expected if scale is None else scale
    problems = []
    for name in OUTPUTS:
        a = np.atleast_1d(np.asarray(actual[name]))
        e = np.atleast_1d(np.asarray(expected[name]))
        assert a.shape == e.shape, f"{label}: {name}: {a.shape} values vs {e.shape} expected"
        if name == "overloaded":
            bad = np.nonzero(a.astype(bool) != e.astype(bool))[0]
            tol = None
        else:
            floor = rtol * float(np.max(np.abs(np.asarray(scale[name]))))
            tol = rtol * np.abs(e) + floor
            bad = np.nonzero(~(np.abs(a - e) <= tol))[0]
        for i in bad:
            w = np.atleast_1d(np.asarray(expected["verticalLoad"]))[i]
            if tol is None:
                problems.append(f"  row {i} (W = {w:.9g} N): {name} = {a[i].item()!r}, reference {e[i].item()!r}")
            else:
                problems.append(
                    f"  row {i} (W = {w:.9g} N): {name} = {a[i].item()!r}, reference {e[i].item()!r}, "
                    f"|diff| = {abs(a[i] - e[i]):.3g} > tol {tol[i]:.3g}"
                )
    if problems:
        shown = "\n".join(problems[:20])
        more = f"\n  ... and {len(problems) - 20} more" if len(problems) > 20 else ""
        pytest.fail(f"{label}: {len(problems)} mismatches with the reference:\n{shown}{more}", pytrace=False)


class FmuLog:
    """Records the FMU's log messages for the whole session.

    fmpy's native logger proxy (fmpy.logging.addLoggerProxy, which formats the
    variadic message) keeps ONE process-wide Python logger: the last one
    registered receives the messages of every instance. So there is a single
    recorder, registered by every callbacks struct made here; each instance
    gets its own componentEnvironment, which the FMU must hand back with each
    message, and tests select their messages by it."""

    def __init__(self):
        from fmpy.fmi2 import fmi2CallbackLoggerTYPE

        self.records = []  # (componentEnvironment, instanceName, status, category, message)
        self._thunk = fmi2CallbackLoggerTYPE(self.log)
        self._structs = []  # callbacks handed to FMUs; kept alive for the session
        self._next_env = 1

    def log(self, env, instance_name, status, category, message):
        """An fmi2CallbackLogger (after fmpy's proxy formatted the message).
        Also usable as simulate_fmu's logger=."""

        def text(b):
            return b.decode("utf-8", "replace") if b is not None else ""

        self.records.append((env, text(instance_name), int(status), text(category), text(message)))

    def callbacks(self):
        """(fmi2CallbackFunctions, env): a struct whose logger records into
        this log with a fresh componentEnvironment env."""
        from fmpy import calloc, free
        from fmpy.fmi2 import fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions
        from fmpy.logging import addLoggerProxy

        env = self._next_env
        self._next_env += 1
        cb = fmi2CallbackFunctions()
        cb.logger = self._thunk
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        cb.componentEnvironment = env
        addLoggerProxy(ctypes.byref(cb))  # (re)points the proxy at self._thunk
        self._structs.append(cb)
        return cb, env

    def reinstall(self):
        """Points fmpy's proxy back at this log (e.g. after simulate_fmu with
        logger=, whose own callback object dies with the simulation)."""
        self.callbacks()

    def messages(self, env=..., min_status=0):
        """(instanceName, status, category, message) of the records for env
        (all when omitted) with at least min_status."""
        return [r[1:] for r in self.records if (env is ... or r[0] == env) and r[2] >= min_status]

    def texts(self, env=..., min_status=0):
        return [f"[{c}] {m}" for (_, _, c, m) in self.messages(env, min_status)]


@pytest.fixture(scope="session")
def fmu_log() -> FmuLog:
    return FmuLog()
