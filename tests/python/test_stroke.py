"""The packaged stroke-driven FMU, target/fmu/FourBarLandingGearStroke.fmu
(from `cargo run --release`), imported with fmpy.

Independent sides: the load-driven FMU (target/fmu/FourBarLandingGear.fmu,
its own equilibrium solver) for the force, and the stroke ramp's own
geometry (where it crosses 0, strokeAtCapacity and travel) for the events.
"""

from pathlib import Path

import fmpy
import fmpy.validation
import numpy as np
import pytest
from fmpy.fmi2 import FMU2Slave

REPO = Path(__file__).resolve().parents[2]
STROKE_FMU = REPO / "target" / "fmu" / "FourBarLandingGearStroke.fmu"
LOAD_FMU = REPO / "target" / "fmu" / "FourBarLandingGear.fmu"


@pytest.fixture(scope="module", autouse=True)
def packaged_fmus():
    for path in (STROKE_FMU, LOAD_FMU):
        if not path.is_file():
            pytest.fail(f"{path} not found: run `cargo run --release` at the repository root first", pytrace=False)


FMI2_OK, FMI2_WARNING = 0, 1
FLAGS = ("contact", "snapThrough", "bottomed")
# The flags along a ramp from off the ground beyond the end of travel and back.
EPISODE = [
    (True, False, False),
    (True, True, False),
    (True, True, True),
    (True, True, False),
    (True, False, False),
    (False, False, False),
]
MESSAGES = [
    "contact begins",
    "snap-through begins",
    "bottomed begins",
    "bottomed ends",
    "snap-through ends",
    "contact ends",
]


@pytest.fixture(scope="module")
def stroke_md():
    return fmpy.read_model_description(str(STROKE_FMU))


@pytest.fixture(scope="module")
def limits(stroke_md, tmp_path_factory):
    """(strokeAtCapacity, travel, capacity) of the nominal gear, read from the FMU."""
    slave = new_slave(stroke_md, str(tmp_path_factory.mktemp("limits")), "limits")
    vr = value_references(stroke_md)
    values = slave.getReal([vr["strokeAtCapacity"], vr["travel"], vr["capacity"]])
    slave.terminate()
    slave.freeInstance()
    return tuple(values)


def value_references(md):
    return {v.name: v.valueReference for v in md.modelVariables}


def new_slave(md, unzipdir, name, start_values=None):
    """An initialized Co-Simulation instance."""
    fmpy.extract(str(STROKE_FMU), unzipdir=unzipdir)
    slave = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    vr = value_references(md)
    for key, value in (start_values or {}).items():
        if key == "forceLaw":
            slave.setInteger([vr[key]], [int(value)])
        else:
            slave.setReal([vr[key]], [float(value)])
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    return slave


def ramp_signal(top, n=3):
    """stroke: -20 mm at t = 0, `top` at t = 1 s, -20 mm at t = 2 s; strokeRate 0."""
    t = np.array([0.0, 1.0, 2.0])
    signal = np.zeros(n, dtype=[("time", np.float64), ("stroke", np.float64), ("strokeRate", np.float64)])
    signal["time"], signal["stroke"] = t, [-0.02, top, -0.02]
    return signal


def crossing_times(level, top):
    """When the ramp of ramp_signal(top) passes `level`, going up and coming down."""
    up = (level + 0.02) / (top + 0.02)
    return up, 2.0 - up


def test_validate_fmu():
    assert fmpy.validation.validate_fmu(str(STROKE_FMU)) == []


def test_model_description(stroke_md):
    assert stroke_md.coSimulation.modelIdentifier == "FourBarLandingGearStroke"
    assert stroke_md.modelExchange.modelIdentifier == "FourBarLandingGearStroke"
    assert stroke_md.numberOfEventIndicators == 4  # stroke, the peak, the travel, W (lift-off)
    assert stroke_md.numberOfContinuousStates == 0
    variables = {v.name: v for v in stroke_md.modelVariables}
    assert [v.name for v in stroke_md.modelVariables if v.causality == "input"] == ["stroke", "strokeRate"]
    for name in FLAGS:
        assert (variables[name].type, variables[name].variability) == ("Boolean", "discrete")
    assert variables["c_d"].unit == "N.s/m" and variables["damping"].unit == "N.s/m"
    assert variables["k_s"].variability == variables["c_d"].variability == "tunable"
    assert variables["k_stop"].variability == "fixed"
    # issue 19's damper: the law (an Enumeration), the orifice coefficient and the rebound factor
    law, c_q, rebound = variables["damperLaw"], variables["c_q"], variables["reboundFactor"]
    assert (law.valueReference, c_q.valueReference, rebound.valueReference) == (40, 41, 42)
    assert (law.type, law.declaredType.name, law.start) == ("Enumeration", "DamperLaw", "1")
    assert [(i.name, i.value) for i in law.declaredType.items] == [("linear", "1"), ("orifice", "2")]
    assert (law.variability, c_q.variability, rebound.variability) == ("fixed", "tunable", "tunable")
    assert (c_q.unit, c_q.min, c_q.start) == ("N.s2/m2", "0", "0")
    assert (rebound.min, rebound.max, rebound.start) == ("0", "100", "1")


@pytest.mark.parametrize("solver", ["CVode", "Euler"])
def test_model_exchange_stroke_ramp_crosses_contact_peak_and_end_of_travel_and_back(solver, limits, fmu_log):
    peak, travel, _ = limits
    top = travel + 0.02
    first = len(fmu_log.records)
    result = fmpy.simulate_fmu(
        str(STROKE_FMU),
        fmi_type="ModelExchange",
        solver=solver,
        step_size=1e-3,
        stop_time=2.0,
        output_interval=1e-3,
        start_values={"c_d": 1000.0},
        input=ramp_signal(top),
        output=["stroke", "force", "stiffness"] + list(FLAGS),
        logger=fmu_log.log,
    )
    fmu_log.reinstall()
    messages = [r[2:] for r in fmu_log.records[first:]]
    assert result["time"][-1] == pytest.approx(2.0), "the run goes on to the end: no master stops"
    flags = np.stack([result[name] for name in FLAGS], axis=1).astype(bool)
    changes = np.nonzero(np.any(flags[1:] != flags[:-1], axis=1))[0] + 1
    assert [tuple(flags[i]) for i in changes] == EPISODE
    # Each change sits where the ramp crosses its limit (CVode locates it, Euler within a step).
    tol = 1e-6 if solver == "CVode" else 2.5e-3  # fmpy's Euler sees the inputs one step late
    expected = sorted(t for level in (0.0, peak, travel) for t in crossing_times(level, top))
    np.testing.assert_allclose(result["time"][changes], expected, atol=tol)
    # One logEvents message per change; a snap-through's or bottoming's beginning (a limit)
    # logged as a warning, a touchdown (an ordinary event) and every end as fmi2OK; no other
    # warning or error.
    events = [(s, m.split(": ")[2]) for (s, c, m) in messages if c == "logEvents"]
    assert len(events) == 6, messages
    for (status, text), what, limit in zip(events, MESSAGES, [False, True, True, False, False, False]):
        assert text.startswith(what), text
        assert status == (FMI2_WARNING if limit else FMI2_OK)
    others = [(s, c, m) for (s, c, m) in messages if c != "logEvents" and s >= FMI2_WARNING]
    assert others == []
    # The force is continuous, 0 off the ground, and never negative.
    assert np.all(result["force"] >= 0.0)
    assert np.all(result["force"][result["stroke"] <= 0.0] == 0.0)


def test_model_exchange_finds_the_lift_off_where_the_damper_pulls(fmu_log):
    """At a fixed stroke of 20 mm a rebound growing faster makes W = k_s (L - L0) G + c_d G^2 xdot
    negative: CVode stops on the fourth event indicator and contact ends there, though the
    stroke stays positive; the force is 0 from then on."""

    from fourbar.droptest import balance

    c_d, x = 3000.0, 0.02
    gear = balance.Gear()
    length = gear.spring_length(x)
    g = (gear.h0 - x) / (3 * length)
    rate = -gear.k_s * (length - gear.L0) / (c_d * g)  # W = 0 here, m/s
    t_zero = (1.0 - rate) / 4.0  # strokeRate runs from 1 to -3 m/s over 1 s
    signal = np.array(
        [(0.0, x, 1.0), (1.0, x, -3.0)],
        dtype=[("time", np.float64), ("stroke", np.float64), ("strokeRate", np.float64)],
    )
    first = len(fmu_log.records)
    result = fmpy.simulate_fmu(
        str(STROKE_FMU),
        fmi_type="ModelExchange",
        solver="CVode",
        step_size=1e-3,
        stop_time=1.0,
        output_interval=1e-3,
        start_values={"c_d": c_d},
        input=signal,
        output=["force", "contact"],
        logger=fmu_log.log,
    )
    fmu_log.reinstall()
    contact = result["contact"].astype(bool)
    ends = np.nonzero(contact[:-1] & ~contact[1:])[0]
    assert len(ends) == 1 and not contact[-1]
    assert result["time"][ends[0] + 1] == pytest.approx(t_zero, abs=1e-6)
    assert np.all(result["force"][~contact] == 0.0)
    said = [m for (_, c, m) in (r[2:] for r in fmu_log.records[first:]) if c == "logEvents"]
    assert [m.split(": ")[2].split(":")[0] for m in said] == ["contact begins", "contact ends"], said


def test_co_simulation_ramp_goes_on_through_every_limit(limits, fmu_log):
    peak, travel, capacity = limits
    top = travel + 0.02
    first = len(fmu_log.records)
    result = fmpy.simulate_fmu(
        str(STROKE_FMU),
        stop_time=2.0,
        output_interval=1e-3,
        input=ramp_signal(top),
        output=["stroke", "force", "stiffness"] + list(FLAGS),
        logger=fmu_log.log,
    )
    fmu_log.reinstall()
    statuses = [r[2] for r in fmu_log.records[first:] if r[3] != "logEvents"]
    assert all(s == FMI2_OK for s in statuses), statuses
    assert len(result) == 2001
    flags = np.stack([result[name] for name in FLAGS], axis=1).astype(bool)
    # In co-simulation each row holds the outputs of its own stroke (fmpy records the outputs
    # after the step, computed from the inputs of the step's start): the flags follow the stroke.
    x = result["stroke"]
    np.testing.assert_array_equal(flags, np.stack([x > 0.0, x > peak, x > travel], axis=1))
    assert result["force"].max() > capacity, "the stop takes more than the linkage's capacity"
    on_stop = x > travel
    np.testing.assert_array_equal(result["stiffness"][on_stop], 1e7)


@pytest.mark.parametrize(
    "params",
    [{}, {"forceLaw": 2}, {"a": 0.2, "b": 0.4, "L0": 0.35}, {"a": 0.2, "b": 0.4, "L0": 0.35, "forceLaw": 2}],
    ids=["nominal", "paper-law", "b-not-1.5a", "b-not-1.5a-paper-law"],
)
def test_force_at_the_load_driven_deflection_is_the_load(params, tmp_path):
    """The issue's check through both packaged FMUs: W from 2.5 % to 97.5 % of the capacity
    into the load-driven FMU, its deflection into the stroke-driven one (strokeRate 0), the
    force back: |force / W - 1| <= 1e-9."""
    load_md = fmpy.read_model_description(str(LOAD_FMU))
    fmpy.extract(str(LOAD_FMU), unzipdir=str(tmp_path / "load"))
    load = FMU2Slave(
        guid=load_md.guid,
        unzipDirectory=str(tmp_path / "load"),
        modelIdentifier=load_md.coSimulation.modelIdentifier,
        instanceName="load",
    )
    load.instantiate()
    load.setupExperiment(startTime=0.0)
    lvr = value_references(load_md)
    for key, value in params.items():
        if key == "forceLaw":
            load.setInteger([lvr[key]], [value])
        else:
            load.setReal([lvr[key]], [value])
    load.setReal([lvr["mass"]], [0.0])
    load.enterInitializationMode()
    load.exitInitializationMode()
    capacity = load.getReal([lvr["capacity"]])[0]

    stroke_md = fmpy.read_model_description(str(STROKE_FMU))
    gear = new_slave(stroke_md, str(tmp_path / "stroke"), "stroke", params)
    svr = value_references(stroke_md)
    assert gear.getReal([svr["capacity"]])[0] == pytest.approx(capacity, rel=1e-12)

    worst, t = 0.0, 0.0
    for w in capacity * 0.025 * np.arange(1, 40):
        load.setReal([lvr["load"]], [w])
        load.doStep(t, 0.01)
        deflection = load.getReal([lvr["deflection"]])[0]
        gear.setReal([svr["stroke"]], [deflection])
        gear.doStep(t, 0.01)
        t += 0.01
        force = gear.getReal([svr["force"]])[0]
        worst = max(worst, abs(force / w - 1.0))
    for slave in (load, gear):
        slave.terminate()
        slave.freeInstance()
    assert worst <= 1e-9, f"|force/W - 1| = {worst:.3g}"


def test_stiffness_is_the_directional_derivative_of_the_force(stroke_md, tmp_path):
    gear = new_slave(stroke_md, str(tmp_path), "jacobian", {"c_d": 2000.0})
    vr = value_references(stroke_md)
    for x, rate in [(0.05, 0.5), (0.3, -0.2), (0.6, 1.0)]:
        gear.setReal([vr["stroke"], vr["strokeRate"]], [x, rate])
        stiffness, damping = gear.getReal([vr["stiffness"], vr["damping"]])
        d_dx = gear.getDirectionalDerivative([vr["force"]], [vr["stroke"]], [1.0])[0]
        d_dv = gear.getDirectionalDerivative([vr["force"]], [vr["strokeRate"]], [1.0])[0]
        assert d_dx == pytest.approx(stiffness, rel=1e-12)
        assert d_dv == pytest.approx(damping, rel=1e-12, abs=1e-12)
    gear.terminate()
    gear.freeInstance()
