"""The landings behind docs/drop-test.md, each co-simulated through the FMUs
on the compiled master (landing.Session) with its figures (summary), and the
energy balance of the undamped landing (balance) beside them."""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

from . import balance
from .landing import Landing, Session, nan_none

# one landing's figures by the page's names (None where a figure does not exist)
Summary = dict[str, Any]

MASS, G = 40.0, 9.81  # the rig's defaults: the SSP's 40 kg, no lift
SINK_SPEEDS = (1.0, 2.0, 3.0)  # m/s
DAMPERS = (0.0, 1000.0, 3000.0)  # c_d, N.s/m
STEP = 1e-5  # s: resolves the stop's 12.6 ms period (see landing)
STOP_TIME = 0.3  # s: the SSP's DefaultExperiment; every landing here is over by 0.29 s
HARD_SPEEDS = (4.0, 5.0, 7.0, 7.6)  # around snap-through (4.49 m/s) and bottoming (7.31 m/s)
CONVERGENCE_STEPS = (4e-4, 2e-4, 1e-4, 5e-5)
STOP_STEPS = (1e-3, 3e-4, 1e-4, 3e-5, 1e-5)


def summary(landing: Landing) -> Summary:
    """The page's figures of one landing, by its names: the engine's
    (crates/campaign-engine/src/metrics.rs), read, not computed here."""
    f = landing.figures
    if math.isnan(f["endOfCycleTime"]):
        raise ValueError("the first rebound does not end before stop_time: run the landing longer")
    lifts_off = not math.isnan(f["liftOffSpeed"])
    return {
        "peak_force": f["peakForce"],
        "peak_load_factor": f["peakLoadFactor"],
        "max_stroke": f["maxStroke"],
        "time_of_max_stroke": f["timeOfMaxStroke"],
        "absorbed_energy": f["absorbedEnergy"],
        "net_work": f["netWork"],
        "damperDissipation": f["damperDissipation"],
        "efficiency": f["efficiency"],
        "lifts_off": lifts_off,
        "lift_off_speed": f["liftOffSpeed"] if lifts_off else None,
        "bounce_height": nan_none(f["bounceHeight"]),
        "end_of_cycle_time": f["endOfCycleTime"],
        "stroke_at_end_of_cycle": f["strokeAtEndOfCycle"],
        "required_energy": f["requiredEnergy"],
    }


def landings(
    session: Session,
    sink_speeds: Iterable[float] = SINK_SPEEDS,
    dampers: Iterable[float] = DAMPERS,
    step_size: float = STEP,
) -> dict[tuple[float, float], tuple[Landing, Summary]]:
    """(sink speed, c_d) -> (Landing, summary)."""
    out = {}
    for v0 in sink_speeds:
        for c_d in dampers:
            landing = session.land(step_size, STOP_TIME, sinkSpeed=v0, c_d=c_d)
            out[(v0, c_d)] = landing, summary(landing)
    return out


def energy_balance(results: dict[tuple[float, float], tuple[Landing, Summary]]) -> list[dict[str, float]]:
    """For each undamped landing: the balance's x_max and the co-simulated
    one, and the gear's work against what the mass brought."""
    rows = []
    for (v0, c_d), (_, s) in results.items():
        if c_d == 0.0:
            x_balance = balance.max_stroke(mass=MASS, sink_speed=v0, g=G)
            rows.append(
                {
                    "sink_speed": v0,
                    "balance": x_balance,
                    "cosim": s["max_stroke"],
                    "error": s["max_stroke"] / x_balance - 1.0,
                    "absorbed": s["absorbed_energy"],
                    "required": s["required_energy"],
                    "spring_energy": balance.Gear().spring_energy(s["max_stroke"]),
                    "lift_off_speed": s["lift_off_speed"],
                }
            )
    return rows


def convergence(
    session: Session, steps: Iterable[float] = CONVERGENCE_STEPS
) -> tuple[float | None, list[dict[str, float]]]:
    """The nominal landing's x_max error against the balance at each step
    (the landing peaks at 0.055 s: 0.12 s suffices)."""
    x_balance = balance.max_stroke(mass=MASS, sink_speed=2.0, g=G)
    rows = []
    for h in steps:
        x = session.land(h, 0.12, sinkSpeed=2.0).stroke.max()
        rows.append({"step": h, "max_stroke": x, "error": x / x_balance - 1.0})
    for a, b in zip(rows, rows[1:]):
        a["ratio"] = a["error"] / b["error"]
    return x_balance, rows


def hard_landings(
    session: Session, speeds: Iterable[float] = HARD_SPEEDS, step_size: float = STEP
) -> dict[float, tuple[Landing, Summary]]:
    """Undamped landings around the snap-through and the bottoming speeds."""
    out = {}
    for v0 in speeds:
        landing = session.land(step_size, STOP_TIME, sinkSpeed=v0)
        out[v0] = landing, summary(landing)
    return out


def stop_steps(
    session: Session, steps: Iterable[float] = STOP_STEPS, sink_speed: float = 7.6
) -> tuple[float, list[dict[str, float]]]:
    """How far beyond the travel the mass goes on the stop at each step,
    against the energy balance's overshoot."""
    expected = balance.stop_overshoot(1e7, mass=MASS, sink_speed=sink_speed, g=G)
    rows = []
    for h in steps:
        landing = session.land(h, STOP_TIME, sinkSpeed=sink_speed)
        over = landing.stroke.max() - landing.limits["travel"]
        rows.append({"step": h, "overshoot": over, "error": over / expected - 1.0, "peak_force": landing.force.max()})
    return expected, rows
