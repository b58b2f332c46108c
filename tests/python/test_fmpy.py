"""The packaged FourBarLandingGear FMU imported with fmpy.

Every expected number comes from the reference binary (the Rust model core's
cold-solved equilibrium for a total load W), never from the FMU itself.
"""

import fmpy
import fmpy.validation
import numpy as np
import pytest
from conftest import (
    OUTPUTS,
    REAL_OUTPUTS,
    RTOL,
    assert_matches_reference,
    reference_params,
)
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

FMI2_WARNING, FMI2_ERROR = 1, 3
G, MASS = 9.81, 40.0  # start values of g and mass
NOMINAL_LAW1_CAPACITY = 3580.9  # N, approximate (exact law, Table 1 gear)

# name -> (type, causality, variability, unit, start) as declared.
EXPECTED_VARIABLES = {
    "a": ("Real", "parameter", "fixed", "m", 0.2),
    "b": ("Real", "parameter", "fixed", "m", 0.3),
    "L0": ("Real", "parameter", "fixed", "m", 0.24),
    "k_s": ("Real", "parameter", "tunable", "N/m", 1e5),
    "g": ("Real", "parameter", "fixed", "m/s2", 9.81),
    "forceLaw": ("Enumeration", "parameter", "fixed", None, 1),
    "mass": ("Real", "input", "continuous", "kg", 40.0),
    "load": ("Real", "input", "continuous", "N", 0.0),
    "verticalLoad": ("Real", "output", "continuous", "N", None),
    "deflection": ("Real", "output", "continuous", "m", None),
    "height": ("Real", "output", "continuous", "m", None),
    "alpha": ("Real", "output", "continuous", "rad", None),
    "beta": ("Real", "output", "continuous", "rad", None),
    "theta3": ("Real", "output", "continuous", "rad", None),
    "theta4": ("Real", "output", "continuous", "rad", None),
    "springLength": ("Real", "output", "continuous", "m", None),
    "springForce": ("Real", "output", "continuous", "N", None),
    "stiffness": ("Real", "output", "continuous", "N/m", None),
    "capacity": ("Real", "calculatedParameter", "tunable", "N", None),
    "overloaded": ("Boolean", "output", "discrete", None, None),
    "warnOnOverload": ("Boolean", "parameter", "tunable", None, False),
    "loadRatio": ("Real", "output", "continuous", "1", None),
    "axialForceBC": ("Real", "output", "continuous", "N", None),
    "axialForceAD": ("Real", "output", "continuous", "N", None),
    "pinForceA": ("Real", "output", "continuous", "N", None),
    "pinForceB": ("Real", "output", "continuous", "N", None),
    "pinForceC": ("Real", "output", "continuous", "N", None),
    "pinForceD": ("Real", "output", "continuous", "N", None),
    "bendingMomentDE": ("Real", "output", "continuous", "N.m", None),
    "bendingMomentBF": ("Real", "output", "continuous", "N.m", None),
}
ANGLES = ("alpha", "beta", "theta3", "theta4")
# The member loads (tests/python/test_member_loads.py checks their values).
MEMBER_LOADS = (
    "axialForceBC",
    "axialForceAD",
    "pinForceA",
    "pinForceB",
    "pinForceC",
    "pinForceD",
    "bendingMomentDE",
    "bendingMomentBF",
)

# Geometries for the load ramps: (FMU start values, supported mass).
RAMP_CASES = {
    "nominal": ({}, MASS),
    "paper-law": ({"forceLaw": 2}, MASS),
    "small-gear": ({"a": 0.1, "b": 0.15, "L0": 0.12}, MASS),
    "long-links": ({"a": 0.2, "b": 0.4, "L0": 0.35, "k_s": 5e4}, MASS),
    "stiff-spring-low-g": ({"k_s": 2e5, "g": 3.71}, 25.0),
}


# --------------------------------------------------------------------------
# the model description


def test_validate_fmu(fmu_path):
    problems = fmpy.validation.validate_fmu(fmu_path)
    for p in problems:
        print("validation problem:", p)
    assert problems == [], f"validate_fmu found {len(problems)} problem(s): {problems}"


def test_model_description(model_description):
    md = model_description
    assert md.fmiVersion == "2.0"
    assert md.modelName == "FourBarLandingGear"
    assert md.coSimulation is not None and md.coSimulation.modelIdentifier == "FourBarLandingGear"
    assert md.modelExchange is not None and md.modelExchange.modelIdentifier == "FourBarLandingGear"
    assert md.numberOfEventIndicators == 2
    assert md.guid.startswith("{") and "@" not in md.guid, f"GUID placeholder not replaced: {md.guid}"
    assert md.coSimulation.canHandleVariableCommunicationStepSize
    assert not md.coSimulation.canBeInstantiatedOnlyOncePerProcess

    variables = {v.name: v for v in md.modelVariables}
    assert sorted(variables) == sorted(EXPECTED_VARIABLES), "variable names differ from the declared set"
    refs = [v.valueReference for v in md.modelVariables]
    for kind in ("Real", "Integer", "Boolean"):
        kind_refs = [v.valueReference for v in md.modelVariables if v.type == kind]
        assert len(kind_refs) == len(set(kind_refs)), f"duplicate {kind} value references: {refs}"

    for name, (type_, causality, variability, unit, start) in EXPECTED_VARIABLES.items():
        v = variables[name]
        got = (v.type, v.causality, v.variability, v.unit)
        assert got == (type_, causality, variability, unit), f"{name}: {got}"
        if start is None:
            assert v.start is None, f"{name} has a start value {v.start!r}"
            assert v.initial == "calculated", f"{name}: initial={v.initial}"
        elif isinstance(start, bool):
            assert v.start == str(start).lower(), f"{name}: start {v.start!r} != {start}"
        else:
            assert v.start is not None and float(v.start) == start, f"{name}: start {v.start!r} != {start}"
        if v.type == "Enumeration":
            items = [(i.name, int(i.value)) for i in v.declaredType.items]
            assert items == [("exact", 1), ("paper", 2)], f"{name}: items {items}"
        if name in ANGLES:
            assert v.displayUnit == "deg", f"{name}: displayUnit {v.displayUnit}"
    assert variables["mass"].min is not None and float(variables["mass"].min) == 0.0

    members = tuple(name for name in EXPECTED_VARIABLES if name in MEMBER_LOADS)
    assert members == MEMBER_LOADS
    outputs = [u.variable.name for u in md.outputs]
    assert sorted(outputs) == sorted(OUTPUTS + ("loadRatio",) + MEMBER_LOADS)
    initial = [u.variable.name for u in md.initialUnknowns]
    assert sorted(initial) == sorted(OUTPUTS + ("loadRatio", "capacity") + MEMBER_LOADS)
    units = {u.name for u in md.unitDefinitions}
    assert {"m", "N", "kg", "N/m", "m/s2", "rad", "N.m"} <= units


def test_nominal_capacity_from_reference(reference):
    """Guards the test data itself: the Table 1 gear's capacity is ~3580.9 N."""
    assert reference.capacity() == pytest.approx(NOMINAL_LAW1_CAPACITY, abs=0.05)


# --------------------------------------------------------------------------
# fmpy.simulate_fmu: a load ramp from m g to 1.1 x capacity


@pytest.mark.parametrize("case", list(RAMP_CASES))
def test_simulate_load_ramp(case, fmu_path, reference, fmu_log):
    params, mass = RAMP_CASES[case]
    ref_params = reference_params(params)
    g = params.get("g", G)
    w0 = mass * g
    capacity = reference.capacity(**ref_params)
    assert w0 < capacity, f"bad test case {case}: the weight {w0} N alone overloads the gear"

    # Input: load ramps so that W goes from m g to 1.1 capacity over 1 s.
    t = np.linspace(0.0, 1.0, 101)
    load = (1.1 * capacity - w0) * t
    signals = np.zeros(len(t), dtype=[("time", np.float64), ("mass", np.float64), ("load", np.float64)])
    signals["time"], signals["mass"], signals["load"] = t, mass, load

    first_record = len(fmu_log.records)
    result = fmpy.simulate_fmu(
        fmu_path,
        start_time=0.0,
        stop_time=1.0,
        output_interval=0.01,
        start_values=params,
        input=signals,
        output=list(OUTPUTS) + ["capacity", "loadRatio"],
        logger=fmu_log.log,
    )
    fmu_log.reinstall()
    messages = [r[1:] for r in fmu_log.records[first_record:]]
    assert len(result) == len(t), f"{len(result)} rows recorded, expected {len(t)}"
    errors = [m for m in messages if m[1] > FMI2_WARNING]
    assert errors == [], f"FMU logged discard/error messages: {errors}"

    # Row i is recorded after doStep(t[i-1], h) with the inputs of t[i-1]
    # (row 0 right after initialization): W = mass g + load(t[i-1]).
    applied = w0 + load[np.maximum(np.arange(len(t)) - 1, 0)]
    np.testing.assert_allclose(
        result["verticalLoad"],
        applied,
        rtol=RTOL,
        atol=0,
        err_msg=f"{case}: verticalLoad is not mass*g + load of the step's inputs",
    )

    expected = reference(result["verticalLoad"], **ref_params)
    assert_matches_reference(result, expected, f"simulate_fmu {case} {params}")
    np.testing.assert_allclose(result["capacity"], capacity, rtol=RTOL, atol=0, err_msg=f"{case}: capacity")
    np.testing.assert_allclose(
        result["loadRatio"], result["verticalLoad"] / capacity, rtol=RTOL, atol=0, err_msg=f"{case}: loadRatio"
    )

    over = result["verticalLoad"] > capacity
    assert over.any() and (~over).any(), f"{case}: the ramp must cross the capacity"
    assert np.array_equal(result["overloaded"], over), (
        f"{case}: overloaded flags {result['overloaded'].astype(int)} for W {result['verticalLoad']}"
    )
    # Past the capacity: the outputs hold the peak (snap-through) configuration.
    peak = reference([capacity], **ref_params)[0]
    for name in REAL_OUTPUTS[1:]:
        tol = RTOL * (abs(peak[name]) + np.max(np.abs(expected[name])))
        bad = np.abs(result[name][over] - peak[name]) > tol
        assert not bad.any(), f"{case}: overloaded rows' {name} {result[name][over][bad]} != peak value {peak[name]!r}"
    # By default an overload returns no warning status: one logEvents message
    # where it begins (logged as a warning, so hosts that show only warnings show
    # it) and one where it ends (the ramp comes back below the capacity only if
    # its last load is below it).
    warnings = [
        m for (_, s, c, m) in messages if s == FMI2_WARNING and not (c == "logEvents" and "overload begins" in m)
    ]
    assert warnings == [], f"{case}: an overload must not warn by default: {warnings}"
    events = [m for (_, s, c, m) in messages if c == "logEvents"]
    begins = [m for m in events if "overload begins" in m]
    ends = [m for m in events if "overload ends" in m]
    assert len(begins) == 1 and len(ends) <= 1 and len(events) == len(begins) + len(ends), (
        f"{case}: expected one message per overload episode, got {events}"
    )


# --------------------------------------------------------------------------
# FMU2Slave: reset, several instances, errors


def new_slave(unzipped, md, name, fmu_log):
    """An instantiated FMU2Slave and the componentEnvironment of its log."""
    callbacks, env = fmu_log.callbacks()
    slave = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipped,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    slave.instantiate(callbacks=callbacks, loggingOn=True)
    slave.setDebugLogging(True, ["logEvents", "logStatusWarning", "logStatusError", "logStatusFatal"])
    return slave, env


def set_parameters(slave, vr, params):
    for name, value in params.items():
        if name == "forceLaw":
            slave.setInteger([vr[name]], [int(value)])
        else:
            slave.setReal([vr[name]], [float(value)])


def initialize(slave, vr, params=None):
    slave.setupExperiment(startTime=0.0)
    set_parameters(slave, vr, params or {})
    slave.enterInitializationMode()
    slave.exitInitializationMode()


def read_outputs(slave, vr):
    names = REAL_OUTPUTS + ("capacity",)
    values = slave.getReal([vr[n] for n in names])
    out = dict(zip(names, values))
    out["overloaded"] = bool(slave.getBoolean([vr["overloaded"]])[0])
    return out


def stack(rows):
    """List of output dicts -> name -> array."""
    return {name: np.array([r[name] for r in rows]) for name in rows[0]}


def run_loads(slave, vr, loads, t0=0.0, h=0.01, mass=None):
    """Steps through the extra loads; outputs after each step."""
    rows, t = [], t0
    for load in loads:
        if mass is not None:
            slave.setReal([vr["mass"]], [mass])
        slave.setReal([vr["load"]], [load])
        slave.doStep(t, h)
        t += h
        rows.append(read_outputs(slave, vr))
    return rows, t


# Extra loads on the 40 kg gear: up the curve, past the capacity (and past
# the long-links gear's), back down and below the weight.
LOADS = [0.0, 1000.0, 2500.0, 3150.0, 3500.0, 4000.0, 2000.0, 500.0, -200.0]


def check_run(rows, reference, params, label, w0=MASS * G, loads=LOADS):
    got = stack(rows)
    np.testing.assert_allclose(
        got["verticalLoad"], w0 + np.asarray(loads), rtol=RTOL, atol=0, err_msg=f"{label}: verticalLoad"
    )
    expected = reference(got["verticalLoad"], **reference_params(params))
    assert_matches_reference(got, expected, label)
    np.testing.assert_allclose(got["capacity"], expected["capacity"], rtol=RTOL, atol=0, err_msg=f"{label}: capacity")
    return got


def test_reset_and_reuse(unzipped, model_description, vr, reference, fmu_log):
    slave, env = new_slave(unzipped, model_description, "reset", fmu_log)
    try:
        initialize(slave, vr)
        first_init = read_outputs(slave, vr)
        first, _ = run_loads(slave, vr, LOADS)
        first = check_run(first, reference, {}, "first run (defaults)")

        slave.reset()
        stiff = {"k_s": 2.5e5}
        initialize(slave, vr, stiff)
        assert read_outputs(slave, vr)["verticalLoad"] == pytest.approx(MASS * G, rel=RTOL), (
            "after reset the inputs must be back at their start values"
        )
        second, _ = run_loads(slave, vr, LOADS)
        second = check_run(second, reference, stiff, f"after reset with {stiff}")
        assert second["capacity"][0] > 1.5 * first["capacity"][0], "k_s did not take effect after reset"

        slave.reset()
        initialize(slave, vr)
        again_init = read_outputs(slave, vr)
        again, _ = run_loads(slave, vr, LOADS)
        again = stack(again)
        assert again_init == first_init, f"outputs after reset and init: {again_init} != first run's {first_init}"
        for name in first:
            assert np.array_equal(again[name], first[name]), (
                f"{name} after the second reset: {again[name]} != first run's {first[name]}"
            )
        slave.terminate()
    finally:
        slave.freeInstance()
    assert not fmu_log.texts(env, min_status=FMI2_ERROR), fmu_log.texts(env)


def test_tunable_spring_constant_between_steps(unzipped, model_description, vr, reference, fmu_log):
    slave, env = new_slave(unzipped, model_description, "tunable", fmu_log)
    try:
        initialize(slave, vr)
        rows, t = run_loads(slave, vr, [1500.0])
        check_run(rows, reference, {}, "before changing k_s", loads=[1500.0])
        slave.setReal([vr["k_s"]], [1.5e5])
        loads = [1500.0, 2800.0, 5500.0, 3000.0]
        rows, t = run_loads(slave, vr, loads, t0=t)
        check_run(rows, reference, {"k_s": 1.5e5}, "after k_s = 1.5e5 in step mode", loads=loads)
        slave.terminate()
    finally:
        slave.freeInstance()
    assert not fmu_log.texts(env, min_status=FMI2_ERROR), fmu_log.texts(env)


def test_two_instances_side_by_side(unzipped, model_description, vr, reference, fmu_log):
    long_links = {"a": 0.2, "b": 0.4, "L0": 0.35, "k_s": 5e4}  # capacity ~1449 N
    a, env_a = new_slave(unzipped, model_description, "gearA", fmu_log)
    b, env_b = new_slave(unzipped, model_description, "gearB", fmu_log)
    try:
        initialize(a, vr)
        initialize(b, vr, long_links)
        loads_a = LOADS  # overloads gearA once (W = 4392 N)
        loads_b = [x / 4 for x in reversed(LOADS)]  # up to 96 % of gearB's capacity
        rows_a, rows_b, t = [], [], 0.0
        for la, lb in zip(loads_a, loads_b):
            ra, _ = run_loads(a, vr, [la], t0=t)
            rb, _ = run_loads(b, vr, [lb], t0=t)
            rows_a += ra
            rows_b += rb
            t += 0.01
        got_a = check_run(rows_a, reference, {}, "instance gearA (defaults)", loads=loads_a)
        got_b = check_run(rows_b, reference, long_links, f"instance gearB {long_links}", loads=loads_b)
        assert got_a["overloaded"].any() and not got_b["overloaded"].any()
        a.terminate()
        b.terminate()
    finally:
        a.freeInstance()
        b.freeInstance()
    # Each message must carry its own instance's componentEnvironment and name.
    for env, name in ((env_a, "gearA"), (env_b, "gearB")):
        names = {n for (n, _, _, _) in fmu_log.messages(env)}
        assert names <= {name}, f"messages with {name}'s componentEnvironment name {names}"
    overloads_a = fmu_log.texts(env_a, min_status=FMI2_WARNING)
    assert len(overloads_a) == 1 and overloads_a[0].startswith("[logEvents]"), overloads_a
    assert "overload begins" in overloads_a[0], overloads_a
    assert fmu_log.texts(env_b, min_status=FMI2_WARNING) == []
    assert not [m for m in fmu_log.texts(env_b) if "overload" in m]


def test_negative_mass_is_an_error(unzipped, model_description, vr, reference, fmu_log):
    slave, env = new_slave(unzipped, model_description, "badmass", fmu_log)
    try:
        initialize(slave, vr)
        run_loads(slave, vr, [100.0])
        before = len(fmu_log.messages(env))
        with pytest.raises(FMICallException) as info:
            slave.setReal([vr["mass"]], [-1.0])
        assert info.value.status == FMI2_ERROR, str(info.value)
        errors = [f"[{c}] {m}" for (_, s, c, m) in fmu_log.messages(env)[before:] if s >= FMI2_ERROR]
        assert errors, "no error message logged for mass = -1"
        assert any("mass" in m for m in errors), f"error messages do not mention mass: {errors}"

        # Error state: only Get*, Reset and FreeInstance are allowed.
        with pytest.raises(FMICallException):
            slave.doStep(0.01, 0.01)

        slave.reset()
        initialize(slave, vr)
        rows, _ = run_loads(slave, vr, [100.0])
        check_run(rows, reference, {}, "after reset from the error state", loads=[100.0])
    finally:
        slave.freeInstance()


def test_invalid_free_length_fails_initialization(unzipped, model_description, vr, reference, fmu_log):
    slave, env = new_slave(unzipped, model_description, "badL0", fmu_log)
    try:
        slave.setupExperiment(startTime=0.0)
        slave.setReal([vr["L0"]], [0.5])  # at most b + a/2 = 0.4 m with the defaults
        slave.enterInitializationMode()
        with pytest.raises(FMICallException) as info:
            slave.exitInitializationMode()
        assert info.value.status >= FMI2_ERROR, str(info.value)
        errors = fmu_log.texts(env, min_status=FMI2_ERROR)
        assert any("L0" in m for m in errors), f"error messages do not name L0: {errors}"

        slave.reset()
        initialize(slave, vr)
        rows, _ = run_loads(slave, vr, [2000.0])
        check_run(rows, reference, {}, "after reset from the failed initialization", loads=[2000.0])
    finally:
        slave.freeInstance()
