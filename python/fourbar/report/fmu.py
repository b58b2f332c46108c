"""The packaged FMU through fmpy: one session (the FMU extracted once), one
initialized instance per gear and load law.

Every equilibrium of the report comes from here: a solve sets the inputs and
does one fmi2DoStep, which solves the equilibrium, then reads the outputs."""

from __future__ import annotations

import ctypes
import math
import shutil
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Self

import numpy as np
from numpy.typing import NDArray

from .. import fmus
from .geometry import NOMINAL

FMU_PATH = fmus.FMU_DIR / "FourBarLandingGear.fmu"
FMU_REL = "target/fmu/FourBarLandingGear.fmu"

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
    "capacity",
)
FMI2_WARNING, FMI2_ERROR = 1, 3


class Unreachable(ValueError):
    """A configuration no static load reaches (beyond the snap-through)."""


LogRecord = tuple[str, int, str, str]  # (instance, status, category, message)
Outputs = dict[str, Any]  # output name -> value (float, overloaded a bool)
_LOGS: list[FmuLog] = []  # fmpy's logger proxy is process-global: its target must never be freed


class FmuLog:
    """Collects the FMUs' log messages: (instance, status, category, message).

    fmpy's native proxy formats the printf-style message and calls one
    process-wide Python logger, the last registered: callbacks() (re)points it
    here. The tests' oracle (tests/python/oracle/cosim.py) logs through it too."""

    def __init__(self) -> None:
        from fmpy.fmi2 import fmi2CallbackLoggerTYPE

        self.records: list[LogRecord] = []
        self._thunk = fmi2CallbackLoggerTYPE(self._log)
        self._keep: list[Any] = []  # callback structs must outlive their instances
        _LOGS.append(self)

    def _log(self, env: object, name: bytes | None, status: int, category: bytes | None, message: bytes | None) -> None:
        def text(b: bytes | None) -> str:
            return b.decode("utf-8", "replace") if b is not None else ""

        self.records.append((text(name), int(status), text(category), text(message)))

    def callbacks(self) -> Any:
        from fmpy import calloc, free
        from fmpy.fmi2 import fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions
        from fmpy.logging import addLoggerProxy

        cb = fmi2CallbackFunctions()
        cb.logger = self._thunk
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        cb.componentEnvironment = None
        addLoggerProxy(ctypes.byref(cb))  # fmpy formats the printf-style message
        self._keep.append(cb)
        return cb

    def at_least(self, status: int) -> list[LogRecord]:
        return [r for r in self.records if r[1] >= status]


class Gear:
    """One initialized FMU instance: a, b, L0, forceLaw fixed; k_s tunable.

    Each solve sets mass = 0 and load = W (so W is the total load) and does one
    doStep, which solves the equilibrium; outputs are read after the step."""

    def __init__(self, session: Session, name: str, params: Mapping[str, float], law: int) -> None:
        from fmpy.fmi2 import FMU2Slave

        self.session, self.law, self.name = session, law, name
        self.vr = session.vr
        self.slave = FMU2Slave(
            guid=session.md.guid,
            unzipDirectory=session.unzipped,
            modelIdentifier=session.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.slave.instantiate(callbacks=session.log.callbacks(), loggingOn=True)
        self.slave.setDebugLogging(True, ["logStatusWarning", "logStatusError", "logStatusFatal"])
        self._freed = False
        try:
            self.slave.setupExperiment(startTime=0.0)
            self.slave.setInteger([self.vr["forceLaw"]], [int(law)])
            for key, value in params.items():
                self.slave.setReal([self.vr[key]], [float(value)])
            self.slave.enterInitializationMode()
            self.slave.exitInitializationMode()
        except Exception:
            self.free()
            raise
        self.t = 0.0
        self.steps = 0
        self.beta_solves, self.worst_beta_error = 0, 0.0
        self._refresh()

    def _refresh(self) -> None:
        self.unloaded = self.solve(0.0)
        self.capacity = self.unloaded["capacity"]
        # W = capacity is the last equilibrium; the FMU flags the limit itself
        # as overloaded (the z <= 0 side of its event indicator capacity - W).
        self.peak = self.solve(self.capacity)
        if not self.peak["overloaded"]:
            raise RuntimeError(f"{self.name}: the FMU does not flag its capacity as the limit")

    def param(self, name: str) -> float:
        return self.slave.getReal([self.vr[name]])[0]

    @property
    def geometry(self) -> dict[str, float]:
        """a, b, L0, k_s as the FMU holds them."""
        return {k: self.param(k) for k in ("a", "b", "L0", "k_s")}

    def set_k_s(self, k_s: float) -> None:
        self.slave.setReal([self.vr["k_s"]], [float(k_s)])  # tunable between steps
        self._refresh()

    def outputs(self) -> Outputs:
        out = dict(zip(REAL_OUTPUTS, self.slave.getReal([self.vr[n] for n in REAL_OUTPUTS])))
        out["overloaded"] = bool(self.slave.getBoolean([self.vr["overloaded"]])[0])
        return out

    def solve(self, W: float, mass: float = 0.0) -> Outputs:
        """Equilibrium under the total load mass*g + W."""
        self.slave.setReal([self.vr["mass"], self.vr["load"]], [float(mass), float(W)])
        self.slave.doStep(self.t, 1.0)
        self.t += 1.0
        self.steps += 1
        return self.outputs()

    def sweep(self, n: int = 121) -> dict[str, NDArray[Any]]:
        """Outputs for n loads from 0 to the capacity, spaced so that the
        deflections are roughly even (W is quadratic in x near the peak)."""
        t = np.linspace(0.0, 1.0, n)
        rows = [self.solve(self.capacity * (1.0 - (1.0 - ti) ** 2)) for ti in t]
        return {k: np.array([r[k] for r in rows]) for k in rows[0]}

    def at_beta(self, beta: float, tol: float = 1e-13) -> Outputs:
        """The equilibrium whose beta output is `beta` (rad), found by a
        bracketed Newton iteration on the load: dW/dbeta = k_t dx/dbeta with
        k_t the FMU's stiffness output and dx/dbeta the secant of its last two
        (deflection, beta) outputs. Raises Unreachable outside [beta0, peak]."""
        lo, hi = 0.0, self.capacity
        b_lo, b_hi = self.unloaded["beta"], self.peak["beta"]
        if not b_lo <= beta <= b_hi:
            raise Unreachable(
                f"beta = {math.degrees(beta):.4f} deg is outside the stable range "
                f"[{math.degrees(b_lo):.4f}, {math.degrees(b_hi):.4f}] deg of {self.name}"
            )
        prev = self.unloaded
        W = lo + (beta - b_lo) / (b_hi - b_lo) * (hi - lo)
        for _ in range(200):
            out = self.solve(W)
            err = out["beta"] - beta
            if abs(err) <= tol:
                return self._solved(out, err)
            if err < 0:
                lo = W
            else:
                hi = W
            W_next = math.nan
            if out["beta"] != prev["beta"]:  # equal near the peak, where beta(W) is flat in doubles
                dxdb = (out["deflection"] - prev["deflection"]) / (out["beta"] - prev["beta"])
                W_next = W - err * out["stiffness"] * dxdb
            if not lo < W_next < hi:
                W_next = 0.5 * (lo + hi)
            if W_next == W:
                return self._solved(out, err)
            prev, W = out, W_next
        raise RuntimeError(f"{self.name}: no load found for beta = {math.degrees(beta)} deg")

    def _solved(self, out: Outputs, err: float) -> Outputs:
        self.beta_solves += 1
        self.worst_beta_error = max(self.worst_beta_error, abs(err))
        return out

    def free(self) -> None:
        if not self._freed:
            self._freed = True
            self.slave.freeInstance()


class Session:
    """The FMU extracted once; gears cached by (parameters, law)."""

    def __init__(self, fmu_path: str | Path = FMU_PATH) -> None:
        import fmpy

        fmu_path = Path(fmu_path)
        if not fmu_path.is_file():
            raise FileNotFoundError(fmus.missing(fmu_path))
        self.fmu_path = fmu_path
        self.md = fmpy.read_model_description(str(fmu_path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self._tmp = tempfile.mkdtemp(prefix="fourbar-report-")
        self.unzipped = fmpy.extract(str(fmu_path), unzipdir=self._tmp)
        self.log = FmuLog()
        self._gears: dict[tuple[tuple[tuple[str, float], ...], int], Gear] = {}

    def gear(self, params: Mapping[str, float] | None = None, law: int = 1) -> Gear:
        params = dict(NOMINAL if params is None else params)
        key = (tuple(sorted(params.items())), law)
        if key not in self._gears:
            name = f"law{law}-" + "-".join(f"{k}{v:g}" for k, v in sorted(params.items()))
            self._gears[key] = Gear(self, name, params, law)
        return self._gears[key]

    def try_initialize(self, params: Mapping[str, float], law: int = 1) -> tuple[bool, list[str]]:
        """(ok, error messages) for parameters the FMU may refuse."""
        from fmpy.fmi1 import FMICallException

        before = len(self.log.records)
        try:
            Gear(self, "probe", params, law).free()
            return True, []
        except FMICallException:
            return False, [m for (_, s, _, m) in self.log.records[before:] if s >= FMI2_ERROR]

    @property
    def total_steps(self) -> int:
        return sum(g.steps for g in self._gears.values())

    @property
    def beta_solves(self) -> tuple[int, float]:
        """(number of load solves for a beta, largest |beta - target| rad)."""
        gears = self._gears.values()
        return sum(g.beta_solves for g in gears), max((g.worst_beta_error for g in gears), default=0.0)

    def close(self) -> None:
        for g in self._gears.values():
            g.free()
        self._gears.clear()
        shutil.rmtree(self._tmp, ignore_errors=True)

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
