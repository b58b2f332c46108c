"""The landing co-simulated: DropTestRig on FourBarLandingGearStroke.

- target/ssp/DropTest.ssp (from `cargo run --release`) read as XML, and run
  by three masters: OMSimulator, fmpy's simulate_ssp and libcosim;
- the two FMUs coupled by the fixed-step master of python/fourbar/droptest
  (Gauss-Seidel, rig first, zero-order hold; see its cosim.py), which checks
  that every FMI call returns fmi2OK: the energy balance, the order of the
  error, the damper, snap-through and the stop;
- scripts/drop-test's core on a coarse step.

The expected maximum strokes come from the energy balance of physics.md
solved in Python (python/fourbar/droptest/balance.py: closed-form geometry
and bisection), never from the FMUs under test; the nominal one is also held
against physics.md's 70.62 mm, which the Rust core's tests derive on their own.
"""

import csv
import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import fmi_tools
import numpy as np
import pytest
from fourbar.droptest import balance
from oracle.cosim import FmiStatusError, Session
from oracle.figures import summary

REPO = Path(__file__).resolve().parents[2]
SSP = REPO / "target" / "ssp" / "DropTest.ssp"
RIG_FMU = REPO / "target" / "fmu" / "DropTestRig.fmu"
GEAR_FMU = REPO / "target" / "fmu" / "FourBarLandingGearStroke.fmu"


NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "oms": "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd",
}
CONNECTIONS = {
    ("rig", "stroke", "gear", "stroke"),
    ("rig", "strokeRate", "gear", "strokeRate"),
    ("gear", "force", "rig", "gearForce"),
}
MASS, G = 40.0, 9.81
X_BALANCE = balance.max_stroke(mass=MASS, sink_speed=2.0, g=G)  # the nominal landing, m
# The non-default binding case: rig.mass = 60 kg and rig.sinkSpeed = 3 m/s. Had a
# master ignored either, it would land at 70.6, 94.6 or 109.7 mm, not 149.4 mm.
BOUND = {"mass": 60.0, "sinkSpeed": 3.0}
X_BOUND = balance.max_stroke(mass=60.0, sink_speed=3.0, g=G)
K_STOP = 1e7  # N/m, the gear's default
NS_PER_S = 1_000_000_000  # libcosim's time unit


@pytest.fixture(scope="module", autouse=True)
def built():
    for path in (SSP, RIG_FMU, GEAR_FMU):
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


@pytest.fixture(scope="module")
def unpacked(tmp_path_factory):
    """The SSP unpacked (libcosim reads a folder)."""
    folder = tmp_path_factory.mktemp("ssp")
    with zipfile.ZipFile(SSP) as z:
        z.extractall(folder)
    return folder


@pytest.fixture(scope="module")
def bound_ssp(tmp_path_factory):
    """A copy of DropTest.ssp binding rig.mass = 60 and rig.sinkSpeed = 3, as an
    SSP file and unpacked."""
    return rebound(tmp_path_factory.mktemp("bound"), BOUND)


def rebound(folder, bound):
    """A copy of DropTest.ssp in folder with the rig's bindings of `bound`
    changed, as an SSP file and unpacked."""
    for prefix, uri in NS.items():
        ET.register_namespace(prefix, uri)
    with zipfile.ZipFile(SSP) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
        rig = root.find(".//ssd:Component[@name='rig']", NS)
        changed = set()
        for p in rig.iterfind(".//ssv:Parameter", NS):
            if p.get("name") in bound:
                p.find("ssv:Real", NS).set("value", repr(bound[p.get("name")]))
                changed.add(p.get("name"))
        assert changed == set(bound), f"DropTest.ssp binds {changed} of {set(bound)}"
        ssd_text = ET.tostring(root, encoding="utf-8", xml_declaration=True)
        path = folder / "DropTestBound.ssp"
        with zipfile.ZipFile(path, "w") as out:
            for item in z.infolist():
                data = ssd_text if item.filename == "SystemStructure.ssd" else z.read(item.filename)
                out.writestr(item, data)
    unpacked = folder / "unpacked"
    with zipfile.ZipFile(path) as z:
        z.extractall(unpacked)
    return path, unpacked


def rel_error(x, expected):
    return x / expected - 1.0


def test_the_energy_balance_is_physics_mds():
    """The Python bisection against physics.md's 70.62 mm (docs/model.md: 70.623 mm)."""
    assert X_BALANCE == pytest.approx(0.070623, abs=5e-7)
    assert balance.Gear().travel == pytest.approx(0.554256, abs=5e-7)
    assert balance.Gear().spring_energy(balance.Gear().travel) == pytest.approx(1280.0, rel=1e-12)


# --------------------------------------------------------------------------
# the SSP file


def test_ssp_holds_the_system_structure_and_both_fmus(ssd):
    with zipfile.ZipFile(SSP) as z:
        names = set(z.namelist())
        assert "SystemStructure.ssd" in names
        sources = {c.get("name"): c.get("source") for c in ssd.iterfind(".//ssd:Component", NS)}
        assert sources == {"rig": "resources/DropTestRig.fmu", "gear": "resources/FourBarLandingGearStroke.fmu"}
        for name, fmu in (("rig", RIG_FMU), ("gear", GEAR_FMU)):
            assert z.read(sources[name]) == fmu.read_bytes(), f"{sources[name]} is not target/fmu/{fmu.name}"
    assert {n for n in names if n.startswith("resources/")} == set(sources.values())


def test_ssp_connects_stroke_rate_and_force(ssd):
    found = {
        (c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
        for c in ssd.iterfind("ssd:System/ssd:Connections/ssd:Connection", NS)
    }
    assert found == CONNECTIONS


def test_ssp_binds_the_nominal_undamped_landing(ssd):
    def bindings(component):
        c = ssd.find(f".//ssd:Component[@name='{component}']", NS)
        return {p.get("name"): float(p.find("ssv:Real", NS).get("value")) for p in c.iterfind(".//ssv:Parameter", NS)}

    rig, gear = bindings("rig"), bindings("gear")
    assert rig == {"mass": 40.0, "sinkSpeed": 2.0, "liftFactor": 0.0}
    assert gear["c_d"] == 0.0
    assert {k: gear[k] for k in ("a", "b", "L0", "k_s")} == {"a": 0.2, "b": 0.3, "L0": 0.24, "k_s": 1e5}


def test_ssp_default_experiment_and_omsimulator_step(ssd):
    experiment = ssd.find("ssd:DefaultExperiment", NS)
    assert (float(experiment.get("startTime")), float(experiment.get("stopTime"))) == (0.0, 0.3)
    master = ssd.find(
        "ssd:System/ssd:Annotations/ssc:Annotation[@type='org.openmodelica']/"
        "oms:Annotations/oms:SimulationInformation/oms:FixedStepMaster",
        NS,
    )
    assert master is not None, "no OMSimulator FixedStepMaster annotation on the system"
    assert 0.0 < float(master.get("stepSize")) <= 1e-4


# --------------------------------------------------------------------------
# three masters on the SSP file


def read_csv(path, columns):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {c: np.array([float(r[c]) for r in rows]) for c in columns}


def omsimulator_lua(tool, ssp, tmp_path, step_size):
    """The SSP imported in a Lua script with the communication step set
    (oms_setFixedStepSize: OMSimulator's --stepSize leaves an SSP's
    FixedStepMaster alone); the stop time is the SSP's 0.3 s."""
    result = tmp_path / "lua.csv"
    script = tmp_path / "run.lua"
    script.write_text(f"""
oms_setTempDirectory("{(tmp_path / "oms").as_posix()}")
local model, status = oms_importFile("{Path(ssp).as_posix()}")
assert(status == 0, "oms_importFile")
assert(oms_setFixedStepSize(model .. ".root", {step_size!r}) == 0, "oms_setFixedStepSize")
assert(oms_setResultFile(model, "{result.as_posix()}") == 0, "oms_setResultFile")
local stop = oms_getStopTime(model)
print("stopTime " .. stop)
assert(oms_instantiate(model) == 0, "oms_instantiate")
assert(oms_initialize(model) == 0, "oms_initialize")
assert(oms_simulate(model) == 0, "oms_simulate")
assert(oms_terminate(model) == 0, "oms_terminate")
oms_delete(model)
""")
    (tmp_path / "oms").mkdir()
    proc = subprocess.run([tool, str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    return proc, result


def check_omsimulator_log(proc, stop_time=0.3):
    """OMSimulator stops a run at any status other than fmi2OK and prints the
    FMUs' warning-status messages: there are none. A touchdown is an ordinary
    event (the gear's 'contact begins' has status fmi2OK, which a release
    build of OMSimulator does not show); this landing neither snaps through nor
    bottoms."""
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    # With nothing to count, OMSimulator prints no closing "N warnings / N errors".
    complaints = [line for line in out.splitlines() if line.startswith(("warning:", "error:"))]
    assert complaints == [] and "errors" not in out.replace("info:    0 errors", ""), out


def test_omsimulator_runs_the_ssp_at_its_own_step(tmp_path):
    """The command line, the SSP's FixedStepMaster step (1e-4 s). The command
    line's --stopTime (default 1 s) overrides the SSP's DefaultExperiment, so
    it is given: 0.3 s, one landing."""
    tool = fmi_tools.require_tool(fmi_tools.OMSIMULATOR)
    result = tmp_path / "r.csv"
    proc = subprocess.run(
        [tool, str(SSP), "--stopTime=0.3", f"--resultFile={result}"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    check_omsimulator_log(proc)
    r = read_csv(result, ["time", "DropTest.root.rig.stroke"])
    assert r["time"][-1] == pytest.approx(0.3)
    assert np.all(np.diff(r["time"]) <= 1e-4 + 1e-12), "the FixedStepMaster step is 1e-4 s"
    err = rel_error(r["DropTest.root.rig.stroke"].max(), X_BALANCE)
    assert abs(err) < 0.01, f"OMSimulator at 1e-4 s: x_max off the energy balance by {err:.2e}"


def test_omsimulator_at_1e_5_s(tmp_path):
    tool = fmi_tools.require_tool(fmi_tools.OMSIMULATOR)
    proc, result = omsimulator_lua(tool, SSP, tmp_path, 1e-5)
    check_omsimulator_log(proc)
    assert "stopTime 0.3" in proc.stdout, "the SSP's DefaultExperiment"
    r = read_csv(result, ["time", "DropTest.root.rig.stroke"])
    assert r["time"][-1] == pytest.approx(0.3)
    assert np.diff(r["time"]).max() == pytest.approx(1e-5, rel=1e-6)
    err = rel_error(r["DropTest.root.rig.stroke"].max(), X_BALANCE)
    assert abs(err) < 0.01, f"OMSimulator at 1e-5 s: x_max off the energy balance by {err:.2e}"


def test_fmpy_simulate_ssp_at_1e_5_s():
    from fmpy.ssp.simulation import simulate_ssp

    # simulate_ssp ignores the SSP's DefaultExperiment (so the stop time is
    # given) and its parameter bindings (so the FMUs run on their own start
    # values, which are the SSP's nominal landing: no binding is tested here).
    r = simulate_ssp(str(SSP), stop_time=0.3, step_size=1e-5)
    assert r["time"][-1] == pytest.approx(0.3, abs=2e-5)
    assert np.diff(r["time"]).max() == pytest.approx(1e-5, rel=1e-6)
    err = rel_error(r["rig.stroke"].max(), X_BALANCE)
    assert abs(err) < 0.01, f"fmpy simulate_ssp at 1e-5 s: x_max off the energy balance by {err:.2e}"


# libcosim runs in a child process, so that its global log level stays out of
# the other tests and its log (boost.log, on stdout) is the child's to read.
LIBCOSIM_RUN = """
import json, os, sys
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver

folder, step_ns, steps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
# libcosim steps its slaves on a thread pool; on two idle cores the hand-offs
# cost about 80 us per step (2.7 s for 30000 steps), on one core 10 us.
if hasattr(os, "sched_setaffinity"):
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
log_output_level(CosimLogLevel.WARNING)  # the FMUs' warning-status messages still show
ex = CosimExecution.from_ssp_file(ssp_path=folder, step_size=step_ns)
rig = {s.name.decode(): s.index for s in ex.slave_infos()}["rig"]
stroke = {v.name.decode(): v.reference for v in ex.slave_variables(rig)}["stroke"]
observer = CosimObserver.create_time_series(buffer_size=steps + 10)
ex.add_observer(observer)
assert observer.start_time_series(rig, stroke, CosimVariableType.REAL)
ok = ex.step(steps)  # all steps in one call
_, _, x = observer.time_series_real_samples(rig, stroke, from_step=0, sample_count=steps + 1)
print(json.dumps({"ok": ok, "end_ns": ex.status().current_time, "samples": len(x), "max_stroke": max(x)}))
"""


def libcosim_run(folder, step_size, stop_time=0.3):
    """libcosim's from_ssp_file on the SSP folder at a fixed step (s): (max
    stroke in m, end time in s); its log checked: no FMU warning and no error."""
    step_ns = int(round(step_size * NS_PER_S))
    steps = int(round(stop_time / step_size))
    proc = subprocess.run(
        [sys.executable, "-c", LIBCOSIM_RUN, str(folder), str(step_ns), str(steps)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    *log, last = proc.stdout.strip().splitlines()
    r = json.loads(last)
    assert r["ok"], f"libcosim stopped: {out}"
    assert r["samples"] >= steps
    # libcosim logs the FMUs' warnings and errors: none (a touchdown is an
    # ordinary event, logged with fmi2OK, and this landing has no limit).
    fmi = [line for line in log if "FMI status=" in line]
    assert fmi == [], out
    assert "error" not in out.lower(), out
    return r["max_stroke"], r["end_ns"] / NS_PER_S


def test_libcosim_from_ssp_file_at_1e_5_s(unpacked):
    x_max, end = libcosim_run(unpacked, 1e-5)
    assert end == pytest.approx(0.3)
    err = rel_error(x_max, X_BALANCE)
    assert abs(err) < 0.01, f"libcosim at 1e-5 s: x_max off the energy balance by {err:.2e}"


def test_omsimulator_honours_a_non_default_binding(bound_ssp, tmp_path):
    tool = fmi_tools.require_tool(fmi_tools.OMSIMULATOR)
    path, _ = bound_ssp
    proc, result = omsimulator_lua(tool, path, tmp_path, 1e-5)
    check_omsimulator_log(proc)
    r = read_csv(result, ["DropTest.root.rig.stroke", "DropTest.root.rig.strokeRate"])
    assert r["DropTest.root.rig.strokeRate"][0] == 3.0, "the bound sink speed at t = 0"
    err = rel_error(r["DropTest.root.rig.stroke"].max(), X_BOUND)
    assert abs(err) < 0.01, f"OMSimulator, 60 kg at 3 m/s: x_max off the energy balance by {err:.2e}"


def test_omsimulator_shows_a_snap_through_but_no_touchdown(tmp_path):
    """A touchdown is an ordinary event (fmi2OK), a snap-through a limit the
    user must see (logged with a warning's severity): OMSimulator, which shows
    only an FMU's warnings and errors, shows one warning for the 5 m/s landing
    (which snaps through, docs/drop-test.md), where the snap-through begins,
    and nothing for its contact."""
    tool = fmi_tools.require_tool(fmi_tools.OMSIMULATOR)
    path, _ = rebound(tmp_path, {"sinkSpeed": 5.0})
    proc, _ = omsimulator_lua(tool, path, tmp_path, 1e-5)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    warnings = [line for line in out.splitlines() if line.startswith("warning:")]
    assert len(warnings) == 1, out
    assert warnings[0].startswith("warning: [fmi2Warning] gear/logEvents: fmi2DoStep: t = "), warnings
    assert ": snap-through begins: " in warnings[0], warnings
    assert "contact begins" not in out and "error" not in out.replace("info:    0 errors", ""), out


def test_libcosim_honours_a_non_default_binding(bound_ssp):
    _, folder = bound_ssp
    x_max, end = libcosim_run(folder, 1e-5)
    assert end == pytest.approx(0.3)
    err = rel_error(x_max, X_BOUND)
    assert abs(err) < 0.01, f"libcosim, 60 kg at 3 m/s: x_max off the energy balance by {err:.2e}"


# --------------------------------------------------------------------------
# the FMUs through the zero-order-hold master


def test_undamped_landing_meets_the_energy_balance_to_0_1_percent_at_2e_5_s(session):
    landing = session.land(2e-5, 0.12)
    err = rel_error(landing.stroke.max(), X_BALANCE)
    # The held force lags the growing force, so the mass goes a little too far.
    assert 0.0 < err < 1e-3, f"x_max off the energy balance by {err:.2e}"


def test_max_stroke_error_is_first_order_in_the_step(session):
    steps = (4e-4, 2e-4, 1e-4, 5e-5)
    errors = [rel_error(session.land(h, 0.12).stroke.max(), X_BALANCE) for h in steps]
    ratios = [a / b for a, b in zip(errors, errors[1:])]
    for h, ratio in zip(steps, ratios):
        assert 1.7 <= ratio <= 2.3, f"error ratio {ratio:.3f} from h = {h:g} s to h/2 (errors {errors})"


def test_a_damper_dissipates_energy(session):
    """c_d = 0, 1000, 3000 N.s/m: the maximum stroke, the lift-off speed and the
    rig's energy after the landing all fall. At 3 m/s all three lift off; at the
    SSP's 2 m/s the stiffest damper keeps the mass on the ground."""
    for v0, lifts_off in ((3.0, (True, True, True)), (2.0, (True, True, False))):
        runs = [session.land(1e-5, 0.3, sinkSpeed=v0, c_d=c_d) for c_d in (0.0, 1000.0, 3000.0)]
        s = [summary(r, MASS, G) for r in runs]
        assert tuple(x["lifts_off"] for x in s) == lifts_off, f"{v0} m/s"
        strokes = [x["max_stroke"] for x in s]
        speeds = [x["lift_off_speed"] if x["lifts_off"] else 0.0 for x in s]
        assert strokes[0] > strokes[1] > strokes[2], f"{v0} m/s: max strokes {strokes}"
        assert speeds[0] > speeds[1] > speeds[2], f"{v0} m/s: lift-off speeds {speeds}"
        # Undamped, the mass leaves at its sink speed (within the hold's energy gain).
        assert speeds[0] == pytest.approx(v0, rel=1e-3)
        # The rig's own energy output (1/2 m v^2 + m g z) at the end of the run.
        energy = [r.energy[-1] for r in runs]
        assert energy[0] == pytest.approx(0.5 * MASS * v0**2, rel=1e-3)
        assert energy[0] > energy[1] > energy[2], f"{v0} m/s: the rig's energy at 0.3 s {energy}"
        if not lifts_off[2]:
            landing = runs[2]
            after = landing.t > s[2]["time_of_max_stroke"]
            assert landing.force[after].min() > 0.0, "the mass stays on the ground"


FLAG_NAMES = {"contact": "contact", "snapThrough": "snap-through", "bottomed": "bottomed"}


def check_episodes(landing, expected):
    """The run went on to the end, each flag follows its limit (Co-Simulation:
    the plain sign at each step's end), and the gear logged one message where
    each condition began (status fmi2OK for contact, an ordinary event; warning
    status for a snap-through or a bottoming, a limit the user must see; every
    call returning fmi2OK: the master checks every status) and one where it
    ended."""
    assert landing.t[-1] == pytest.approx(0.3) and len(landing.t) == 30001
    x, limits = landing.stroke, landing.limits
    np.testing.assert_array_equal(landing.flags["contact"], x > 0.0)
    np.testing.assert_array_equal(landing.flags["snapThrough"], x > limits["strokeAtCapacity"])
    np.testing.assert_array_equal(landing.flags["bottomed"], x > limits["travel"])
    got = {name: bool(landing.flags[name].any()) for name in FLAG_NAMES}
    assert got == expected
    events = [(status, text.split(": ")[2]) for (instance, status, text) in landing.events()]
    assert all(instance == "gear" for (instance, _, _) in landing.events())
    for flag, name in FLAG_NAMES.items():
        mine = [(s, what) for (s, what) in events if what.startswith(name)]
        begins = 0 if flag == "contact" else 1
        assert mine == ([(begins, f"{name} begins"), (0, f"{name} ends")] if expected[flag] else []), events
    others = [m for m in landing.messages if m[2] != "logEvents"]
    assert others == [], others


@pytest.mark.parametrize("v0, snap", [(4.0, False), (5.0, True)])
def test_snap_through_above_4_49_m_per_s(session, v0, snap):
    landing = session.land(1e-5, 0.3, sinkSpeed=v0)
    check_episodes(landing, {"contact": True, "snapThrough": snap, "bottomed": False})


@pytest.mark.parametrize("v0, bottomed", [(7.0, False), (7.6, True)])
def test_bottoming_above_7_31_m_per_s_and_the_stop_holds(session, v0, bottomed):
    """At 1e-5 s (1257 steps per stop period, 2 pi sqrt(m / k_stop) = 12.6 ms)
    the overshoot beyond the travel is the energy balance's: the energy left at
    the end of travel taken by the stop, 4.35 mm at 7.6 m/s."""
    landing = session.land(1e-5, 0.3, sinkSpeed=v0)
    check_episodes(landing, {"contact": True, "snapThrough": True, "bottomed": bottomed})
    beyond = landing.stroke.max() - landing.limits["travel"]
    if bottomed:
        expected = balance.stop_overshoot(K_STOP, mass=MASS, sink_speed=v0, g=G)
        assert 0.0 < beyond < 0.010, f"{beyond * 1e3:.3f} mm beyond the travel"
        assert beyond == pytest.approx(expected, rel=0.01)
        assert landing.force.max() == pytest.approx(K_STOP * expected, rel=0.01)
    else:
        assert beyond < 0.0


def test_the_stop_needs_a_step_of_1e_4_s(session):
    """The zero-order hold feeds energy into the stop: at 1e-4 s (126 steps per
    period) the overshoot is within 3 % of the balance, at 1e-3 s (13) it is not
    within 10 %."""
    expected = balance.stop_overshoot(K_STOP, mass=MASS, sink_speed=7.6, g=G)
    error = {}
    for h in (1e-4, 1e-3):
        landing = session.land(h, 0.3, sinkSpeed=7.6)
        error[h] = rel_error(landing.stroke.max() - landing.limits["travel"], expected)
    assert 0.0 < error[1e-4] < 0.03 and error[1e-3] > 0.10, error


def test_the_master_fails_on_a_status_other_than_ok(session):
    """The status check can fail: a negative damper is refused (fmi2Error)."""
    with pytest.raises(FmiStatusError, match="gear: fmi2SetReal returned fmi2Error"):
        session.land(1e-4, 0.01, c_d=-1.0)


@pytest.mark.parametrize(
    "params, message",
    [
        ({"liftFactor": 1.5}, "liftFactor = 1.5 is above its maximum 1"),
        ({"liftFactor": -0.1}, "liftFactor = -0.1 is below its minimum 0"),
        ({"sinkSpeed": -2.0}, "sinkSpeed = -2 m/s is below its minimum 0"),
    ],
)
def test_the_rig_refuses_lift_and_sink_speed_outside_their_bounds(session, params, message):
    """0.2.0's physical bounds, the modelDescription's min and max: refused
    with fmi2Error and a message naming the bound; the bounds themselves pass."""
    first = len(session.log.records)
    with pytest.raises(FmiStatusError, match="rig: fmi2SetReal returned fmi2Error"):
        session.land(1e-3, 0.01, **params)
    logged = [record[3] for record in session.log.records[first:]]
    assert any(message in text for text in logged), logged
    for edge in ({"liftFactor": 0.0, "sinkSpeed": 0.0, "dropHeight": 0.01}, {"liftFactor": 1.0}):
        session.land(1e-3, 0.01, **edge)


# --------------------------------------------------------------------------
# scripts/drop-test


def test_drop_test_script_on_a_coarse_step(tmp_path):
    """The script's core (fourbar.droptest.cli.generate) at 1e-4 s into a
    temporary docs folder: the figures, the page, and its checks of its own
    prose all pass."""
    from fourbar.droptest import cli as module

    r = module.generate(tmp_path, step_size=1e-4, progress=lambda _: None)
    for name in ("drop_test_time.png", "drop_test_loops.png", "drop_test_hard.png"):
        path = tmp_path / "figures" / name
        assert path.is_file() and path.stat().st_size > 10_000, name
    page = (tmp_path / "drop-test.md").read_text()
    assert "{" not in page and "}" not in page, "a template field left unfilled"
    assert "| 2 | 0 | " in page and "| 3 | 3000 | " in page
    nominal = next(row for row in r["balance"] if row["sink_speed"] == 2.0)
    assert nominal["balance"] == pytest.approx(X_BALANCE, rel=1e-12)
    assert 0.0 < nominal["error"] < 2e-3  # 1.4e-3 at 1e-4 s


def test_committed_page_is_the_scripts_output():
    """docs/drop-test.md is generated: its header names the script and its template."""
    page = (REPO / "docs" / "drop-test.md").read_text()
    assert "Generated by `scripts/drop-test`" in page
    for name in ("drop_test_time.png", "drop_test_loops.png", "drop_test_hard.png"):
        assert (REPO / "docs" / "figures" / name).is_file(), name
        assert f"(figures/{name})" in page
    assert os.access(REPO / "scripts" / "drop-test", os.X_OK)
