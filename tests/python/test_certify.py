"""scripts/certify: the drops of FAR/CS 23.723-23.727 through the packaged FMUs.

Independent oracles: the contract's example numbers (40 kg on 1.2 m2: h =
0.239 m; the tricycle of 90 kg on 2.4 m2: W/S = 368 Pa, h = 0.2535 m, v0 =
2.230 m/s), the unit's share by a free body solved here, the undamped landing's
energy balance (balance.py: x_max, the spring's energy, the bottoming stop's
overshoot), the ballistic bounce of an elastic landing, a two-mass landing by
scipy's Radau, and the bisection's height checked by landing again there.
The command line's verdicts, JSON and refusals are checked as a user meets them."""

import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest
from fourbar.droptest import balance, certification, weights
from fourbar.droptest.landing import Session

REPO = Path(__file__).resolve().parents[2]
CERTIFY = REPO / "scripts" / "certify"


G = 9.81
GEAR = balance.Gear()
# The contract's tricycle: 90 kg on 2.4 m2, the main units 1 m behind the nose gear and the
# centre of gravity 8/9 m behind it, so that each of the two main units carries 40 kg.
TRICYCLE = ["--aircraft-mass", "90", "--wing-area", "2.4", "--x-nose", "0", "--x-main", "1", "--x-cg", str(8 / 9)]


@pytest.fixture(scope="module", autouse=True)
def built():
    for name in ("DropTestRig", "FourBarLandingGearStroke"):
        if not (REPO / "target" / "fmu" / f"{name}.fmu").is_file():
            pytest.fail("target/fmu not found: run `cargo build --release` first", pytrace=False)


@pytest.fixture(scope="module")
def session():
    with Session() as s:
        yield s


def certify(*args, json_path=None):
    cmd = [str(CERTIFY), *args]
    if json_path is not None:
        cmd += ["--json", str(json_path)]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=900)


def run_json(tmp_path_factory, *args):
    out = tmp_path_factory.mktemp("certify") / "c.json"
    proc = certify(*args, json_path=out)
    assert proc.returncode in (0, 1), proc.stderr
    assert proc.stderr == ""
    return proc, json.loads(out.read_text())


def static_force(x, gear=GEAR):
    """The undamped gear's force at stroke x (exact law, G = h / (3 L))."""
    length = gear.spring_length(x)
    return gear.k_s * (length - gear.L0) * (gear.h0 - x) / (3 * length)


def drops_of(result, weight="landing"):
    return {d["name"]: d for d in result["drops"] if d["weight"] == weight}


# --------------------------------------------------------------------------
# the rule's heights and the unit's share, against the contract's numbers


def test_the_drop_heights_are_the_contracts_examples():
    h, wing_loading, h_in = certification.limit_drop_height(40.0, 1.2, G)
    assert 40 * G / 1.2 == pytest.approx(327.0, abs=0.5)
    assert wing_loading == pytest.approx(6.83, abs=5e-3)
    assert h_in == pytest.approx(9.41, abs=5e-3)
    assert h == pytest.approx(0.239, abs=5e-4)
    assert math.sqrt(2 * G * 1.44 * h) == pytest.approx(2.60, abs=5e-3)
    # the tricycle: W/S is the aeroplane's, not the unit's 40 kg
    h, wing_loading, h_in = certification.limit_drop_height(90.0, 2.4, G)
    assert 90 * G / 2.4 == pytest.approx(368.0, abs=0.5)
    assert wing_loading == pytest.approx(7.68, abs=5e-3)
    assert h_in == pytest.approx(9.98, abs=5e-3)
    assert h == pytest.approx(0.2535, abs=5e-5)
    assert math.sqrt(2 * G * h) == pytest.approx(2.230, abs=5e-4)
    assert 1.44 * h == pytest.approx(0.365, abs=5e-4)
    assert math.sqrt(2 * G * 1.44 * h) == pytest.approx(2.676, abs=5e-4)
    # the rule's clamp to [9.2, 18.7] in
    assert certification.limit_drop_height(1.0, 100.0, G)[0] == pytest.approx(9.2 * 0.0254)
    assert certification.limit_drop_height(1e4, 1.0, G)[0] == pytest.approx(18.7 * 0.0254)


def free_body(x_nose, x_main, x_cg, cg_height, forward_g):
    """(nose, all mains) reactions per unit weight: vertical balance and moments about the
    centre of gravity, with the forward inertia load reacted at the ground, solved as a
    linear system."""
    # unknowns N, M: N + M = 1;  moments about the cg (x aft, nose forward of the cg):
    # -N (x_cg - x_nose) + M (x_main - x_cg) + forward_g * cg_height = 0
    a = np.array([[1.0, 1.0], [-(x_cg - x_nose), x_main - x_cg]])
    return np.linalg.solve(a, [1.0, -forward_g * cg_height])


def test_the_units_share_is_the_free_bodys():
    nose, mains = free_body(0.0, 1.0, 8 / 9, 0.0, 0.0)
    main = weights.from_positions(0.0, 1.0, 8 / 9, unit="main", main_units=2)
    assert main.unit_mass(90.0) == pytest.approx(90 * mains / 2, rel=1e-12)
    assert main.unit_mass(90.0) == pytest.approx(40.0, rel=1e-9), "the contract's tricycle"
    # the same in a frame with x forward
    assert weights.from_positions(3.0, 2.0, 2 + 1 / 9, unit="main").unit_mass(90.0) == pytest.approx(40.0)
    # the nose unit under 1.0 g down and 0.33 g forward, centre of gravity 0.3 m up
    nose, _ = free_body(0.0, 1.0, 8 / 9, 0.3, 0.33)
    share = weights.from_positions(0.0, 1.0, 8 / 9, unit="nose", cg_height=0.3)
    assert share.unit_mass(90.0) == pytest.approx(90 * nose, rel=1e-12)
    assert share.unit_mass(90.0) > 10.0, "more than its static 10 kg"


# --------------------------------------------------------------------------
# the tricycle's main unit, mechanical lift, single-mass rig: one run, many checks


@pytest.fixture(scope="module")
def tricycle(tmp_path_factory):
    return run_json(tmp_path_factory, *TRICYCLE, "--takeoff-mass", "100", "--limit-load-factor", "6")


OLD_KEYS = {
    "name",
    "dropHeight",
    "sinkSpeed",
    "liftFactor",
    "maxStroke",
    "peakForce",
    "inertiaLoadFactor",
    "snapThrough",
    "bottomed",
    "pass",
    "reason",
}


def test_the_take_off_share_follows_its_own_options():
    from fourbar.certify import cli as script

    base = ["--wing-area", "2.4", "--limit-load-factor", "6", "--aircraft-mass", "90", "--takeoff-mass", "100"]
    landing, takeoff = script.parse([*base, "--unit-mass", "40"]).weights
    assert (landing.unit_mass, takeoff.unit_mass) == (40.0, pytest.approx(400 / 9))
    landing, takeoff = script.parse([*base, "--unit-mass", "40", "--takeoff-unit-mass", "41"]).weights
    assert takeoff.unit_mass == 41.0 and takeoff.aircraft_mass == 100.0
    # the centre of gravity 0.85 m aft at take-off: each main unit carries 100 * 0.85 / 2
    args = [*base, "--x-nose", "0", "--x-main", "1", "--x-cg", str(8 / 9), "--takeoff-x-cg", "0.85"]
    landing, takeoff = script.parse(args).weights
    assert landing.unit_mass == pytest.approx(40.0) and takeoff.unit_mass == pytest.approx(42.5)
    landing, takeoff = script.parse(base[:-2]).weights
    assert landing.unit_mass == 90.0 and takeoff.unit_mass == 90.0 and "whole aeroplane" in landing.basis


def test_it_prints_the_share_it_used_for_both_weights(tricycle):
    proc, r = tricycle
    assert "landing weight: the unit carries 40 kg of the aeroplane's 90 kg (main unit" in proc.stdout
    assert "take-off weight: the unit carries 44.44 kg of the aeroplane's 100 kg" in proc.stdout
    assert [w["name"] for w in r["weights"]] == ["landing", "take-off"]
    landing, takeoff = r["weights"]
    assert landing["unitMass"] == pytest.approx(40.0, rel=1e-9)
    assert landing["wingLoading"] == pytest.approx(90 * G / 2.4, rel=1e-12)
    assert landing["limitDropHeight"] == pytest.approx(0.2535, abs=5e-5)
    assert takeoff["unitMass"] == pytest.approx(400 / 9, rel=1e-9)
    assert takeoff["limitDropHeight"] == pytest.approx(3.6 * math.sqrt(100 * G / 2.4 / 47.88) * 0.0254, rel=1e-12)
    # the old keys stay: inputs.mass is the unit's share at the landing weight
    assert r["inputs"]["mass"] == pytest.approx(40.0) and r["inputs"]["wingArea"] == 2.4
    assert r["inputs"]["wingLoading"] == pytest.approx(368.0, abs=0.5)
    names = [(d["weight"], d["name"]) for d in r["drops"]]
    assert names == [
        (w, n) for w in ("landing", "take-off") for n in ("limit", "reserve", "ground-load", "ground-load-1.5n")
    ]
    assert "take-off limit" in " ".join(proc.stdout.split())
    for d in r["drops"]:
        assert OLD_KEYS <= set(d), "the JSON keeps its keys"


@pytest.mark.parametrize("weight", ["landing", "take-off"])
def test_the_mechanical_drops_follow_the_energy_balance(tricycle, weight):
    """Undamped single-mass: x_max from 1/2 m v0^2 + m g (1 - L) x = E(x), F_max the static
    force there, n = F/(m g) + L, the absorbed energy E(x_max), the margins against the
    spring's energy at the capacity (474.1 J) and the strokes of the peak and of the travel."""
    _, r = tricycle
    w = next(x for x in r["weights"] if x["name"] == weight)
    m, h = w["unitMass"], w["limitDropHeight"]
    drops = drops_of(r, weight)
    assert r["gear"]["energyAtCapacity"] == pytest.approx(GEAR.spring_energy(0.18205), rel=1e-4)
    assert r["gear"]["energyAtCapacity"] == pytest.approx(474.1, abs=0.05)
    # physics.md's peak stroke 182.05 mm and travel 554.26 mm
    assert r["gear"]["strokeAtCapacity"] == pytest.approx(0.18205, abs=5e-6)
    assert r["gear"]["travel"] == pytest.approx(GEAR.travel, rel=1e-12)
    for name, factor, lift in (("limit", 1.0, 0.667), ("reserve", 1.44, 1.0), ("ground-load", 2.25, 0.667)):
        d = drops[name]
        assert d["dropHeight"] == pytest.approx(factor * h, rel=1e-12), "h of the rule, not the rig's"
        assert d["sinkSpeed"] == pytest.approx(math.sqrt(2 * G * factor * h), rel=1e-12)
        assert d["liftFactor"] == lift and d["carriageMass"] == pytest.approx(m)
        x_max = balance.max_stroke(mass=m, sink_speed=d["sinkSpeed"], g=G, lift_factor=lift)
        assert d["maxStroke"] == pytest.approx(x_max, rel=2e-3)
        assert d["peakForce"] == pytest.approx(static_force(x_max), rel=3e-3)
        assert d["inertiaLoadFactor"] == pytest.approx(d["peakForce"] / (m * G) + lift, rel=1e-9)
        assert d["groundLoadFactor"] == pytest.approx(d["peakForce"] / (m * G), rel=1e-9)
        energy = GEAR.spring_energy(x_max)
        assert d["absorbedEnergy"] == pytest.approx(energy, rel=5e-3)
        assert d["efficiency"] == pytest.approx(energy / (static_force(x_max) * x_max), rel=5e-3)
        assert d["energyMargin"] == pytest.approx(GEAR.spring_energy(0.182049) - energy, rel=5e-3)
        assert d["strokeMarginToCapacity"] == pytest.approx(r["gear"]["strokeAtCapacity"] - d["maxStroke"], rel=1e-12)
        assert d["strokeMarginToTravel"] == pytest.approx(r["gear"]["travel"] - d["maxStroke"], rel=1e-12)
        assert not d["snapThrough"] and not d["bottomed"] and d["peakStopForce"] == 0.0
        assert set(d["memberLoads"]) == set(certification.MEMBER_LOADS), "the gear FMU's member-load outputs, by name"
        assert d["memberLoads"]["springForce"] == pytest.approx(GEAR.k_s * (GEAR.spring_length(x_max) - GEAR.L0), 3e-3)
        # elastic: it leaves the ground at v0 and, with the lift on, climbs to v0^2 / (2 g (1 - L))
        assert d["liftOffSpeed"] == pytest.approx(d["sinkSpeed"], rel=2e-3)
        if lift < 1.0:
            assert d["bounceHeight"] == pytest.approx(d["dropHeight"] / (1 - lift), rel=5e-3)
        else:
            assert d["bounceHeight"] is None, "a lift of the whole weight never lets it come down"
    assert drops["limit"]["pass"] is False and drops["reserve"]["pass"] is True
    assert drops["ground-load"]["pass"] is None, "23.726 is reported, not passed"


def links_free_body(x, gear=GEAR):
    """The member loads at stroke x of the undamped gear (exact law, b = 1.5a), by a numpy
    solve of link DE's equilibrium (two forces and the moment about C) for the axial forces
    N_BC, N_AD and the load W along EF under the spring's tension T = k_s (L - L0); the pins
    carry the resultants of the forces on them, the moments are the loads' at E about C and
    at F about A (clockwise positive, as docs/model.md draws them). BF's equilibrium is
    checked, not used."""
    a, b = gear.a, gear.b
    h = gear.h0 - x
    cos2 = ((1.5 * a + b) ** 2 - h * h) / (6 * a * b)
    alpha = math.acos(math.sqrt(cos2))
    e = np.array([math.cos(alpha), math.sin(alpha)])
    c = np.zeros(2)
    d, pin_e = -(a / 2) * e, (a / 2) * e
    pin_b = b * np.array([math.cos(alpha), -math.sin(alpha)])
    pin_a, pin_f = pin_b + d, pin_b - a * e
    length = np.linalg.norm(pin_b - d)
    tension = gear.k_s * (length - gear.L0)

    def cross(r, f):
        return r[0] * f[1] - r[1] * f[0]

    n_bc, n_ad = (pin_b - c) / b, (pin_a - d) / b  # on DE at C and at D: a link in tension pulls
    n_db = (pin_b - d) / length  # the spring on DE at D
    u = (pin_f - pin_e) / np.linalg.norm(pin_f - pin_e)  # W presses E towards F
    system = np.array(
        [[n_bc[0], n_ad[0], u[0]], [n_bc[1], n_ad[1], u[1]], [0.0, cross(d - c, n_ad), cross(pin_e - c, u)]]
    )
    rhs = -tension * np.array([n_db[0], n_db[1], cross(d - c, n_db)])
    axial_bc, axial_ad, load = np.linalg.solve(system, rhs)
    # BF: BC and the spring at B, AD at A, -W u at F; forces and moments about B balance
    on_b = axial_bc * (c - pin_b) / b - tension * n_db
    on_a = -axial_ad * n_ad
    on_f = -load * u
    assert np.allclose(on_b + on_a + on_f, 0.0, atol=1e-9 * tension)
    assert abs(cross(pin_a - pin_b, on_a) + cross(pin_f - pin_b, on_f)) < 1e-9 * tension * a
    return load, {
        "springForce": tension,
        "axialForceBC": axial_bc,
        "axialForceAD": axial_ad,
        "pinForceA": abs(axial_ad),
        "pinForceB": float(np.linalg.norm(on_b)),
        "pinForceC": abs(axial_bc),
        "pinForceD": float(np.linalg.norm(axial_ad * n_ad + tension * n_db)),
        "bendingMomentDE": -cross(pin_e - c, load * u),
        "bendingMomentBF": -cross(pin_f - pin_a, -load * u),
    }


def test_the_member_loads_peak_where_the_free_body_says(tricycle):
    """Undamped, every load grows with the stroke: each peak is the free body's at the largest
    stroke the drop recorded (the same communication point), to rounding; the links BC and AD
    in compression peak negative."""
    _, r = tricycle
    checked = 0
    for d in r["drops"]:
        if not d.get("memberLoads") or d["snapThrough"] or d["bottomed"]:
            continue
        checked += 1
        load, want = links_free_body(d["maxStroke"])
        assert d["peakForce"] == pytest.approx(load, rel=1e-9), "W = T h / (3 L) from the free body"
        for name, value in want.items():
            assert d["memberLoads"][name] == pytest.approx(value, rel=1e-9), (d["name"], name)
        assert d["memberLoads"]["axialForceBC"] < 0 and d["memberLoads"]["axialForceAD"] < 0
        assert d["memberLoads"]["bendingMomentDE"] > 0
    assert checked >= 6, "both weights' limit, reserve and 2.25 h drops"
    for name in certification.MEMBER_LOADS:
        assert r["units"][f"memberLoads.{name}"] == ("N.m" if name.startswith("bending") else "N")


def test_certify_prints_each_member_loads_peak(tricycle):
    proc, r = tricycle
    lines = proc.stdout.splitlines()
    head = lines.index(next(line for line in lines if line.startswith("member loads: ")))
    assert "the largest magnitude, with its sign" in lines[head]
    columns = lines[head + 1].split()
    for name in certification.MEMBER_LOADS:
        assert name in columns
    drops = [d for d in r["drops"] if d.get("memberLoads")]  # not a height never reached
    assert len(drops) >= 6
    rows = [line.split() for line in lines[head + 2 : head + 2 + len(drops)]]
    assert lines[head + 2 + len(drops)].startswith("certify: wrote")
    for d, cells in zip(drops, rows, strict=True):
        assert cells[:2] == [d["weight"], d["name"]]
        assert cells[2:] == [f"{d['memberLoads'][n]:.1f}" for n in certification.MEMBER_LOADS]


def test_the_landing_limit_drop_fails_at_6_with_its_reason(tricycle):
    _, r = tricycle
    assert r["verdict"] == "fail"
    limit = drops_of(r)["limit"]
    assert limit["inertiaLoadFactor"] == pytest.approx(7.35, abs=0.01)
    assert limit["reason"] == f"inertia load factor {limit['inertiaLoadFactor']:.2f} exceeds the limit load factor 6"


def test_the_height_for_one_and_a_half_times_n_lands_there_again(tricycle, session):
    """The bisection's height, landed again here: n reaches 1.5 x 6 at its top and not at
    its bottom, which is within the stated tolerance of it."""
    _, r = tricycle
    d = drops_of(r)["ground-load-1.5n"]
    assert d["targetLoadFactor"] == 9.0 and d["pass"] is None
    lo, hi = d["heightBracket"]
    assert hi == d["dropHeight"] and hi - lo <= certification.HEIGHT_TOLERANCE * hi
    # 2.25 h develops 9.02 here: the height lies between the limit drop's and it
    assert drops_of(r)["ground-load"]["inertiaLoadFactor"] > 9.0
    assert drops_of(r)["limit"]["dropHeight"] <= lo < hi <= drops_of(r)["ground-load"]["dropHeight"]

    def n_at(height):
        v0 = math.sqrt(2 * G * height)
        landing = session.land(1e-5, 0.25, sinkSpeed=v0, mass=40.0, liftFactor=0.667)
        return landing.inertiaLoadFactor.max()

    assert n_at(hi) >= 9.0 > n_at(lo)
    assert d["inertiaLoadFactor"] == pytest.approx(n_at(hi), rel=1e-12)


# --------------------------------------------------------------------------
# the effective-weight method


def test_the_effective_weight_of_an_undamped_gear_is_the_mechanical_drop(session):
    """Undamped, the free drop of We = W [h + (1 - L) d]/(h + d) stores what the lifted drop
    stores: the same x_max, so n = F/W + L is the mechanical n and the balance's."""
    drops = certification.Drops(session, {}, {})
    weight = certification.Weight("landing", 40.0, 40.0, "test")
    h = certification.limit_drop_height(40.0, 1.2, G)[0]
    mech = drops.drop("mechanical", weight, "limit", h, 0.667)
    eff = drops.drop("effective-weight", weight, "limit", h, 0.667)
    d = eff["deflection"]
    assert eff["effectiveWeight"] == pytest.approx(40 * G * (h + 0.333 * d) / (h + d), rel=2e-4)
    assert eff["rigLiftFactor"] == 0.0 and eff["droppedMass"] == pytest.approx(eff["effectiveWeight"] / G)
    x_max = balance.max_stroke(mass=40.0, sink_speed=math.sqrt(2 * G * h), g=G, lift_factor=0.667)
    assert d == pytest.approx(x_max, rel=2e-3) and eff["maxStroke"] == pytest.approx(d)
    assert eff["inertiaLoadFactor"] == pytest.approx(static_force(x_max) / (40 * G) + 0.667, rel=3e-3)
    assert eff["inertiaLoadFactor"] == pytest.approx(mech["inertiaLoadFactor"], rel=2e-5)
    assert eff["maxStroke"] == pytest.approx(mech["maxStroke"], abs=5e-6)
    # n = n_j We/W + L, n_j the free drop's peak deceleration in g plus 1
    assert eff["inertiaLoadFactor"] == pytest.approx(
        eff["dropLoadFactor"] * eff["effectiveWeight"] / (40 * G) + 0.667, rel=1e-12
    )
    assert eff["dropLoadFactor"] == pytest.approx(eff["peakForce"] / eff["effectiveWeight"], rel=1e-9)
    # a free drop of an elastic gear bounces back to its drop height
    assert eff["bounceHeight"] == pytest.approx(h, rel=5e-3)


def test_the_command_line_runs_every_drop_by_the_effective_weight(tmp_path_factory):
    args = ["--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6"]
    _, r = run_json(tmp_path_factory, *args, "--lift-method", "effective-weight")
    assert r["inputs"]["liftMethod"] == "effective-weight"
    drops = drops_of(r)
    for name in ("limit", "reserve", "ground-load", "ground-load-1.5n"):
        d = drops[name]
        assert d["liftMethod"] == "effective-weight" and d["rigLiftFactor"] == 0.0
        h, lift, d_ = d["dropHeight"], d["liftFactor"], d["deflection"]
        assert d["effectiveWeight"] == pytest.approx(40 * G * (h + (1 - lift) * d_) / (h + d_), rel=2e-4)
    # undamped, the limit drop's n is the mechanical one (7.22), the reserve's We = W h/(h + d)
    assert drops["limit"]["inertiaLoadFactor"] == pytest.approx(7.22, abs=0.01)
    reserve = drops["reserve"]
    h, d_ = reserve["dropHeight"], reserve["deflection"]
    assert reserve["effectiveWeight"] == pytest.approx(40 * G * h / (h + d_), rel=2e-4)
    assert drops["ground-load-1.5n"]["inertiaLoadFactor"] >= 9.0


def test_the_effective_weight_is_converged_to_1e_4(session):
    """With a damper: land the reported We again; the measured d is the reported one to
    1e-4, and We follows from it; here the two methods differ (by 0.1 mm of stroke, where
    undamped they agree to 1 um)."""
    drops = certification.Drops(session, {}, {"c_d": 750.0})
    weight = certification.Weight("landing", 40.0, 40.0, "test")
    h = certification.limit_drop_height(40.0, 1.2, G)[0]
    eff = drops.drop("effective-weight", weight, "limit", h, 0.667)
    assert eff["iterations"] >= 2
    landing = session.land(1e-5, 0.2, sinkSpeed=math.sqrt(2 * G * h), mass=eff["effectiveMass"], c_d=750.0)
    d = float(-landing.z.min())
    assert d == pytest.approx(eff["deflection"], rel=1e-4)
    assert eff["effectiveWeight"] == pytest.approx(40 * G * (h + 0.333 * d) / (h + d), rel=1e-4)
    mech = drops.drop("mechanical", weight, "limit", h, 0.667)
    assert abs(eff["maxStroke"] - mech["maxStroke"]) > 5e-5


# --------------------------------------------------------------------------
# the two-mass rig: carriage and wheel weigh the share


def test_the_two_mass_drop_weighs_the_share_and_lifts_it_on_the_carriage(session):
    """m1 = W_g/g - m2 = 39 kg under the lift L W_g: against scipy's Radau of the contract's
    equations, n = (F_s + L W_g)/(m1 g) and F_t,max / W_g."""
    from scipy.integrate import solve_ivp

    drops = certification.Drops(session, {"wheelMass": 1.0}, {"strutOnly": True})
    weight = certification.Weight("landing", 40.0, 40.0, "test")
    h = certification.limit_drop_height(40.0, 1.2, G)[0]
    d = drops.drop("mechanical", weight, "limit", h, 0.667)
    assert d["carriageMass"] == pytest.approx(39.0) and d["droppedMass"] == pytest.approx(40.0)
    m1, m2, k_t, k_stop, lift, v0 = 39.0, 1.0, 1.5e5, 1e7, 0.667, math.sqrt(2 * G * h)

    def strut(x):
        if x < 0.0:
            return k_stop * x
        length = GEAR.spring_length(x)
        return GEAR.k_s * (length - GEAR.L0) * (GEAR.h0 - x) / (3 * length)

    def rhs(_, y):
        y1, v1, y2, v2 = y
        f_s, f_t = strut(y2 - y1), max(0.0, -k_t * y2)
        return [v1, (f_s + lift * 40.0 * G) / m1 - G, v2, (f_t - f_s) / m2 - G]

    t = np.linspace(0.0, 0.08, 8001)
    sol = solve_ivp(rhs, (0, 0.08), [0, -v0, 0, -v0], method="Radau", t_eval=t, rtol=1e-10, atol=1e-12, max_step=2e-5)
    y1, _, y2, _ = sol.y
    f_s = np.array([strut(b - a) for a, b in zip(y1, y2)])
    assert d["peakForce"] == pytest.approx(f_s.max(), rel=3e-3)
    assert d["inertiaLoadFactor"] == pytest.approx((f_s.max() + lift * 40 * G) / (m1 * G), rel=3e-3)
    assert d["groundLoadFactor"] == pytest.approx(max(0.0, (-k_t * y2).max()) / (40 * G), rel=5e-3)
    assert d["maxDescent"] == pytest.approx(-y1.min(), rel=3e-3)


# --------------------------------------------------------------------------
# the reserve drop: a snap-through fails it, the bottoming stop does not


def test_a_snap_through_fails_the_reserve_drop(tmp_path_factory):
    # k_s = 2.7e4: the spring holds 128 J at the capacity, more than the limit drop brings
    # (117 J) and less than the reserve drop (135 J)
    args = ["--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6", "--set", "gear.k_s=2.7e4"]
    proc, r = run_json(tmp_path_factory, *args)
    assert proc.returncode == 1
    drops = drops_of(r)
    assert drops["limit"]["pass"] and not drops["limit"]["snapThrough"]
    assert drops["reserve"]["snapThrough"] and drops["reserve"]["pass"] is False
    assert drops["reserve"]["reason"] == "the gear snaps through: it collapses in the reserve-energy drop"
    assert r["verdict"] == "fail"


def test_bottoming_passes_the_reserve_drop_with_the_stops_force(tmp_path_factory):
    """A gear without a snap-through peak (b = 4 a, L0 = 0.82 m: its force grows up to the
    end of travel) bottoms in the reserve drop: allowed, and the stop's force is the
    balance's k_stop * overshoot."""
    gear = balance.Gear(a=0.2, b=0.8, L0=0.82)
    args = ["--aircraft-mass", "60", "--wing-area", "0.5", "--limit-load-factor", "20"]
    args += ["--set", "gear.b=0.8", "--set", "gear.L0=0.82", "--set", "gear.k_stop=1e6"]
    proc, r = run_json(tmp_path_factory, *args)
    reserve = drops_of(r)["reserve"]
    assert reserve["bottomed"] and not reserve["snapThrough"]
    assert reserve["pass"] is True
    overshoot = balance.stop_overshoot(1e6, gear, mass=60.0, sink_speed=reserve["sinkSpeed"], g=G, lift_factor=1.0)
    assert overshoot > 0.0
    assert reserve["peakStopForce"] == pytest.approx(1e6 * overshoot, rel=1e-2)
    assert r["gear"]["frozenForce"] == pytest.approx(balance.frozen_force(gear), rel=1e-9)
    assert "stop force" in proc.stdout


# --------------------------------------------------------------------------
# the command line


def test_the_whole_aeroplane_is_the_default_share(tmp_path):
    out = tmp_path / "c.json"
    proc = certify("--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "7.5", json_path=out)
    assert proc.returncode == 0, proc.stderr
    assert "the unit carries 40 kg of the aeroplane's 40 kg (the whole aeroplane" in proc.stdout
    r = json.loads(out.read_text())
    assert r["verdict"] == "pass" and r["ruleBasis"].startswith("14 CFR 23.723-23.727 before amendment 23-64")
    # today's limit drop, bit for bit the single-mass rig's n = F/(m g) + L
    assert drops_of(r)["limit"]["inertiaLoadFactor"] == pytest.approx(7.22, abs=0.01)
    take_off = drops_of(r, "take-off")
    assert take_off["limit"]["inertiaLoadFactor"] == drops_of(r)["limit"]["inertiaLoadFactor"]


def test_forcelaw_is_set_by_name_or_number(session):
    assert certification.parse_set("gear.forceLaw=paper", session) == ("gear.forceLaw", 2)
    assert certification.parse_set("gear.forceLaw=1", session) == ("gear.forceLaw", 1)
    assert certification.parse_set("gear.strutOnly=true", session) == ("gear.strutOnly", True)
    with pytest.raises(certification.InputError, match=r"expected one of exact \(1\), paper \(2\)"):
        certification.parse_set("gear.forceLaw=3", session)
    # the landing under eq. 8 is the gear's, by its Integer parameter
    drops = certification.Drops(session, {}, {"forceLaw": 2})
    assert drops.limits["capacity"] < 0.6 * certification.Drops(session, {}, {}).limits["capacity"]


MASS_GONE = "--mass is gone: give the aeroplane's --aircraft-mass KG and --wing-area M2, and the unit's share"


@pytest.mark.parametrize(
    "args, words",
    [
        (["--mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6"], MASS_GONE),
        (["--mass=40", "--wing-area", "1.2", "--limit-load-factor", "6"], "--unit-mass KG or --x-nose M"),
        (["--aircraft-mass", "-40", "--wing-area", "1.2", "--limit-load-factor", "6"], "--aircraft-mass must be"),
        (["--aircraft-mass", "40", "--wing-area", "0", "--limit-load-factor", "6"], "--wing-area must be positive"),
        (["--aircraft-mass", "40", "--takeoff-mass", "0", "--wing-area", "1", "--limit-load-factor", "6"], "--takeoff"),
        (["--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6", "--lift", "0.7"], "at most 0.667"),
        (["--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6", "--lift-method", "x"], "one of"),
        (["--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6", "--step", "0"], "positive"),
        (
            ["--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6", "--step", "2e-5"]
            + ["--set", "rig.wheelMass=1"],
            "sqrt(k_stop (1/m1 + 1/m2)) = 3203 rad/s (carriage 39 kg): omega h <= 0.05 needs --step 1.56e-05 or less",
        ),
        (
            ["--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6", "--step", "2e-4"],
            "the bottoming stop under the carriage, sqrt(k_stop/m1) = 500 rad/s",
        ),
        (
            ["--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6", "--set", "gear.forceLaw=3"],
            "--set gear.forceLaw=3: expected one of exact (1), paper (2)",
        ),
        (["--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6", "--ssp", "none.ssp"], "no such"),
        (
            ["--aircraft-mass", "90", "--unit-mass", "100", "--wing-area", "2.4", "--limit-load-factor", "6"],
            "--unit-mass 100 kg is above the aeroplane's mass 90 kg",
        ),
        (["--aircraft-mass", "90", "--unit-mass", "-1", "--wing-area", "2.4", "--limit-load-factor", "6"], "positive"),
        ([*TRICYCLE, "--unit", "nose", "--limit-load-factor", "6"], "--unit nose needs --cg-height"),
        ([*TRICYCLE, "--main-units", "0", "--limit-load-factor", "6"], "--main-units must be at least 1"),
        (
            [*TRICYCLE, "--unit-mass", "40", "--limit-load-factor", "6"],
            "either as --unit-mass or by the gear positions",
        ),
        (
            ["--aircraft-mass", "90", "--x-nose", "0", "--x-main", "1", "--x-cg", "1.5", "--wing-area", "2.4"]
            + ["--limit-load-factor", "6"],
            "must lie between",
        ),
        (
            ["--aircraft-mass", "90", "--x-nose", "0", "--wing-area", "2.4", "--limit-load-factor", "6"],
            "need --x-main and --x-cg",
        ),
        (
            ["--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6", "--set", "gear.k_x=1"],
            "--set gear.k_x: unknown variable",
        ),
        (
            ["--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6", "--set", "rig.mass=3"],
            "--set rig.mass: the drops set it themselves",
        ),
        (
            ["--aircraft-mass", "40", "--unit-mass", "0.5", "--wing-area", "1.2", "--limit-load-factor", "6"]
            + ["--set", "rig.wheelMass=1"],
            "is not above the wheel's rig.wheelMass = 1 kg",
        ),
    ],
)
def test_bad_input_is_one_line_naming_the_option(tmp_path, args, words):
    out = tmp_path / "c.json"
    proc = certify(*args, json_path=out)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert lines[0].startswith("certify: ") and words in lines[0], lines[0]
    assert not out.exists()


def test_a_parameter_the_fmu_refuses_is_one_line_with_the_fmus_words(tmp_path):
    args = ["--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6", "--set", "gear.L0=0.5"]
    proc = certify(*args, json_path=tmp_path / "c.json")
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "L0 = 0.5 m" in lines[0], proc.stderr
    assert not (tmp_path / "c.json").exists()


def test_the_committed_certification_page_is_the_reports_output():
    """docs/certification.md is generated from runs, not typed; it names the rule's basis,
    both lift methods, and which drops a design meets."""
    page = (REPO / "docs" / "certification.md").read_text()
    assert "Generated by `scripts/certification-report`" in page
    assert "| undamped (the paper's gear) | 7.22 | 6.55 |" in page
    assert certification.RULE_BASIS in page
    assert "| undamped (the paper's gear) | 7.220 | 7.220 |" in page, "both lift methods"
    every = next(line for line in page.splitlines() if line.startswith("Meeting n = 5 in every drop"))
    assert "k_s = 4e4" not in every, "k_s = 4e4 N/m snaps through in the 2.25 h drop"
    assert "k_s = 4e4 N/m (2.25 h: snaps through" in page
    # the member loads: every output's peak, and the spring's tension over the ground load
    # rising to the closed form's 3L/h at the capacity (182.05 mm)
    head = next(line for line in page.splitlines() if line.startswith("| drop | F_max (N) | T/F_max |"))
    assert all(f"| {name} (" in head for name in certification.MEMBER_LOADS)
    x_cap = 0.18205
    ratio = 3 * GEAR.spring_length(x_cap) / (GEAR.h0 - x_cap)
    assert f"to {ratio:.3f} at the capacity" in page and "1.763 times the ground load in the limit drop" in page
    import os

    for script in ("certify", "certification-report"):
        assert os.access(REPO / "scripts" / script, os.X_OK), script


# --------------------------------------------------------------------------
# the step rule and the physical range


def test_the_step_rule_names_the_stiffest_pair(session):
    """certify's step rule is the campaigns' (fourbar.campaign.step_rule), in certify's words:
    each pair against its closed form."""
    h, pair, omega = certification.Drops(session, {}, {}).largest_step(40.0)
    assert omega == pytest.approx(500.0) and h == pytest.approx(1e-4) and "k_stop/m1" in pair
    # the contract's 3202 rad/s of 1 kg under 40 kg on 1e7 N/m, not the wheel's 3162 alone
    wheel = {"wheelMass": 1.0, "tyreStiffness": 1.5e5}
    h, pair, omega = certification.Drops(session, wheel, {"strutOnly": True}).largest_step(40.0)
    assert omega == pytest.approx(math.sqrt(1e7 * (1 / 40 + 1)), rel=1e-12) and h == pytest.approx(0.05 / omega)
    assert omega == pytest.approx(3202, abs=0.5) and "top-out" in pair
    # a tyre stiffer than the stop's share: the wheel between it and the bottomed strut sets the step
    stiff = certification.Drops(session, {**wheel, "tyreStiffness": 1e9}, {"strutOnly": True})
    h, pair, omega = stiff.largest_step(40.0)
    assert omega == pytest.approx(math.sqrt((1e9 + 1e7) / 1.0), rel=1e-12) and "tyre" in pair
    assert h == pytest.approx(0.05 / omega, rel=1e-12)
    # the default step passes the nominal rigs: omega h = 0.005 alone, 0.032 with the wheel
    for rig, gear, m1 in (({}, {}, 40.0), (wheel, {"strutOnly": True}, 39.0)):
        h, _, _ = certification.Drops(session, rig, gear).largest_step(m1)
        assert certification.STEP <= h


@pytest.mark.parametrize(
    "k_stop, words",
    [
        (1e10, "past the gear's travel"),  # the hold at 1 ms gains energy on the stop: the master stops it
        # the master's range check stops it on the first point past the travel, before the
        # rig would refuse to integrate the stop's force (it overflows there)
        (1e300, "plus the stop's reach 0.000000 m"),
    ],
)
def test_a_landing_that_leaves_the_physical_range_is_a_failed_drop(session, k_stop, words):
    """Past the step rule (checked off here: certify refuses this step) the landing goes where
    no gear goes: a failed drop with the reason, not an exception."""
    drops = certification.Drops(session, {}, {"k_stop": k_stop}, step_size=1e-3, check_step=False)
    weight = certification.Weight("landing", 40.0, 40.0, "test")
    d = drops.drop("mechanical", weight, "limit", 3.5, 0.0)
    assert d["failed"] and "the landing left the physical range" in d["reason"] and words in d["reason"]
    assert certification.verdict_of(d, 6.0) == (False, d["reason"])
    assert certification.verdict_of(dict(d, name="ground-load"), 6.0)[0] is None
    # the session goes on: the next landing runs
    assert session.land(1e-5, 0.01).stroke.max() > 0.0


# --------------------------------------------------------------------------
# traceability


def leaves(value, key=""):
    """(key, number) of every number in a JSON value, lists under their key."""
    if isinstance(value, dict):
        for k, v in value.items():
            yield from leaves(v, k if key != "memberLoads" else f"memberLoads.{k}")
    elif isinstance(value, list):
        for v in value:
            yield from leaves(v, key)
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        yield key, value


def test_the_json_traces_the_run(tricycle):
    import hashlib

    from fmpy import read_model_description

    _, r = tricycle
    version = next(
        line.split('"')[1] for line in (REPO / "Cargo.toml").read_text().splitlines() if line.startswith("version")
    )
    assert r["productVersion"] == version
    for role, name in (("rig", "DropTestRig"), ("gear", "FourBarLandingGearStroke")):
        md = read_model_description(str(REPO / "target" / "fmu" / f"{name}.fmu"))
        fmu = r["fmus"][role]
        assert fmu["guid"] == md.guid and fmu["version"] == version and fmu["modelName"] == name
        assert fmu["file"] == f"target/ssp/DropTest.ssp:resources/{name}.fmu"
        assert fmu["sha256"] == hashlib.sha256((REPO / "target" / "fmu" / f"{name}.fmu").read_bytes()).hexdigest()
    assert r["commandLine"].startswith("fourbar certify --aircraft-mass 90 --wing-area 2.4 --x-nose 0")
    assert r["ssp"] is None
    missing = {key for key, _ in leaves({k: v for k, v in r.items() if k != "units"}) if key not in r["units"]}
    assert not missing, missing
    assert r["units"]["memberLoads.springForce"] == "N" and r["units"]["dropHeight"] == "m"


def test_a_clamped_drop_height_is_flagged_and_said(tmp_path_factory):
    # 40 kg of a 10 t aeroplane on 1 m2: the rule's h is 68 in, the drops use 18.7 in
    args = ["--aircraft-mass", "1e4", "--unit-mass", "40", "--wing-area", "1", "--limit-load-factor", "20"]
    proc, r = run_json(tmp_path_factory, *args)
    w = r["weights"][0]
    assert w["limitDropHeightRuleInches"] == pytest.approx(3.6 * math.sqrt(1e4 * G / 47.88), rel=1e-12)
    assert w["dropHeightClamped"].startswith("ceiling") and r["inputs"]["dropHeightClamped"] == w["dropHeightClamped"]
    assert w["limitDropHeight"] == pytest.approx(18.7 * 0.0254, rel=1e-12)
    assert "landing weight: the limit drop height is clamped at the rule's ceiling" in proc.stdout
    assert certification.clamped(certification.limit_drop_height(40.0, 1.2, G)[2]) is False
    assert certification.clamped(8.0).startswith("floor")


# --------------------------------------------------------------------------
# an SSP of one's own


def ssp_variant(source, target, rename=None, replace=None, drop=None):
    """A copy of an SSP with its SystemStructure.ssd edited: components renamed, text
    replaced, a line dropped."""
    import zipfile

    with zipfile.ZipFile(source) as z:
        files = {n: z.read(n) for n in z.namelist()}
    ssd = files["SystemStructure.ssd"].decode()
    for old, new in (rename or {}).items():
        ssd = ssd.replace(f'"{old}"', f'"{new}"')
    for old, new in (replace or {}).items():
        assert old in ssd, old
        ssd = ssd.replace(old, new)
    if drop:
        ssd = "\n".join(line for line in ssd.splitlines() if drop not in line)
    files["SystemStructure.ssd"] = ssd.encode()
    with zipfile.ZipFile(target, "w") as z:
        for n, data in files.items():
            z.writestr(n, data)
    return target


def test_an_ssp_outside_the_repository_is_certified_with_its_bindings(tmp_path):
    """DropTestTwoMass.ssp copied away: its wheel and strutOnly bindings give the run that
    --set rig.wheelMass=1 gives on target/fmu, bit for bit."""
    import shutil

    ssp = shutil.copy(REPO / "target" / "ssp" / "DropTestTwoMass.ssp", tmp_path / "mine.ssp")
    common = ["--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6"]
    proc = certify(*common, "--ssp", str(ssp), json_path=tmp_path / "a.json")
    assert proc.returncode == 1, proc.stderr
    ref = certify(*common, "--set", "rig.wheelMass=1", json_path=tmp_path / "b.json")
    assert ref.returncode == 1, ref.stderr
    a, b = (json.loads((tmp_path / f).read_text()) for f in ("a.json", "b.json"))
    assert a["ssp"]["rig"] == "rig" and a["ssp"]["gear"] == "gear"
    assert set(a["ssp"]["ignored"]) == {"rig.mass", "rig.sinkSpeed", "rig.liftFactor"}
    assert a["inputs"]["base"]["gear.strutOnly"] is True and a["inputs"]["twoMass"]
    assert a["fmus"]["rig"]["file"] == f"{ssp}:resources/DropTestRig.fmu"
    assert a["fmus"]["gear"]["guid"] == b["fmus"]["gear"]["guid"]
    assert [d["inertiaLoadFactor"] for d in a["drops"]] == [d["inertiaLoadFactor"] for d in b["drops"]]


def test_an_ssp_is_read_by_its_connections_not_its_names(tmp_path, session):
    """DropTest.ssp with its components renamed and k_s = 5e4 bound: the limit drop of
    that gear; --set still names the rig's and the gear's parameters by their roles."""
    ssp = ssp_variant(
        REPO / "target" / "ssp" / "DropTest.ssp",
        tmp_path / "renamed.ssp",
        rename={"rig": "airframe", "gear": "strut"},
        replace={'value="100000.0"': 'value="50000.0"'},
    )
    args = ["--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6", "--set", "gear.c_d=500"]
    proc = certify(*args, "--ssp", str(ssp), json_path=tmp_path / "c.json")
    assert proc.returncode in (0, 1), proc.stderr
    r = json.loads((tmp_path / "c.json").read_text())
    assert (r["ssp"]["rig"], r["ssp"]["gear"]) == ("airframe", "strut")
    assert r["inputs"]["base"]["gear.k_s"] == 5e4 and r["inputs"]["set"] == {"gear.c_d": 500.0}
    drops = certification.Drops(session, {}, {"k_s": 5e4, "c_d": 500.0})
    weight = certification.Weight("landing", 40.0, 40.0, "test")
    want = drops.drop("mechanical", weight, "limit", certification.limit_drop_height(40.0, 1.2, G)[0], 0.667)
    assert drops_of(r)["limit"]["inertiaLoadFactor"] == want["inertiaLoadFactor"]


def test_an_ssp_without_a_rig_gear_pair_is_refused_in_one_line(tmp_path):
    ssp = ssp_variant(REPO / "target" / "ssp" / "DropTest.ssp", tmp_path / "open.ssp", drop='endConnector="gearForce"')
    args = ["--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6", "--ssp", str(ssp)]
    proc = certify(*args, json_path=tmp_path / "c.json")
    assert proc.returncode == 2 and proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "no rig/gear pair" in lines[0], proc.stderr
    assert not (tmp_path / "c.json").exists()
