"""The two-mass drop test: DropTestRig with its wheel and tyre (wheelMass > 0)
on FourBarLandingGearStroke as a strut (strutOnly = true).

- target/ssp/DropTestTwoMass.ssp read as XML, and run by OMSimulator, fmpy's
  simulate_ssp and libcosim;
- the landing through the reference master (tests/python/oracle/cosim.py)
  against an accurate solution of physics.md's equations (scipy's Radau at
  rtol 1e-10, the strut force written here from the closed forms of
  balance.py, not taken from the FMUs);
- the lift device carries lambda (m1 + m2) g on the carriage m1: in the air the
  centre of mass of carriage and wheel falls at g (1 - lambda) (closed form);
- damped, it settles where the load-driven FMU deflects under
  m1 - lambda (m1 + m2), with the tyre carrying (m1 + m2)(1 - lambda) g;
- undamped, the contract's energy holds to first order in the step.
"""

import math
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import fmi_tools
import numpy as np
import pytest
from fourbar.droptest import balance
from oracle.cosim import Session
from test_drop_test import LIBCOSIM_RUN, NS, omsimulator_lua, read_csv

REPO = Path(__file__).resolve().parents[2]
SSP = REPO / "target" / "ssp" / "DropTestTwoMass.ssp"
RIG_FMU = REPO / "target" / "fmu" / "DropTestRig.fmu"
GEAR_FMU = REPO / "target" / "fmu" / "FourBarLandingGearStroke.fmu"
LOAD_FMU = REPO / "target" / "fmu" / "FourBarLandingGear.fmu"


M1, M2, G, K_T, K_STOP, V0 = 40.0, 1.0, 9.81, 1.5e5, 1e7, 2.0
WHEEL = {"wheelMass": M2, "tyreStiffness": K_T, "strutOnly": True}
GEAR = balance.Gear()


@pytest.fixture(scope="module", autouse=True)
def built():
    for path in (SSP, RIG_FMU, GEAR_FMU, LOAD_FMU):
        if not path.is_file():
            pytest.fail(f"{path} not found: run `cargo run --release` at the repository root first", pytrace=False)


@pytest.fixture(scope="module")
def session():
    with Session(RIG_FMU, GEAR_FMU) as s:
        yield s


@pytest.fixture(scope="module")
def ssd():
    with zipfile.ZipFile(SSP) as z:
        return ET.fromstring(z.read("SystemStructure.ssd"))


def bindings(ssd):
    """component.parameter -> value text, from the SSD's parameter bindings."""
    out = {}
    for component in ssd.iterfind(".//ssd:Component", NS):
        for p in component.iterfind(".//ssv:Parameter", NS):
            value = next(iter(p))
            out[f"{component.get('name')}.{p.get('name')}"] = (value.tag.split("}")[1], value.get("value"))
    return out


# --------------------------------------------------------------------------
# the oracle: physics.md's "Strut, wheel and tyre", solved by scipy


def strut_force(x, xdot, c_d):
    """F_s of physics.md: the top-out stop below 0, W = k_s (L - L0) G + c_d G^2 xdot
    in the travel (exact law, G = h / (3 L)); the landings here stay inside it."""
    if x < 0.0:
        return K_STOP * x
    assert x < GEAR.travel
    length = GEAR.spring_length(x)
    g = (GEAR.h0 - x) / (3.0 * length)
    return (GEAR.k_s * (length - GEAR.L0) + c_d * g * xdot) * g


def oracle(t_end, c_d=0.0, c_t=0.0, lift=0.0, drop_height=0.0):
    """y1, v1, y2, v2 on a fine grid, and the strut and tyre forces there."""
    from scipy.integrate import solve_ivp

    def rhs(_, y):
        y1, v1, y2, v2 = y
        f_s = strut_force(y2 - y1, v2 - v1, c_d)
        d = -y2
        f_t = max(0.0, K_T * d - c_t * v2) if d > 0.0 else 0.0
        # the lift device carries lift (m1 + m2) g, on the carriage
        return [v1, (f_s + lift * (M1 + M2) * G) / M1 - G, v2, (f_t - f_s) / M2 - G]

    t = np.linspace(0.0, t_end, int(round(t_end / 1e-5)) + 1)
    sol = solve_ivp(
        rhs,
        (0.0, t_end),
        [drop_height, -V0, drop_height, -V0],
        method="Radau",
        t_eval=t,
        rtol=1e-10,
        atol=1e-12,
        max_step=2e-5,
    )
    assert sol.success, sol.message
    y1, v1, y2, v2 = sol.y
    f_s = np.array([strut_force(a - b, c - d, c_d) for a, b, c, d in zip(y2, y1, v2, v1)])
    return sol.t, y2 - y1, f_s, np.maximum(0.0, -K_T * y2) * (y2 < 0)


def test_the_oracle_is_the_energy_balance_without_a_wheel():
    """The oracle's strut force integrates to the spring energy (the exact law's potential)."""
    from scipy.integrate import quad

    for x in (0.02, 0.07, 0.15):
        work, _ = quad(lambda s: strut_force(s, 0.0, 0.0), 0.0, x, epsabs=1e-12)
        assert work == pytest.approx(GEAR.spring_energy(x), rel=1e-9)


# --------------------------------------------------------------------------
# the SSP


def test_ssp_binds_the_two_mass_drop(ssd):
    b = bindings(ssd)
    assert b["gear.strutOnly"] == ("Boolean", "true")
    assert b["rig.wheelMass"] == ("Real", "1.0")
    assert b["rig.tyreStiffness"] == ("Real", "150000.0")
    assert b["rig.tyreDamping"] == ("Real", "0.0")
    assert b["rig.mass"] == ("Real", "40.0") and b["rig.sinkSpeed"] == ("Real", "2.0")
    master = ssd.find(".//oms:FixedStepMaster", NS)
    assert float(master.get("stepSize")) == 1e-5, (
        "carriage and wheel ring on the top-out stop at 3202 rad/s: omega h = 0.032"
    )
    experiment = ssd.find("ssd:DefaultExperiment", NS)
    assert float(experiment.get("stopTime")) == 0.3


@pytest.fixture(scope="module")
def reference():
    """The undamped two-mass landing of the SSP, by the oracle."""
    t, x, f_s, f_t = oracle(0.1)
    return {"max_stroke": x.max(), "peak_force": f_s.max(), "peak_tyre": f_t.max(), "t": t, "x": x}


def test_the_reference_master_lands_on_the_oracle(session, reference):
    landing = session.land(1e-5, 0.1, **WHEEL)
    assert landing.stroke.max() == pytest.approx(reference["max_stroke"], rel=2e-3)
    assert landing.force.max() == pytest.approx(reference["peak_force"], rel=2e-3)
    assert landing.tyreForce.max() == pytest.approx(reference["peak_tyre"], rel=5e-3)
    # the whole stroke history, not only its peak
    assert np.abs(landing.stroke - reference["x"]).max() < 2e-3 * reference["max_stroke"]
    # the error is the master's hold: first order
    coarse = session.land(2e-5, 0.1, **WHEEL)
    e1 = abs(landing.stroke.max() / reference["max_stroke"] - 1)
    e2 = abs(coarse.stroke.max() / reference["max_stroke"] - 1)
    assert 1.6 < e2 / e1 < 2.4, (e1, e2)
    # the wheel's own mass: the tyre carries more than the strut at the peak
    assert landing.tyreForce.max() > landing.force.max()


def test_a_damped_tyre_and_lift_against_the_oracle(session):
    t, x, f_s, _ = oracle(0.1, c_d=1500.0, c_t=50.0, lift=0.667)
    landing = session.land(1e-5, 0.1, c_d=1500.0, tyreDamping=50.0, liftFactor=0.667, **WHEEL)
    assert landing.stroke.max() == pytest.approx(x.max(), rel=3e-3)
    assert landing.force.max() == pytest.approx(f_s.max(), rel=3e-3)
    # n = (F_s + L (m1 + m2) g) / (m1 g): the lift applied mechanically
    n = landing.inertiaLoadFactor.max()
    assert n == pytest.approx((f_s.max() + 0.667 * (M1 + M2) * G) / (M1 * G), rel=3e-3)


def test_in_the_air_the_lift_carries_both_masses(session):
    """Released from 0.3 m with the lift on: the wheel hangs on the top-out stop, and
    the centre of mass of both falls at g (1 - lambda), the closed form."""
    lift, d, t_end = 0.667, 0.3, 0.04
    landing = session.land(1e-5, t_end, liftFactor=lift, dropHeight=d, sinkSpeed=V0, **WHEEL)
    zw = -landing.tyreDeflection
    assert zw.min() > 0.0, "still in the air"
    assert landing.stroke.min() < 0.0, "the wheel hangs on the top-out stop"
    centre = (M1 * landing.z + M2 * zw) / (M1 + M2)
    want = d - V0 * landing.t - 0.5 * G * (1 - lift) * landing.t**2
    assert np.abs(centre - want).max() < 1e-9
    # a lift of 0.667 m1 g, the carriage's weight only (0.2.0 before this change): 0.13 mm off by 0.04 s
    old = d - V0 * t_end - 0.5 * G * (1 - lift * M1 / (M1 + M2)) * t_end**2
    assert abs(centre[-1] - old) > 1e-4


def energy(landing, c_d=0.0):
    """The contract's energy: the rig's (both masses and the tyre) plus E_strut."""
    x = landing.stroke
    inside = np.array([GEAR.spring_energy(s) if s > 0 else 0.0 for s in x])
    return landing.energy + inside + 0.5 * K_STOP * np.minimum(x, 0.0) ** 2


def test_undamped_the_energy_holds_to_first_order_in_the_step(session):
    drift = []
    for h in (4e-5, 2e-5, 1e-5):
        landing = session.land(h, 0.12, **WHEEL)
        e = energy(landing)
        drift.append(np.abs(e - e[0]).max())
    assert drift[-1] < 2e-3 * 0.5 * (M1 + M2) * V0**2, drift
    for a, b in zip(drift, drift[1:]):
        assert 1.7 < a / b < 2.3, drift


def load_driven_deflection(mass):
    """The load-driven FMU's deflection under `mass` (kg) at the rig's g."""
    from fmpy import simulate_fmu

    r = simulate_fmu(
        str(LOAD_FMU),
        start_values={"mass": mass},
        stop_time=1e-3,
        output_interval=1e-3,
        output=["deflection", "verticalLoad"],
    )
    return float(r["deflection"][-1]), float(r["verticalLoad"][-1])


def test_damped_it_settles_where_the_load_driven_fmu_deflects(session):
    lift = 0.3
    landing = session.land(2e-5, 1.5, c_d=3000.0, tyreDamping=50.0, liftFactor=lift, **WHEEL)
    # the strut carries the carriage's weight less the lift on both masses
    strut_mass = M1 - lift * (M1 + M2)
    deflection, load = load_driven_deflection(strut_mass)
    assert load == pytest.approx(strut_mass * G, rel=1e-12)
    assert landing.stroke[-1] == pytest.approx(deflection, rel=1e-5)
    assert landing.force[-1] == pytest.approx(strut_mass * G, rel=1e-5)
    assert landing.tyreForce[-1] == pytest.approx((M1 + M2) * (1 - lift) * G, rel=1e-5)


def test_damper_dissipation_is_the_energy_the_landing_loses(session):
    """The oracle's damperDissipation (the integral of damping strokeRate^2 dt) against the
    work-energy balance of the single-mass rig: what the mass lost less what the spring
    still holds; and the net work of the first cycle is not it where the mass stays down."""
    from oracle.figures import summary

    landing = session.land(1e-5, 0.3, c_d=3000.0)
    s = summary(landing, M1, G)
    lost = landing.energy[0] - landing.energy[-1] - GEAR.spring_energy(landing.stroke[-1])
    assert s["damperDissipation"] == pytest.approx(lost, rel=5e-3)
    undamped = summary(session.land(1e-5, 0.3), M1, G)
    assert undamped["damperDissipation"] == 0.0


# --------------------------------------------------------------------------
# three masters on the SSP


def test_omsimulator_runs_the_two_mass_ssp(tmp_path, reference):
    tool = fmi_tools.require_tool(fmi_tools.OMSIMULATOR)
    proc, result = omsimulator_lua(tool, SSP, tmp_path, 1e-5)
    out = proc.stdout + proc.stderr
    # No warning or error (a touchdown is an ordinary event, logged with fmi2OK): with
    # nothing to count, OMSimulator prints no closing "N warnings / N errors".
    assert proc.returncode == 0, out
    assert not [line for line in out.splitlines() if line.startswith(("warning:", "error:"))], out
    r = read_csv(result, ["time", "DropTestTwoMass.root.rig.stroke", "DropTestTwoMass.root.rig.tyreForce"])
    assert r["time"][-1] == pytest.approx(0.3)
    x_max = r["DropTestTwoMass.root.rig.stroke"].max()
    assert x_max == pytest.approx(reference["max_stroke"], rel=0.01)
    assert r["DropTestTwoMass.root.rig.tyreForce"].max() == pytest.approx(reference["peak_tyre"], rel=0.02)


def test_fmpy_simulate_ssp_runs_the_two_mass_ssp(ssd, reference):
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet

    # simulate_ssp does not read the SSP's bindings: they are given as its parameter set
    # (Booleans as 1.0 / 0.0, as fmpy converts them).
    params = [
        Parameter(name=name, value=1.0 if value == "true" else 0.0 if value == "false" else float(value))
        for name, (_, value) in bindings(ssd).items()
    ]
    r = simulate_ssp(str(SSP), stop_time=0.15, step_size=1e-5, parameter_set=ParameterSet(parameters=params))
    assert r["rig.stroke"].max() == pytest.approx(reference["max_stroke"], rel=0.01)


def test_libcosim_runs_the_two_mass_ssp(tmp_path, reference):
    folder = tmp_path / "ssp"
    with zipfile.ZipFile(SSP) as z:
        z.extractall(folder)
    proc = subprocess.run(
        [sys.executable, "-c", LIBCOSIM_RUN, str(folder), str(10_000), str(15_000)],
        capture_output=True,
        text=True,
        timeout=180,
    )
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    import json

    r = json.loads(proc.stdout.strip().splitlines()[-1])
    assert r["ok"], out
    assert r["max_stroke"] == pytest.approx(reference["max_stroke"], rel=0.01)
    assert math.isclose(r["end_ns"], 0.15e9)
