"""The packaged LandingWheel FMUs (target/fmu/LandingWheel.fmu and its FMI 3.0
twin, `cargo build --release`) in fmpy, Co-Simulation and Model Exchange,
against an independent oracle: scipy's solve_ivp (Radau, rtol 1e-11) of the
spin ODE written here from the contract's equations,

    kappa = (omega r - v_x) / max(|v_x|, v_eps),  F_x = mu_x(kappa) F_z,
    I dw/dt = -F_x r - c_b omega,  dJ/dt = F_x,
    psi = atan2(v_y, |v_x|),  F_y = -mu_y(psi) F_z,  no force with F_z <= 0,

with the curve the FMU documents, mu(s) = mu_max B s / sqrt(1 + (B s)^2),
B = stiffness / mu_max. Also: the drag impulse of a spin-up is the momentum
balance -I v_x / r^2 at a coarse and a fine step, the spin ends at
omega r = v_x, the forces never exceed mu_max F_z, and the FMU Compliance
Checker finds nothing to report in either interface.
"""

import math
import os
import re
import subprocess
from ctypes import c_double

import fmpy
import numpy as np
import pytest
from conftest import REPO
from fmi_tools import FMUCHECK, require_tool
from fmpy.fmi2 import FMU2Model, FMU2Slave
from fmpy.fmi3 import FMU3Model, FMU3Slave
from scipy.integrate import solve_ivp

FMU_DIR = REPO / os.environ.get("FMU_DIR", "target/fmu")
VERSIONS = {"2.0": FMU_DIR / "LandingWheel.fmu", "3.0": FMU_DIR / "fmi3" / "LandingWheel.fmu"}
OUTPUTS = ["dragForce", "sideForce", "spin", "slip", "slipAngle", "dragImpulse"]
# The defaults of the modelDescription, as its page states them.
DEFAULTS = {
    "inertia": 4e-3,
    "rollingRadius": 0.1,
    "frictionMax": 0.8,
    "slipStiffness": 8.0,
    "corneringStiffness": 8.0,
    "slipSpeedFloor": 0.1,
    "bearingDamping": 0.0,
    "initialSpin": 0.0,
}
START_INPUTS = (196.2, 20.0, 0.0)  # verticalLoad N, forwardSpeed m/s, sideSpeed m/s


def fmu(version):
    path = VERSIONS[version]
    if not path.is_file():
        pytest.fail(f"{path} not found: run `cargo build --release` first", pytrace=False)
    return str(path)


def friction(level, stiffness, s):
    b = stiffness / level
    return level * b * s / math.sqrt(1.0 + (b * s) ** 2)


def rates(p, omega, inputs):
    """(d omega/dt, dJ/dt) of the contract's equations."""
    load, v_x, _ = inputs
    pressing = max(load, 0.0)
    kappa = (omega * p["rollingRadius"] - v_x) / max(abs(v_x), p["slipSpeedFloor"])
    drag = pressing * friction(p["frictionMax"], p["slipStiffness"], kappa)
    return (-(drag * p["rollingRadius"] + p["bearingDamping"] * omega) / p["inertia"], drag)


def oracle(p, times, inputs_at, hold=None):
    """omega(t) and J(t) at `times` by Radau: the inputs `inputs_at(t)`, or with `hold`
    (the communication grid) held over each interval at their value at its start,
    as fmpy's masters apply them."""
    x = [p["initialSpin"], 0.0]
    out = [list(x)]
    for t0, t1 in zip(times[:-1], times[1:]):
        held = inputs_at(t0) if hold else None

        def f(t, y, held=held):
            return rates(p, y[0], held if held is not None else inputs_at(t))

        sol = solve_ivp(f, (t0, t1), x, method="Radau", rtol=1e-11, atol=[1e-10, 1e-12])
        assert sol.success, sol.message
        x = list(sol.y[:, -1])
        out.append(list(x))
    return np.array(out)


def side_force(p, inputs):
    load, v_x, v_y = inputs
    return -max(load, 0.0) * friction(p["frictionMax"], p["corneringStiffness"], math.atan2(v_y, abs(v_x)))


def simulate(version, fmi_type, stop, interval, start_values=None, signals=None, **kwargs):
    if fmi_type == "ModelExchange":
        kwargs.setdefault("relative_tolerance", 1e-10)
    return fmpy.simulate_fmu(
        fmu(version),
        fmi_type=fmi_type,
        start_time=0.0,
        stop_time=stop,
        output_interval=interval,
        start_values=start_values or {},
        input=signals,
        output=OUTPUTS,
        **kwargs,
    )


CASES = [(v, t) for v in VERSIONS for t in ("CoSimulation", "ModelExchange")]


@pytest.mark.parametrize("version,fmi_type", CASES)
def test_the_default_spin_up_follows_the_odes_solution(version, fmi_type):
    """The FMU's own defaults: at rest under 196.2 N on ground at 20 m/s."""
    result = simulate(version, fmi_type, stop=0.2, interval=1e-3)
    times = result["time"]
    want = oracle(DEFAULTS, times, lambda t: START_INPUTS)
    r, v = DEFAULTS["rollingRadius"], START_INPUTS[1]
    # The rim speed to 1e-7 of v_x (the CS step's tolerance is 1e-8 per sub-step; CVode's 1e-10).
    assert np.max(np.abs(result["spin"] - want[:, 0])) * r <= 1e-7 * v
    assert np.max(np.abs(result["dragImpulse"] - want[:, 1])) <= 1e-7 * DEFAULTS["inertia"] * v / r**2
    drag = [START_INPUTS[0] * friction(0.8, 8.0, (w * r - v) / v) for w in want[:, 0]]
    assert np.max(np.abs(result["dragForce"] - drag)) <= 1e-5 * START_INPUTS[0]
    # Slip below 1 % at 61 ms (the closed form of docs/model.md): before and after.
    assert result["slip"][times <= 0.060].min() < -0.01 < result["slip"][times >= 0.062].min()


@pytest.mark.parametrize("version,fmi_type", CASES)
@pytest.mark.parametrize("load,speed", [(196.2, 20.0), (600.0, 35.0)])
def test_the_drag_impulse_is_i_v_over_r_squared_and_the_spin_ends_locked(version, fmi_type, load, speed):
    """The momentum balance, exact whatever the curve: a coarse communication step (0.1 s,
    longer than the spin-up) and a fine one (1e-4 s) in Co-Simulation; CVode in Model Exchange."""
    p = DEFAULTS
    balance = -p["inertia"] * speed / p["rollingRadius"] ** 2
    inputs = {"verticalLoad": load, "forwardSpeed": speed}
    intervals = (0.1, 1e-4) if fmi_type == "CoSimulation" else (1e-3,)
    for interval in intervals:
        result = simulate(version, fmi_type, stop=0.5, interval=interval, start_values=inputs)
        last = result[-1]
        tolerance = 1e-10 if fmi_type == "CoSimulation" else 1e-7
        assert abs(last["dragImpulse"] - balance) <= tolerance * abs(balance), (interval, last["dragImpulse"])
        assert abs(last["spin"] * p["rollingRadius"] - speed) <= 1e-7 * speed
        assert np.all(np.abs(result["dragForce"]) <= p["frictionMax"] * load)
        # The ground drags the slower wheel back, and the friction never carries the rim past
        # v_x in a co-simulation step; CVode's steps may, by its tolerance.
        overshoot = 0.0 if fmi_type == "CoSimulation" else 1e-6 * p["frictionMax"] * load
        assert np.all(result["dragForce"] <= overshoot), result["dragForce"].max()
        if fmi_type == "CoSimulation":
            # Each step's mean drag, from the impulse, is within mu_max F_z too.
            mean = np.diff(result["dragImpulse"]) / np.diff(result["time"])
            assert np.all(np.abs(mean) <= p["frictionMax"] * load * (1 + 1e-9))


def landing():
    """The touchdown of `landing_inputs` as fmpy's input table on a 1 ms grid."""
    t = np.round(np.arange(0.0, 0.3 + 5e-4, 1e-3), 12)
    signals = np.zeros(len(t), dtype=[(n, np.float64) for n in ("time", "verticalLoad", "forwardSpeed", "sideSpeed")])
    signals["time"] = t
    for i, ti in enumerate(t):
        signals["verticalLoad"][i], signals["forwardSpeed"][i], signals["sideSpeed"][i] = landing_inputs(ti)
    return signals


INPUTS = ("verticalLoad", "forwardSpeed", "sideSpeed")


class Wheel:
    """One instance through fmpy's low-level classes: Co-Simulation (`step`) or Model
    Exchange (`rates`, for an integrator), initialized with `start_values`."""

    def __init__(self, version, fmi_type, start_values):
        path = fmu(version)
        md = fmpy.read_model_description(path)
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmi3 = version == "3.0"
        classes = {
            (False, True): FMU2Slave,
            (False, False): FMU2Model,
            (True, True): FMU3Slave,
            (True, False): FMU3Model,
        }
        cls = classes[(self.fmi3, fmi_type == "CoSimulation")]
        token = md.instantiationToken if self.fmi3 else md.guid
        self.fmu = cls(guid=token, unzipDirectory=fmpy.extract(path), modelIdentifier="LandingWheel", instanceName="w")
        self.fmu.instantiate()
        if self.fmi3:
            self.set, self.get = self.fmu.setFloat64, self.fmu.getFloat64
        else:
            self.fmu.setupExperiment(startTime=0.0)
            self.set, self.get = self.fmu.setReal, self.fmu.getReal
        self.fmu.enterInitializationMode()
        if start_values:
            self.set([self.vr[n] for n in start_values], list(start_values.values()))
        self.fmu.exitInitializationMode()
        if fmi_type == "ModelExchange":
            if not self.fmi3:
                self.fmu.newDiscreteStates()
            else:
                self.fmu.updateDiscreteStates()
            self.fmu.enterContinuousTimeMode()
        self.x, self.dx = (c_double * 2)(), (c_double * 2)()

    def inputs(self, u, rates=None):
        self.set([self.vr[n] for n in INPUTS], list(u))
        if rates is not None:
            self.fmu.setRealInputDerivatives([self.vr[n] for n in INPUTS], [1, 1, 1], list(rates))

    def outputs(self):
        return dict(zip(OUTPUTS, self.get([self.vr[n] for n in OUTPUTS])))

    def rates(self, t, x, u):
        """The state derivatives at (t, x) under the inputs u: the FMU's right-hand side."""
        self.fmu.setTime(t)
        self.inputs(u)
        self.x[:] = list(x)
        self.fmu.setContinuousStates(self.x, 2)
        if self.fmi3:
            self.fmu.getContinuousStateDerivatives(self.dx, 2)
        else:
            self.fmu.getDerivatives(self.dx, 2)
        return list(self.dx)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def landing_inputs(t):
    """A touchdown: the wheel in the air, the load ramping up from 5 ms to 350 N, the
    airframe slowing from 25 m/s and swaying sideways."""
    return (min(max(6000.0 * (t - 0.005), -30.0), 350.0), 25.0 - 8.0 * t, 1.5 * math.sin(20.0 * t))


def landing_slopes(t):
    load = 6000.0 if -30.0 < 6000.0 * (t - 0.005) < 350.0 else 0.0
    return (load, -8.0, 30.0 * math.cos(20.0 * t))


LANDING = dict(DEFAULTS, bearingDamping=2e-4, initialSpin=10.0)
GRID = np.round(np.arange(0.0, 0.3 + 5e-4, 2e-3), 12)


def assert_follows(spin, impulse, want, tolerance=1e-7, speed=25.0):
    """The rim speed to `tolerance` of the touchdown speed, the impulse to as much of I v / r²."""
    p = LANDING
    assert np.max(np.abs(np.array(spin) - want[:, 0])) * p["rollingRadius"] <= tolerance * speed
    scale = p["inertia"] * speed / p["rollingRadius"] ** 2
    assert np.max(np.abs(np.array(impulse) - want[:, 1])) <= tolerance * scale


@pytest.mark.parametrize("version", VERSIONS)
def test_a_landing_in_co_simulation_follows_the_ode_with_the_inputs_held(version):
    """The master holds the inputs over each 2 ms step; the oracle holds them the same way.
    The side force at each point is the side curve of that point's inputs."""
    start = {k: LANDING[k] for k in ("bearingDamping", "initialSpin")}
    w = Wheel(version, "CoSimulation", start)
    spin, impulse = [LANDING["initialSpin"]], [0.0]
    for t0, t1 in zip(GRID[:-1], GRID[1:]):
        u = landing_inputs(t0)
        w.inputs(u)
        w.fmu.doStep(t0, t1 - t0)
        o = w.outputs()
        spin.append(o["spin"])
        impulse.append(o["dragImpulse"])
        assert abs(o["sideForce"] - side_force(LANDING, u)) <= 1e-12 * 350.0, t1
        for force in (o["dragForce"], o["sideForce"]):
            assert abs(force) <= LANDING["frictionMax"] * max(u[0], 0.0)
        if u[0] <= 0.0:
            assert (o["dragForce"], o["sideForce"]) == (0.0, 0.0), "in the air"
    w.close()
    # The step's local tolerance is 1e-8 of the speeds.
    assert_follows(spin, impulse, oracle(LANDING, GRID, landing_inputs, hold=True))
    assert spin[1] < LANDING["initialSpin"], "in the air the bearing slows the wheel"


def test_a_landing_in_co_simulation_with_input_derivatives_follows_the_moving_inputs():
    """FMI 2.0's input derivatives (order 1): over each step the FMU takes each input as the
    line of its value and slope at the step's start; the oracle takes the same lines."""
    start = {k: LANDING[k] for k in ("bearingDamping", "initialSpin")}
    w = Wheel("2.0", "CoSimulation", start)
    spin, impulse = [LANDING["initialSpin"]], [0.0]
    for t0, t1 in zip(GRID[:-1], GRID[1:]):
        w.inputs(landing_inputs(t0), landing_slopes(t0))
        w.fmu.doStep(t0, t1 - t0)
        o = w.outputs()
        spin.append(o["spin"])
        impulse.append(o["dragImpulse"])
    w.close()
    # The kink of the load where it reaches 350 N falls inside a step: integrate step by step.
    x, want = [LANDING["initialSpin"], 0.0], [[LANDING["initialSpin"], 0.0]]
    for t0, t1 in zip(GRID[:-1], GRID[1:]):
        u0, d0 = landing_inputs(t0), landing_slopes(t0)

        def f(t, y, u0=u0, d0=d0, t0=t0):
            return rates(LANDING, y[0], tuple(u + d * (t - t0) for u, d in zip(u0, d0)))

        sol = solve_ivp(f, (t0, t1), x, method="Radau", rtol=1e-11, atol=[1e-10, 1e-12])
        x = list(sol.y[:, -1])
        want.append(x)
    assert_follows(spin, impulse, np.array(want))


@pytest.mark.parametrize("version", VERSIONS)
def test_a_landing_in_model_exchange_through_an_integrator_follows_the_ode(version):
    """scipy's Radau on the FMU's right-hand side (fmi2GetDerivatives or
    fmi3GetContinuousStateDerivatives) against the same integrator on the ODE written here."""
    w = Wheel(version, "ModelExchange", {k: LANDING[k] for k in ("bearingDamping", "initialSpin")})
    sol = solve_ivp(
        lambda t, x: w.rates(t, x, landing_inputs(t)),
        (0.0, 0.3),
        [LANDING["initialSpin"], 0.0],
        method="Radau",
        rtol=1e-11,
        atol=[1e-10, 1e-12],
        t_eval=GRID,
    )
    assert sol.success, sol.message
    # Through the FMU: the outputs at the integrated states.
    forces = []
    for t, x in zip(sol.t, sol.y.T):
        w.rates(t, x, landing_inputs(t))
        o = w.outputs()
        assert (o["spin"], o["dragImpulse"]) == (x[0], x[1])
        forces.append((o["dragForce"], o["sideForce"], landing_inputs(t)[0]))
    w.close()
    want = solve_ivp(
        lambda t, x: rates(LANDING, x[0], landing_inputs(t)),
        (0.0, 0.3),
        [LANDING["initialSpin"], 0.0],
        method="Radau",
        rtol=1e-11,
        atol=[1e-10, 1e-12],
        t_eval=GRID,
    )
    # One integrator on two right-hand sides: they agree to its tolerance.
    assert_follows(sol.y[0], sol.y[1], want.y.T, tolerance=1e-10)
    assert all(abs(fx) <= 0.8 * max(fz, 0.0) and abs(fy) <= 0.8 * max(fz, 0.0) for fx, fy, fz in forces)


@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_the_fmi3_fmu_gives_the_fmi2_results_bit_for_bit(fmi_type):
    signals = landing()
    # CVode at 1e-8: tighter, it fails on fmpy's steps of the inputs (it is not restarted).
    kwargs = dict(stop=0.1, interval=1e-3, signals=signals, relative_tolerance=1e-8)
    two, three = simulate("2.0", fmi_type, **kwargs), simulate("3.0", fmi_type, **kwargs)
    for name in OUTPUTS:
        assert np.array_equal(two[name], three[name]), name


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize(
    "name,value,words",
    [
        ("inertia", 0.0, "inertia = 0 kg.m2 is below its minimum 2.2250738585072014e-308: it must be positive"),
        ("initialSpin", -1.0, "initialSpin = -1 rad/s is below its minimum 0"),
        ("bearingDamping", -0.5, "bearingDamping = -0.5 N.m.s/rad is below its minimum 0"),
    ],
)
def test_a_value_past_a_bound_is_refused_with_its_message(version, name, value, words, fmu_log):
    """fmi2SetReal / fmi3SetFloat64 in Instantiated Mode: an error, and the rule in the log.
    The FMI 2.0 messages come through the session's log (fmpy's message proxy is process-wide:
    a logger that dies with its test would be called later by other FMUs)."""
    path = fmu(version)
    md = fmpy.read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = fmpy.extract(path)
    messages = []
    if version == "2.0":
        callbacks, env = fmu_log.callbacks()
        s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="LandingWheel", instanceName="bounds")
        s.instantiate(callbacks=callbacks, loggingOn=True)
        set_ = s.setReal
    else:

        def record(env, status, category, message):
            messages.append(message.decode())

        s = FMU3Slave(
            guid=md.instantiationToken, unzipDirectory=unzipped, modelIdentifier="LandingWheel", instanceName="bounds"
        )
        s.instantiate(loggingOn=True, logMessage=record)
        set_ = s.setFloat64
    try:
        with pytest.raises(fmpy.fmi1.FMICallException, match="status 3"):
            set_([vr[name]], [value])
    finally:
        s.freeInstance()
    if version == "2.0":
        messages = [m for (_, _, _, m) in fmu_log.messages(env)]
    assert any(words in m for m in messages), messages


@pytest.mark.parametrize("kind", ["cs", "me"])
def test_the_compliance_checker_reports_nothing(kind, tmp_path):
    fmucheck = require_tool(FMUCHECK)
    args = [fmucheck, "-k", kind, "-h", "1e-3", "-s", "0.2", "-l", "3", "-o", "out.csv", "-e", "log.txt"]
    proc = subprocess.run(
        [*args, "-t", str(tmp_path), fmu("2.0")], cwd=tmp_path, capture_output=True, text=True, timeout=120
    )
    log = (tmp_path / "log.txt").read_text(errors="replace")
    assert proc.returncode == 0, log[-3000:]
    found = re.search(r"Checker reported:\s*(\d+) Warning\(s\)\s*(\d+) Error\(s\)", log)
    assert found and found.groups() == ("0", "0"), log[-3000:]
    rows = (tmp_path / "out.csv").read_text().splitlines()
    header = [h.strip('"') for h in rows[0].split(",")]
    last = dict(zip(header, map(float, rows[-1].split(","))))
    # fmuCheck's own stepping (0.2 s at 1e-3 s, Euler in ME) reaches the lock and the balance.
    assert abs(last["spin"] * 0.1 - 20.0) < 1e-6
    assert abs(last["dragImpulse"] + 8.0) < 1e-6
