"""The campaign spec (TOML) read and checked before anything runs.

Every problem found is one line naming the key it is about; a spec with any
problem is refused whole (SpecError carries the lines). A relative `system`
is resolved from the spec file's folder. A fixed value, or a range wholly
outside a parameter's declared bounds (the modelDescription's min and max: a
uniform's [lo, hi], every value of a list), is refused; a range that only
partly crosses them runs, and the landings outside are failed rows that say
why. A normal has no ends: it is never refused for its bounds."""

from __future__ import annotations

import hashlib
import json
import math
import sys
import tomllib
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .._engine import FIGURES as LIMITABLE  # the figures a limit may bound (pass: each at or below it)
from .._engine import FLAGS

if TYPE_CHECKING:
    from .landing_spec import LandingSpec

SAMPLERS = ("sobol", "random", "lhs", "grid")
DISTRIBUTIONS = ("uniform", "normal", "values")
FLAG_LIMITS = tuple(FLAGS)  # = false: the landing must not set it
DEFAULT_BATCH = 50
# a spec of JSBSim landings (fourbar.campaign.landing_spec) says so; without kind, the SSP's
LANDING_KIND = "jsbsim-landing"
# The layout of the rows (columns, nulls, units): part of what a campaign's
# folder holds, so that a folder of an older layout is not resumed into this one.
RESULTS_FORMAT = 2


class SpecError(Exception):
    """A refused spec: .errors is the list of one-line messages."""

    def __init__(self, errors: Iterable[str]) -> None:
        super().__init__("\n".join(errors))
        self.errors = list(errors)


@dataclass
class Spec:
    path: Path
    name: str
    system: Path
    stop_time: float
    step: float
    samples: int
    seed: int
    sampler: str
    fixed: dict[str, float]  # name -> float
    vary: dict[str, tuple[str, list[float]]]  # name -> (kind, list of floats)
    limits: dict[str, float | bool]  # figure -> float or bool
    batch_size: int = DEFAULT_BATCH
    ssp_bytes: bytes = field(default=b"", repr=False)
    # component.variable -> the engine's variable dict (type, causality,
    # start, min, max, unit; "bound": the SSP's value where it binds one)
    variables: dict[str, dict[str, Any]] = field(default_factory=dict, repr=False)

    def canonical(self) -> str:
        """What decides the rows: the same text for the same campaign."""
        return json.dumps(
            {
                "name": self.name,
                "ssp_sha256": hashlib.sha256(self.ssp_bytes).hexdigest(),
                "stop_time": self.stop_time,
                "step": self.step,
                "samples": self.samples,
                "seed": self.seed,
                "sampler": self.sampler,
                "fixed": self.fixed,
                "vary": {k: [kind, v] for k, (kind, v) in self.vary.items()},
                "limits": self.limits,
                "batch_size": self.batch_size,
                "results_format": RESULTS_FORMAT,
            },
            sort_keys=True,
        )

    def digest(self) -> str:
        return hashlib.sha256(self.canonical().encode()).hexdigest()


def _number(x: object) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _finite(x: Any) -> bool:
    return _number(x) and math.isfinite(x)


def _bound(x: float | None) -> str:
    return "> 0" if x == sys.float_info.min else f"{x:g}"


def declared_bounds(v: Mapping[str, Any]) -> str:
    """A variable's declared bounds as the modelDescription gives them, in words."""
    unit = f" {v['unit']}" if v.get("unit") not in (None, "1") else ""
    lo, hi = v.get("min"), v.get("max")
    if lo is not None and hi is not None:
        return f"{_bound(lo)} to {_bound(hi)}{unit}"
    if lo is not None:
        return f"min {_bound(lo)}{unit}" if lo != sys.float_info.min else f"> 0{unit}"
    return f"max {_bound(hi)}{unit}"


def outside(v: Mapping[str, Any], x: float) -> bool:
    """Whether x is outside the declared bounds of variable v."""
    return (v.get("min") is not None and x < v["min"]) or (v.get("max") is not None and x > v["max"])


def _wholly_outside(v: Mapping[str, Any], kind: str, values: Sequence[float]) -> bool:
    """Whether a range has no value within v's declared bounds: a uniform's
    [lo, hi] or every listed value (a normal reaches everywhere)."""
    if kind == "normal" or (v.get("min") is None and v.get("max") is None):
        return False
    if kind == "values":
        return all(outside(v, x) for x in values)
    lo, hi = values
    return (v.get("max") is not None and lo > v["max"]) or (v.get("min") is not None and hi < v["min"])


def _distribution(
    key: str, dist: Any, v: Mapping[str, Any] | None, errors: list[str]
) -> tuple[str, list[float]] | None:
    """A vary entry checked: (kind, values), or None with the problem in errors; v, the
    variable (None: not known), bounds the range (refused where wholly outside)."""
    if not isinstance(dist, dict) or len(dist) != 1 or next(iter(dist)) not in DISTRIBUTIONS:
        errors.append(
            f"vary: {key}: must be one of {{ uniform = [lo, hi] }}, {{ normal = [mean, sigma] }}, {{ values = [...] }}"
        )
        return None
    kind, values = next(iter(dist.items()))
    if not isinstance(values, list):
        errors.append(f"vary: {key}: {kind} must be a list")
        return None
    values = [float(x) if isinstance(x, bool) else x for x in values]
    bad = [x for x in values if not _finite(x)]
    if bad:
        errors.append(f"vary: {key}: {kind} has a value that is not a finite number: {bad[0]!r}")
        return None
    if kind == "values":
        if not values:
            errors.append(f"vary: {key}: values is an empty list")
            return None
    else:
        if len(values) != 2:
            what = "[lo, hi]" if kind == "uniform" else "[mean, sigma]"
            errors.append(f"vary: {key}: {kind} needs 2 numbers {what}, got {len(values)}")
            return None
        if kind == "uniform" and values[0] > values[1]:
            errors.append(f"vary: {key}: uniform range [{values[0]}, {values[1]}] has lo > hi")
            return None
        if kind == "normal" and values[1] <= 0:
            errors.append(f"vary: {key}: normal sigma = {values[1]} must be > 0")
            return None
        if v is not None and v["type"] != "Real":
            errors.append(f"vary: {key} is a {v['type']}: a {kind} range needs a Real (use values = [...])")
            return None
    if v is not None and _wholly_outside(v, kind, values):
        what = f"{kind} {values}"
        errors.append(
            f"vary: {key}: {what} is wholly outside its declared bounds ({declared_bounds(v)} in the "
            "modelDescription): no landing could run"
        )
        return None
    return kind, [float(x) for x in values]


Getter = Callable[..., Any]


def getter(doc: Mapping[str, Any], errors: list[str]) -> Getter:
    """get(key, check, what, default=None, required=True): doc[key] if check passes, else
    default with the problem (missing, or not `what`) in errors."""

    def get(key: str, check: Callable[[Any], bool], what: str, default: Any = None, required: bool = True) -> Any:
        if key not in doc:
            if required:
                errors.append(f"{key}: missing ({what})")
            return default
        v = doc[key]
        if not check(v):
            errors.append(f"{key} = {v!r}: must be {what}")
            return default
        return v

    return get


def sampling_keys(
    path: Path,
    doc: Mapping[str, Any],
    get: Getter,
    errors: list[str],
    step_required: bool = True,
    stop_time_default: float | None = None,
) -> tuple[str, Any, Any, Any, int, str, int]:
    """The keys every spec kind shares, checked: (name, stop_time, step, samples, seed,
    sampler, batch_size); a step not given (step_required False) is None, a stop time not
    given stop_time_default (None: required)."""
    name = get(
        "name", lambda v: isinstance(v, str) and v != "", "a non-empty string", default=path.stem, required=False
    )
    stop_time = get(
        "stop_time",
        lambda v: _finite(v) and v > 0,
        "a positive number of seconds",
        default=stop_time_default,
        required=stop_time_default is None,
    )
    step = get("step", lambda v: _finite(v) and v > 0, "a positive number of seconds", required=step_required)
    samples = get(
        "samples",
        lambda v: isinstance(v, int) and not isinstance(v, bool) and v > 0,
        "a positive integer (the number of landings)",
        required=False,
        default=None,
    )
    seed = get(
        "seed",
        lambda v: isinstance(v, int) and not isinstance(v, bool) and v >= 0,
        "a non-negative integer",
        default=0,
        required=False,
    )
    sampler = get("sampler", lambda v: v in SAMPLERS, f"one of {', '.join(SAMPLERS)}", default="sobol", required=False)
    batch_size = get(
        "batch_size",
        lambda v: isinstance(v, int) and not isinstance(v, bool) and v > 0,
        "a positive integer",
        default=DEFAULT_BATCH,
        required=False,
    )
    if stop_time and step:
        n = round(stop_time / step)
        if n < 1 or abs(n * step - stop_time) > 1e-9 * stop_time:
            errors.append(f"stop_time = {stop_time} is not a whole number of steps of {step}")
    if "samples" not in doc and sampler != "grid":
        errors.append("samples: missing (a positive integer, the number of landings)")
    return name, stop_time, step, samples, seed, sampler, batch_size


def _read(path: Path) -> dict[str, Any]:
    try:
        text = path.read_text()
    except OSError as e:
        raise SpecError([f"{path}: cannot read the spec: {e.strerror or e}"]) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SpecError([f"{path}: not valid TOML: {e}"]) from None


def load_any(path: str | Path, variables_of: Callable[[Path], Iterable[dict[str, Any]]]) -> Spec | LandingSpec:
    """The spec at path of either kind: a JSBSim landing's (`kind = "jsbsim-landing"`,
    fourbar.campaign.landing_spec) or, without a kind, the SSP system's ([load])."""
    path = Path(path)
    doc = _read(path)
    if "kind" in doc:
        if doc["kind"] != LANDING_KIND:
            raise SpecError(
                [f"kind = {doc['kind']!r}: must be {LANDING_KIND!r} (or no kind: landings of an SSP's system)"]
            )
        from .landing_spec import load_landing

        return load_landing(path, doc)
    return _load(path, doc, variables_of)


def load(path: str | Path, variables_of: Callable[[Path], Iterable[dict[str, Any]]]) -> Spec:
    """Reads and checks the spec at path. variables_of(ssp_path) gives the
    system's variables (dicts with component, name, type, causality)."""
    path = Path(path)
    return _load(path, _read(path), variables_of)


def _load(path: Path, doc: dict[str, Any], variables_of: Callable[[Path], Iterable[dict[str, Any]]]) -> Spec:
    errors: list[str] = []
    known = {
        "name",
        "system",
        "stop_time",
        "step",
        "samples",
        "seed",
        "sampler",
        "fixed",
        "vary",
        "limits",
        "batch_size",
    }
    for k in doc:
        if k not in known:
            errors.append(f"unknown key {k!r} (known: {', '.join(sorted(known))})")

    get = getter(doc, errors)
    name, stop_time, step, samples, seed, sampler, batch_size = sampling_keys(path, doc, get, errors)
    system_text = get("system", lambda v: isinstance(v, str) and v != "", "the path of an SSP file")

    ssp_bytes = b""
    system: Path | None = None
    variables: dict[str, dict[str, Any]] | None = None
    if system_text:
        system = Path(system_text)
        if not system.is_absolute():
            system = (path.parent / system).resolve()
        if not system.is_file():
            errors.append(f"system: {system_text}: no such file: looked for {system}{_missing_hint(system_text, path)}")
        else:
            ssp_bytes = system.read_bytes()
            try:
                variables = {f"{v['component']}.{v['name']}": v for v in variables_of(system)}
            except Exception as e:  # the engine's refusal of the SSP, one line
                errors.append(f"system: {system_text}: {e}")

    def parameter(section: str, key: str) -> dict[str, Any] | None:
        """Checks key names a parameter; returns its variable or None."""
        if variables is None:
            return None
        v = variables.get(key)
        if v is None:
            comp, _, var = key.partition(".")
            comps = sorted({x["component"] for x in variables.values()})
            if comp not in comps:
                errors.append(f"{section}: {key}: no component {comp!r} in the system (components: {', '.join(comps)})")
            else:
                errors.append(f"{section}: {key}: {comp} has no variable {var!r}")
            return None
        if v["causality"] != "parameter":
            errors.append(
                f"{section}: {key} is {'an' if v['causality'][0] in 'aeiou' else 'a'} {v['causality']}, not a parameter"
            )
            return None
        return v

    fixed: dict[str, float] = {}
    raw_fixed = doc.get("fixed", {})
    if not isinstance(raw_fixed, dict):
        errors.append("fixed: must be a table of component.variable = value")
        raw_fixed = {}
    for key, value in raw_fixed.items():
        v = parameter("fixed", key)
        if isinstance(value, bool):
            value = float(value)
        if not _finite(value):
            errors.append(f"fixed: {key} = {value!r}: must be a finite number")
            continue
        if v is not None and outside(v, value):
            errors.append(
                f"fixed: {key} = {value:g} is outside its declared bounds "
                f"({declared_bounds(v)} in the modelDescription)"
            )
            continue
        if v is not None:
            fixed[key] = float(value)

    vary = {}
    raw_vary = doc.get("vary", {})
    if not isinstance(raw_vary, dict):
        errors.append("vary: must be a table of component.variable = { uniform | normal | values = [...] }")
        raw_vary = {}
    for key, dist in raw_vary.items():
        v = parameter("vary", key)
        if key in raw_fixed:
            errors.append(f"vary: {key} is also fixed")
        checked = _distribution(key, dist, v, errors)
        if checked is not None and v is not None:
            vary[key] = checked

    limits: dict[str, float | bool] = {}
    raw_limits = doc.get("limits", {})
    if not isinstance(raw_limits, dict):
        errors.append("limits: must be a table of figure = largest allowed value")
        raw_limits = {}
    for key, value in raw_limits.items():
        if key in FLAG_LIMITS:
            if value is not False:
                errors.append(f"limits: {key} = {value!r}: a flag's limit is false (the landing must not set it)")
            else:
                limits[key] = False
        elif key in LIMITABLE:
            if not _finite(value):
                errors.append(f"limits: {key} = {value!r}: must be a finite number")
            else:
                limits[key] = float(value)
        else:
            errors.append(f"limits: unknown figure {key!r} (figures: {', '.join(list(LIMITABLE) + list(FLAG_LIMITS))})")

    if errors:
        raise SpecError(errors)
    assert system is not None  # else an error above
    return Spec(
        path=path,
        name=name,
        system=system,
        stop_time=float(stop_time),
        step=float(step),
        samples=samples or 0,
        seed=seed,
        sampler=sampler,
        fixed=fixed,
        vary=vary,
        limits=limits,
        batch_size=batch_size,
        ssp_bytes=ssp_bytes,
        variables=variables or {},
    )


def _missing_hint(system_text: str, spec_path: Path) -> str:
    """Why a system file may be missing: where a relative one is looked for,
    and, for an SSP that a checkout's build makes, the command that makes it."""
    system = Path(system_text)
    hint = ""
    if not system.is_absolute():
        hint = f" (a relative system is resolved from the spec's folder, {spec_path.parent.resolve()})"
    looked = system if system.is_absolute() else (spec_path.parent / system).resolve()
    root = looked.parent.parent.parent
    if looked.parent.name == "ssp" and looked.parent.parent.name == "target" and (root / "Cargo.toml").is_file():
        hint += f"; `cargo run --release` in {root} builds it"
    return hint
