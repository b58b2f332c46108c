"""A landing on the compiled master: the rig and gear of a drop-test SSP
(DropTest.ssp by default) through fourbar._engine.System
(crates/campaign-engine, the campaigns' master). Its figures are the engine's
(crates/campaign-engine/src/metrics.rs); here they are only read.

The master, per communication step [t_n, t_n + h] (Gauss-Seidel, rig first,
zero-order hold): the rig steps under the gear force it holds, F_n, and ends
at x_{n+1}, v_{n+1}; the gear, given them, steps and gives F_{n+1}, which the
rig holds over the next step. The error is first order in h. The stop beyond
the end of travel is the fastest dynamics: its period 2 pi sqrt(m / k_stop)
is 12.6 ms for 40 kg on 1e7 N/m, and h = 1e-5 s resolves it with 1260 steps;
the two-mass rig rings on the top-out stop at sqrt(k_stop (1/m1 + 1/m2)) =
3202 rad/s for 1 kg under 40 kg (fourbar.campaign.step_rule).

The parameters are each FMU's (by name, as in `land(sinkSpeed=3)`, or rig=
and gear= dicts), over the SSP's bindings; the FMUs' modelDescriptions (read
with fmpy from the SSP's FMUs) give their types, start values and units."""

from __future__ import annotations

import math
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Self

import numpy as np
from numpy.typing import NDArray

from .. import fmus
from . import ssp

SSP = fmus.SSP_DIR / "DropTest.ssp"
# how the pages and the JSON name it: relative to a checkout
SSP_REL = str(SSP.relative_to(fmus.REPO)) if fmus.REPO else str(SSP)
Array = NDArray[np.float64]
LogRecord = tuple[str, int, str, str]  # (instance, status, category, message)
FLAGS = ("contact", "snapThrough", "bottomed")
LIMITS = ("capacity", "strokeAtCapacity", "travel")
# The rig's variables a landing records (z and v are its locals), then the gear's.
RIG_RECORDED = (
    "stroke",
    "strokeRate",
    "energy",
    "tyreForce",
    "inertiaLoadFactor",
    "groundLoadFactor",
    "tyreDeflection",
    "z",
    "v",
)
GEAR_RECORDED = ("force", "damping", *FLAGS)
STOPS = ("time", "lift-off", "rebound")


class SetupError(ValueError):
    """A landing the FMUs refuse to set up (a parameter they reject): its message, with
    the FMU's own words, is the one line the user reads."""


class LandingFailed(RuntimeError):
    """A landing the master stopped on the way (an FMU's refusal, or a state past the
    physical range), at time t (s)."""

    def __init__(self, message: str, t: float, landing: Landing | None = None) -> None:
        super().__init__(message)
        self.t = t
        self.landing = landing


@dataclass
class Landing:
    """One landing, sampled at every communication point t_n = n h (n = 0 ..
    steps): the rig's outputs (stroke compression positive, strokeRate
    compressing positive, z and v the carriage's height and velocity, up
    positive) and the gear's; `figures` every figure of the engine by name."""

    params: dict[str, Any]
    step_size: float
    t: Array
    stroke: Array
    strokeRate: Array
    force: Array
    energy: Array
    flags: dict[str, NDArray[np.bool_]]  # name -> bool array
    figures: dict[str, Any]  # None where the landing failed
    messages: list[LogRecord] = field(default_factory=list)
    limits: dict[str, float] = field(default_factory=dict)  # the gear's capacity, strokeAtCapacity, travel
    damping: Array = field(default_factory=lambda: np.empty(0))
    tyreForce: Array = field(default_factory=lambda: np.empty(0))
    inertiaLoadFactor: Array = field(default_factory=lambda: np.empty(0))
    groundLoadFactor: Array = field(default_factory=lambda: np.empty(0))
    tyreDeflection: Array = field(default_factory=lambda: np.empty(0))
    z: Array = field(default_factory=lambda: np.empty(0))
    v: Array = field(default_factory=lambda: np.empty(0))
    gear_outputs: dict[str, Array] = field(default_factory=dict)  # name -> array: the gear's Real outputs asked for

    def events(self) -> list[tuple[str, int, str]]:
        """The logEvents messages (instance, status, text)."""
        return [(i, s, m) for (i, s, c, m) in self.messages if c == "logEvents"]


def parameters(md: Any) -> dict[str, str]:
    """name -> type of the modelDescription's parameters, in declaration order."""
    return {v.name: v.type for v in md.modelVariables if v.causality == "parameter"}


def outputs(md: Any) -> list[str]:
    """The names of the modelDescription's Real outputs."""
    return [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]


class Session:
    """A drop-test SSP's rig and gear on the compiled master, unpacked once."""

    def __init__(self, path: str | Path = SSP) -> None:
        import fmpy

        from .. import _engine

        path = Path(path)
        if path == SSP and not path.is_file():
            raise FileNotFoundError(fmus.missing(path))
        self.dir = tempfile.mkdtemp(prefix="drop-test-")
        try:
            self.ssp = ssp.read(path, Path(self.dir) / "fmus")
            self.system = _engine.System(str(path), str(Path(self.dir) / "unpacked"))
        except RuntimeError as e:  # the engine's refusal of the SSP
            shutil.rmtree(self.dir, ignore_errors=True)
            raise SetupError(f"{path}: {e}") from None
        except Exception:
            shutil.rmtree(self.dir, ignore_errors=True)
            raise
        self.path = path
        self.rig_name, self.gear_name = self.system.roles()
        self.rig_fmu, self.gear_fmu = self.ssp.rig_fmu, self.ssp.gear_fmu
        self.rig_md = fmpy.read_model_description(str(self.rig_fmu))
        self.gear_md = fmpy.read_model_description(str(self.gear_fmu))
        self.rig_parameters = parameters(self.rig_md)
        self.gear_parameters = parameters(self.gear_md)
        self.steps = 0
        self.messages: list[LogRecord] = []  # every landing's

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)

    def _split(
        self,
        params: dict[str, Any] | None = None,
        rig: dict[str, Any] | None = None,
        gear: dict[str, Any] | None = None,
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        """(rig, gear): each FMU's parameters by its own names, params split by name."""
        params = dict(params or {})
        unknown = set(params) - set(self.rig_parameters) - set(self.gear_parameters)
        if unknown:
            raise ValueError(f"no such parameter of the rig or the gear: {sorted(unknown)}")
        rig = {**{k: v for k, v in params.items() if k in self.rig_parameters}, **(rig or {})}
        gear = {**{k: v for k, v in params.items() if k in self.gear_parameters}, **(gear or {})}
        return rig, gear

    def _named(self, rig: dict[str, Any], gear: dict[str, Any]) -> list[tuple[str, float]]:
        """The engine's (component.variable, float) pairs."""
        return [(f"{self.rig_name}.{k}", float(v)) for k, v in rig.items()] + [
            (f"{self.gear_name}.{k}", float(v)) for k, v in gear.items()
        ]

    def limits(self, gear: dict[str, Any] | None = None) -> dict[str, float]:
        """The gear's capacity, strokeAtCapacity and travel (its calculated parameters)."""
        names = [f"{self.gear_name}.{n}" for n in LIMITS]
        try:
            return dict(zip(LIMITS, self.system.values(self._named({}, gear or {}), names)))
        except RuntimeError as e:
            raise SetupError(str(e)) from None

    def land(
        self,
        step_size: float = 1e-5,
        stop_time: float = 0.3,
        stop: str = "time",
        gear_outputs: tuple[str, ...] | list[str] = (),
        rig: dict[str, Any] | None = None,
        gear: dict[str, Any] | None = None,
        **params: Any,
    ) -> Landing:
        """A landing from t = 0 to stop_time at the communication step step_size (s),
        ended earlier by `stop`: "lift-off" (the single mass off the ground for good)
        or "rebound" (the end of the first rebound: a certification drop's figures).
        params: the rig's and the gear's by name, or rig= and gear= dicts of each FMU's
        own. gear_outputs: more of the gear's Real outputs to record, each with its
        signed peak in figures["memberLoads"]. A wheel (wheelMass > 0) needs strutOnly =
        True, as the two-mass SSP pairs them.

        SetupError where the FMUs refuse the parameters; LandingFailed where the
        landing stops on the way (its points so far in .landing)."""
        if stop not in STOPS:
            raise ValueError(f"stop {stop!r}: expected one of {', '.join(STOPS)}")
        steps = int(round(stop_time / step_size))
        if steps < 1 or abs(steps * step_size - stop_time) > 1e-9 * stop_time:
            raise ValueError(f"stop_time {stop_time} s is not a whole number of steps of {step_size} s")
        rig, gear = self._split(params, rig, gear)
        named = self._named(rig, gear)
        limits = self.limits(gear)
        gear_outputs = list(gear_outputs)
        rig_names = [f"{self.rig_name}.{n}" for n in RIG_RECORDED]
        gear_names = [f"{self.gear_name}.{n}" for n in (*GEAR_RECORDED, *gear_outputs)]
        members = [f"{self.gear_name}.{n}" for n in gear_outputs]
        r = self.system.run_one(
            named, stop_time, step_size, stop=stop, record=rig_names + gear_names, members=members, events=True
        )
        self.messages += r["messages"]
        columns = {name: np.array(r["recorded"][name]) for name in rig_names + gear_names}
        rig_of = {n: columns[f"{self.rig_name}.{n}"] for n in RIG_RECORDED}
        gear_of = {n: columns[f"{self.gear_name}.{n}"] for n in (*GEAR_RECORDED, *gear_outputs)}
        points = len(rig_of["stroke"])
        figures = r["figures"]
        if figures is not None:
            figures = dict(figures, memberLoads={n: figures["memberLoads"][m] for n, m in zip(gear_outputs, members)})
        landing = Landing(
            params={**rig, **gear},
            step_size=step_size,
            t=np.arange(points, dtype=np.float64) * step_size,
            stroke=rig_of["stroke"],
            strokeRate=rig_of["strokeRate"],
            force=gear_of["force"],
            energy=rig_of["energy"],
            flags={n: gear_of[n] != 0.0 for n in FLAGS},
            figures=figures,
            messages=r["messages"],
            limits=limits,
            damping=gear_of["damping"],
            tyreForce=rig_of["tyreForce"],
            inertiaLoadFactor=rig_of["inertiaLoadFactor"],
            groundLoadFactor=rig_of["groundLoadFactor"],
            tyreDeflection=rig_of["tyreDeflection"],
            z=rig_of["z"],
            v=rig_of["v"],
            gear_outputs={n: gear_of[n] for n in gear_outputs},
        )
        if r["status"] != "ok":
            if points == 0:
                raise SetupError(r["message"])
            raise LandingFailed(r["message"], (points - 1) * step_size, landing)
        self.steps += points - 1
        return landing

    def static_force(self, strokes: Any, gear: dict[str, Any] | None = None, **gear_params: Any) -> Array:
        """The gear's force at strokeRate 0 for each stroke (the static curve), one
        fmi2DoStep per stroke through the stroke-driven FMU; gear= a dict of the gear's
        own parameters, or them by name."""
        _, gear = self._split(gear_params, gear=gear)
        named = self._named({}, gear)
        rows = [[float(x), 0.0] for x in strokes]
        try:
            out = self.system.drive(named, self.gear_name, ["stroke", "strokeRate"], rows, ["force"])
        except RuntimeError as e:
            raise SetupError(str(e)) from None
        return np.array([row[0] for row in out])


def nan_none(x: Any) -> Any:
    """A figure the engine gives as NaN where it has none (a lift-off that never came), as None."""
    return None if x is None or (isinstance(x, float) and math.isnan(x)) else x
