"""The compiled landing master (crates/campaign-py over crates/campaign-engine):
the types of the extension module, for the type checker."""

from os import PathLike
from typing import Any

FIGURES: list[str]
"""The landing's figures, in the order of a row."""
FLAGS: list[str]
"""The landing's physics-limit flags."""

class System:
    """An SSP's FMI 2.0 Co-Simulation FMUs, unpacked into workdir and instantiated once."""

    def __init__(self, ssp: str | PathLike[str], workdir: str | PathLike[str]) -> None: ...
    def variables(self) -> list[dict[str, Any]]:
        """Every variable: component, name, type, causality, variability, start, min, max, unit."""
    def roles(self) -> tuple[str, str]:
        """The components in the roles of the rig and the gear: (rig, gear)."""
    def components(self) -> list[tuple[str, str, str]]:
        """(component, model name, GUID) in execution order."""
    def bindings(self) -> list[tuple[str, float | int | bool]]:
        """The SSP's parameter bindings: (component.variable, value)."""
    def run(
        self,
        params: list[tuple[str, float]],
        stop_time: float,
        step: float,
        early_stop: bool = True,
        record: bool = False,
    ) -> dict[str, Any]:
        """One landing: status, message, steps, the figures and flags (and with record the points)."""
    def run_one(
        self,
        params: list[tuple[str, float]],
        stop_time: float,
        step: float,
        stop: str = "time",
        record: list[str] = ...,
        members: list[str] = ...,
        events: bool = False,
    ) -> dict[str, Any]:
        """One landing to its stop rule ("time", "lift-off" or "rebound"): status, message, steps,
        figures (every figure by name, memberLoads the signed peaks of `members`; None where
        failed), recorded (name -> the points of `record`) and messages."""
    def values(self, params: list[tuple[str, float]], names: list[str]) -> list[float]:
        """Real variables (component.variable) right after initialization with params."""
    def drive(
        self,
        params: list[tuple[str, float]],
        component: str,
        inputs: list[str],
        rows: list[list[float]],
        outputs: list[str],
        dt: float = 1e-3,
    ) -> list[list[float]]:
        """One component alone: each row into its inputs, fmi2DoStep(i dt, dt), its outputs read."""

class Units:
    """The gear units of an airframe landing (fourbar land): per unit a FourBarLandingGearStroke
    and a LandingWheel FMU, stepped together in one call per airframe step."""

    def __init__(
        self,
        gear_fmu: str | PathLike[str],
        wheel_fmu: str | PathLike[str],
        workdir: str | PathLike[str],
        units: list[tuple[str, list[float], list[tuple[str, float]], list[tuple[str, float]]]],
        record: bool = False,
    ) -> None: ...
    def names(self) -> list[str]: ...
    def ranges(self) -> list[tuple[float, float]]:
        """Each unit's (capacity N, travel m)."""
    def step_jsbsim(
        self,
        h_agl_ft: float,
        phi: float,
        theta: float,
        u_fps: float,
        v_fps: float,
        w_fps: float,
        p: float,
        q: float,
        r: float,
        dt: float,
    ) -> tuple[float, float, float, float, float, float]:
        """One step: the total force in body axes (lbs) and moment about the c.g. (lbs ft)."""
    def states(self) -> list[dict[str, Any]]: ...
    def trace(self) -> dict[str, Any]: ...
    def warnings(self) -> list[tuple[str, str]]: ...
