"""fourbar land (issue 22): a JSBSim aircraft on the four-bar gear units. The oracles are
JSBSim's own mass properties and gravity, the contact points of the aircraft file read here,
and the wheel's momentum balance on the airframe's own ground speed."""

import json
import math
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import jsbsim
import pytest
from fourbar.land import coupling, summary

REPO = Path(__file__).resolve().parents[2]

UAV = REPO / "python" / "fourbar" / "land" / "aircraft" / "fourbar_uav" / "fourbar_uav.xml"


def contacts_x(path):
    root = ET.parse(path).getroot()
    cg = float(root.find("mass_balance/location/x").text)
    xs = {c.get("name"): float(c.find("location/x").text) for c in root.iter("contact") if c.get("type") == "BOGEY"}
    return cg, xs


def test_the_uav_file_loads_trims_and_runs_in_jsbsim():
    fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
    fdm.set_debug_level(0)
    fdm.set_aircraft_path(str(UAV.parent.parent))
    assert fdm.load_model("fourbar_uav")
    fdm["ic/h-agl-ft"] = 2.5
    assert fdm.run_ic()
    fdm["simulation/do_simple_trim"] = 2  # on the ground
    for _ in range(2000):
        assert fdm.run()
    assert fdm["inertia/weight-lbs"] * 0.45359237 == pytest.approx(90.0, rel=1e-6)
    assert all(fdm[f"gear/unit[{i}]/WOW"] == 1.0 for i in range(3))


@pytest.fixture(scope="module")
def rest():
    return coupling.land("fourbar_uav", coupling.Setup(condition="rest", stop_time=4.0))


def test_at_rest_the_units_carry_the_support_and_the_nose_its_moment_share(rest):
    final = {n: rest.trace[n]["verticalForce"][-1] for n in rest.units}
    # m (g - omega_E^2 r cos^2 lat) from JSBSim's own mass, gravity and position
    assert sum(final.values()) == pytest.approx(rest.support, rel=1e-3)
    cg, xs = contacts_x(UAV)
    x_main = xs["LEFT_MAIN"]
    share = rest.support * (x_main - cg) / (x_main - xs["NOSE"])
    assert final["NOSE"] == pytest.approx(share, rel=1e-3)


def test_a_symmetric_level_landing_loads_both_mains_alike():
    landing = coupling.land("fourbar_uav", coupling.Setup(condition="level", stop_time=0.3, earth_rotation=False))
    left, right = landing.trace["LEFT_MAIN"], landing.trace["RIGHT_MAIN"]
    peak = max(left["verticalForce"])
    assert peak > 1000.0
    for key in ("verticalForce", "dragForce", "stroke"):
        scale = max(abs(x) for x in left[key])
        assert max(abs(a - b) for a, b in zip(left[key], right[key])) <= 1e-9 * scale


def test_each_units_drag_impulse_over_its_spin_up_is_the_wheels_momentum():
    landing = coupling.land("fourbar_uav", coupling.Setup(condition="level", stop_time=0.3))
    for n in landing.units:
        got = summary.drag_impulse(landing, n)
        assert got is not None, n
        impulse, expected = got
        # I_w v_x / r_w^2 with v_x the contact patch's ground speed (the airframe's) at the
        # spin-up's end, where the rim speed is within the slip kappa of it: the impulse is
        # I_w omega / r_w = I_w v_x (1 + kappa) / r_w^2, to the change of v_x over a step
        _, _, end = summary.spin_up(landing, n)
        kappa = landing.trace[n]["slip"][end]
        assert abs(kappa) < summary.SPIN_UP_SLIP
        assert impulse / expected - 1.0 == pytest.approx(kappa, abs=1e-4), n
        assert impulse == pytest.approx(expected, rel=2e-3), n


@pytest.mark.parametrize("name", ["c172p", "J3Cub"])
def test_jsbsims_aircraft_land_on_units_sized_from_their_static_loads(name, tmp_path):
    out = tmp_path / name
    r = subprocess.run(
        [sys.executable, "-m", "fourbar.land", "--aircraft", name, "--out", str(out), "--stop-time", "0.3"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["weight"] > 4000.0
    for u in s["units"]:
        for key in (
            "name",
            "peakVerticalForce",
            "peakDragForce",
            "peakSideForce",
            "maxStroke",
            "finalVerticalForce",
            "spinUpTime",
        ):
            assert key in u
        # sized so that the static load is the paper's 40 kg fraction of the capacity
        assert u["staticLoad"] / u["capacity"] == pytest.approx(392.26650 / 3580.8985723, rel=1e-5)
    assert (out / "history.parquet").is_file() and (out / "report.md").is_file()
    assert "finalPitch" in s


@pytest.mark.parametrize(
    "args, message",
    [
        (["--aircraft", "no-such-plane"], "unknown aircraft"),
        (["--set", "TAIL.gear.k_s=1e5"], "no BOGEY contact 'TAIL'"),
        (["--set", "LEFT_MAIN.gear.k_s=1e4"], "cannot carry its static load"),
        (["--condition", "sideways"], "invalid choice"),
    ],
)
def test_bad_input_gets_one_line_and_status_2(args, message, tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "fourbar.land", "--out", str(tmp_path), *args],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and "Traceback" not in r.stderr


def test_units_in_the_air_skip_steps_without_changing_the_landing():
    """A unit in the air is stepped in one step when it next touches: the landing matches the one
    whose wheels have a (negligible) bearing damping, which steps every unit every step."""
    coast = coupling.land("fourbar_uav", coupling.Setup(condition="tail-down", stop_time=0.3))
    every = coupling.Setup(condition="tail-down", stop_time=0.3)
    every.overrides = {n: {("wheel", "bearingDamping"): 1e-300} for n in coast.units}
    stepped = coupling.land("fourbar_uav", every)
    nose = coast.trace["NOSE"]["verticalForce"]
    first = next(i for i, f in enumerate(nose) if f > 0.0)
    assert first > 100  # the nose was in the air for a while, then touched
    for n in coast.units:
        for key in ("verticalForce", "dragForce", "spin"):
            a, b = coast.trace[n][key], stepped.trace[n][key]
            scale = max(abs(x) for x in b)
            assert max(abs(x - y) for x, y in zip(a, b)) <= 1e-9 * scale, (n, key)


@pytest.fixture(scope="module")
def level_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("level")
    r = subprocess.run(
        [sys.executable, "-m", "fourbar.land", "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    return out, json.loads((out / "summary.json").read_text())


def test_the_report_states_the_difference_to_certifys_limit_drop(level_run):
    out, s = level_run
    drop = s["limitDrop"]
    main = next(u for u in s["units"] if u["name"] == drop["unit"])
    assert drop["landingPeakVerticalForce"] == main["peakVerticalForce"]
    assert drop["sinkSpeed"] == s["sinkSpeed"]
    diff = main["peakVerticalForce"] / drop["limitDrop"]["peakForce"] - 1.0
    page = (out / "report.md").read_text()
    assert f"{100 * diff:+.1f} %" in page
    assert f"{drop['limitDrop']['peakForce']:.1f} N" in page and "What the drop leaves out" in page
    assert (out / "landing_units.png").stat().st_size > 1000


def test_the_fitted_bogeys_hold_the_gears_static_stiffness_and_damping(level_run):
    """The fit against the stroke-driven FMU through fmpy: its force at the static stroke is the
    unit's static load, its stiffness and damping outputs are the BOGEY's coefficients."""
    import fmpy
    from fmpy.fmi2 import FMU2Slave

    _, s = level_run
    path = REPO / "target" / "fmu" / "FourBarLandingGearStroke.fmu"
    md = fmpy.read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = fmpy.extract(path)
    for u in s["bogeyComparison"]["units"]:
        unit = next(x for x in s["units"] if x["name"] == u["name"])
        fmu = FMU2Slave(
            guid=md.guid, unzipDirectory=unzipped, modelIdentifier="FourBarLandingGearStroke", instanceName="fit"
        )
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        for name, value in unit["gear"].items():
            fmu.setReal([vr[name]], [value])
        fmu.exitInitializationMode()
        fmu.setReal([vr["stroke"], vr["strokeRate"]], [u["staticStroke"], 0.0])
        fmu.doStep(0.0, 1e-3)
        force, stiffness, damping = fmu.getReal([vr["force"], vr["stiffness"], vr["damping"]])
        fmu.terminate()
        fmu.freeInstance()
        assert force == pytest.approx(unit["staticLoad"], rel=1e-9)
        assert u["springCoeff"] == pytest.approx(stiffness, rel=1e-5)
        assert u["dampingCoeff"] == pytest.approx(damping, rel=1e-5)
        # side by side: both gears landed and carried load
        assert u["bogeyPeakVerticalForce"] > 0.0 and u["gearPeakVerticalForce"] > 0.0


@pytest.mark.parametrize("condition", ["one-wheel", "tail-down"])
def test_units_touch_when_jsbsims_own_contacts_do(condition, tmp_path):
    """The units' contact geometry against JSBSim's: the original file's BOGEY contacts from the
    same initial state report weight on wheels (WOW) at the steps where our units first push."""
    from fourbar.land import aircraft

    landing = coupling.land("fourbar_uav", coupling.Setup(condition=condition, stop_time=0.1))
    ours = {
        n: next((i for i, f in enumerate(landing.trace[n]["verticalForce"]) if f > 0.0), None) for n in landing.units
    }
    fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
    fdm.set_debug_level(0)
    fdm.set_aircraft_path(str(UAV.parent.parent))
    assert fdm.load_model("fourbar_uav")
    fdm.set_dt(landing.step)
    coupling._initial(
        fdm,
        landing.airspeed,
        landing.sink_speed,
        math.radians(landing.pitch_deg),
        math.radians(landing.roll_deg),
        landing.height,
    )
    names = [c.name for c in aircraft.find("fourbar_uav").bogeys]
    theirs = {n: None for n in names}
    for k in range(len(landing.trace["time"])):
        for i, n in enumerate(names):
            if theirs[n] is None and fdm[f"gear/unit[{i}]/WOW"] > 0.5:
                theirs[n] = k
        fdm.run()
    # JSBSim's own gear pushes the airframe differently once it touches: compare the first touch
    # of each unit that touches before any other's force has had 50 steps to act
    order = sorted((i, n) for n, i in ours.items() if i is not None)
    assert order[0][1] == min((i, n) for n, i in theirs.items() if i is not None)[1]
    assert abs(theirs[order[0][1]] - order[0][0]) <= 1
    if len(order) > 1 and order[1][0] < 50:
        assert abs(theirs[order[1][1]] - order[1][0]) <= 2


@pytest.mark.parametrize(
    "args, said",
    [
        (["--sink-speed", "9"], "unit LEFT_MAIN snapped through"),
        (["--pitch", "30"], "crash: structure contact TAIL_SKID touched the ground"),
        (["--sink-speed", "9", "--step", "0.02", "--condition", "one-wheel"], "past the travel plus the stop's reach"),
    ],
)
def test_a_hard_landing_says_what_happened_and_still_writes(args, said, tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "fourbar.land", "--out", str(tmp_path), "--stop-time", "0.3", *args],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert said in r.stdout
    s = json.loads((tmp_path / "summary.json").read_text())
    assert said.split(": ")[-1] in (tmp_path / "report.md").read_text() or said in json.dumps(s)
    assert (tmp_path / "history.parquet").is_file()


def test_fourbar_land_mass_is_jsbsims_mass_and_keeps_the_units_sizing():
    """--mass: JSBSim's own mass is the one given (the file's 90 kg is JSBSim's conversion of
    it), and the units' parameters are those of the file's mass."""
    base = coupling.land("fourbar_uav", coupling.Setup(stop_time=0.01))
    heavy = coupling.land("fourbar_uav", coupling.Setup(stop_time=0.01, mass=110.0))
    assert heavy.mass == pytest.approx(110.0, rel=1e-12) and base.mass == pytest.approx(90.0, rel=1e-6)
    assert heavy.parameters == base.parameters
    assert heavy.static_loads == base.static_loads
    assert heavy.weight == pytest.approx(110.0 * 9.80665, rel=1e-12)
