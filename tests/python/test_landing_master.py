"""The compiled master's landings (System.run_one, crates/campaign-engine) against
the Python master on fmpy (the oracle: tests/python/oracle/cosim.py) and the
figures computed from its points in numpy (tests/python/oracle/figures.py):

- the drop tests' landings: every recorded variable bit for bit, the figures
  of docs/drop-test.md (the points' own values bit for bit, the trapezoidal
  sums, summed in time order here and pairwise by numpy, to 1e-12);
- the certification drops of docs/certification.md (limit and reserve, the
  massless wheel and the wheel and tyre, undamped and damped): stopped at the
  end of the first rebound, every figure certify reports bit for bit, numpy's
  pairwise sum included;
- a renamed SSP (the rig and gear found by their connections), the gear's
  limits and static curve, and a refused stop rule."""

import math
import zipfile
from pathlib import Path

import numpy as np
import pytest
from oracle import figures as oracle
from oracle.cosim import Session

try:
    from fourbar import _engine as engine
except ImportError as error:
    raise ImportError(f"{error}: run scripts/python-env (it builds the campaign engine)") from error

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]

SSP = REPO / "target" / "ssp" / "DropTest.ssp"
STEP = 1e-5
MEMBERS = oracle.MEMBER_LOADS
# what a drop-test landing records, and the oracle's name of each
RECORDED = {
    "rig.stroke": "stroke",
    "rig.strokeRate": "strokeRate",
    "gear.force": "force",
    "gear.damping": "damping",
    "rig.energy": "energy",
    "rig.tyreForce": "tyreForce",
    "rig.inertiaLoadFactor": "inertiaLoadFactor",
    "rig.groundLoadFactor": "groundLoadFactor",
    "rig.tyreDeflection": "tyreDeflection",
    "rig.z": "z",
    "rig.v": "v",
}
LANDINGS = [
    {"rig.sinkSpeed": 2.0, "gear.c_d": 0.0},
    {"rig.sinkSpeed": 1.0, "gear.c_d": 1000.0},
    {"rig.sinkSpeed": 3.0, "gear.c_d": 3000.0},
    {"rig.sinkSpeed": 7.6, "gear.c_d": 0.0},
]


def same(a, b):
    """Two figure dicts equal to the bit, NaN equal to NaN."""
    return a.keys() == b.keys() and all(a[k] == b[k] or (a[k] != a[k] and b[k] != b[k]) for k in a)


def local(params):
    """{"rig.x": v} -> the oracle's rig= and gear= dicts."""
    rig = {k[4:]: v for k, v in params.items() if k.startswith("rig.")}
    gear = {k[5:]: v for k, v in params.items() if k.startswith("gear.")}
    return rig, gear


@pytest.fixture(scope="module")
def system(tmp_path_factory):
    if not SSP.is_file():
        pytest.fail(f"{SSP} not found: run `cargo build --release` first", pytrace=False)
    return engine.System(str(SSP), str(tmp_path_factory.mktemp("engine") / "unpacked"))


@pytest.fixture(scope="module")
def session():
    with Session() as s:
        yield s


@pytest.mark.parametrize("i", range(len(LANDINGS)))
def test_a_drop_test_landing_is_the_oracles_bit_for_bit(system, session, i):
    params = LANDINGS[i]
    rig, gear = local(params)
    ref = session.land(STEP, 0.3, rig=rig, gear=gear)
    r = system.run_one(list(params.items()), 0.3, STEP, record=list(RECORDED), events=True)
    assert r["status"] == "ok", r["message"]
    for name, theirs in RECORDED.items():
        a, b = np.array(r["recorded"][name]), getattr(ref, theirs)
        assert a.shape == b.shape, name
        diff = np.nonzero(a != b)[0]
        assert len(diff) == 0, f"{name} differs first at point {diff[0]}: {a[diff[0]]!r} vs {b[diff[0]]!r}"
    # the gear's events, as the oracle logged them
    mine = [(c, s, m) for (c, s, cat, m) in r["messages"] if cat == "logEvents"]
    assert mine == ref.events()

    f, s = r["figures"], oracle.summary(ref, mass=40.0, g=9.81, lift_factor=0.0)
    for key, theirs in (
        ("peakForce", "peak_force"),
        ("peakLoadFactor", "peak_load_factor"),
        ("maxStroke", "max_stroke"),
        ("timeOfMaxStroke", "time_of_max_stroke"),
        ("endOfCycleTime", "end_of_cycle_time"),
        ("strokeAtEndOfCycle", "stroke_at_end_of_cycle"),
        ("requiredEnergy", "required_energy"),
    ):
        assert f[key] == s[theirs], (key, f[key], s[theirs])
    if s["lifts_off"]:
        assert f["liftOffSpeed"] == s["lift_off_speed"] and f["bounceHeight"] == s["bounce_height"]
    else:
        assert math.isnan(f["liftOffSpeed"]) and math.isnan(f["bounceHeight"])
    for key, theirs in (
        ("absorbedEnergy", "absorbed_energy"),
        ("efficiency", "efficiency"),
        ("damperDissipation", "damperDissipation"),
    ):
        assert f[key] == pytest.approx(s[theirs], rel=1e-12, abs=1e-12), key
    # the net work is a difference of nearly equal sums undamped: to 1e-12 of the energy
    assert f["netWork"] == pytest.approx(s["net_work"], abs=1e-12 * s["absorbed_energy"])
    assert f["snapThrough"] == bool(ref.flags["snapThrough"].any())
    assert f["bottomed"] == bool(ref.flags["bottomed"].any())


def test_the_stop_after_the_lift_off_changes_no_figure_of_the_drop_test(system):
    params = list(LANDINGS[0].items())
    full = system.run_one(params, 0.3, STEP)
    early = system.run_one(params, 0.3, STEP, stop="lift-off")
    assert early["steps"] < full["steps"]
    keep = ("maxStroke", "peakForce", "absorbedEnergy", "liftOffSpeed", "bounceHeight", "netWork", "endOfCycleTime")
    assert {k: early["figures"][k] for k in keep} == {k: full["figures"][k] for k in keep}


# --------------------------------------------------------------------------
# the certification drops: the oracle's loop stopped as certify stopped it

G, H = 9.81, 0.2390  # the nominal 40 kg on 1.2 m2: h = 3.6 (W/S)^(1/2) in, 0.239 m
WHEEL = {"rig.wheelMass": 1.0, "gear.strutOnly": 1.0}
DROPS = [
    (rig, gear, name, height, lift)
    for rig in ({}, WHEEL)
    for gear in ({}, {"gear.c_d": 1500.0})
    for name, height, lift in (("limit", H, 0.667), ("reserve", 1.44 * H, 1.0))
]


def drop_params(rig, gear, height, lift):
    m1 = 40.0 - rig.get("rig.wheelMass", 0.0)
    v0 = math.sqrt(2.0 * G * height)
    return {**rig, **gear, "rig.mass": m1, "rig.sinkSpeed": v0, "rig.dropHeight": 0.0, "rig.liftFactor": lift}


@pytest.mark.parametrize("rig, gear, name, height, lift", DROPS)
def test_a_certification_drop_is_the_oracles_bit_for_bit(system, session, rig, gear, name, height, lift):
    params = drop_params(rig, gear, height, lift)
    rig_local, gear_local = local(params)
    gear_local = {k: (True if k == "strutOnly" else v) for k, v in gear_local.items()}
    ref = session.land(STEP, 2.4, until=lambda run: oracle.first_rebound_end(run) is not None, gear_outputs=MEMBERS,
                       rig=rig_local, gear=gear_local)  # fmt: skip
    end = oracle.first_rebound_end(ref)
    assert end is not None
    frozen = 1234.5  # any force: the stop's force is the bottomed force less the linkage's frozen one
    want = oracle.drop_figures(ref, end, frozen)
    speed, bounce = oracle.rebound(ref, end, G * (1.0 - lift))

    r = system.run_one(list(params.items()), 2.4, STEP, stop="rebound", members=list(f"gear.{m}" for m in MEMBERS))
    assert r["status"] == "ok", r["message"]
    f = r["figures"]
    assert r["steps"] == end and f["duration"] == float(ref.t[end])
    got = {
        "maxStroke": f["maxStroke"],
        "peakForce": f["peakForce"],
        "peakTyreForce": f["peakTyreForce"],
        "maxDescent": f["maxDescent"],
        "peakInertiaLoadFactor": f["inertiaLoadFactor"],
        "absorbedEnergy": f["dropAbsorbedEnergy"],
        "efficiency": None if math.isnan(f["dropEfficiency"]) else f["dropEfficiency"],
        "snapThrough": f["snapThrough"],
        "bottomed": f["bottomed"],
        "peakStopForce": f["peakBottomedForce"] - frozen if f["bottomed"] else 0.0,
        "memberLoads": {m: f["memberLoads"][f"gear.{m}"] for m in MEMBERS},
    }
    assert got == want
    nan_none = [None if math.isnan(x) else x for x in (f["carriageLiftOffSpeed"], f["carriageBounceHeight"])]
    assert nan_none == [speed, bounce]
    # the ground load factor of the mechanical drop: the rig's, over the dropped weight
    assert f["groundLoadFactor"] == float(ref.groundLoadFactor[: end + 1].max())


def test_the_gears_limits_and_static_curve_are_the_oracles(system, session):
    gear = {"c_d": 1500.0, "k_s": 7e4}
    params = [(f"gear.{k}", v) for k, v in gear.items()]
    names = ["gear.capacity", "gear.strokeAtCapacity", "gear.travel"]
    limits = system.values(params, names)
    strokes = list(np.linspace(0.0, limits[2], 41))
    forces = [row[0] for row in system.drive(params, "gear", ["stroke", "strokeRate"], [[x, 0.0] for x in strokes],
                                             ["force"])]  # fmt: skip
    assert forces == list(session.static_force(strokes, gear=gear))
    from oracle.cosim import LIMITS, _Slave

    slave = _Slave(session.gear_dir, session.gear_md, "limits", session.log, gear)
    try:
        assert limits == slave.get_real(list(LIMITS))
    finally:
        slave.free()


def test_a_renamed_ssp_is_read_by_its_connections(system, tmp_path):
    renamed = tmp_path / "renamed.ssp"
    with zipfile.ZipFile(SSP) as src, zipfile.ZipFile(renamed, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "SystemStructure.ssd":
                text = data.decode()
                for old, new in (("rig", "airframe"), ("gear", "strut")):
                    text = text.replace(f'name="{old}"', f'name="{new}"').replace(f'"{old}"', f'"{new}"')
                data = text.encode()
            dst.writestr(item, data)
    other = engine.System(str(renamed), str(tmp_path / "unpacked"))
    assert other.roles() == ("airframe", "strut")
    a = other.run_one([("airframe.sinkSpeed", 3.0)], 0.1, STEP)
    b = system.run_one([("rig.sinkSpeed", 3.0)], 0.1, STEP)
    assert same(a["figures"], b["figures"])


def test_a_bad_stop_rule_is_refused(system):
    with pytest.raises(ValueError, match='stop "never"'):
        system.run_one([], 0.1, STEP, stop="never")
