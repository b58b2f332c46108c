"""The spec of a campaign of JSBSim landings (`kind = "jsbsim-landing"`), read and checked
before anything runs, one line per problem (SpecError) like the SSP's (spec.py).

Each landing is `fourbar land`'s (fourbar.land.coupling.land): the aircraft (`aircraft`, a
name of the project's or JSBSim's set, or a file or folder, relative to the spec's folder),
the landing condition (`condition`, or varied as `condition = { values = [...] }`), and any
of the airframe's `sinkSpeed`, `airspeed` (m/s), `pitch`, `roll` (deg), `mass` (kg) and the
units' parameters `UNIT.gear.NAME`, `UNIT.wheel.NAME` (as `fourbar land --set` takes them)
fixed or varied. The aircraft's folder travels with the campaign as bytes (a tar); the FMUs
are the installed package's on every worker."""

from __future__ import annotations

import hashlib
import json
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .spec import (
    DEFAULT_BATCH,
    LANDING_KIND,
    RESULTS_FORMAT,
    SpecError,
    _distribution,
    _finite,
    declared_bounds,
    getter,
    outside,
    sampling_keys,
)

# the airframe's inputs: name -> (unit, what it must be)
AIRFRAME = {
    "sinkSpeed": ("m/s", "not negative"),
    "airspeed": ("m/s", "positive"),
    "pitch": ("deg", "any"),
    "roll": ("deg", "any"),
    "mass": ("kg", "positive"),
}
KINDS = {"gear": "FourBarLandingGearStroke", "wheel": "LandingWheel"}
CONDITION = "condition"


@dataclass
class LandingSpec:
    path: Path
    name: str
    aircraft: str  # the aircraft's name (its file NAME.xml in the folder of aircraft_bytes)
    units: list[str]  # the BOGEY contacts' names, in the file's order
    conditions: list[str]  # the fixed condition, or the varied ones (the rows' index into it)
    stop_time: float
    step: float | None
    samples: int
    seed: int
    sampler: str
    fixed: dict[str, float]
    vary: dict[str, tuple[str, list[float]]]
    batch_size: int = DEFAULT_BATCH
    aircraft_bytes: bytes = field(default=b"", repr=False)
    # NAME -> the parameter's dict (unit, min, max) for the units' parameters
    variables: dict[str, dict[str, Any]] = field(default_factory=dict, repr=False)
    components: list[tuple[str, str, str]] = field(default_factory=list, repr=False)
    limits: dict[str, float | bool] = field(default_factory=dict)
    kind: str = LANDING_KIND

    def canonical(self) -> str:
        """What decides the rows: the same text for the same campaign."""
        return json.dumps(
            {
                "kind": self.kind,
                "name": self.name,
                "aircraft": self.aircraft,
                "aircraft_sha256": hashlib.sha256(self.aircraft_bytes).hexdigest(),
                "conditions": self.conditions,
                "stop_time": self.stop_time,
                "step": self.step,
                "samples": self.samples,
                "seed": self.seed,
                "sampler": self.sampler,
                "fixed": self.fixed,
                "vary": {k: [kind, v] for k, (kind, v) in self.vary.items()},
                "batch_size": self.batch_size,
                "results_format": RESULTS_FORMAT,
            },
            sort_keys=True,
        )

    def digest(self) -> str:
        return hashlib.sha256(self.canonical().encode()).hexdigest()

    def condition_varied(self) -> bool:
        return CONDITION in self.vary


def fmu_parameters(fmu: Path) -> tuple[dict[str, dict[str, Any]], tuple[str, str]]:
    """The FMU's Real parameters from its modelDescription (name -> type, causality, unit,
    min, max) and (model name, GUID)."""
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    out: dict[str, dict[str, Any]] = {}
    for sv in root.iter("ScalarVariable"):
        real = sv.find("Real")
        if sv.get("causality") != "parameter" or real is None:
            continue
        v: dict[str, Any] = {"type": "Real", "causality": "parameter", "unit": real.get("unit")}
        for k in ("min", "max"):
            v[k] = float(real.get(k)) if real.get(k) is not None else None  # type: ignore[arg-type]
        out[sv.get("name") or ""] = v
    return out, (root.get("modelName") or "", root.get("guid") or "")


def load_landing(path: Path, doc: dict[str, Any]) -> LandingSpec:
    from ..land import aircraft as ac
    from ..land.coupling import CONDITIONS, LandingError, repo_fmu
    from .worker import pack_aircraft

    errors: list[str] = []
    known = {"kind", "name", "aircraft", "condition", "stop_time", "step", "samples", "seed", "sampler"}
    known |= {"fixed", "vary", "batch_size"}
    for k in doc:
        if k not in known:
            errors.append(f"unknown key {k!r} (known: {', '.join(sorted(known))})")
    get = getter(doc, errors)
    name, stop_time, step, samples, seed, sampler, batch_size = sampling_keys(
        path, doc, get, errors, step_required=False, stop_time_default=0.5
    )
    aircraft_text = get(
        "aircraft",
        lambda v: isinstance(v, str) and v != "",
        "an aircraft's name or file",
        default=ac.DEFAULT_AIRCRAFT,
        required=False,
    )
    plane = None
    if aircraft_text:
        where = Path(aircraft_text)
        given = where if where.is_absolute() else (path.parent / where)
        try:
            plane = ac.find(str(given) if given.exists() else aircraft_text)
        except LandingError as e:
            errors.append(f"aircraft: {e}")
    units = [c.name for c in plane.bogeys] if plane else []

    variables: dict[str, dict[str, Any]] = {}
    components: list[tuple[str, str, str]] = []
    try:
        per_kind = {}
        for kind, model in KINDS.items():
            per_kind[kind], (model_name, guid) = fmu_parameters(repo_fmu(model))
            components.append((kind, model_name, guid))
    except LandingError as e:
        raise SpecError([str(e)]) from None

    def variable(section: str, key: str) -> dict[str, Any] | None:
        """The variable key names (an airframe input or UNIT.gear|wheel.NAME), or None with
        the problem in errors."""
        if key in AIRFRAME:
            return {"type": "Real", "unit": AIRFRAME[key][0], "min": None, "max": None}
        unit, _, rest = key.partition(".")
        kind, _, par = rest.partition(".")
        if not par or kind not in KINDS:
            errors.append(
                f"{section}: {key}: not a landing variable ({', '.join(AIRFRAME)}, {CONDITION}, "
                "UNIT.gear.NAME or UNIT.wheel.NAME)"
            )
            return None
        if plane is not None and unit not in units:
            errors.append(f"{section}: {key}: aircraft {plane.name} has no BOGEY contact {unit!r} ({', '.join(units)})")
            return None
        v = per_kind[kind].get(par)
        if v is None:
            errors.append(f"{section}: {key}: {KINDS[kind]} has no parameter {par!r}")
            return None
        variables[key] = v
        return v

    def airframe_value(section: str, key: str, x: float) -> bool:
        rule = AIRFRAME.get(key, (None, "any"))[1]
        if (rule == "positive" and not x > 0.0) or (rule == "not negative" and x < 0.0):
            errors.append(f"{section}: {key} = {x:g}: must be {rule}")
            return False
        return True

    condition_text = doc.get(CONDITION, "level")
    raw_fixed = doc.get("fixed", {})
    raw_vary = doc.get("vary", {})
    if not isinstance(raw_fixed, dict):
        errors.append("fixed: must be a table of name = value")
        raw_fixed = {}
    if not isinstance(raw_vary, dict):
        errors.append("vary: must be a table of name = { uniform | normal | values = [...] }")
        raw_vary = {}
    conditions: list[str] = []
    vary: dict[str, tuple[str, list[float]]] = {}
    if CONDITION in raw_vary:
        dist = raw_vary[CONDITION]
        if CONDITION in doc:
            errors.append(f"vary: {CONDITION} is also given as the key {CONDITION}")
        if not isinstance(dist, dict) or list(dist) != ["values"] or not isinstance(dist["values"], list):
            errors.append(f"vary: {CONDITION}: must be {{ values = [...] }} of {', '.join(CONDITIONS)}")
        elif not dist["values"] or any(c not in CONDITIONS for c in dist["values"]):
            errors.append(f"vary: {CONDITION} = {dist['values']!r}: each must be one of {', '.join(CONDITIONS)}")
        else:
            conditions = list(dist["values"])
            vary[CONDITION] = ("values", [float(i) for i in range(len(conditions))])
    elif condition_text not in CONDITIONS:
        errors.append(f"{CONDITION} = {condition_text!r}: must be one of {', '.join(CONDITIONS)}")
    else:
        conditions = [condition_text]

    fixed: dict[str, float] = {}
    for key, value in raw_fixed.items():
        v = variable("fixed", key)
        if isinstance(value, bool) or not _finite(value):
            errors.append(f"fixed: {key} = {value!r}: must be a finite number")
            continue
        if v is None or not airframe_value("fixed", key, float(value)):
            continue
        if outside(v, value):
            errors.append(
                f"fixed: {key} = {value:g} is outside its declared bounds "
                f"({declared_bounds(v)} in the modelDescription)"
            )
            continue
        fixed[key] = float(value)
    for key, dist in raw_vary.items():
        if key == CONDITION:
            continue
        v = variable("vary", key)
        if key in raw_fixed:
            errors.append(f"vary: {key} is also fixed")
        checked = _distribution(key, dist, v, errors)
        if checked is None or v is None:
            continue
        kind, values = checked
        ends = values if kind != "normal" else []
        if all(airframe_value("vary", key, x) for x in ends):
            vary[key] = checked
    if errors:
        raise SpecError(errors)
    assert plane is not None
    return LandingSpec(
        path=path,
        name=name,
        aircraft=plane.name,
        units=units,
        conditions=conditions,
        stop_time=float(stop_time),
        step=float(step) if step is not None else None,
        samples=samples or 0,
        seed=seed,
        sampler=sampler,
        fixed=fixed,
        vary=vary,
        batch_size=batch_size,
        aircraft_bytes=pack_aircraft(plane.folder),
        variables=variables,
        components=components,
    )


def unit_of(spec: LandingSpec, name: str) -> str | None:
    """The unit of an input column (an airframe input's, or the FMU parameter's)."""
    if name in AIRFRAME:
        return AIRFRAME[name][0]
    v = spec.variables.get(name)
    return v.get("unit") if v else None
