"""The test oracle of the compiled master (crates/campaign-engine): a landing
co-simulated through the packaged FMUs, DropTestRig on FourBarLandingGearStroke,
both in Co-Simulation through fmpy's FMU2Slave, coupled by a fixed-step master
written here in Python. The product's tools run on the compiled master;
tests/python/test_landing_master.py holds it to this one bit for bit.

The master, per communication step [t_n, t_n + h] (Gauss-Seidel, rig first,
zero-order hold):

1. rig:  gearForce := F_n, fmi2DoStep(t_n, h): the rig integrates its mass
   over the step exactly under the held force and ends at x_{n+1}, v_{n+1};
2. gear: stroke, strokeRate := the rig's new x_{n+1}, xdot_{n+1},
   fmi2DoStep(t_n, h): the gear has no state and evaluates its outputs at the
   step's end, so its force is F_{n+1} = force(x_{n+1}, xdot_{n+1}), the
   value the rig holds over the next step.

So the force the rig holds over a step is the gear's at the step's start, with
no extra lag (a Jacobi master such as libcosim's, or fmpy's simulate_ssp, lags
one step more). The error is first order in h. The stop beyond the end of
travel is the fastest dynamics: its period 2 pi sqrt(m / k_stop) is 12.6 ms for
40 kg on 1e7 N/m, and h = 1e-5 s resolves it with 1260 steps.

The two-mass rig (rig wheelMass > 0, gear strutOnly = true) runs through the
same loop: the rig steps its wheel on the tyre itself, under the same held
strut force. Its fastest dynamics is the carriage and the wheel ringing on the
top-out stop, sqrt(k_stop (1/m1 + 1/m2)) = 3202 rad/s for 1 kg under 40 kg on
1e7 N/m: at 1e-5 s, omega h = 0.032 (fourbar.campaign.step_rule).

Every FMI call's status must be fmi2OK: anything else raises FmiStatusError at
once. The FMUs' log messages (logEvents and the status categories) are
recorded with their instance.

The loop calls the FMUs' C functions directly with preallocated buffers
(fmpy's wrappers build ctypes arrays at each call and drop the status). Measured
on the project's shared two-core machine under load: 1.2 s for a 0.3 s landing
at 1e-5 s (0.9 s before the loop read the gear's damping and the rig's tyre
force and inertia load factor for the two-mass rig); 0.22 s was measured for
the older loop on an idle machine."""

from __future__ import annotations

import ctypes
import shutil
import tempfile
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Self

import numpy as np
from fourbar import fmus
from fourbar.report.fmu import FmuLog, LogRecord  # the log collector: no physics
from numpy.typing import NDArray

RIG_FMU = fmus.FMU_DIR / "DropTestRig.fmu"
GEAR_FMU = fmus.FMU_DIR / "FourBarLandingGearStroke.fmu"
FMU_REL = "target/fmu/"

FMI2_OK = 0
STATUS_NAMES = ("fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal", "fmi2Pending")
LOG_CATEGORIES = ["logEvents", "logStatusWarning", "logStatusError", "logStatusFatal"]
FLAGS = ("contact", "snapThrough", "bottomed")

Array = NDArray[np.float64]


class FmiStatusError(RuntimeError):
    """An FMI call returned something other than fmi2OK."""


class FmiStepError(FmiStatusError):
    """An FMI call of a landing's loop (after initialization) returned something other
    than fmi2OK: the landing went where the FMUs refuse to follow (a value that is not
    finite), at time t (s)."""

    def __init__(self, message: str, t: float) -> None:
        super().__init__(message)
        self.t = t


def _empty() -> Array:
    return np.empty(0)


@dataclass
class Landing:
    """One co-simulated landing, sampled at every communication point
    t_n = n h (n = 0 .. steps): the rig's outputs and the gear's outputs for
    them. stroke is compression positive, strokeRate compressing positive
    (the rig's -v), force up positive."""

    params: dict[str, Any]
    step_size: float
    t: Array
    stroke: Array
    strokeRate: Array
    force: Array
    energy: Array  # the rig's 1/2 m v^2 + m g (1 - lambda) z (+ the wheel's and the tyre's)
    flags: dict[str, NDArray[np.bool_]]  # name -> bool array
    messages: list[LogRecord] = field(default_factory=list)  # (instance, status, category, text)
    limits: dict[str, float] = field(default_factory=dict)  # the gear's capacity, strokeAtCapacity, travel
    damping: Array = field(default_factory=_empty)  # the gear's d force / d strokeRate
    tyreForce: Array = field(default_factory=_empty)  # the ground reaction (the gear force without a wheel)
    inertiaLoadFactor: Array = field(default_factory=_empty)  # (gearForce + lift) / (m g): + lambda without a wheel
    groundLoadFactor: Array = field(default_factory=_empty)  # tyreForce / ((m + m2) g)
    tyreDeflection: Array = field(default_factory=_empty)  # the rig's -zWheel (0 without a wheel)
    z: Array = field(default_factory=_empty)  # the mass's (the carriage's) height, m: 0 at touchdown from dropHeight 0
    v: Array = field(default_factory=_empty)  # its velocity, m/s, up positive
    gear_outputs: dict[str, Array] = field(default_factory=dict)  # name -> array: the gear's Real outputs asked for

    def events(self) -> list[tuple[str, int, str]]:
        """The logEvents messages (instance, status, text)."""
        return [(i, s, m) for (i, s, c, m) in self.messages if c == "logEvents"]


def _check(status: int, instance: str, function: str) -> None:
    if status != FMI2_OK:
        name = STATUS_NAMES[status] if 0 <= status < len(STATUS_NAMES) else str(status)
        raise FmiStatusError(f"{instance}: {function} returned {name}")


def parameters(md: Any) -> dict[str, str]:
    """name -> type ("Real", "Integer", "Boolean", "Enumeration", "String") of the
    modelDescription's parameters (causality parameter), in declaration order."""
    return {v.name: v.type for v in md.modelVariables if v.causality == "parameter"}


def outputs(md: Any) -> list[str]:
    """The names of the modelDescription's Real outputs."""
    return [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]


class _Slave:
    """One initialized Co-Simulation instance with status-checked raw calls."""

    def __init__(self, unzipped: str, md: Any, name: str, log: FmuLog, params: Mapping[str, Any]) -> None:
        from fmpy.fmi2 import FMU2Slave

        self.name = name
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        types = parameters(md)
        self.slave = FMU2Slave(
            guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name
        )
        # loggingOn=False: with it on, the layer logs the instantiation itself under
        # logCalls before fmi2SetDebugLogging narrows the categories.
        self.slave.instantiate(callbacks=log.callbacks(), loggingOn=False)
        self._f = self.slave._functions
        self.in_error = False
        try:
            categories = (ctypes.c_char_p * len(LOG_CATEGORIES))(*[n.encode() for n in LOG_CATEGORIES])
            self.call("fmi2SetDebugLogging", True, len(LOG_CATEGORIES), categories)
            self.call("fmi2SetupExperiment", False, 0.0, 0.0, False, 0.0)
            booleans = {k: v for k, v in params.items() if types.get(k) == "Boolean"}
            integers = {k: v for k, v in params.items() if types.get(k) in ("Integer", "Enumeration")}
            reals = {k: v for k, v in params.items() if k not in booleans and k not in integers}
            if reals:
                self.set_real(list(reals), list(reals.values()))
            if integers:
                self.set_integer(list(integers), list(integers.values()))
            if booleans:
                self.set_boolean(list(booleans), list(booleans.values()))
            self.call("fmi2EnterInitializationMode")
            self.call("fmi2ExitInitializationMode")
        except Exception:
            self.slave.freeInstance()
            raise

    def call(self, function: str, *args: Any) -> None:
        status = self._f[function](self.slave.component, *args)
        self.in_error = self.in_error or status >= 3
        _check(status, self.name, function)

    def set_boolean(self, names: Sequence[str], values: Sequence[Any]) -> None:
        from fmpy.fmi2 import fmi2Boolean, fmi2ValueReference

        vr = (fmi2ValueReference * len(names))(*[self.vr[n] for n in names])
        self.call("fmi2SetBoolean", vr, len(names), (fmi2Boolean * len(names))(*[bool(v) for v in values]))

    def set_integer(self, names: Sequence[str], values: Sequence[Any]) -> None:
        from fmpy.fmi2 import fmi2Integer, fmi2ValueReference

        vr = (fmi2ValueReference * len(names))(*[self.vr[n] for n in names])
        self.call("fmi2SetInteger", vr, len(names), (fmi2Integer * len(names))(*[int(v) for v in values]))

    def set_real(self, names: Sequence[str], values: Sequence[Any]) -> None:
        from fmpy.fmi2 import fmi2Real, fmi2ValueReference

        vr = (fmi2ValueReference * len(names))(*[self.vr[n] for n in names])
        self.call("fmi2SetReal", vr, len(names), (fmi2Real * len(names))(*[float(v) for v in values]))

    def get_real(self, names: Sequence[str]) -> list[float]:
        from fmpy.fmi2 import fmi2Real, fmi2ValueReference

        vr = (fmi2ValueReference * len(names))(*[self.vr[n] for n in names])
        out = (fmi2Real * len(names))()
        self.call("fmi2GetReal", vr, len(names), out)
        return list(out)

    def buffers(self, names: Sequence[str], ctype: Any) -> tuple[Any, Any]:
        from fmpy.fmi2 import fmi2ValueReference

        return (fmi2ValueReference * len(names))(*[self.vr[n] for n in names]), (ctype * len(names))()

    def free(self) -> None:
        """Terminates and frees the instance; one in the standard's Error state (after a
        refused call, which has raised already) is freed without fmi2Terminate, which the
        standard does not allow there."""
        try:
            if not self.in_error:
                self.call("fmi2Terminate")
        finally:
            self.slave.freeInstance()


# The rig's outputs the loop reads: of the states (after each step) and of the held force.
RIG_STATE_OUTPUTS = ("stroke", "strokeRate", "energy", "tyreDeflection", "z", "v")
RIG_FORCE_OUTPUTS = ("tyreForce", "inertiaLoadFactor", "groundLoadFactor")
# The gear's variables the loop and the figures need.
LIMITS = ("capacity", "strokeAtCapacity", "travel")
GEAR_VARIABLES = ("stroke", "strokeRate", "force", "damping", *FLAGS, *LIMITS)
CHECK_EVERY = 500  # steps between two calls of a landing's `until`


class Session:
    """Both FMUs extracted once; landings and static curves through them."""

    def __init__(self, rig_fmu: str | Path = RIG_FMU, gear_fmu: str | Path = GEAR_FMU) -> None:
        import fmpy

        for path in (rig_fmu, gear_fmu):
            if not Path(path).is_file():
                raise FileNotFoundError(fmus.missing(Path(path)))
        self.dir = tempfile.mkdtemp(prefix="drop-test-")
        self.rig_md = fmpy.read_model_description(str(rig_fmu))
        self.gear_md = fmpy.read_model_description(str(gear_fmu))
        self.rig_dir = fmpy.extract(str(rig_fmu), unzipdir=str(Path(self.dir) / "rig"))
        self.gear_dir = fmpy.extract(str(gear_fmu), unzipdir=str(Path(self.dir) / "gear"))
        self.rig_fmu, self.gear_fmu = Path(rig_fmu), Path(gear_fmu)
        self.rig_parameters = parameters(self.rig_md)
        self.gear_parameters = parameters(self.gear_md)
        self.log = FmuLog()
        self.steps = 0

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)

    def _split(self, params: Mapping[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
        unknown = set(params) - set(self.rig_parameters) - set(self.gear_parameters)
        if unknown:
            raise ValueError(f"no such parameter of the rig or the gear: {sorted(unknown)}")
        rig = {k: v for k, v in params.items() if k in self.rig_parameters}
        gear = {k: v for k, v in params.items() if k in self.gear_parameters}
        return rig, gear

    def land(
        self,
        step_size: float = 1e-5,
        stop_time: float = 0.3,
        until: Callable[[Landing], bool] | None = None,
        gear_outputs: Sequence[str] = (),
        rig: Mapping[str, Any] | None = None,
        gear: Mapping[str, Any] | None = None,
        **params: Any,
    ) -> Landing:
        """A landing from t = 0 to stop_time at the communication step
        step_size (s). params: the rig's (mass, g, liftFactor, sinkSpeed,
        dropHeight, wheelMass, tyreStiffness, tyreDamping) and the gear's (a, b,
        L0, k_s, c_d, k_stop, forceLaw, strutOnly, damperLaw, c_q, reboundFactor), split by name; or rig= and
        gear= as dicts of each FMU's own. The FMUs' defaults otherwise (40 kg at
        2 m/s on the nominal gear, c_d = 0, no wheel). A wheel (wheelMass > 0)
        needs strutOnly = True: as the two-mass SSP pairs them.

        until(landing): called every CHECK_EVERY steps with the landing so far;
        True ends it there (stop_time is then the longest run). gear_outputs:
        more of the gear's Real outputs to record (Landing.gear_outputs)."""
        rig_params, gear_params = self._split(params)
        rig_params.update(rig or {})
        gear_params.update(gear or {})
        steps = int(round(stop_time / step_size))
        if steps < 1 or abs(steps * step_size - stop_time) > 1e-9 * stop_time:
            raise ValueError(f"stop_time {stop_time} s is not a whole number of steps of {step_size} s")
        first = len(self.log.records)
        rig_slave = _Slave(self.rig_dir, self.rig_md, "rig", self.log, rig_params)
        try:
            gear_slave = _Slave(self.gear_dir, self.gear_md, "gear", self.log, gear_params)
        except Exception:
            rig_slave.free()
            raise
        try:
            missing = [n for n in ("gearForce", *RIG_STATE_OUTPUTS, *RIG_FORCE_OUTPUTS) if n not in rig_slave.vr]
            missing += [n for n in (*GEAR_VARIABLES, *gear_outputs) if n not in gear_slave.vr]
            if missing:
                raise ValueError(
                    f"the FMUs have no variable {', '.join(missing)}: not a rig and gear of this drop test"
                )
            limits = dict(zip(LIMITS, gear_slave.get_real(list(LIMITS))))
            run = self._loop(rig_slave, gear_slave, step_size, steps, list(gear_outputs), until, params, limits)
        finally:
            gear_slave.free()
            rig_slave.free()
        self.steps += len(run.t) - 1
        run.messages = self.log.records[first:]
        return run

    @staticmethod
    def _loop(
        rig: _Slave,
        gear: _Slave,
        h: float,
        steps: int,
        gear_names: list[str],
        until: Callable[[Landing], bool] | None,
        params: Mapping[str, Any],
        limits: dict[str, float],
    ) -> Landing:
        from fmpy.fmi2 import fmi2Boolean, fmi2Real

        n_state, n_force, n_gear = len(RIG_STATE_OUTPUTS), len(RIG_FORCE_OUTPUTS), 2 + len(gear_names)
        rig_in, force_held = rig.buffers(["gearForce"], fmi2Real)
        rig_state, state_values = rig.buffers(list(RIG_STATE_OUTPUTS), fmi2Real)
        rig_force, force_values = rig.buffers(list(RIG_FORCE_OUTPUTS), fmi2Real)
        gear_in, stroke_in = gear.buffers(["stroke", "strokeRate"], fmi2Real)
        gear_out, gear_values = gear.buffers(["force", "damping", *gear_names], fmi2Real)
        gear_flags, flag_values = gear.buffers(list(FLAGS), fmi2Boolean)
        states = np.empty((steps + 1, n_state))
        forced = np.empty((steps + 1, n_force))
        geared = np.empty((steps + 1, n_gear))
        flags = np.empty((steps + 1, len(FLAGS)), dtype=bool)

        rc, gc = rig.slave.component, gear.slave.component
        rig_set, rig_get, rig_step = (rig._f[n] for n in ("fmi2SetReal", "fmi2GetReal", "fmi2DoStep"))
        gear_set, gear_get, gear_get_bool, gear_step = (
            gear._f[n] for n in ("fmi2SetReal", "fmi2GetReal", "fmi2GetBoolean", "fmi2DoStep")
        )

        def check(status: int, n: int, instance: str, function: str) -> None:
            if status != FMI2_OK:
                slave = rig if instance == "rig" else gear
                slave.in_error = slave.in_error or status >= 3
                try:
                    _check(status, instance, f"{function} at t = {n * h:.6g} s")
                except FmiStatusError as e:
                    raise FmiStepError(str(e), n * h) from None

        def landing(points: int) -> Landing:
            """The run up to `points` communication points."""
            k = points
            return Landing(
                params=dict(params),
                step_size=h,
                t=np.asarray(np.arange(k) * h, dtype=np.float64),
                stroke=states[:k, 0],
                strokeRate=states[:k, 1],
                force=geared[:k, 0],
                energy=states[:k, 2],
                flags={name: flags[:k, i] for i, name in enumerate(FLAGS)},
                limits=limits,
                damping=geared[:k, 1],
                tyreForce=forced[:k, 0],
                inertiaLoadFactor=forced[:k, 1],
                groundLoadFactor=forced[:k, 2],
                tyreDeflection=states[:k, 3],
                z=states[:k, 4],
                v=states[:k, 5],
                gear_outputs={name: geared[:k, 2 + i] for i, name in enumerate(gear_names)},
            )

        def gear_point(n: int) -> None:
            """The rig's state at point n into the gear, the gear's outputs read back."""
            stroke_in[0], stroke_in[1] = state_values[0], state_values[1]
            check(gear_set(gc, gear_in, 2, stroke_in), n, "gear", "fmi2SetReal")
            if n > 0:
                check(gear_step(gc, (n - 1) * h, h, 1), n, "gear", "fmi2DoStep")
            check(gear_get(gc, gear_out, n_gear, gear_values), n, "gear", "fmi2GetReal")
            check(gear_get_bool(gc, gear_flags, len(FLAGS), flag_values), n, "gear", "fmi2GetBoolean")
            states[n] = tuple(state_values)
            geared[n] = tuple(gear_values)
            flags[n] = tuple(flag_values)
            force_held[0] = gear_values[0]

        def force_point(n: int) -> None:
            """The gear's force at point n onto the rig: the rig's outputs of that force."""
            check(rig_set(rc, rig_in, 1, force_held), n, "rig", "fmi2SetReal")
            check(rig_get(rc, rig_force, n_force, force_values), n, "rig", "fmi2GetReal")
            forced[n] = tuple(force_values)

        # t = 0: the rig's initial outputs into the gear, the gear's force read back
        check(rig_get(rc, rig_state, n_state, state_values), 0, "rig", "fmi2GetReal")
        gear_point(0)
        last = steps
        for n in range(steps):
            force_point(n)
            check(rig_step(rc, n * h, h, 1), n, "rig", "fmi2DoStep")
            check(rig_get(rc, rig_state, n_state, state_values), n, "rig", "fmi2GetReal")
            gear_point(n + 1)
            if until is not None and (n + 1) % CHECK_EVERY == 0 and n + 1 < steps:
                force_point(n + 1)
                if until(landing(n + 2)):
                    last = n + 1
                    break
        force_point(last)
        return landing(last + 1)

    def static_force(
        self, strokes: Iterable[float], gear: Mapping[str, Any] | None = None, **gear_params: Any
    ) -> Array:
        """The gear's force at strokeRate 0 for each stroke (the static curve),
        one fmi2DoStep per stroke through the stroke-driven FMU; gear= a dict of
        the gear's own parameters, or them by name."""
        _, gear_params = self._split(gear_params)
        gear_params.update(gear or {})
        slave = _Slave(self.gear_dir, self.gear_md, "static", self.log, gear_params)
        try:
            forces = []
            for i, x in enumerate(strokes):
                slave.set_real(["stroke", "strokeRate"], [x, 0.0])
                slave.call("fmi2DoStep", i * 1e-3, 1e-3, True)
                forces.append(slave.get_real(["force"])[0])
        finally:
            slave.free()
        return np.array(forces)
