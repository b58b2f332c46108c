"""The level landing's main unit against scripts/certify's limit drop of the same unit at the
same sink speed: the drop-test rig (target/ssp/DropTest.ssp: DropTestRig on the stroke-driven
gear, through the compiled master) with the unit's static share of the mass, the gear's
parameters, touchdown at the landing's sink speed and the mechanical lift of the rule
(L = 0.667, 23.725), and the same drop with the lift equal to the weight (L = 1, the
landing's own assumption, 23.473(b))."""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

from .aircraft import STANDARD_GRAVITY
from .coupling import Landing, _engine, repo_ssp

LIMIT_LIFT = 0.667
DROP_STEP = 1e-5
DROP_STOP = 0.3


def compare(landing: Landing) -> dict[str, Any] | None:
    """None where the landing has no main unit that touched."""
    if not landing.main:
        return None
    unit = landing.main[0]
    tr = landing.trace[unit]
    if max(tr["verticalForce"], default=0.0) <= 0.0:
        return None
    gear = landing.parameters[unit]["gear"]
    mass = landing.static_loads[unit] / STANDARD_GRAVITY
    with tempfile.TemporaryDirectory(prefix="fourbar-drop-") as tmp:
        system = _engine.System(str(repo_ssp("DropTest")), str(Path(tmp) / "ssp"))
        rows = {}
        for name, lift in (("limitDrop", LIMIT_LIFT), ("dropWithFullLift", 1.0)):
            params = [
                ("rig.mass", mass),
                ("rig.g", STANDARD_GRAVITY),
                ("rig.sinkSpeed", landing.sink_speed),
                ("rig.dropHeight", 0.0),
                ("rig.liftFactor", lift),
            ] + [(f"gear.{k}", v) for k, v in gear.items()]
            rows[name] = system.run(params, DROP_STOP, DROP_STEP, early_stop=True)
    peak = max(tr["verticalForce"])
    out: dict[str, Any] = {
        "unit": unit,
        "unitMass": mass,
        "sinkSpeed": landing.sink_speed,
        "landingPeakVerticalForce": peak,
        "landingMaxStroke": max(tr["stroke"]),
    }
    for name, row in rows.items():
        out[name] = {
            "lift": LIMIT_LIFT if name == "limitDrop" else 1.0,
            "peakForce": row["peakForce"],
            "maxStroke": row["maxStroke"],
            "status": row["status"],
        }
    out["difference"] = peak / rows["limitDrop"]["peakForce"] - 1.0
    return out


def explanation(c: dict[str, Any], landing: Landing) -> str:
    """The report page's paragraph (the test checks that the page states the difference)."""
    drop, full = c["limitDrop"], c["dropWithFullLift"]
    return (
        f"**Against the limit drop.** Unit {c['unit']} peaks at {c['landingPeakVerticalForce']:.1f} N in this "
        f"landing; `scripts/certify`'s limit drop of the same unit ({c['unitMass']:.2f} kg, its static share) at "
        f"the same sink speed {c['sinkSpeed']:.3f} m/s with the rule's lift L = {drop['lift']} peaks at "
        f"{drop['peakForce']:.1f} N, so the landing differs by {100 * c['difference']:+.1f} %. The same drop with "
        f"the lift equal to the weight (L = 1, what the landing's aerodynamics give at touchdown) peaks at "
        f"{full['peakForce']:.1f} N. What the drop leaves out: the wing's lift (it is the airframe's, from the "
        "aerodynamics, and changes with the pitch and the speed through the landing), the airframe's pitch and "
        "roll (the main unit does not stop its share of the mass alone: the nose unit and the pitching of the "
        "airframe about its centre of gravity change the mass the unit decelerates), and the spin-up drag, whose "
        "moment about the centre of gravity pitches the airframe. The damper's step at touchdown, c_d G0^2 v0, is "
        "in both."
    )
