"""The units of the results file's computed columns (the parameters' units
come from the FMUs' modelDescription): each field of results.parquet carries
its unit in its metadata (key b"unit"), and the report's tables and axes show
it. A figure the engine adds needs its unit here (tests/python/test_campaign.py
checks that every figure has one)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

# figure -> unit, as the modelDescription writes units ("1": dimensionless)
FIGURE_UNITS = {
    "maxStroke": "m",
    "timeOfMaxStroke": "s",
    "peakForce": "N",
    "peakLoadFactor": "1",
    "inertiaLoadFactor": "1",
    "absorbedEnergy": "J",
    "efficiency": "1",
    "liftOffSpeed": "m/s",
    "damperDissipation": "J",
    "peakSpringForce": "N",
    "peakPinForce": "N",
    "bounceHeight": "m",
}
# the figures of a JSBSim landing's row (fourbar.campaign.worker.LANDING_FIGURES and, per
# unit, UNIT_FIGURES; the flags have no unit)
LANDING_UNITS = {
    "weight": "N",
    "step": "s",
    "peakLoadFactor": "1",
    "finalPitch": "deg",
    "peakVerticalForce": "N",
    "peakDragForce": "N",
    "peakSideForce": "N",
    "maxStroke": "m",
    "spinUpTime": "s",
    "finalVerticalForce": "N",
}
# the step rule's omega h of the landing's fastest pair (fourbar.campaign.step_rule)
OMEGA_H = "omegaH"
COARSE_STEP = "coarseStep"
OTHER_UNITS = {OMEGA_H: "1"}


def unit(name: str, variables: Mapping[str, Mapping[str, Any]] | None = None) -> str | None:
    """The unit of a column: a figure's, or a parameter's from its
    modelDescription (variables: name -> the engine's variable dict); None
    for a column without one (flags, status, a Boolean parameter)."""
    if name in FIGURE_UNITS:
        return FIGURE_UNITS[name]
    if name in OTHER_UNITS:
        return OTHER_UNITS[name]
    if variables and name in variables:
        return variables[name].get("unit")
    return None


def label(name: str, variables: Mapping[str, Mapping[str, Any]] | None = None) -> str:
    """`name (unit)` for a table header or an axis; `name` without a unit."""
    u = unit(name, variables)
    return f"{name} ({u})" if u else name
