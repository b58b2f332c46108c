"""The landing: JSBSim steps the airframe, the compiled gear units (fourbar._engine.Units:
a FourBarLandingGearStroke and a LandingWheel FMU per BOGEY contact) give the total force
and moment, passed back through the aircraft's external reactions. Per JSBSim step: nine
property reads, one engine call, six property writes, fdm.run().

Initial conditions (FAR/CS 23.479-23.485): `level` in the ground attitude (tricycle: every
unit touching together; tail wheel: a level attitude, pitch 0), `tail-down` (tricycle: the
largest pitch at which only the main units touch, one degree of margin, at most 15 deg;
tail wheel: the ground attitude, tail and mains together), `one-wheel` (level, rolled 3 deg:
one main unit first), `rest` (the ground attitude on flat ground, at rest). Sink speed
4.4 (W/S)^(1/4) ft/s within 7-10 ft/s (23.473(d)) and the airspeed at which the wing's lift
equals the weight in that attitude (23.473(b))."""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .. import _engine, fmus
from . import aircraft as ac
from .aircraft import METRE_PER_FOOT, NEWTON_PER_POUND, LandingError

CONDITIONS = ("level", "tail-down", "one-wheel", "rest")
ONE_WHEEL_ROLL_DEG = 3.0
TAIL_DOWN_MARGIN_DEG = 1.0
TAIL_DOWN_MAX_DEG = 15.0
PASCAL_PER_PSF = 47.880259
READS = (
    "position/h-agl-ft",
    "attitude/phi-rad",
    "attitude/theta-rad",
    "velocities/u-fps",
    "velocities/v-fps",
    "velocities/w-fps",
    "velocities/p-rad_sec",
    "velocities/q-rad_sec",
    "velocities/r-rad_sec",
)
WRITES = tuple(f"external_reactions/{ac.FORCE_NAME}/{a}" for a in "xyz") + tuple(
    f"external_reactions/{ac.MOMENT_NAME}/{a}" for a in "lmn"
)
AIRFRAME = {
    "forceZ": "forces/fbz-total-lbs",
    "pitch": "attitude/theta-deg",
    "roll": "attitude/phi-deg",
    "heading": "attitude/psi-deg",
    "pitchRate": "velocities/q-rad_sec",
    "rollRate": "velocities/p-rad_sec",
    "yawRate": "velocities/r-rad_sec",
    "height": "position/h-agl-ft",
    "sinkSpeed": "velocities/v-down-fps",
    "groundSpeed": "velocities/vg-fps",
}


def repo_fmu(name: str) -> Path:
    """The packaged FMU NAME.fmu (fourbar.fmus: the wheel's data folder or the checkout's target/)."""
    try:
        return fmus.fmu(name)
    except FileNotFoundError as e:
        raise LandingError(str(e)) from None


def repo_ssp(name: str) -> Path:
    """The packaged SSP NAME.ssp, found like [repo_fmu]."""
    try:
        return fmus.ssp(name)
    except FileNotFoundError as e:
        raise LandingError(str(e)) from None


@dataclass
class Setup:
    """What a landing needs besides the aircraft."""

    condition: str | None = "level"
    sink_speed: float | None = None
    airspeed: float | None = None
    pitch_deg: float | None = None
    roll_deg: float | None = None
    stop_time: float = 0.5
    step: float | None = None
    # unit name -> ("gear"|"wheel", parameter) -> value
    overrides: dict[str, dict[tuple[str, str], float]] = field(default_factory=dict)
    record_every: float = 1e-3
    # kg, the all-up mass at touchdown (None: the aircraft file's); the units stay sized for
    # the file's own mass
    mass: float | None = None
    # False: a planet that does not rotate (the symmetric landing's check)
    earth_rotation: bool = True


@dataclass
class Landing:
    aircraft: str
    weight: float
    mass: float
    wing_area: float
    units: list[str]
    main: list[str]
    nose: list[str]
    tail_wheel: bool
    parameters: dict[str, dict[str, dict[str, float]]]
    capacities: dict[str, float]
    static_loads: dict[str, float]
    condition: str | None
    sink_speed: float
    airspeed: float
    pitch_deg: float
    roll_deg: float
    step: float
    stop_time: float
    # unit -> per-step trace (time in "time"); airframe rows every record_every.
    trace: dict[str, Any]
    airframe: dict[str, list[float]]
    structure_hits: list[tuple[str, float]]
    warnings: list[tuple[str, str]]
    support: float
    # the centre of gravity's height at touchdown, m
    height: float
    # why the landing ended before the stop time (None: it ran to it)
    stopped: str | None = None


def design_sink_speed(weight_n: float, wing_area_m2: float) -> float:
    """23.473(d): 4.4 (W/S)^(1/4) ft/s, W/S in lb/ft2, at least 7 and at most 10 ft/s; m/s."""
    ws = weight_n / wing_area_m2 / PASCAL_PER_PSF
    return min(max(4.4 * ws**0.25, 7.0), 10.0) * METRE_PER_FOOT


def step_rule(static_loads: dict[str, float], params: dict[str, dict[str, dict[str, float]]], sink: float) -> float:
    """The step each aircraft needs: the bottoming stop resolved (omega h <= 0.05 with omega =
    sqrt(k_stop/m_i), m_i the unit's static share of the mass) and the spin-up in at least 20
    steps (I_w v / (r_w^2 mu_max F), at a load of 2 g), whichever is shorter; 1e-3 s at most."""
    h = 1e-3
    for name, load in static_loads.items():
        m_i = load / ac.STANDARD_GRAVITY
        k_stop = params[name]["gear"].get("k_stop", 1e7)
        h = min(h, 0.05 / math.sqrt(k_stop / m_i))
        w = params[name]["wheel"]
        spin_up = w["inertia"] * 30.0 / (w["rollingRadius"] ** 2 * w.get("frictionMax", 0.8) * 2.0 * load)
        h = min(h, spin_up / 20.0)
    # a whole number of steps per millisecond, for the record
    return 1e-3 / math.ceil(1e-3 / h - 1e-9)


def _attitude(condition: str | None, lay: ac.Layout, setup: Setup) -> tuple[float, float]:
    """(pitch, roll) in rad."""
    if condition in ("level", "one-wheel", "rest"):
        pitch = 0.0 if (lay.tail_wheel and condition != "rest") else lay.ground_pitch
        roll = math.radians(ONE_WHEEL_ROLL_DEG) if condition == "one-wheel" else 0.0
    elif condition == "tail-down":
        if lay.tail_wheel:
            pitch = lay.ground_pitch
        else:
            pitch = math.radians(TAIL_DOWN_MAX_DEG)
        roll = 0.0
    else:
        pitch, roll = 0.0, 0.0
    if setup.pitch_deg is not None:
        pitch = math.radians(setup.pitch_deg)
    if setup.roll_deg is not None:
        roll = math.radians(setup.roll_deg)
    return pitch, roll


def _tail_clearance(lay: ac.Layout, structures: list[tuple[float, float, float]]) -> float:
    """The largest pitch (rad) at which no structure behind the mains touches while they do:
    equal depth -x sin(theta) + z cos(theta) of the point and the main unit."""
    best = math.radians(TAIL_DOWN_MAX_DEG)
    for m in (lay.locations[lay.names.index(n)] for n in lay.main):
        for p in structures:
            if p[0] < m[0]:
                best = min(best, math.atan((p[2] - m[2]) / (p[0] - m[0])))
    return best


def _depth(p: tuple[float, float, float], pitch: float, roll: float) -> float:
    st, ct = math.sin(pitch), math.cos(pitch)
    sf, cf = math.sin(roll), math.cos(roll)
    return -st * p[0] + ct * sf * p[1] + ct * cf * p[2]


@dataclass
class Prepared:
    """A landing set up and not yet run: the JSBSim instance at its initial condition, the
    units, the step and what the summary reports of the set-up."""

    plane: ac.Aircraft
    lay: ac.Layout
    fdm: Any
    units: Any
    step: float
    mass: float
    weight: float
    wing_area: float
    params: dict[str, dict[str, dict[str, float]]]
    capacities: dict[str, float]
    static_loads: dict[str, float]
    sink: float
    airspeed: float
    pitch: float
    roll: float
    height: float
    support: float


def prepare(aircraft_name: str, setup: Setup, folder: Path) -> Prepared:
    plane = ac.find(aircraft_name)
    path = ac.write_copy(plane, folder / "aircraft", earth_rotation=setup.earth_rotation)
    fdm = ac.load(path, plane.name, 1e-3)
    cg = (fdm["inertia/cg-x-in"], fdm["inertia/cg-y-in"], fdm["inertia/cg-z-in"])
    lay = ac.layout(plane, cg)
    for n in setup.overrides:
        if n not in lay.names:
            raise LandingError(
                f"--set {n}...: aircraft {plane.name} has no BOGEY contact {n!r} (its contacts: {', '.join(lay.names)})"
            )
    mass = fdm["inertia/mass-slugs"] * NEWTON_PER_POUND / METRE_PER_FOOT
    # the units are sized for the file's own mass, whatever the landing's
    sizing_loads = ac.static_loads(lay, mass * ac.STANDARD_GRAVITY, lay.ground_pitch)
    if setup.mass is not None:
        if not (setup.mass > 0.0 and math.isfinite(setup.mass)):
            raise LandingError(f"--mass {setup.mass:g}: must be a positive number of kg")
        # the difference as a point mass at the file's centre of gravity (which stays there),
        # in JSBSim's own pounds per kilogram of this file (its conversions are its own)
        added = (setup.mass - mass) * fdm["inertia/weight-lbs"] / mass
        path = ac.write_copy(plane, folder / "aircraft", earth_rotation=setup.earth_rotation, added_weight=(added, cg))
        fdm = ac.load(path, plane.name, 1e-3)
        mass = fdm["inertia/mass-slugs"] * NEWTON_PER_POUND / METRE_PER_FOOT
        cg = (fdm["inertia/cg-x-in"], fdm["inertia/cg-y-in"], fdm["inertia/cg-z-in"])
        lay = ac.layout(plane, cg)
    weight = mass * ac.STANDARD_GRAVITY
    wing_area = fdm["metrics/Sw-sqft"] * METRE_PER_FOOT**2
    params: dict[str, dict[str, dict[str, float]]] = {}
    for n in lay.names:
        gear, wheel = ac.sized_parameters(sizing_loads[n])
        for (kind, p), v in setup.overrides.get(n, {}).items():
            (gear if kind == "gear" else wheel)[p] = v
        params[n] = {"gear": gear, "wheel": wheel}
    configs = [
        (n, list(loc), sorted(params[n]["gear"].items()), sorted(params[n]["wheel"].items()))
        for n, loc in zip(lay.names, lay.locations)
    ]
    try:
        units = _engine.Units(
            str(repo_fmu("FourBarLandingGearStroke")),
            str(repo_fmu("LandingWheel")),
            str(folder / "fmus"),
            configs,
            record=True,
        )
    except RuntimeError as e:
        raise LandingError(f"the gear units cannot be set up: {e}") from None
    capacities = {n: r[0] for n, r in zip(units.names(), units.ranges())}
    for n in lay.names:
        if capacities[n] <= sizing_loads[n]:
            raise LandingError(
                f"unit {n} cannot carry its static load: {sizing_loads[n]:.1f} N is at or above "
                f"its capacity {capacities[n]:.1f} N"
            )
    condition = setup.condition
    pitch, roll = _attitude(condition, lay, setup)
    structures = [ac.body_location(c, cg) for c in plane.structures]
    if condition == "tail-down" and not lay.tail_wheel and setup.pitch_deg is None:
        pitch = min(pitch, _tail_clearance(lay, structures) - math.radians(TAIL_DOWN_MARGIN_DEG))
    at_rest = condition == "rest"
    if setup.sink_speed is not None:
        sink = setup.sink_speed
    else:
        sink = 0.0 if at_rest else design_sink_speed(weight, wing_area)
    h = setup.step or step_rule(sizing_loads, params, max(sink, 1.0))
    fdm.set_dt(h)
    # the lowest point, a unit or a structure, just touches: nothing starts below the ground
    height = max(_depth(p, pitch, roll) for p in lay.locations + structures)
    if at_rest and setup.airspeed is None:
        airspeed = 0.0
    else:
        airspeed = _airspeed(fdm, setup.airspeed, sink, pitch, roll, height, weight)
    _initial(fdm, airspeed, sink, pitch, roll, height)
    for a, v in zip("xyz", cg):
        fdm[f"external_reactions/{ac.FORCE_NAME}/location-{a}-in"] = v
    fdm[f"external_reactions/{ac.FORCE_NAME}/magnitude"] = 1.0
    fdm[f"external_reactions/{ac.MOMENT_NAME}/magnitude-lbsft"] = 1.0
    return Prepared(
        plane=plane,
        lay=lay,
        fdm=fdm,
        units=units,
        step=h,
        mass=mass,
        weight=weight,
        wing_area=wing_area,
        params=params,
        capacities=capacities,
        static_loads=sizing_loads,
        sink=sink,
        airspeed=airspeed,
        pitch=pitch,
        roll=roll,
        height=height,
        support=_support(fdm),
    )


def land(aircraft_name: str, setup: Setup, workdir: Path | None = None) -> Landing:
    with tempfile.TemporaryDirectory(prefix="fourbar-land-") as tmp:
        p = prepare(aircraft_name, setup, Path(workdir) if workdir else Path(tmp))
        airframe, hits, stopped = _run(p.fdm, p.units, p.step, setup.stop_time, setup.record_every, p.plane)
        return Landing(
            aircraft=p.plane.name,
            weight=p.weight,
            mass=p.mass,
            wing_area=p.wing_area,
            units=p.lay.names,
            main=p.lay.main,
            nose=p.lay.nose,
            tail_wheel=p.lay.tail_wheel,
            parameters=p.params,
            capacities=p.capacities,
            static_loads=p.static_loads,
            condition=setup.condition,
            sink_speed=p.sink,
            airspeed=p.airspeed,
            pitch_deg=math.degrees(p.pitch),
            roll_deg=math.degrees(p.roll),
            step=p.step,
            stop_time=setup.stop_time,
            trace=p.units.trace(),
            airframe=airframe,
            structure_hits=hits,
            warnings=p.units.warnings(),
            support=p.support,
            height=p.height,
            stopped=stopped,
        )


def _initial(fdm: Any, airspeed: float, sink: float, pitch: float, roll: float, height: float) -> None:
    fdm["ic/lat-geod-deg"] = 0.0
    fdm["ic/long-gc-deg"] = 0.0
    fdm["ic/terrain-elevation-ft"] = 0.0
    fdm["ic/h-agl-ft"] = height / METRE_PER_FOOT
    fdm["ic/psi-true-deg"] = 0.0
    fdm["ic/theta-rad"] = pitch
    fdm["ic/phi-rad"] = roll
    fdm["ic/vn-fps"] = math.sqrt(max(airspeed**2 - sink**2, 0.0)) / METRE_PER_FOOT
    fdm["ic/ve-fps"] = 0.0
    fdm["ic/vd-fps"] = sink / METRE_PER_FOOT
    fdm["ic/p-rad_sec"] = 0.0
    fdm["ic/q-rad_sec"] = 0.0
    fdm["ic/r-rad_sec"] = 0.0
    if not fdm.run_ic():
        raise LandingError("JSBSim refused the initial condition")


def _airspeed(
    fdm: Any, given: float | None, sink: float, pitch: float, roll: float, height: float, weight: float
) -> float:
    """The given airspeed, or the one at which the lift equals the weight in this attitude."""
    if given is not None:
        return given
    v = 30.0
    for _ in range(30):
        _initial(fdm, v, sink, pitch, roll, height + 10.0)
        # JSBSim keeps the lift positive in the wind axes' z
        lift = fdm["forces/fwz-aero-lbs"] * NEWTON_PER_POUND
        if lift <= 0.0:
            raise LandingError("the wing gives no lift in this attitude: give --airspeed")
        new = v * math.sqrt(weight / lift)
        if abs(new - v) < 1e-6 * v:
            return new
        v = min(new, 150.0)
    return v


def _support(fdm: Any) -> float:
    """m (g - omega_E^2 r cos^2 lat), N: the ground's support of the airframe at rest."""
    omega_e = 7.292115e-5
    m = fdm["inertia/mass-slugs"]
    g = fdm["accelerations/gravity-ft_sec2"]
    r = fdm["position/radius-to-vehicle-ft"]
    lat = fdm["position/lat-geod-rad"]
    return m * (g - omega_e**2 * r * math.cos(lat) ** 2) * NEWTON_PER_POUND


def _run(
    fdm: Any, units: Any, h: float, stop: float, every: float, plane: ac.Aircraft
) -> tuple[dict[str, list[float]], list[tuple[str, float]], str | None]:
    gets = [ac.node(fdm, p).get_double_value for p in READS]
    sets = [ac.node(fdm, p).set_double_value for p in WRITES]
    rows = {k: ac.node(fdm, p).get_double_value for k, p in AIRFRAME.items()}
    # JSBSim's own ground reactions are now the STRUCTURE contacts': a force means one touched,
    # the deepest of them by the attitude.
    struct_force = ac.node(fdm, "forces/fbz-gear-lbs").get_double_value
    cg = (fdm["inertia/cg-x-in"], fdm["inertia/cg-y-in"], fdm["inertia/cg-z-in"])
    struct_points = [(c.name, ac.body_location(c, cg)) for c in plane.structures]
    airframe: dict[str, list[float]] = {"time": []}
    for k in rows:
        airframe[k] = []
    hits: list[tuple[str, float]] = []
    steps = int(round(stop / h))
    per_record = max(1, int(round(every / h)))
    step = units.step_jsbsim
    run = fdm.run
    # unrolled: the loop's own Python cost is a large part of the per-step overhead
    g0, g1, g2, g3, g4, g5, g6, g7, g8 = gets
    s0, s1, s2, s3, s4, s5 = sets
    stopped: str | None = None
    for n in range(steps):
        try:
            fx, fy, fz, mx, my, mz = step(g0(), g1(), g2(), g3(), g4(), g5(), g6(), g7(), g8(), h)
        except RuntimeError as e:  # an FMU refused the step (e.g. a state that is not finite)
            stopped = f"the landing stopped at t = {n * h:.6g} s: {e}"
            break
        s0(fx)
        s1(fy)
        s2(fz)
        s3(mx)
        s4(my)
        s5(mz)
        run()
        if (n + 1) % per_record == 0 or n + 1 == steps:
            airframe["time"].append((n + 1) * h)
            for k, g in rows.items():
                airframe[k].append(g())
            if struct_points and struct_force() != 0.0:
                pitch, roll = math.radians(airframe["pitch"][-1]), math.radians(airframe["roll"][-1])
                name = max(struct_points, key=lambda c: _depth(c[1], pitch, roll))[0]
                if name not in (c for c, _ in hits):
                    hits.append((name, (n + 1) * h))
    # JSBSim's feet and radians to SI and degrees in the record; the load factor at the centre
    # of gravity from the total force without gravity.
    weight_lbs = fdm["inertia/weight-lbs"]
    airframe["loadFactor"] = [-f / weight_lbs for f in airframe.pop("forceZ")]
    airframe["height"] = [x * METRE_PER_FOOT for x in airframe["height"]]
    airframe["sinkSpeed"] = [x * METRE_PER_FOOT for x in airframe["sinkSpeed"]]
    airframe["groundSpeed"] = [x * METRE_PER_FOOT for x in airframe["groundSpeed"]]
    for k in ("pitchRate", "rollRate", "yawRate"):
        airframe[k] = [math.degrees(x) for x in airframe[k]]
    return airframe, hits, stopped
