"""The landing's figures: DIR/summary.json (the keys of issue 22) and DIR/history.parquet
(per unit: stroke, vertical, drag and side force, spin; the airframe: load factor at the
centre of gravity, attitude, rates)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from .coupling import Landing

# The spin-up ends where the rim speed is within this fraction of the ground speed.
SPIN_UP_SLIP = 1e-3


def spin_up(landing: Landing, unit: str, slip: float = SPIN_UP_SLIP) -> tuple[float | None, int | None, int | None]:
    """(spin-up time s, index of the first contact step, index of its end: the first step whose
    |slip| is below `slip`) or Nones."""
    tr = landing.trace[unit]
    first = next((i for i, f in enumerate(tr["verticalForce"]) if f > 0.0), None)
    if first is None:
        return None, None, None
    end = next((i for i in range(first, len(tr["slip"])) if abs(tr["slip"][i]) < slip), None)
    if end is None:
        return None, first, None
    t = landing.trace["time"]
    return t[end] - (t[first] - landing.step), first, end


def drag_impulse(landing: Landing, unit: str, slip: float = SPIN_UP_SLIP) -> tuple[float, float] | None:
    """(the drag impulse over the spin-up N s, -I_w v_x / r_w^2 at its end) or None."""
    _, first, end = spin_up(landing, unit, slip)
    if first is None or end is None:
        return None
    tr = landing.trace[unit]
    impulse = sum(tr["dragForce"][first : end + 1]) * landing.step
    w = landing.parameters[unit]["wheel"]
    return impulse, -w["inertia"] * tr["forwardSpeed"][end] / w["rollingRadius"] ** 2


def summary(landing: Landing) -> dict[str, Any]:
    units = []
    for n in landing.units:
        tr = landing.trace[n]
        t_spin, _, _ = spin_up(landing, n)
        units.append(
            {
                "name": n,
                "peakVerticalForce": max(tr["verticalForce"], default=0.0),
                "peakDragForce": max((abs(x) for x in tr["dragForce"]), default=0.0),
                "peakSideForce": max((abs(x) for x in tr["sideForce"]), default=0.0),
                "maxStroke": max(tr["stroke"], default=0.0),
                "finalVerticalForce": tr["verticalForce"][-1] if tr["verticalForce"] else None,
                "spinUpTime": t_spin,
                "snapThrough": any(tr["snapThrough"]),
                "bottomed": any(tr["bottomed"]),
                "capacity": landing.capacities[n],
                "staticLoad": landing.static_loads[n],
                "main": n in landing.main,
                "gear": landing.parameters[n]["gear"],
                "wheel": landing.parameters[n]["wheel"],
            }
        )
    crashed = [{"contact": c, "time": t} for c, t in landing.structure_hits]
    return {
        "aircraft": landing.aircraft,
        "weight": landing.weight,
        "mass": landing.mass,
        "wingArea": landing.wing_area,
        "condition": landing.condition,
        "sinkSpeed": landing.sink_speed,
        "airspeed": landing.airspeed,
        "initialPitch": landing.pitch_deg,
        "initialRoll": landing.roll_deg,
        "step": landing.step,
        "stopTime": landing.stop_time,
        "finalPitch": landing.airframe["pitch"][-1] if landing.airframe["pitch"] else None,
        "peakLoadFactor": max(landing.airframe["loadFactor"], default=None),
        "support": landing.support,
        "units": units,
        "structureContacts": crashed,
        "stopped": landing.stopped,
        "warnings": [f"{u}: {m}" for u, m in landing.warnings],
        "rigidStrut": "the strut is taken as rigid fore and aft and sideways: the drag and side "
        "forces pass to the airframe at the contact point",
    }


def events(s: dict[str, Any]) -> list[str]:
    """What the user must see: a structure on the ground, a snap-through, a bottoming."""
    out = [
        f"crash: structure contact {c['contact']} touched the ground at t = {c['time']:.4f} s"
        for c in s["structureContacts"]
    ]
    if s.get("stopped"):
        out.append(s["stopped"])
    for u in s["units"]:
        if u["snapThrough"]:
            out.append(f"unit {u['name']} snapped through (the force fell while the stroke grew)")
        if u["bottomed"]:
            out.append(f"unit {u['name']} bottomed (past the end of travel, on the stop)")
    return out


def _clean(x: Any) -> Any:
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_clean(v) for v in x]
    return x


def write(landing: Landing, out: Path, extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """Writes both files; `extra` (the comparisons) joins the summary."""
    out.mkdir(parents=True, exist_ok=True)
    s = summary(landing)
    s.update(extra or {})
    (out / "summary.json").write_text(json.dumps(_clean(s), indent=2) + "\n")
    # one row per JSBSim step for the units; the airframe's record joined where it was taken
    t = landing.trace["time"]
    columns: dict[str, Any] = {"time": t}
    for n in landing.units:
        tr = landing.trace[n]
        for k in ("stroke", "verticalForce", "dragForce", "sideForce", "spin", "slip", "snapThrough", "bottomed"):
            columns[f"{n}.{k}"] = tr[k]
    index = {round(x / landing.step): i for i, x in enumerate(landing.airframe["time"])}
    for k, v in landing.airframe.items():
        if k == "time":
            continue
        col: list[float | None] = [None] * len(t)
        for j, x in enumerate(t):
            i = index.get(round(x / landing.step))
            if i is not None:
                col[j] = v[i]
        columns[f"airframe.{k}"] = col
    pq.write_table(pa.table(columns), out / "history.parquet")
    return s
