"""The certification drop tests of 14 CFR 23.723-23.727 before amendment 23-64
and CS-23 up to amendment 4 (which later CS-23 amendments accept as a means of
compliance), run through the FMUs with the reference master (cosim.Session);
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

import math
from dataclasses import dataclass

from . import metrics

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


class InputError(ValueError):
    """A bad option: its message is the one line the user reads."""


@dataclass(frozen=True)
class Weight:
    """One design weight: the aeroplane's mass and the unit's share of it, kg."""

    name: str  # "landing" or "take-off"
    aircraft_mass: float
    unit_mass: float
    basis: str


def limit_drop_height(aircraft_mass, wing_area, g=DEFAULT_G):
    """(h in m, W/S in lb/ft^2, h before the clamp in inches) of 23.725, W/S the aeroplane's."""
    wing_loading = aircraft_mass * g / wing_area / PA_PER_PSF
    h_in = 3.6 * math.sqrt(wing_loading)
    return min(max(h_in, H_MIN_IN), H_MAX_IN) * M_PER_IN, wing_loading, h_in


def check_inputs(wing_area, limit_load_factor, lift, method="mechanical"):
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

    def __init__(self, session, rig, gear, step_size=STEP):
        self.session, self.rig, self.gear, self.step = session, dict(rig), dict(gear), step_size
        self.g = float(rig.get("g", start(session.rig_md, "g")))
        self.m2 = float(rig.get("wheelMass", start(session.rig_md, "wheelMass", 0.0)))
        self.members = [n for n in metrics.MEMBER_LOADS if n in _gear_outputs(session)]
        self.landings = 0
        x_cap, travel = self._gear_limits()
        # the static work to the capacity (the spring's energy there under the exact law)
        n = 400
        strokes = [x_cap * i / n for i in range(n + 1)]
        forces = session.static_force([*strokes, travel], gear=self.gear)
        simpson = forces[0] + forces[n] + sum((4 if i % 2 else 2) * forces[i] for i in range(1, n))
        self.limits["energyAtCapacity"] = float(simpson * x_cap / (3 * n))
        self.limits["frozenForce"] = float(forces[-1])

    def _gear_limits(self):
        from .cosim import LIMITS, _Slave

        slave = _Slave(self.session.gear_dir, self.session.gear_md, "limits", self.session.log, self.gear)
        try:
            self.limits = dict(zip(LIMITS, slave.get_real(list(LIMITS))))
        finally:
            slave.free()
        return self.limits["strokeAtCapacity"], self.limits["travel"]

    def land(self, drop_mass, height, rig_lift):
        """One drop of drop_mass kg (carriage and wheel) from height h, touching down at
        sqrt(2 g h) with the rig's lift factor from touchdown: (landing, end of its first rebound)."""
        m1 = drop_mass - self.m2
        if not m1 > 0.0:
            raise InputError(
                f"the dropped mass {drop_mass:.4g} kg is not above the wheel's rig.wheelMass = {self.m2:g} kg"
            )
        rig = {**self.rig, "mass": m1, "sinkSpeed": math.sqrt(2.0 * self.g * height), "dropHeight": 0.0}
        rig["liftFactor"] = rig_lift

        def over(landing):
            return metrics.first_rebound_end(landing) is not None

        landing = self.session.land(
            self.step, LONGEST_RUN, until=over, gear_outputs=self.members, rig=rig, gear=self.gear
        )
        self.landings += 1
        end = metrics.first_rebound_end(landing)
        return landing, len(landing.t) - 1 if end is None else end

    def mechanical(self, unit_weight, height, lift):
        """The drop with the lift device carrying lift * W_g on the carriage."""
        landing, end = self.land(unit_weight / self.g, height, lift)
        figures = metrics.drop_figures(landing, end, self.limits["frozenForce"])
        figures["inertiaLoadFactor"] = figures.pop("peakInertiaLoadFactor")
        return landing, end, figures, {"droppedMass": unit_weight / self.g}

    def effective_weight(self, unit_weight, height, lift, d=None):
        """The free drop of the effective weight We = W_g [h + (1 - L) d]/(h + d), d
        iterated from d (or 0: We = W_g) until the drop's own d agrees to CONVERGENCE."""
        d = 0.0 if d is None else d
        iterations, converged = 0, False
        while not converged:
            if iterations == MAX_ITERATIONS:
                raise RuntimeError(f"the effective weight's d did not converge in {MAX_ITERATIONS} drops ({d:.6g} m)")
            we = unit_weight * (height + (1.0 - lift) * d) / (height + d)
            landing, end = self.land(we / self.g, height, 0.0)
            iterations += 1
            figures = metrics.drop_figures(landing, end, self.limits["frozenForce"])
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
        return landing, end, figures, extra

    def drop(self, method, weight, name, height, lift, d=None):
        """One drop's JSON entry (without its verdict)."""
        unit_weight = weight.unit_mass * self.g
        if method == "mechanical":
            landing, end, figures, extra = self.mechanical(unit_weight, height, lift)
            rig_lift = lift
        else:
            landing, end, figures, extra = self.effective_weight(unit_weight, height, lift, d)
            rig_lift = 0.0
        speed, bounce = metrics.rebound(landing, end, self.g * (1.0 - rig_lift))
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
            "duration": float(landing.t[end]),
            **extra,
        }
        return entry

    def run_weight(self, method, weight, wing_area, limit_load_factor, lift):
        """The four drops at one weight: limit, reserve, 2.25 h and the 1.5 n height."""
        h = limit_drop_height(weight.aircraft_mass, wing_area, self.g)[0]
        limit = self.drop(method, weight, "limit", h, lift)
        reserve = self.drop(method, weight, "reserve", RESERVE_FACTOR * h, 1.0, limit.get("deflection"))
        ground = self.drop(method, weight, "ground-load", GROUND_FACTOR * h, lift, limit.get("deflection"))
        target = GROUND_LOAD_FACTOR * limit_load_factor
        high = self.height_for(method, weight, lift, target, limit, ground, h)
        return [limit, reserve, ground, high]

    def height_for(self, method, weight, lift, target, limit, ground, h):
        """The drop at the height that develops the target n (bisection on the height,
        to HEIGHT_TOLERANCE of it): the lowest evaluated height with n >= target."""
        name = "ground-load-1.5n"
        known = sorted([(limit["dropHeight"], limit), (ground["dropHeight"], ground)], key=lambda p: p[0])
        lo, hi = 0.0, None
        for height, d in known:
            if d["inertiaLoadFactor"] >= target:
                hi = (height, d)
                break
            lo = height
        highest = ground
        while hi is None:
            height = 2.0 * lo
            if height > HIGHEST * h * (1.0 + 1e-12):
                what = [
                    w for w, hit in (("snaps through", highest["snapThrough"]), ("bottoms", highest["bottomed"])) if hit
                ]
                return {
                    "name": name,
                    "weight": weight.name,
                    "liftMethod": method,
                    "targetLoadFactor": target,
                    "dropHeight": None,
                    "highestDropHeight": lo,
                    "highestLoadFactor": highest["inertiaLoadFactor"],
                    "reason": f"n stays below {target:.3g} up to {lo:.3f} m ({lo / h:.3g} h, n = "
                    f"{highest['inertiaLoadFactor']:.2f}{'; the gear ' + ' and '.join(what) if what else ''})",
                }
            highest = self.drop(method, weight, name, height, lift, highest.get("deflection"))
            if highest["inertiaLoadFactor"] >= target:
                hi = (height, highest)
            else:
                lo = height
        bisections = 0
        while hi[0] - lo > HEIGHT_TOLERANCE * hi[0]:
            mid = 0.5 * (lo + hi[0])
            d = self.drop(method, weight, name, mid, lift, hi[1].get("deflection"))
            bisections += 1
            if d["inertiaLoadFactor"] >= target:
                hi = (mid, d)
            else:
                lo = mid
        entry = dict(hi[1], name=name)
        entry.update(targetLoadFactor=target, heightBracket=[lo, hi[0]], bisections=bisections)
        return entry


def parse_set(text, session):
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
    md = {"rig": session.rig_md, "gear": session.gear_md}.get(component)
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


def start(md, name, default=None):
    """A variable's start value in a modelDescription (default if it has none)."""
    for v in md.modelVariables:
        if v.name == name and v.start is not None:
            return float(v.start)
    if default is None:
        raise InputError(f"the rig has no {name} with a start value")
    return default


def _gear_outputs(session):
    from .cosim import outputs

    return outputs(session.gear_md)


def verdict_of(drop, limit_load_factor):
    """(pass, reason) of one drop: None for the reported-only ground-load drops."""
    reasons = []
    if drop["name"] == "limit":
        n = drop["inertiaLoadFactor"]
        if n > limit_load_factor:
            reasons.append(f"inertia load factor {n:.2f} exceeds the limit load factor {limit_load_factor:g}")
        if drop["snapThrough"]:
            reasons.append("the gear snaps through past its peak")
        if drop["bottomed"]:
            reasons.append("the gear bottoms")
    elif drop["name"] == "reserve":
        if drop["snapThrough"]:
            reasons.append("the gear snaps through: it collapses in the reserve-energy drop")
    else:
        return None, drop.get("reason", "")
    return not reasons, "; ".join(reasons)


def run(
    session,
    weights,
    wing_area,
    limit_load_factor,
    lift=MAX_LIFT,
    sets=None,
    method="mechanical",
    step_size=STEP,
):
    """Every drop at every weight and the verdict, as the JSON of scripts/certify.

    weights: [Weight] (landing first; a take-off weight equal to it is not run
    again but listed). sets: {"rig.x": value, "gear.y": value}."""
    check_inputs(wing_area, limit_load_factor, lift, method)
    sets = dict(sets or {})
    rig = {k.split(".", 1)[1]: v for k, v in sets.items() if k.startswith("rig.")}
    gear = {k.split(".", 1)[1]: v for k, v in sets.items() if k.startswith("gear.")}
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
    return {
        "verdict": verdict,
        "ruleBasis": RULE_BASIS,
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
            "set": sets,
            "stepSize": step_size,
            "twoMass": drops.m2 > 0.0,
            "wheelMass": drops.m2,
        },
        "weights": [weight_entry(w, wing_area, g, drops.m2) for w in weights],
        "gear": dict(drops.limits),
        "landings": drops.landings,
        "drops": entries,
    }


def weight_entry(weight, wing_area, g, m2):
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
    }


def _cell(value, fmt, scale=1.0):
    return "-" if value is None else format(value * scale, fmt)


def table(result):
    """The printed table: one row per drop."""
    lines = [
        f"{'weight':<8} {'drop':<16} {'h (m)':>7} {'v0 (m/s)':>8} {'lift':>5} {'stroke (mm)':>11} "
        f"{'F_max (N)':>9} {'n':>6} {'F_t/W_g':>7} {'eff':>5} {'bounce (mm)':>11}  result"
    ]
    for d in result["drops"]:
        if d.get("dropHeight") is None:
            lines.append(f"{d['weight']:<8} {d['name']:<16} {'-':>7}  reported: {d['reason']}")
            continue
        outcome = "reported" if d["pass"] is None else ("pass" if d["pass"] else f"FAIL: {d['reason']}")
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
    inputs = result["inputs"]
    lines.append(
        f"verdict: {result['verdict']} (limit load factor {inputs['limitLoadFactor']:g}, "
        f"lift {inputs['lift']:g} {inputs['liftMethod']})"
    )
    return "\n".join(lines)
