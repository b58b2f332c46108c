"""The step rule of a gear coupled through a zero-order hold: the communication
step h must resolve the fastest dynamics of the landing, omega h <= 0.05
(README, "Coupling to an airframe: the step size"; docs/model.md). A coarser
step does not just lose accuracy: past omega h ~ 2 the held stop force pumps
energy in and the landing blows up.

The stiffest pairs of the drop-test systems, with the parameters' names in the
SSP (`rig` the DropTestRig, `gear` the stroke-driven gear):

- the stop: the airframe mass m = rig.mass on the stop k_stop = gear.k_stop,
  sqrt(k_stop / m);
- with a wheel (rig.wheelMass = m2 > 0, the two-mass rig): the wheel between
  its tyre k_t = rig.tyreStiffness and the strut at its stiffest, on a stop
  (k_strut = k_stop; the linkage's own k_s G^2 is far softer),
  sqrt((k_t + k_strut) / m2);
- and the two masses ringing against each other on the top-out stop,
  sqrt(k_stop (1/m1 + 1/m2)).

These are the contract's pairs (one mass between its springs, the other
held, or the two masses on one spring): each is the exact frequency of its
mode. Where the strut is bottomed with the tyre on the ground, the two masses
couple through both springs and the mode is up to 7 % faster than the
fastest pair for m1 >= 5 m2 (the nominal 1 kg under 40 kg: 3224 against
3202 rad/s), well inside the rule's margin: omega h = 0.05 is an accuracy
rule, some 40 times below where a held force goes unstable.

The functions take numbers or numpy arrays (one value per landing: mass and
stiffness vary over a campaign) and have no other dependency, so any script
can use them (the campaign checks every landing before it runs)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

# one value, or one per landing
Values = float | NDArray[np.float64]

OMEGA_H_MAX = 0.05
# The parameters the rule reads: keyword -> component.variable of the SSP.
PARAMETERS = {
    "mass": "rig.mass",
    "k_stop": "gear.k_stop",
    "wheel_mass": "rig.wheelMass",
    "tyre_stiffness": "rig.tyreStiffness",
}
PAIRS = ("the mass on the stop", "the wheel on its tyre and the bottomed strut", "the two masses on the top-out stop")


def pairs(
    mass: Values, k_stop: Values, wheel_mass: Values = 0.0, tyre_stiffness: Values = 0.0
) -> list[NDArray[np.float64]]:
    """The angular frequencies (rad/s) of the three pairs of PAIRS, as arrays
    (0 where a pair does not exist: no wheel)."""
    m1, k, m2, kt = (np.asarray(x, dtype=np.float64) for x in (mass, k_stop, wheel_mass, tyre_stiffness))
    wheel = m2 > 0
    safe_m2 = np.where(wheel, m2, 1.0)
    stop = np.sqrt(k / m1)
    tyre = np.where(wheel, np.sqrt((kt + k) / safe_m2), 0.0)
    top_out = np.where(wheel, np.sqrt(k * (1.0 / m1 + 1.0 / safe_m2)), 0.0)
    return list(np.broadcast_arrays(stop, tyre, top_out))


def fastest(
    mass: Values, k_stop: Values, wheel_mass: Values = 0.0, tyre_stiffness: Values = 0.0
) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
    """(omega, which): the fastest pair's angular frequency (rad/s) and its
    index in PAIRS, as arrays."""
    table = np.stack(pairs(mass, k_stop, wheel_mass, tyre_stiffness))
    which = np.argmax(table, axis=0)
    return np.take_along_axis(table, which[None], axis=0)[0], which


def largest_step(
    mass: Values, k_stop: Values, wheel_mass: Values = 0.0, tyre_stiffness: Values = 0.0
) -> NDArray[np.float64]:
    """The largest communication step (s) the rule allows."""
    return OMEGA_H_MAX / fastest(mass, k_stop, wheel_mass, tyre_stiffness)[0]


def omega_h(
    step: Values, mass: Values, k_stop: Values, wheel_mass: Values = 0.0, tyre_stiffness: Values = 0.0
) -> NDArray[np.float64]:
    """omega h of the fastest pair: at most OMEGA_H_MAX for a step the rule allows."""
    return fastest(mass, k_stop, wheel_mass, tyre_stiffness)[0] * step


def nice_step(largest: float, stop_time: float) -> float | None:
    """A round step at or below `largest` that divides stop_time into whole
    steps (1, 1.2, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6 or 8 times a power of ten),
    or None."""
    if not (largest > 0 and np.isfinite(largest)):
        return None
    mantissas = (8, 6, 5, 4, 3, 2.5, 2, 1.5, 1.25, 1.2, 1)
    e = int(np.floor(np.log10(largest)))
    for exponent in range(e, e - 6, -1):
        for m in mantissas:
            h = float(f"{m}e{exponent}")
            n = round(stop_time / h)
            if h <= largest and n >= 1 and abs(n * h - stop_time) <= 1e-9 * stop_time:
                return h
    return None
