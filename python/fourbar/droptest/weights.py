"""The weight a certification drop puts on one gear unit (FAR/CS 23.725(b)),
from the aeroplane's weight and either the unit's share as given or the gear
positions and the centre of gravity.

Positions are along the aeroplane's axis in any one frame (the side of the
nose gear from the centre of gravity is the forward side), l_N = |x_N - x_cg|
and l_M = |x_M - x_cg| the distances of the nose and main gear from the
centre of gravity, l_N + l_M the wheelbase:

- main units, level attitude: W_M = W l_N / (l_N + l_M), shared by the main
  units (each carries W_M / units);
- the nose unit under 1.0 g down and 0.33 g forward at the centre of gravity,
  h_cg above the ground: moments about the main wheels' contact give
  W_N = W (l_M + 0.33 h_cg) / (l_N + l_M).

Without a share or positions the unit carries the whole aeroplane."""

from __future__ import annotations

import math
from dataclasses import dataclass

FORWARD_G = 0.33  # the forward inertia load of the nose gear condition, in g


class ShareError(ValueError):
    """A share that cannot be: its message is the one line the user reads."""


@dataclass(frozen=True)
class Share:
    """The unit's share of one weight: fraction of the aeroplane's weight and how it was found."""

    fraction: float
    basis: str

    def unit_mass(self, aircraft_mass: float) -> float:
        return self.fraction * aircraft_mass


def _positive(option: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0.0):
        raise ShareError(f"{option} must be positive")


def whole() -> Share:
    return Share(1.0, "the whole aeroplane (no share given)")


def given(unit_mass: float, aircraft_mass: float, option: str = "--unit-mass") -> Share:
    """The share as given, in kg of the aeroplane's aircraft_mass kg."""
    _positive(option, unit_mass)
    if unit_mass > aircraft_mass:
        raise ShareError(f"{option} {unit_mass:g} kg is above the aeroplane's mass {aircraft_mass:g} kg")
    return Share(unit_mass / aircraft_mass, f"given by {option} {unit_mass:g}")


def from_positions(
    x_nose: float,
    x_main: float,
    x_cg: float,
    unit: str = "main",
    main_units: int = 2,
    cg_height: float | None = None,
) -> Share:
    """The share of a main unit or of the nose unit from the gear positions (m)."""
    for option, value in (("--x-nose", x_nose), ("--x-main", x_main), ("--x-cg", x_cg)):
        if not math.isfinite(value):
            raise ShareError(f"{option} must be a finite number")
    l_nose, l_main = abs(x_nose - x_cg), abs(x_main - x_cg)
    if not min(x_nose, x_main) < x_cg < max(x_nose, x_main):
        raise ShareError(
            f"--x-cg {x_cg:g} m must lie between --x-nose {x_nose:g} m and --x-main {x_main:g} m: "
            "else the aeroplane tips over"
        )
    wheelbase = l_nose + l_main
    if unit == "main":
        if main_units < 1:
            raise ShareError("--main-units must be at least 1")
        fraction = l_nose / wheelbase / main_units
        basis = (
            f"main unit, level attitude: W (x_N - x_cg)/(x_N - x_M) = {l_nose / wheelbase:.6g} W "
            f"shared by {main_units} main units"
        )
    elif unit == "nose":
        if cg_height is None:
            raise ShareError("--unit nose needs --cg-height M (the centre of gravity above the ground)")
        if not (math.isfinite(cg_height) and cg_height >= 0.0):
            raise ShareError("--cg-height must not be negative")
        fraction = (l_main + FORWARD_G * cg_height) / wheelbase
        basis = (
            f"nose unit under 1.0 g down and {FORWARD_G} g forward, centre of gravity {cg_height:g} m "
            f"above the ground: W (l_M + {FORWARD_G} h_cg)/(l_N + l_M)"
        )
        if fraction > 1.0:
            raise ShareError(
                f"the nose unit's share {fraction:.4g} W is above the aeroplane's weight: "
                "check --cg-height and the positions"
            )
    else:
        raise ShareError(f"--unit {unit}: expected main or nose")
    return Share(fraction, basis)
