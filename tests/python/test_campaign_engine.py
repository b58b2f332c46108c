"""The compiled campaign master (fourbar._engine, crates/campaign-engine)
against the reference master of tests/python/oracle/cosim.py: the same
landings bit for bit, the figures as the oracle's numpy computes them (oracle/figures.py), the stop after
a lift-off for good changing no figure, fmi2Reset between landings, a refused
landing as a failed row, and the SSP's component order not mattering."""

import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from oracle.cosim import Session
from oracle.figures import summary

try:
    from fourbar import _engine as engine
except ImportError as error:
    raise ImportError(f"{error}: run scripts/python-env (it builds the campaign engine)") from error

REPO = Path(__file__).resolve().parents[2]
SSP = REPO / "target" / "ssp" / "DropTest.ssp"

STEP, STOP = 1e-5, 0.3
# Landings of docs/drop-test.md: undamped, damped (lifting off and staying on
# the ground), a snap-through and a bottoming.
LANDINGS = [
    {"sinkSpeed": 2.0, "c_d": 0.0},
    {"sinkSpeed": 1.0, "c_d": 1000.0},
    {"sinkSpeed": 2.0, "c_d": 3000.0},
    {"sinkSpeed": 5.0, "c_d": 0.0},
    {"sinkSpeed": 7.6, "c_d": 0.0},
]
COMPONENT = {"sinkSpeed": "rig", "c_d": "gear", "mass": "rig", "liftFactor": "rig", "k_s": "gear"}


def names(params):
    return [(f"{COMPONENT[k]}.{k}", v) for k, v in params.items()]


@pytest.fixture(scope="module")
def system(tmp_path_factory):
    if not SSP.is_file():
        pytest.fail(f"{SSP} not found: run `cargo run --release` first", pytrace=False)
    return engine.System(str(SSP), str(tmp_path_factory.mktemp("engine") / "unpacked"))


@pytest.fixture(scope="module")
def reference():
    with Session() as s:
        yield {i: s.land(step_size=STEP, stop_time=STOP, **p) for i, p in enumerate(LANDINGS)}


@pytest.mark.parametrize("i", range(len(LANDINGS)))
def test_trajectory_bit_for_bit_with_cosim(system, reference, i):
    ref = reference[i]
    r = system.run(names(LANDINGS[i]), STOP, STEP, early_stop=False, record=True)
    assert r["status"] == "ok", r["message"]
    for mine, theirs in (("stroke", "stroke"), ("strokeRate", "strokeRate"), ("force", "force")):
        a = np.array(r[mine])
        b = getattr(ref, theirs)
        assert a.shape == b.shape
        diff = np.nonzero(a != b)[0]
        assert len(diff) == 0, f"{mine} differs first at point {diff[0]}: {a[diff[0]]!r} vs {b[diff[0]]!r}"
    assert np.array_equal(np.array(r["snapThroughFlag"]), ref.flags["snapThrough"])
    assert np.array_equal(np.array(r["bottomedFlag"]), ref.flags["bottomed"])


# The keys of a recorded landing's points (record=True).
TRACE = (
    "steps",
    "stroke",
    "strokeRate",
    "force",
    "damping",
    "springForce",
    "pinForce",
    "snapThroughFlag",
    "bottomedFlag",
)
PINS = ("pinForceA", "pinForceB", "pinForceC", "pinForceD")


def same(a, b):
    """Two rows equal to the bit, NaN equal to NaN."""
    assert a.keys() == b.keys()
    for k in a:
        assert a[k] == b[k] or (a[k] != a[k] and b[k] != b[k]), (k, a[k], b[k])
    return True


def sequential_work(f, x):
    w = 0.0
    for k in range(1, len(f)):
        w += 0.5 * (f[k] + f[k - 1]) * (x[k] - x[k - 1])
    return w


@pytest.mark.parametrize("i", range(len(LANDINGS)))
def test_figures_as_the_oracles(system, reference, i):
    ref = reference[i]
    r = system.run(names(LANDINGS[i]), STOP, STEP)
    full = system.run(names(LANDINGS[i]), STOP, STEP, early_stop=False, record=True)
    assert r["status"] == "ok", r["message"]
    m = summary(ref, mass=40.0, g=9.81, lift_factor=0.0)
    x, f = ref.stroke, ref.force
    i_max = int(np.argmax(x))
    # one of the points: the same bits
    assert r["maxStroke"] == x[i_max]
    assert r["timeOfMaxStroke"] == ref.t[i_max]
    assert r["peakForce"] == f.max()
    assert r["peakLoadFactor"] == f.max() / (40.0 * 9.81)
    assert r["inertiaLoadFactor"] == r["peakLoadFactor"] + 0.0
    after = np.nonzero(f[i_max:] <= 0)[0]
    if len(after):
        assert r["liftOffSpeed"] == -ref.strokeRate[i_max + after[0]]
        # the same formula as the oracle, from the same point: the same bits
        assert r["bounceHeight"] == m["bounce_height"]
    else:
        assert np.isnan(r["liftOffSpeed"])
        assert np.isnan(r["bounceHeight"]) and m["bounce_height"] is None
    # sums: in time order, bit for bit; numpy's pairwise sum within rounding
    first = int(np.argmax(f > 0))
    assert r["absorbedEnergy"] == sequential_work(f[first : i_max + 1], x[first : i_max + 1])
    assert r["absorbedEnergy"] == pytest.approx(m["absorbed_energy"], rel=1e-12)
    assert r["efficiency"] == pytest.approx(m["efficiency"], rel=1e-12)
    assert r["maxStroke"] == m["max_stroke"] and r["peakForce"] == m["peak_force"]
    d, xd = np.array(full["damping"]), ref.strokeRate
    expected = np.trapezoid(d * xd**2, dx=STEP)
    assert r["damperDissipation"] == pytest.approx(expected, rel=1e-12, abs=1e-15)
    if LANDINGS[i]["c_d"] == 0:
        assert r["damperDissipation"] == 0.0
    assert r["snapThrough"] == bool(ref.flags["snapThrough"].any())
    assert r["bottomed"] == bool(ref.flags["bottomed"].any())
    # the early stop changes no figure, to the bit
    for k, v in r.items():
        if k not in TRACE:
            assert v == full[k] or (v != v and full[k] != full[k]), k


@pytest.mark.parametrize("lift", [0.0, 0.5])
def test_the_bounce_height_of_an_undamped_landing_is_the_touchdown_speeds_flight(system, lift):
    """The oracle: the undamped gear gives back what it took, so the mass leaves the ground at
    its touchdown speed v0 and rises v0^2 / (2 g (1 - lambda)) with the lift on. The master's
    hold is first order: 5.6e-4 high at 1e-5 s, twice that at 2e-5 s."""
    params = [("rig.liftFactor", lift), ("rig.sinkSpeed", 2.0)]
    exact = 2.0**2 / (2 * 9.81 * (1 - lift))
    fine = system.run(params, STOP, STEP)["bounceHeight"] / exact - 1
    coarse = system.run(params, STOP, 2 * STEP)["bounceHeight"] / exact - 1
    assert abs(fine) < 1e-3, fine
    assert 1.7 < coarse / fine < 2.3, (fine, coarse)


def test_no_bounce_height_where_the_mass_stays_down_or_never_comes_back(system, tmp_path):
    stays = system.run(names({"sinkSpeed": 2.0, "c_d": 3000.0}), STOP, STEP)
    assert np.isnan(stays["liftOffSpeed"]) and np.isnan(stays["bounceHeight"])
    floats = system.run([("rig.liftFactor", 1.0)], STOP, STEP)
    assert floats["liftOffSpeed"] > 1.9 and np.isnan(floats["bounceHeight"]), "lift 1: no way down"
    if TWO_MASS_SSP.is_file():
        two = engine.System(str(TWO_MASS_SSP), str(tmp_path / "unpacked"))
        r = two.run([], 0.05, STEP)
        assert r["status"] == "ok" and np.isnan(r["bounceHeight"]), "the strut's stroke is no height"


def test_a_missing_bounce_height_is_null_in_the_parquet_and_passes_only_without_lift_off():
    """No NaN for bounceHeight in the results: null. A limit on it passes a landing that stays
    on the ground (no bounce) and fails one that lifts off and never comes back."""
    from types import SimpleNamespace

    from fourbar.campaign import campaign

    spec = SimpleNamespace(fixed={}, vary={}, variables={}, limits={"bounceHeight": 0.05})
    cols = {k: [1.0, 1.0, 1.0, float("nan")] for k in engine.FIGURES}
    cols["bounceHeight"] = [0.02, float("nan"), float("nan"), float("nan")]
    cols["liftOffSpeed"] = [0.6, float("nan"), 2.0, float("nan")]
    cols.update(snapThrough=[False] * 4, bottomed=[False] * 4, status=["ok", "ok", "ok", "failed"], message=[""] * 4)
    values = np.array([[1.0], [2.0], [3.0], [4.0]])
    omega_h = np.full(4, 0.01)
    t = campaign.batch_table(spec, ["rig.sinkSpeed"], values, 0, 4, cols, omega_h)
    bounce = t.column("bounceHeight")
    assert bounce.null_count == 3 and bounce.to_pylist() == [0.02, None, None, None]
    assert t.column("pass").to_pylist() == [True, True, False, False]
    assert t.column("failedLimits").to_pylist() == [[], [], ["bounceHeight"], None]
    assert np.isnan(t.column("liftOffSpeed").to_pylist()[1]), "the other figures keep their NaN"


def test_early_stop_after_lift_off_for_good(system):
    r = system.run(names(LANDINGS[0]), STOP, STEP)
    assert r["steps"] < 0.5 * STOP / STEP, "the undamped 2 m/s landing lifts off at about 0.11 s"
    back = system.run(names({"sinkSpeed": 1.0, "c_d": 0.0}), 1.0, STEP, early_stop=True)
    full = system.run(names({"sinkSpeed": 1.0, "c_d": 0.0}), 1.0, STEP, early_stop=False)
    # 1 m/s up comes back after 2 v / g = 0.204 s, well within 1 s: no stop, a second touchdown
    assert back["steps"] == full["steps"] == 100000
    assert back["peakForce"] == full["peakForce"]


def test_reset_between_landings_is_a_fresh_start(system):
    a = system.run(names(LANDINGS[1]), 0.05, STEP)
    system.run(names(LANDINGS[4]), 0.05, STEP)
    again = system.run(names(LANDINGS[1]), 0.05, STEP)
    assert same(a, again)


def test_a_refused_landing_is_a_failed_row(system):
    r = system.run([("rig.mass", -1.0)], 0.01, STEP)
    assert r["status"] == "failed"
    assert "rig" in r["message"] and "mass" in r["message"], r["message"]
    assert np.isnan(r["maxStroke"])
    ok = system.run([("rig.mass", 40.0)], 0.01, STEP)
    assert ok["status"] == "ok", "the next landing runs after a refusal"
    bad = system.run([("rig.nothing", 1.0)], 0.01, STEP)
    assert bad["status"] == "failed" and "nothing" in bad["message"]


def test_a_value_past_a_declared_bound_fails_the_landing_with_the_layers_message(system):
    """rig.tyreStiffness is unused on the single-mass rig, but the modelDescription
    declares min = 0 and the FMI layer enforces every declared bound: the FMU
    refuses -1 N/m with the layer's one message, and the row fails, saying so."""
    r = system.run([("rig.tyreStiffness", -1.0)], 0.01, STEP)
    assert r["status"] == "failed"
    assert r["message"] == (
        "rig: fmi2SetReal of tyreStiffness returned fmi2Error: "
        "fmi2SetReal: tyreStiffness = -1 N/m is below its minimum 0"
    )
    assert r["snapThrough"] is None and r["bottomed"] is None and np.isnan(r["peakForce"])
    assert system.run([("rig.tyreStiffness", 0.0)], 0.01, STEP)["status"] == "ok", "the bound itself is in"


def test_a_landing_past_the_stops_reach_stops_there_as_failed(system):
    """The stop's reach: past the travel by 100 capacities' worth of stop
    force. At 2e-2 s the stop (500 rad/s under 40 kg) is not resolved and a
    12 m/s bottoming overshoots; the landing stops at the first communication
    point past travel + reach (the last of its trace), and says so."""
    params = names({"sinkSpeed": 12.0, "c_d": 0.0})
    r = system.run(params, 0.3, 2e-2, early_stop=False, record=True)
    assert r["status"] == "failed", r
    travel, capacity, k_stop = 0.554256, 3580.9, 1e7
    limit = travel + 100 * capacity / k_stop
    stroke = np.array(r["stroke"])
    assert stroke[-1] > limit and (stroke[:-1] <= limit).all(), (stroke, limit)
    assert f"rig.stroke = {float(stroke[-1])!r} m is past the gear's travel 0.554256 m" in r["message"], r["message"]
    assert "left the physical range" in r["message"]


def test_component_order_in_the_ssp_does_not_matter(system, tmp_path):
    """The gear listed first: the execution order still starts with the rig,
    whose outputs need none of its inputs (its ModelStructure)."""
    with zipfile.ZipFile(SSP) as z:
        entries = {n: z.read(n) for n in z.namelist()}
    ssd = entries["SystemStructure.ssd"].decode()
    a, b = ssd.index('<ssd:Component name="rig"'), ssd.index('<ssd:Component name="gear"')
    end = ssd.index("</ssd:Elements>")
    swapped = ssd[:a] + ssd[b:end] + ssd[a:b] + ssd[end:]
    assert swapped.index('name="gear"') < swapped.index('name="rig"')
    entries["SystemStructure.ssd"] = swapped.encode()
    path = tmp_path / "Swapped.ssp"
    with zipfile.ZipFile(path, "w") as z:
        for n, data in entries.items():
            z.writestr(n, data)
    other = engine.System(str(path), str(tmp_path / "unpacked"))
    assert [c[0] for c in other.components()] == ["rig", "gear"]
    p = names(LANDINGS[2])
    assert same(other.run(p, 0.05, STEP), system.run(p, 0.05, STEP))


def test_variables_and_guids(system):
    v = {f"{x['component']}.{x['name']}": x for x in system.variables()}
    assert v["rig.mass"]["causality"] == "parameter" and v["gear.force"]["causality"] == "output"
    assert v["gear.c_d"]["min"] == 0.0
    assert (v["gear.c_d"]["unit"], v["rig.mass"]["unit"], v["gear.strutOnly"]["unit"]) == ("N.s/m", "kg", None)
    bound = dict(system.bindings())
    assert bound["rig.mass"] == 40.0 and bound["gear.k_s"] == 100000.0 and "gear.k_stop" not in bound
    comps = system.components()
    assert [c[0] for c in comps] == ["rig", "gear"]
    assert all(g.startswith("{") for _, _, g in comps)


def test_the_ssp_parameter_bindings_are_applied(system, tmp_path):
    """A copy of DropTest.ssp binding rig.mass = 60 kg and rig.sinkSpeed = 3
    m/s: the same landing as those values given per run, and the maximum stroke
    of the energy balance (python/fourbar/droptest/balance.py) within 0.1 %."""
    from fourbar.droptest import balance

    with zipfile.ZipFile(SSP) as z:
        entries = {n: z.read(n) for n in z.namelist()}
    ssd = entries["SystemStructure.ssd"].decode()
    for old, new in (
        ('name="mass"><ssv:Real value="40.0"', 'name="mass"><ssv:Real value="60.0"'),
        ('name="sinkSpeed"><ssv:Real value="2.0"', 'name="sinkSpeed"><ssv:Real value="3.0"'),
    ):
        assert old in ssd
        ssd = ssd.replace(old, new)
    entries["SystemStructure.ssd"] = ssd.encode()
    path = tmp_path / "Bound.ssp"
    with zipfile.ZipFile(path, "w") as z:
        for n, data in entries.items():
            z.writestr(n, data)
    bound = engine.System(str(path), str(tmp_path / "unpacked")).run([], STOP, STEP)
    given = system.run([("rig.mass", 60.0), ("rig.sinkSpeed", 3.0)], STOP, STEP)
    assert same(bound, given)
    x = balance.max_stroke(mass=60.0, sink_speed=3.0, g=9.81)
    assert abs(bound["maxStroke"] / x - 1) < 1e-3


def test_a_worker_needs_only_the_engine(tmp_path):
    """A batch runs with nothing imported but the standard library and the
    extension (README: a worker needs dask, distributed and the wheel)."""
    import subprocess

    code = f"""
import sys
from fourbar.campaign import worker
out = worker.run_batch(open({str(SSP)!r}, "rb").read(), [("rig.liftFactor", 0.0)], ["rig.sinkSpeed"], [[2.0]],
                       0.05, 1e-5)
assert out["status"] == ["ok"], out
print(sorted(m for m in ("numpy", "scipy", "pyarrow", "matplotlib", "fmpy") if m in sys.modules))
"""
    env = {"PATH": "/usr/bin:/bin", "FOURBAR_CAMPAIGN_CACHE": str(tmp_path)}
    r = subprocess.run([sys.executable, "-I", "-c", code], capture_output=True, text=True, timeout=60, env=env)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "[]"


TWO_MASS_SSP = REPO / "target" / "ssp" / "DropTestTwoMass.ssp"
# The two-mass drop test of DropTestTwoMass.ssp (its bindings: strutOnly, the
# 1 kg wheel on its 1.5e5 N/m tyre), undamped and with a damper on a damped tyre.
TWO_MASS_LANDINGS = [
    {},
    {"gear.c_d": 1500.0, "rig.tyreDamping": 50.0, "rig.sinkSpeed": 2.5},
    {"rig.liftFactor": 0.667, "rig.mass": 39.0, "rig.sinkSpeed": 2.16529},
]


@pytest.mark.parametrize("i", range(len(TWO_MASS_LANDINGS)))
def test_two_mass_landing_bit_for_bit_with_cosim(tmp_path, i):
    """The engine runs the two-mass SSP generically, as cosim.py runs the rig
    with its wheel on the strut: the same points, bit for bit."""
    if not TWO_MASS_SSP.is_file():
        pytest.fail(f"{TWO_MASS_SSP} not found: run `cargo run --release` first", pytrace=False)
    system = engine.System(str(TWO_MASS_SSP), str(tmp_path / "unpacked"))
    stop = 0.12
    params = TWO_MASS_LANDINGS[i]
    r = system.run(list(params.items()), stop, STEP, early_stop=False, record=True)
    assert r["status"] == "ok", r["message"]
    with Session() as s:
        kwargs = {"wheelMass": 1.0, "tyreStiffness": 1.5e5, "strutOnly": True}
        kwargs.update({k.split(".")[1]: v for k, v in params.items()})
        ref = s.land(step_size=STEP, stop_time=stop, **kwargs)
    for name in ("stroke", "strokeRate", "force"):
        a, b = np.array(r[name]), getattr(ref, name)
        assert a.shape == b.shape, name
        diff = np.nonzero(a != b)[0]
        assert len(diff) == 0, f"{name} differs first at point {diff[0]}: {a[diff[0]]!r} vs {b[diff[0]]!r}"
    assert r["maxStroke"] == ref.stroke.max() and r["peakForce"] == ref.force.max()
    # n as the rig FMU itself gives it: the lift device carries liftFactor (m1 + m2) g
    assert r["inertiaLoadFactor"] == pytest.approx(ref.inertiaLoadFactor.max(), rel=1e-12)


def gear_outputs_at(points, c_d, tmp_path):
    """The stroke-driven gear FMU, on its own through fmpy, at each (stroke, strokeRate):
    its springForce and the largest of its four pin forces."""
    import fmpy
    from fmpy.fmi2 import FMU2Slave

    fmu = REPO / "target" / "fmu" / "FourBarLandingGearStroke.fmu"
    md = fmpy.read_model_description(str(fmu))
    unzipdir = fmpy.extract(str(fmu), unzipdir=str(tmp_path / "gear"))
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="FourBarLandingGearStroke", instanceName="g")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.setReal([vr["c_d"]], [c_d])
    s.enterInitializationMode()
    s.exitInitializationMode()
    inputs = [vr["stroke"], vr["strokeRate"]]
    outputs = [vr["springForce"], *(vr[p] for p in PINS)]
    spring, pin = [], []
    for x, xd in points:
        s.setReal(inputs, [x, xd])
        values = s.getReal(outputs)
        spring.append(values[0])
        pin.append(max(values[1:]))
    s.terminate()
    s.freeInstance()
    return np.array(spring), np.array(pin)


@pytest.mark.parametrize("i", [0, 2, 3])
def test_peak_spring_and_pin_forces_are_the_landings_largest(system, i, tmp_path):
    """peakSpringForce and peakPinForce: the largest springForce and pin force over the
    landing's points, against the gear FMU evaluated on its own (fmpy) at the recorded strokes
    and rates; for the undamped landing also the closed form at the largest stroke (the spring
    force grows with the stroke, and for b = 1.5a pin C's 2 b T / (3 L) is the largest pin)."""
    r = system.run(names(LANDINGS[i]), STOP, STEP, early_stop=False, record=True)
    assert r["status"] == "ok", r["message"]
    points = list(zip(r["stroke"], r["strokeRate"]))
    spring, pin = gear_outputs_at(points, LANDINGS[i]["c_d"], tmp_path)
    assert r["peakSpringForce"] == spring.max()
    assert r["peakPinForce"] == pin.max()
    assert np.array_equal(np.array(r["springForce"]), spring)
    assert np.array_equal(np.array(r["pinForce"]), pin)
    if LANDINGS[i]["c_d"] == 0 and i == 0:
        a, b, l0, k_s = 0.2, 0.3, 0.24, 1e5
        h0 = 3 * a * np.sqrt(1 - (l0**2 - (b - a / 2) ** 2) / (2 * a * b))
        x = r["maxStroke"]
        length = np.sqrt(l0**2 + x * (2 * h0 - x) / 3)
        tension = k_s * (length - l0)
        assert r["peakSpringForce"] == pytest.approx(tension, rel=1e-12)
        assert r["peakPinForce"] == pytest.approx(2 * b * tension / (3 * length), rel=1e-12)
        # T / W = 3 L / h at the largest stroke (70.62 mm), where the force peaks at 2612.5 N
        assert r["peakSpringForce"] / r["peakForce"] == pytest.approx(1.777, abs=2e-3)
