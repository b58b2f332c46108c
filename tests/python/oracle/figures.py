"""The test oracle of the landing's figures (crates/campaign-engine/src/metrics.rs
computes them for the product): the numbers a landing-gear engineer reads off
a drop test, computed in numpy from one landing of the oracle master
(cosim.Landing).

- peak force F_max (N) and peak load factor F_max / (m g);
- maximum stroke x_max (m);
- absorbed energy E (J): the work the gear takes from the mass while it
  compresses, the integral of F dx from touchdown to x_max. It is what the gear
  must absorb, 1/2 m v0^2 + m g (1 - lambda) x_max, whatever it does with it;
- net work of the first cycle (J): the integral of F dx over the first cycle
  (compression minus the work the gear gives back while it extends), which
  ends at lift-off or, when the mass stays on the ground, where the stroke
  stops falling. It is the damper's dissipation plus the spring energy still
  held at the cycle's end (a damped gear that keeps the mass on the ground ends
  the cycle loaded): not the dissipation; 0 for an undamped gear that lifts off;
- damperDissipation (J): what the damper turns into heat, the integral of its
  power over the whole run: c_d G^2 xdot^2 (linear) or c_q |G xdot|^3 (orifice,
  damperLaw 2), the rebound factor's coefficient on extension, computed as
  damping * strokeRate^2 / n with `damping` the gear's output
  d force / d strokeRate (0 off the ground and on the stop) and n the degree of
  the damper force in the rate, 1 linear, 2 orifice (Euler's theorem: the
  damper's share of the force times the rate is damping * rate^2 / n);
- shock-absorber efficiency E / (F_max x_max): how fully the gear uses its
  peak force over its stroke (1 for a constant force, 0.5 for a linear spring);
- lift-off speed (m/s, upwards): the mass's speed at the first communication
  point after x_max where the force is back to 0 (None when a damper keeps
  the mass on the ground);
- bounce height (m): how high above its touchdown point the mass rises after
  that lift-off, with the lift on, z_lo + max(v_lo, 0)^2 / (2 g (1 - lambda))
  (None where it stays on the ground, where lambda >= 1, and on the two-mass
  rig, whose stroke is the strut's, not the carriage's height).

Integrals are trapezoidal over the communication points."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

# one landing's figures, by name (None where a figure does not exist)
Summary = dict[str, Any]

if TYPE_CHECKING:
    from oracle.cosim import Array, Landing


def _work(force: Array, stroke: Array) -> float:
    return float(np.sum(0.5 * (force[1:] + force[:-1]) * np.diff(stroke)))


def damper_degree(landing: Landing) -> int:
    """The degree of the gear's damper force in the stroke rate: 2 for the
    orifice law (damperLaw = 2), 1 for the linear one."""
    return 2 if int(landing.params.get("damperLaw", 1)) == 2 else 1


def damper_dissipation(landing: Landing) -> float:
    """The integral of the damper's power damping * strokeRate^2 / n dt over the
    run (J, trapezoidal; n = damper_degree)."""
    power = landing.damping * landing.strokeRate**2
    degree = damper_degree(landing)
    if degree != 1:
        power = power / degree
    return float(np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(landing.t)))


def summary(landing: Landing, mass: float, g: float = 9.81, lift_factor: float = 0.0) -> Summary:
    x, f, xd = landing.stroke, landing.force, landing.strokeRate
    if x[0] != 0.0:
        raise ValueError("summary() expects a touchdown at t = 0 (dropHeight = 0)")
    i_max = int(np.argmax(x))
    after = np.nonzero(f[i_max:] <= 0.0)[0]
    if len(after):
        i_end = i_max + int(after[0])  # lift-off
    else:
        # A damped gear may keep the mass on the ground: the first cycle ends
        # where the stroke stops falling (strokeRate back to >= 0).
        rising = np.nonzero(xd[i_max + 1 :] >= 0.0)[0]
        if len(rising) == 0:
            raise ValueError("the first rebound does not end before stop_time: run the landing longer")
        i_end = i_max + 1 + int(rising[0])
    lifts_off = bool(len(after))
    descent = g * (1 - lift_factor)
    bounce = None
    if lifts_off and descent > 0 and float(landing.params.get("wheelMass", 0.0)) == 0.0:
        rise = max(float(-xd[i_end]), 0.0)
        bounce = float(-x[i_end]) + rise**2 / (2 * descent)
    contact = f > 0.0
    first = int(np.argmax(contact))
    f_max = float(f.max())
    x_max = float(x[i_max])
    absorbed = _work(f[first : i_max + 1], x[first : i_max + 1])
    net_work = _work(f[first : i_end + 1], x[first : i_end + 1])
    return {
        "peak_force": f_max,
        "peak_load_factor": f_max / (mass * g),
        "max_stroke": x_max,
        "time_of_max_stroke": float(landing.t[i_max]),
        "absorbed_energy": absorbed,
        "net_work": net_work,
        "damperDissipation": damper_dissipation(landing),
        "efficiency": absorbed / (f_max * x_max),
        "lifts_off": lifts_off,
        "lift_off_speed": float(-xd[i_end]) if lifts_off else None,
        "bounce_height": bounce,
        "end_of_cycle_time": float(landing.t[i_end]),
        "stroke_at_end_of_cycle": float(x[i_end]),
        # what the gear must absorb by the balance of the mass (kinetic energy
        # at touchdown plus the fall over x_max): absorbed_energy within the
        # master's first-order error
        "required_energy": 0.5 * mass * float(xd[0]) ** 2 + mass * g * (1 - lift_factor) * x_max,
    }


# --------------------------------------------------------------------------
# A certification drop's figures (fourbar.droptest.certification). The
# carriage is the rig's mass: its height z, 0 at touchdown (dropHeight 0), and
# its velocity v; with a wheel the stroke is the strut's and the ground
# reaction the tyre's (without one the gear force), so one rule serves both.

# The gear's member loads the drops report where the gear FMU has them (by name).
MEMBER_LOADS = (
    "springForce",
    "axialForceBC",
    "axialForceAD",
    "pinForceA",
    "pinForceB",
    "pinForceC",
    "pinForceD",
    "bendingMomentDE",
    "bendingMomentBF",
)


def first_rebound_end(landing: Landing) -> int | None:
    """Index of the first rebound's end: the lift-off (the ground reaction back to
    0 after the carriage's lowest point) or, where the carriage stays on the
    ground, the top of its rebound (v from rising back to falling); None while
    the rebound goes on."""
    i_low = int(np.argmax(-landing.z))
    off = np.nonzero(landing.tyreForce[i_low + 1 :] <= 0.0)[0]
    lift_off = i_low + 1 + int(off[0]) if len(off) else None
    v = landing.v[i_low + 1 :]
    rising = np.nonzero(v > 0.0)[0]
    top = None
    if len(rising):
        falling = np.nonzero(v[rising[0] :] < 0.0)[0]
        if len(falling):
            top = i_low + 1 + int(rising[0] + falling[0])
    ends = [i for i in (lift_off, top) if i is not None]
    return min(ends) if ends else None


def lifts_off(landing: Landing, i_end: int) -> bool:
    """True where the first rebound ends with the ground reaction at 0."""
    return bool(landing.tyreForce[i_end] <= 0.0 and i_end > int(np.argmax(-landing.z)))


def rebound(landing: Landing, i_end: int, net_gravity: float) -> tuple[float | None, float | None]:
    """(lift-off speed, bounce height) of the carriage, m/s and m: its upward
    speed where the ground reaction goes to 0, and its apex above its touchdown
    position, ballistic from that state under the net gravity g (1 - lift);
    (None, None) where it stays on the ground, the bounce None where the lift
    carries the whole weight."""
    if not lifts_off(landing, i_end):
        return None, None
    z, v = float(landing.z[i_end]), float(landing.v[i_end])
    if net_gravity <= 0.0:
        return v, None
    return v, z + max(v, 0.0) ** 2 / (2.0 * net_gravity)


def peak_signed(values: Array) -> float:
    """The value of the largest magnitude, with its sign."""
    return float(values[int(np.argmax(np.abs(values)))])


def drop_figures(landing: Landing, i_end: int, frozen_force: float) -> dict[str, Any]:
    """Peaks and the energy figures over the drop up to i_end: the gear's
    work to the largest stroke, the efficiency, the bottoming stop's force (the
    gear force beyond the travel less the linkage's frozen force there) and the
    member loads the landing recorded."""
    k = i_end + 1
    x, f = landing.stroke[:k], landing.force[:k]
    i_max = int(np.argmax(x))
    contact = np.nonzero(f[: i_max + 1] != 0.0)[0]
    first = int(contact[0]) if len(contact) else 0
    absorbed = _work(f[first : i_max + 1], x[first : i_max + 1])
    f_max, x_max = float(f.max()), float(x[i_max])
    bottomed = landing.flags["bottomed"][:k]
    stop = float((f[bottomed] - frozen_force).max()) if bottomed.any() else 0.0
    return {
        "maxStroke": x_max,
        "peakForce": f_max,
        "peakTyreForce": float(landing.tyreForce[:k].max()),
        "maxDescent": float(-landing.z[:k].min()),
        "peakInertiaLoadFactor": float(landing.inertiaLoadFactor[:k].max()),
        "absorbedEnergy": absorbed,
        "efficiency": absorbed / (f_max * x_max) if f_max > 0.0 and x_max > 0.0 else None,
        "snapThrough": bool(landing.flags["snapThrough"][:k].any()),
        "bottomed": bool(bottomed.any()),
        "peakStopForce": stop,
        "memberLoads": {name: peak_signed(values[:k]) for name, values in landing.gear_outputs.items()},
    }
