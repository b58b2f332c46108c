"""The certification drop tests of 14 CFR 23.723-23.727 before amendment 23-64
and CS-23 up to amendment 4 (which later CS-23 amendments accept as a means of
compliance), run through the FMUs on the compiled master (landing.Session), which gives
each drop's figures (crates/campaign-engine/src/metrics.rs);
docs/certification.md and docs/model.md, "Certification drop tests".

Weights (23.723(a), 23.725(b)): the drops run at the design landing weight and
at the design take-off weight. W/S is the aeroplane's weight over its wing
area; the weight dropped on the unit is its share W_g (weights.py), carriage
and wheel together: the rig's mass m1 = W_g/g - m2, m2 its wheelMass.

Drops, each from touchdown (dropHeight 0, sinkSpeed v0 = sqrt(2 g h)):
- limit (23.725): h = 3.6 (W/S)^(1/2) in with W/S in lb/ft^2, at least 9.2
  and at most 18.7 in; lift L (default and at most 0.667);
- reserve (23.727): 1.44 h, L = 1; a snap-through fails it, the bottoming
  stop is allowed and its force reported;
- ground-load (23.726), reported only: 2.25 h with L, and the height that
  develops 1.5 times the limit load factor (bisection on the height).

Lift methods:
- mechanical (default): the rig's liftFactor = L from touchdown, the lift
  device carrying L W_g on the carriage; n = (F_s + L W_g)/(m1 g), the rig's
  inertiaLoadFactor (F/(m g) + L on the single-mass rig);
- effective-weight (23.725(d)): a free drop (no lift) of
  We = W_g [h + (1 - L) d]/(h + d), d the carriage's travel below touchdown at
  its lowest point in that drop (the tyre's deflection plus the axle's travel
  relative to the drop weight), iterated until d agrees to 1e-4;
  n = n_j We/W_g + L, n_j the carriage's peak acceleration in g plus 1 (the
  free drop's inertiaLoadFactor).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..campaign import step_rule
from .landing import LandingFailed, nan_none, outputs

if TYPE_CHECKING:
    from .landing import Landing, Session

PA_PER_PSF = 47.880  # 1 lb/ft^2 in Pa
M_PER_IN = 0.0254
H_MIN_IN, H_MAX_IN = 9.2, 18.7
MAX_LIFT = 0.667
DEFAULT_G = 9.81
STEP = 1e-5  # s: the two-mass SSP's step (the wheel on the top-out stop)
LONGEST_RUN = 2.4  # s: a drop ends with its first rebound, at the latest here
RESERVE_FACTOR, GROUND_FACTOR, GROUND_LOAD_FACTOR = 1.44, 2.25, 1.5
CONVERGENCE = 1e-4  # the effective weight's d, relative
MAX_ITERATIONS = 30
HEIGHT_TOLERANCE = 1e-3  # the 1.5 n height's bracket, relative to the height
HIGHEST = 9.0  # the 1.5 n height is looked for up to 9 h (three times the limit drop's sink speed)
METHODS = ("mechanical", "effective-weight")
# certify's words for the step rule's pairs (fourbar.campaign.step_rule.PAIRS, in its order)
PAIR_WORDS = (
    "the bottoming stop under the carriage, sqrt(k_stop/m1)",
    "the wheel on the tyre and the bottomed strut, sqrt((k_t + k_stop)/m2)",
    "the carriage and the wheel on the top-out stop, sqrt(k_stop (1/m1 + 1/m2))",
)
RULE_BASIS = (
    "14 CFR 23.723-23.727 before amendment 23-64, and CS-23 up to amendment 4 (CS 23.723-23.727), "
    "which later CS-23 amendments accept as a means of compliance"
)
# What the drops set themselves: not settable with --set.
OWN = {
    "rig.mass": "the unit's share less the wheel (--aircraft-mass, --unit-mass or the gear positions)",
    "rig.sinkSpeed": "the drop's v0",
    "rig.dropHeight": "the rule's h (0 on the rig)",
    "rig.liftFactor": "--lift and --lift-method",
}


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
# The figures of a drop that has none (a failed landing, a height not reached): null.
NO_FIGURES = dict.fromkeys(("maxStroke", "peakForce", "inertiaLoadFactor", "snapThrough", "bottomed"))


class InputError(ValueError):
    """A bad option: its message is the one line the user reads."""


class DropFailed(RuntimeError):
    """A landing that left the physical range: a failed drop, with the reason."""


@dataclass(frozen=True)
class Weight:
    """One design weight: the aeroplane's mass and the unit's share of it, kg."""

    name: str  # "landing" or "take-off"
    aircraft_mass: float
    unit_mass: float
    basis: str


def limit_drop_height(aircraft_mass: float, wing_area: float, g: float = DEFAULT_G) -> tuple[float, float, float]:
    """(h in m, W/S in lb/ft^2, h before the clamp in inches) of 23.725, W/S the aeroplane's."""
    wing_loading = aircraft_mass * g / wing_area / PA_PER_PSF
    h_in = 3.6 * math.sqrt(wing_loading)
    return min(max(h_in, H_MIN_IN), H_MAX_IN) * M_PER_IN, wing_loading, h_in


def check_inputs(wing_area: float, limit_load_factor: float, lift: float, method: str = "mechanical") -> None:
    for option, value in (("--wing-area", wing_area), ("--limit-load-factor", limit_load_factor)):
        if not (math.isfinite(value) and value > 0.0):
            raise InputError(f"{option} must be positive")
    if not math.isfinite(lift) or lift < 0.0:
        raise InputError("--lift must not be negative")
    if lift > MAX_LIFT:
        raise InputError(f"--lift must be at most {MAX_LIFT} for the limit drop (FAR/CS 23.725)")
    if method not in METHODS:
        raise InputError(f"--lift-method {method}: expected one of {', '.join(METHODS)}")


class Drops:
    """The drops of one gear configuration on one session: rig and gear are each
    FMU's parameters as set (--set), the drops add their own."""

    def __init__(
        self,
        session: Session,
        rig: Mapping[str, Any],
        gear: Mapping[str, Any],
        step_size: float = STEP,
        check_step: bool = True,
    ) -> None:
        self.session, self.rig, self.gear, self.step = session, dict(rig), dict(gear), step_size
        self.check_step = check_step
        self.g = float(rig.get("g", start(session.rig_md, "g", component="rig")))
        self.m2 = float(rig.get("wheelMass", start(session.rig_md, "wheelMass", 0.0)))
        self.k_tyre = float(rig.get("tyreStiffness", start(session.rig_md, "tyreStiffness", 0.0)))
        self.k_stop = float(gear.get("k_stop", start(session.gear_md, "k_stop", component="gear")))
        self.members = [n for n in MEMBER_LOADS if n in outputs(session.gear_md)]
        self.landings = 0
        x_cap, travel = self._gear_limits()
        # the static work to the capacity (the spring's energy there under the exact law)
        n = 400
        strokes = [x_cap * i / n for i in range(n + 1)]
        forces = session.static_force([*strokes, travel], gear=self.gear)
        simpson = forces[0] + forces[n] + sum((4 if i % 2 else 2) * forces[i] for i in range(1, n))
        self.limits["energyAtCapacity"] = float(simpson * x_cap / (3 * n))
        self.limits["frozenForce"] = float(forces[-1])

    def largest_step(self, m1: float) -> tuple[float, str, float]:
        """(largest step in s, the pair that sets it in certify's words, its omega in rad/s) of
        the step rule (fourbar.campaign.step_rule) for the carriage m1."""
        omega, which = step_rule.fastest(m1, self.k_stop, self.m2, self.k_tyre)
        return step_rule.OMEGA_H_MAX / float(omega), PAIR_WORDS[int(which)], float(omega)

    def check(self, m1: float) -> None:
        """Refuses the step where the step rule does not allow it for the carriage m1."""
        h_max, pair, omega = self.largest_step(m1)
        if self.step > h_max:
            raise InputError(
                f"the step {self.step:g} s is too long for {pair} = {omega:.0f} rad/s (carriage {m1:.4g} kg): "
                f"omega h <= {step_rule.OMEGA_H_MAX} needs --step {h_max:.3g} or less"
            )

    def reach(self, drop_mass: float, sink_speed: float) -> float:
        """The largest stroke a physical landing can reach: the travel plus twice the overshoot
        delta at which the stop alone would hold all the drop brings, 1/2 k_stop delta^2 =
        1/2 M v0^2 + M g (travel + delta + the tyre's deflection under the stop, k_stop delta / k_t),
        the fall counted without lift and without the spring's share."""
        weight = drop_mass * self.g
        b = weight * (1.0 + (self.k_stop / self.k_tyre if self.m2 > 0.0 else 0.0))
        c = 0.5 * drop_mass * sink_speed**2 + weight * self.limits["travel"]
        delta = (b + math.sqrt(b * b + 2.0 * self.k_stop * c)) / self.k_stop
        return self.limits["travel"] + 2.0 * delta

    def _gear_limits(self) -> tuple[float, float]:
        self.limits = self.session.limits(self.gear)
        return self.limits["strokeAtCapacity"], self.limits["travel"]

    def land(self, drop_mass: float, height: float, rig_lift: float) -> Landing:
        """One drop of drop_mass kg (carriage and wheel) from height h, touching down at
        sqrt(2 g h) with the rig's lift factor from touchdown, to the end of its first
        rebound (or LONGEST_RUN): the landing, its figures the drop's."""
        m1 = drop_mass - self.m2
        if not m1 > 0.0:
            raise InputError(
                f"the dropped mass {drop_mass:.4g} kg is not above the wheel's rig.wheelMass = {self.m2:g} kg"
            )
        if self.check_step:
            self.check(m1)
        v0 = math.sqrt(2.0 * self.g * height)
        rig = {**self.rig, "mass": m1, "sinkSpeed": v0, "dropHeight": 0.0, "liftFactor": rig_lift}
        reach = self.reach(drop_mass, v0)

        def out_of_range(landing: Landing) -> str | None:
            """Why the landing is not physical (None while it is)."""
            values = np.concatenate([landing.stroke, landing.force, landing.z, landing.v, landing.tyreForce])
            if not np.all(np.isfinite(values)):
                return "a value is not finite"
            beyond = np.nonzero(landing.stroke > reach)[0]
            if len(beyond):
                return (
                    f"the stroke {landing.stroke[beyond[0]]:.4g} m at t = {landing.t[beyond[0]]:.6g} s is past the "
                    f"travel plus the stop's reach, {reach:.4g} m"
                )
            return None

        try:
            landing = self.session.land(
                self.step, LONGEST_RUN, stop="rebound", gear_outputs=self.members, rig=rig, gear=self.gear
            )
        except LandingFailed as e:
            # the master's own words: a state past the stop's reach, or an FMU's refusal
            self.landings += 1
            said = str(e).replace(": the landing left the physical range", "")
            where = said if said.startswith("t = ") else f"at t = {e.t:.6g} s: {said}"
            raise DropFailed(f"the landing left the physical range: {where}") from None
        self.landings += 1
        reason = out_of_range(landing)
        if reason is not None:
            raise DropFailed(f"the landing left the physical range: {reason}")
        return landing

    def figures(self, landing: Landing) -> dict[str, Any]:
        """A drop's figures as the JSON gives them, from the engine's: the peaks, the
        gear's work to the largest stroke and its efficiency, the bottoming stop's force
        (the gear force while bottomed less the linkage's frozen force there, 0 where it
        never bottoms) and the member loads' signed peaks."""
        f = landing.figures
        return {
            "maxStroke": f["maxStroke"],
            "peakForce": f["peakForce"],
            "peakTyreForce": f["peakTyreForce"],
            "maxDescent": f["maxDescent"],
            "peakInertiaLoadFactor": f["inertiaLoadFactor"],
            "absorbedEnergy": f["dropAbsorbedEnergy"],
            "efficiency": nan_none(f["dropEfficiency"]),
            "snapThrough": f["snapThrough"],
            "bottomed": f["bottomed"],
            "peakStopForce": f["peakBottomedForce"] - self.limits["frozenForce"] if f["bottomed"] else 0.0,
            "memberLoads": dict(f["memberLoads"]),
        }

    def mechanical(
        self, unit_weight: float, height: float, lift: float
    ) -> tuple[Landing, dict[str, Any], dict[str, Any]]:
        """The drop with the lift device carrying lift * W_g on the carriage."""
        landing = self.land(unit_weight / self.g, height, lift)
        figures = self.figures(landing)
        figures["inertiaLoadFactor"] = figures.pop("peakInertiaLoadFactor")
        return landing, figures, {"droppedMass": unit_weight / self.g}

    def effective_weight(
        self, unit_weight: float, height: float, lift: float, d: float | None = None
    ) -> tuple[Landing, dict[str, Any], dict[str, Any]]:
        """The free drop of the effective weight We = W_g [h + (1 - L) d]/(h + d), d
        iterated from d (or 0: We = W_g) until the drop's own d agrees to CONVERGENCE."""
        d = 0.0 if d is None else d
        iterations, converged = 0, False
        while not converged:
            if iterations == MAX_ITERATIONS:
                raise RuntimeError(f"the effective weight's d did not converge in {MAX_ITERATIONS} drops ({d:.6g} m)")
            we = unit_weight * (height + (1.0 - lift) * d) / (height + d)
            landing = self.land(we / self.g, height, 0.0)
            iterations += 1
            figures = self.figures(landing)
            measured = figures["maxDescent"]
            converged = abs(measured - d) <= CONVERGENCE * measured
            d = measured
        n_j = figures.pop("peakInertiaLoadFactor")
        figures["inertiaLoadFactor"] = n_j * we / unit_weight + lift
        extra = {
            "droppedMass": we / self.g,
            "effectiveWeight": we,
            "effectiveMass": we / self.g,
            "deflection": d,
            "iterations": iterations,
            "dropLoadFactor": n_j,
        }
        return landing, figures, extra

    def drop(
        self, method: str, weight: Weight, name: str, height: float, lift: float, d: float | None = None
    ) -> dict[str, Any]:
        """One drop's JSON entry (without its verdict); a landing that leaves the physical
        range is a failed drop (`failed` true) with the reason."""
        unit_weight = weight.unit_mass * self.g
        rig_lift = lift if method == "mechanical" else 0.0
        try:
            if method == "mechanical":
                landing, figures, extra = self.mechanical(unit_weight, height, lift)
            else:
                landing, figures, extra = self.effective_weight(unit_weight, height, lift, d)
        except DropFailed as e:
            return {
                "name": name,
                "weight": weight.name,
                "liftMethod": method,
                "dropHeight": height,
                "sinkSpeed": math.sqrt(2.0 * self.g * height),
                "liftFactor": lift,
                "rigLiftFactor": rig_lift,
                "unitMass": weight.unit_mass,
                **NO_FIGURES,
                "failed": True,
                "reason": str(e),
            }
        # the carriage's rise after the lift-off, under g (1 - rig lift): the engine's
        speed = nan_none(landing.figures["carriageLiftOffSpeed"])
        bounce = nan_none(landing.figures["carriageBounceHeight"])
        x_max = figures["maxStroke"]
        entry = {
            "name": name,
            "weight": weight.name,
            "liftMethod": method,
            "dropHeight": height,
            "sinkSpeed": math.sqrt(2.0 * self.g * height),
            "liftFactor": lift,
            "rigLiftFactor": rig_lift,
            "unitMass": weight.unit_mass,
            "carriageMass": extra["droppedMass"] - self.m2,
            **figures,
            "groundLoadFactor": figures["peakTyreForce"] / unit_weight,
            "strokeMarginToCapacity": self.limits["strokeAtCapacity"] - x_max,
            "strokeMarginToTravel": self.limits["travel"] - x_max,
            "energyMargin": self.limits["energyAtCapacity"] - figures["absorbedEnergy"],
            "liftOffSpeed": speed,
            "bounceHeight": bounce,
            "duration": landing.figures["duration"],
            "failed": False,
            **extra,
        }
        return entry

    def run_weight(
        self, method: str, weight: Weight, wing_area: float, limit_load_factor: float, lift: float
    ) -> list[dict[str, Any]]:
        """The four drops at one weight: limit, reserve, 2.25 h and the 1.5 n height."""
        h = limit_drop_height(weight.aircraft_mass, wing_area, self.g)[0]
        limit = self.drop(method, weight, "limit", h, lift)
        reserve = self.drop(method, weight, "reserve", RESERVE_FACTOR * h, 1.0, limit.get("deflection"))
        ground = self.drop(method, weight, "ground-load", GROUND_FACTOR * h, lift, limit.get("deflection"))
        target = GROUND_LOAD_FACTOR * limit_load_factor
        high = self.height_for(method, weight, lift, target, limit, ground, h)
        return [limit, reserve, ground, high]

    def height_for(
        self,
        method: str,
        weight: Weight,
        lift: float,
        target: float,
        limit: dict[str, Any],
        ground: dict[str, Any],
        h: float,
    ) -> dict[str, Any]:
        """The drop at the height that develops the target n (bisection on the height,
        to HEIGHT_TOLERANCE of it): the lowest evaluated height with n >= target. A failed
        drop on the way ends the search with its reason."""
        name = "ground-load-1.5n"
        head = {"name": name, "weight": weight.name, "liftMethod": method, "targetLoadFactor": target}

        def stopped(d: dict[str, Any]) -> dict[str, Any]:
            return dict(d, **head, reason=f"the search for the 1.5 n height stopped: {d['reason']}")

        known = sorted([(limit["dropHeight"], limit), (ground["dropHeight"], ground)], key=lambda p: p[0])
        lo, hi = 0.0, None
        for height, d in known:
            if d["failed"]:
                return stopped(d)
            if d["inertiaLoadFactor"] >= target:
                hi = (height, d)
                break
            lo = height
        highest = ground
        while hi is None:
            height = 2.0 * lo
            if height > HIGHEST * h * (1.0 + 1e-12):
                hits = (("snaps through", highest["snapThrough"]), ("bottoms", highest["bottomed"]))
                what = " and ".join(w for w, hit in hits if hit)
                n = highest["inertiaLoadFactor"]
                return dict(
                    head,
                    **NO_FIGURES,
                    dropHeight=None,
                    sinkSpeed=None,
                    liftFactor=lift,
                    failed=False,
                    highestDropHeight=lo,
                    highestLoadFactor=n,
                    reason=f"n stays below {target:.3g} up to {lo:.3f} m ({lo / h:.3g} h, n = {n:.2f}"
                    + (f"; the gear {what})" if what else ")"),
                )
            highest = self.drop(method, weight, name, height, lift, highest.get("deflection"))
            if highest["failed"]:
                return stopped(highest)
            if highest["inertiaLoadFactor"] >= target:
                hi = (height, highest)
            else:
                lo = height
        bisections = 0
        while hi[0] - lo > HEIGHT_TOLERANCE * hi[0]:
            mid = 0.5 * (lo + hi[0])
            d = self.drop(method, weight, name, mid, lift, hi[1].get("deflection"))
            bisections += 1
            if d["failed"]:
                return stopped(d)
            if d["inertiaLoadFactor"] >= target:
                hi = (mid, d)
            else:
                lo = mid
        return dict(hi[1], **head, heightBracket=[lo, hi[0]], bisections=bisections)


def parse_set(text: str, session: Session) -> tuple[str, float | int | bool]:
    """'component.variable=VALUE' -> (name, value) for a parameter of the rig's or the
    gear's modelDescription: a number, true/false for a Boolean, an Enumeration's
    item by number or by name."""
    name, sep, value = text.partition("=")
    name, value = name.strip(), value.strip()
    if not sep or not value:
        raise InputError(f"--set {text}: expected component.variable=VALUE, e.g. gear.c_d=1500")
    if name in OWN:
        raise InputError(f"--set {name}: the drops set it themselves ({OWN[name]})")
    component, _, variable = name.partition(".")
    md: Any = {"rig": session.rig_md, "gear": session.gear_md}.get(component)
    types = {"rig": session.rig_parameters, "gear": session.gear_parameters}.get(component, {})
    if variable not in types:
        known = [f"rig.{n}" for n in session.rig_parameters] + [f"gear.{n}" for n in session.gear_parameters]
        raise InputError(f"--set {name}: unknown variable; known: {', '.join(k for k in known if k not in OWN)}")
    kind = types[variable]
    if kind == "Boolean":
        if value.lower() not in ("true", "false"):
            raise InputError(f"--set {name}={value}: expected true or false")
        return name, value.lower() == "true"
    if kind == "Enumeration":
        var = next(v for v in md.modelVariables if v.name == variable)
        items = {item.name: int(item.value) for item in var.declaredType.items}
        if value in items:
            return name, items[value]
        if value.lstrip("+-").isdigit() and int(value) in items.values():
            return name, int(value)
        choices = ", ".join(f"{n} ({v})" for n, v in items.items())
        raise InputError(f"--set {name}={value}: expected one of {choices}")
    if kind == "Integer":
        if not value.lstrip("+-").isdigit():
            raise InputError(f"--set {name}={value}: not an integer")
        return name, int(value)
    if kind != "Real":
        raise InputError(f"--set {name}: a {kind} parameter cannot be set here")
    try:
        number = float(value)
    except ValueError:
        raise InputError(f"--set {name}={value}: not a number") from None
    if not math.isfinite(number):
        raise InputError(f"--set {name}={value}: not a finite number")
    return name, number


def start(md: Any, name: str, default: float | None = None, component: str = "rig") -> float:
    """A variable's start value in a modelDescription (default if it has none)."""
    for v in md.modelVariables:
        if v.name == name and v.start is not None:
            return float(v.start)
    if default is None:
        raise InputError(f"the {component} FMU has no {name} with a start value: the drops need it")
    return default


def verdict_of(drop: dict[str, Any], limit_load_factor: float) -> tuple[bool | None, str]:
    """(pass, reason) of one drop: None for the reported-only ground-load drops; a failed
    landing fails the limit and reserve drops."""
    if drop["name"] not in ("limit", "reserve"):
        return None, drop.get("reason", "")
    if drop["failed"]:
        return False, drop["reason"]
    reasons = []
    if drop["name"] == "limit":
        n = drop["inertiaLoadFactor"]
        if n > limit_load_factor:
            reasons.append(f"inertia load factor {n:.2f} exceeds the limit load factor {limit_load_factor:g}")
        if drop["snapThrough"]:
            reasons.append("the gear snaps through past its peak")
        if drop["bottomed"]:
            reasons.append("the gear bottoms")
    elif drop["snapThrough"]:
        reasons.append("the gear snaps through: it collapses in the reserve-energy drop")
    return not reasons, "; ".join(reasons)


# The unit of every number the JSON holds, by key (memberLoads' from the gear FMU).
UNITS = {
    "mass": "kg",
    "wingArea": "m2",
    "limitLoadFactor": "1",
    "lift": "1",
    "g": "m/s2",
    "wingLoading": "Pa",
    "wingLoadingPsf": "lb/ft2",
    "limitDropHeightRuleInches": "in",
    "stepSize": "s",
    "largestStep": "s",
    "wheelMass": "kg",
    "aircraftMass": "kg",
    "unitMass": "kg",
    "unitWeight": "N",
    "unitShare": "1",
    "carriageMass": "kg",
    "limitDropHeight": "m",
    "capacity": "N",
    "strokeAtCapacity": "m",
    "travel": "m",
    "energyAtCapacity": "J",
    "frozenForce": "N",
    "landings": "1",
    "dropHeight": "m",
    "sinkSpeed": "m/s",
    "liftFactor": "1",
    "rigLiftFactor": "1",
    "droppedMass": "kg",
    "maxStroke": "m",
    "peakForce": "N",
    "peakTyreForce": "N",
    "maxDescent": "m",
    "inertiaLoadFactor": "1",
    "groundLoadFactor": "1",
    "absorbedEnergy": "J",
    "efficiency": "1",
    "strokeMarginToCapacity": "m",
    "strokeMarginToTravel": "m",
    "energyMargin": "J",
    "peakStopForce": "N",
    "liftOffSpeed": "m/s",
    "bounceHeight": "m",
    "duration": "s",
    "effectiveWeight": "N",
    "effectiveMass": "kg",
    "deflection": "m",
    "iterations": "1",
    "dropLoadFactor": "1",
    "targetLoadFactor": "1",
    "heightBracket": "m",
    "bisections": "1",
    "highestDropHeight": "m",
    "highestLoadFactor": "1",
}


def units(session: Session) -> dict[str, str]:
    """key -> unit of the JSON's numbers, with the gear FMU's member loads."""
    out = dict(UNITS)
    for v in session.gear_md.modelVariables:
        if v.name in MEMBER_LOADS:
            out[f"memberLoads.{v.name}"] = v.unit or "1"
    return out


def fmu_identity(path: str | Path, md: Any) -> dict[str, Any]:
    """What identifies an FMU a run used: its file's SHA-256, its GUID, version and tool."""
    import hashlib

    from ..fmus import REPO

    path = Path(path).resolve()
    return {
        "file": str(path.relative_to(REPO)) if REPO and path.is_relative_to(REPO) else str(path),
        "sha256": hashlib.sha256(Path(path).read_bytes()).hexdigest(),
        "modelName": md.modelName,
        "guid": md.guid,
        "version": md.version,
        "generationTool": md.generationTool,
    }


def product_version(repo: str | Path | None) -> str | None:
    """The workspace version of the project's Cargo.toml; installed from a wheel (repo None),
    the package's version, which is that of the Cargo.toml it was built from."""
    import tomllib

    if repo is None:
        from .. import __version__

        return __version__
    try:
        cargo = tomllib.loads((Path(repo) / "Cargo.toml").read_text())
    except (OSError, tomllib.TOMLDecodeError):
        return None
    return cargo.get("workspace", {}).get("package", {}).get("version") or cargo.get("package", {}).get("version")


def split_sets(sets: Mapping[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """{"rig.x": v, "gear.y": w} -> (rig, gear) parameter dicts."""
    rig = {k.split(".", 1)[1]: v for k, v in sets.items() if k.startswith("rig.")}
    gear = {k.split(".", 1)[1]: v for k, v in sets.items() if k.startswith("gear.")}
    return rig, gear


def run(
    session: Session,
    weights: Sequence[Weight],
    wing_area: float,
    limit_load_factor: float,
    lift: float = MAX_LIFT,
    sets: Mapping[str, Any] | None = None,
    method: str = "mechanical",
    step_size: float = STEP,
    base: Mapping[str, Any] | None = None,
    trace: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """Every drop at every weight and the verdict, as the JSON of scripts/certify.

    weights: [Weight] (landing first; a take-off weight equal to it is not run
    again but listed). sets: {"rig.x": value, "gear.y": value} (--set), over
    base (an SSP's bindings). trace: what the JSON records of the run
    (commandLine, ssp, ...)."""
    check_inputs(wing_area, limit_load_factor, lift, method)
    sets = dict(sets or {})
    rig, gear = split_sets({**(base or {}), **sets})
    if rig.get("wheelMass", 0.0) > 0.0 and "strutOnly" not in gear:
        gear["strutOnly"] = True  # a wheel runs the gear as its strut, as DropTestTwoMass.ssp pairs them
    g = float(rig.get("g", start(session.rig_md, "g")))
    m2 = float(rig.get("wheelMass", start(session.rig_md, "wheelMass", 0.0)))
    for weight in weights:
        if not weight.unit_mass > m2:
            raise InputError(
                f"the unit's share at the {weight.name} weight, {weight.unit_mass:.4g} kg, is not above "
                f"the wheel's rig.wheelMass = {m2:g} kg: nothing is left for the carriage"
            )
    drops = Drops(session, rig, gear, step_size)
    for weight in weights:  # the step rule, before any drop
        drops.check(weight.unit_mass - m2)
    results, entries = {}, []
    for weight in weights:
        key = (weight.aircraft_mass, weight.unit_mass)
        if key not in results:
            results[key] = drops.run_weight(method, weight, wing_area, limit_load_factor, lift)
        for d in results[key]:
            entry = dict(d, weight=weight.name)
            entry["pass"], entry["reason"] = verdict_of(entry, limit_load_factor)
            entries.append(entry)
    verdict = "pass" if all(d["pass"] is not False for d in entries) else "fail"
    landing = weights[0]
    h, wing_loading, h_in = limit_drop_height(landing.aircraft_mass, wing_area, g)
    from ..fmus import REPO

    return {
        "verdict": verdict,
        "ruleBasis": RULE_BASIS,
        "productVersion": product_version(REPO),
        **(trace or {}),
        "fmus": {
            "rig": fmu_identity(session.rig_fmu, session.rig_md),
            "gear": fmu_identity(session.gear_fmu, session.gear_md),
        },
        "inputs": {
            "mass": landing.unit_mass,
            "wingArea": wing_area,
            "limitLoadFactor": limit_load_factor,
            "lift": lift,
            "liftMethod": method,
            "g": g,
            "wingLoading": landing.aircraft_mass * g / wing_area,
            "wingLoadingPsf": wing_loading,
            "limitDropHeightRuleInches": h_in,
            "dropHeightClamped": clamped(h_in),
            "set": sets,
            "base": dict(base or {}),
            "stepSize": step_size,
            "largestStep": min(drops.largest_step(w.unit_mass - m2)[0] for w in weights),
            "twoMass": drops.m2 > 0.0,
            "wheelMass": drops.m2,
        },
        "weights": [weight_entry(w, wing_area, g, drops.m2) for w in weights],
        "gear": dict(drops.limits),
        "landings": drops.landings,
        "units": units(session),
        "drops": entries,
    }


def clamped(h_in: float) -> str | bool:
    """False, or which bound of 23.725(a) the rule's height was clamped to."""
    if h_in < H_MIN_IN:
        return f"floor: {h_in:.2f} in is raised to the {H_MIN_IN} in the rule asks at least"
    if h_in > H_MAX_IN:
        return f"ceiling: {h_in:.2f} in is lowered to the {H_MAX_IN} in the rule needs at most"
    return False


def weight_entry(weight: Weight, wing_area: float, g: float, m2: float) -> dict[str, Any]:
    h, wing_loading, h_in = limit_drop_height(weight.aircraft_mass, wing_area, g)
    return {
        "name": weight.name,
        "aircraftMass": weight.aircraft_mass,
        "unitMass": weight.unit_mass,
        "unitWeight": weight.unit_mass * g,
        "unitShare": weight.unit_mass / weight.aircraft_mass,
        "shareBasis": weight.basis,
        "carriageMass": weight.unit_mass - m2,
        "wingLoading": weight.aircraft_mass * g / wing_area,
        "wingLoadingPsf": wing_loading,
        "limitDropHeightRuleInches": h_in,
        "limitDropHeight": h,
        "dropHeightClamped": clamped(h_in),
    }


# How the printed table and the JSON read a member load's peak.
PEAK_SIGN = (
    "the peak over each drop is the value of the largest magnitude, with its sign (axial forces and "
    "springForce tension positive, so a link in compression peaks negative; pin forces are magnitudes)"
)


def member_table(result: dict[str, Any]) -> str | None:
    """The printed table of the member loads: one row per drop that has them, each the
    peak over the drop (PEAK_SIGN), the units from the gear FMU; None without any."""
    drops = [d for d in result["drops"] if d.get("memberLoads")]
    if not drops:
        return None
    names = [n for n in MEMBER_LOADS if n in drops[0]["memberLoads"]]
    heads = [f"{n} ({result['units'][f'memberLoads.{n}']})" for n in names]
    lines = [f"member loads: {PEAK_SIGN}", f"{'weight':<8} {'drop':<16} " + " ".join(f"{h:>{len(h)}}" for h in heads)]
    for d in drops:
        cells = [f"{d['memberLoads'][n]:>{len(h)}.1f}" for n, h in zip(names, heads)]
        lines.append(f"{d['weight']:<8} {d['name']:<16} " + " ".join(cells))
    return "\n".join(lines)


def _cell(value: float | None, fmt: str, scale: float = 1.0) -> str:
    return "-" if value is None else format(value * scale, fmt)


def table(result: dict[str, Any]) -> str:
    """The printed table: one row per drop, a line per clamped drop height."""
    lines = [
        f"{'weight':<8} {'drop':<16} {'h (m)':>7} {'v0 (m/s)':>8} {'lift':>5} {'stroke (mm)':>11} "
        f"{'F_max (N)':>9} {'n':>6} {'F_t/W_g':>7} {'eff':>5} {'bounce (mm)':>11}  result"
    ]
    for d in result["drops"]:
        outcome = "reported" if d["pass"] is None else ("pass" if d["pass"] else "FAIL")
        if d.get("dropHeight") is None or d["failed"]:
            h = "-" if d.get("dropHeight") is None else f"{d['dropHeight']:.3f}"
            lines.append(f"{d['weight']:<8} {d['name']:<16} {h:>7}  {outcome}: {d['reason']}")
            continue
        if d["pass"] is False:
            outcome += f": {d['reason']}"
        limits = [w for w, hit in (("snaps through", d["snapThrough"]), ("bottoms", d["bottomed"])) if hit]
        if limits:
            outcome += f" ({' and '.join(limits)}"
            outcome += f", stop force {d['peakStopForce']:.0f} N)" if d["bottomed"] else ")"
        lines.append(
            f"{d['weight']:<8} {d['name']:<16} {d['dropHeight']:>7.3f} {d['sinkSpeed']:>8.3f} {d['liftFactor']:>5.3f} "
            f"{d['maxStroke'] * 1e3:>11.2f} {d['peakForce']:>9.1f} {d['inertiaLoadFactor']:>6.2f} "
            f"{d['groundLoadFactor']:>7.2f} {_cell(d['efficiency'], '.3f'):>5} "
            f"{_cell(d['bounceHeight'], '.1f', 1e3):>11}  {outcome}"
        )
    for w in result["weights"]:
        if w["dropHeightClamped"]:
            lines.append(f"{w['name']} weight: the limit drop height is clamped at the rule's {w['dropHeightClamped']}")
    inputs = result["inputs"]
    lines.append(f"basis: {result['ruleBasis']}")
    lines.append(
        f"verdict: {result['verdict']} (limit load factor {inputs['limitLoadFactor']:g}, "
        f"lift {inputs['lift']:g} {inputs['liftMethod']})"
    )
    return "\n".join(lines)
