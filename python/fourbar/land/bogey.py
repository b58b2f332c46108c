"""The same aircraft on JSBSim's own BOGEY gear fitted to the units' static stiffness and
damping, in the same run: each BOGEY's spring_coeff is the stroke-driven gear's stiffness
dF/dx at its static stroke (the stroke where it carries its static load) and its damping_coeff
the gear's dF/dx' there, c_d G^2. JSBSim's own law on its own compression: per unit
F = k x + c x' (clipped at zero), and its friction model (no spin-up) for the drag."""

from __future__ import annotations

import math
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

from . import aircraft as ac
from . import coupling
from .aircraft import METRE_PER_FOOT, NEWTON_PER_POUND


def _gear_force(units: Any, stroke: float, rate: float) -> float:
    """The unit's strut force (N) at a stroke and rate: a unit at the centre of gravity, level,
    whose contact point is `stroke` below the ground."""
    fz = units.step_jsbsim(-stroke / METRE_PER_FOOT, 0.0, 0.0, 0.0, 0.0, rate / METRE_PER_FOOT, 0.0, 0.0, 0.0, 1e-3)[2]
    return -fz * NEWTON_PER_POUND


def fit(landing: coupling.Landing, folder: Path) -> dict[str, tuple[float, float, float]]:
    """Per unit (static stroke m, stiffness N/m, damping N s/m) of the gear at its static load."""
    out = {}
    for n in landing.units:
        p = landing.parameters[n]
        probe = coupling._engine.Units(
            str(coupling.repo_fmu("FourBarLandingGearStroke")),
            str(coupling.repo_fmu("LandingWheel")),
            str(folder / f"probe-{n}"),
            [(n, [0.0, 0.0, 0.0], sorted(p["gear"].items()), sorted(p["wheel"].items()))],
        )
        load = landing.static_loads[n]
        lo, hi = 0.0, 0.5
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            if _gear_force(probe, mid, 0.0) < load:
                lo = mid
            else:
                hi = mid
        x = 0.5 * (lo + hi)
        d = 1e-6
        k = (_gear_force(probe, x + d, 0.0) - _gear_force(probe, x - d, 0.0)) / (2 * d)
        c = (_gear_force(probe, x, 1e-3) - _gear_force(probe, x, -1e-3)) / 2e-3
        out[n] = (x, k, c)
    return out


def compare(landing: coupling.Landing) -> dict[str, Any]:
    plane = ac.find(landing.aircraft)
    with tempfile.TemporaryDirectory(prefix="fourbar-bogey-") as tmp:
        folder = Path(tmp)
        fitted = fit(landing, folder)
        path = ac.write_copy(plane, folder / "aircraft", keep_bogeys=True)
        file = path / plane.name / f"{plane.name}.xml"
        tree = ET.parse(file)
        for c in tree.getroot().iter("contact"):
            name = c.get("name")
            if name is not None and name in fitted:
                _, k, cd = fitted[name]
                for tag, value, unit in (("spring_coeff", k, "N/M"), ("damping_coeff", cd, "N/M/SEC")):
                    e = c.find(tag)
                    if e is None:
                        e = ET.SubElement(c, tag)
                    e.set("unit", unit)
                    e.text = repr(value)
                for tag in ("damping_coeff_rebound", "spring_coeff_rebound"):
                    e = c.find(tag)
                    if e is not None:
                        c.remove(e)
        tree.write(file, encoding="utf-8", xml_declaration=True)
        fdm = ac.load(path, plane.name, landing.step)
        coupling._initial(
            fdm,
            landing.airspeed,
            landing.sink_speed,
            math.radians(landing.pitch_deg),
            math.radians(landing.roll_deg),
            landing.height,
        )
        names = [c.name for c in plane.bogeys]
        index = {n: i for i, n in enumerate(names)}
        comp = {n: ac.node(fdm, f"gear/unit[{index[n]}]/compression-ft").get_double_value for n in names}
        rate = {n: ac.node(fdm, f"gear/unit[{index[n]}]/compression-velocity-fps").get_double_value for n in names}
        drag = ac.node(fdm, "forces/fbx-gear-lbs").get_double_value
        peak = {n: 0.0 for n in names}
        stroke = {n: 0.0 for n in names}
        peak_drag = 0.0
        for _ in range(int(round(landing.stop_time / landing.step))):
            fdm.run()
            for n in names:
                x = comp[n]() * METRE_PER_FOOT
                if x > 0.0:
                    _, k, cd = fitted[n]
                    peak[n] = max(peak[n], k * x + cd * rate[n]() * METRE_PER_FOOT)
                    stroke[n] = max(stroke[n], x)
            peak_drag = max(peak_drag, abs(drag() * NEWTON_PER_POUND))
    units_drag = max(
        (abs(sum(landing.trace[n]["dragForce"][i] for n in landing.units)) for i in range(len(landing.trace["time"]))),
        default=0.0,
    )
    return {
        "units": [
            {
                "name": n,
                "staticStroke": fitted[n][0],
                "springCoeff": fitted[n][1],
                "dampingCoeff": fitted[n][2],
                "gearPeakVerticalForce": max(landing.trace[n]["verticalForce"], default=0.0),
                "bogeyPeakVerticalForce": peak[n],
                "gearMaxStroke": max(landing.trace[n]["stroke"], default=0.0),
                "bogeyMaxCompression": stroke[n],
            }
            for n in names
        ],
        "gearPeakTotalDrag": units_drag,
        "bogeyPeakTotalDrag": peak_drag,
    }
