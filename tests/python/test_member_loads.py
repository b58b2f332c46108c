"""The member loads of the packaged gear FMUs (axialForceBC, axialForceAD,
pinForceA..D, bendingMomentDE, bendingMomentBF), read through fmpy, against a
free-body solve written here: the planar equilibrium of the four links (BC, AD,
DE, BF) with the spring's force T given, assembled from the joint positions of
docs/model.md and solved with numpy's least squares. The stroke-driven FMU's
configuration and T are computed here from the stroke and its rate (the exact
law's closed form), not read from the FMU; the load-driven FMU's angle is read
and its free body must carry the applied load."""

from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy.fmi2 import FMU2Slave

REPO = Path(__file__).resolve().parents[2]
STROKE_FMU = REPO / "target" / "fmu" / "FourBarLandingGearStroke.fmu"
LOAD_FMU = REPO / "target" / "fmu" / "FourBarLandingGear.fmu"
MEMBERS = (
    "axialForceBC",
    "axialForceAD",
    "pinForceA",
    "pinForceB",
    "pinForceC",
    "pinForceD",
    "bendingMomentDE",
    "bendingMomentBF",
)
K_S = 1e5


@pytest.fixture(scope="module", autouse=True)
def packaged_fmus():
    for path in (STROKE_FMU, LOAD_FMU):
        if not path.is_file():
            pytest.fail(f"{path} not found: run `cargo build --release` at the repository root first", pytrace=False)


def cross(p, q):
    return p[0] * q[1] - p[1] * q[0]


def unit(p, q):
    d = q - p
    n = np.hypot(*d)
    return d / n if n > 0 else np.zeros(2)


def free_body(a, b, alpha, tension):
    """The eight loads and W at alpha (rad) under the spring-axis force T (N).

    Unknowns: the forces on BC at C and at B, on AD at D and at A (2 each), and
    W along EF (pressing E towards F). Equations: the forces and the moment of
    each of BC, AD, DE, BF (12, rank 9)."""
    e = np.array([np.cos(alpha), np.sin(alpha)])
    C = np.zeros(2)
    D, E = C - a / 2 * e, C + a / 2 * e
    B = b * np.array([np.cos(alpha), -np.sin(alpha)])
    A, F = B + D, B - a * e
    spring = tension * unit(D, B)  # on DE at D; minus that on BF at B
    u = unit(F, E)
    m, rhs = np.zeros((12, 9)), np.zeros(12)

    def force(row, col, sign):
        m[row, col] += sign
        m[row + 1, col + 1] += sign

    def moment(row, col, arm, sign):
        m[row, col] += -arm[1] * sign
        m[row, col + 1] += arm[0] * sign

    # columns: 0-1 on BC at C, 2-3 on BC at B, 4-5 on AD at D, 6-7 on AD at A, 8 W
    force(0, 0, 1.0), force(0, 2, 1.0), moment(2, 2, B - C, 1.0)
    force(3, 4, 1.0), force(3, 6, 1.0), moment(5, 6, A - D, 1.0)
    force(6, 0, -1.0), force(6, 4, -1.0)
    m[6:8, 8] = -u
    rhs[6:8] = -spring
    moment(8, 4, D - C, -1.0)
    m[8, 8] = -cross(E - C, u)
    rhs[8] = -cross(D - C, spring)
    force(9, 2, -1.0), force(9, 6, -1.0)
    m[9:11, 8] = u
    rhs[9:11] = spring
    moment(11, 6, A - B, -1.0)
    m[11, 8] = cross(F - B, u)
    x = np.linalg.lstsq(m, rhs, rcond=None)[0]
    assert np.linalg.norm(m @ x - rhs) <= 1e-9 * abs(tension)
    bc_c, bc_b, ad_d, ad_a, w = x[0:2], x[2:4], x[4:6], x[6:8], x[8]
    loads = {
        # a link in tension is pulled outwards at its ends
        "axialForceBC": bc_b @ unit(C, B),
        "axialForceAD": ad_a @ unit(D, A),
        "pinForceA": np.hypot(*ad_a),
        "pinForceB": np.hypot(*(-bc_b - spring)),
        "pinForceC": np.hypot(*bc_c),
        "pinForceD": np.hypot(*(-ad_d + spring)),
        # the load's moment about the middle pin, clockwise positive
        "bendingMomentDE": -cross(E - C, -w * u),
        "bendingMomentBF": -cross(F - A, w * u),
    }
    return loads, w


def slave(path, name, tmp_path, reals=None):
    md = fmpy.read_model_description(str(path))
    unzipdir = fmpy.extract(str(path), unzipdir=str(tmp_path / name))
    s = FMU2Slave(
        guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name
    )
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    for k, v in (reals or {}).items():
        s.setReal([vr[k]], [v])
    s.enterInitializationMode()
    s.exitInitializationMode()
    return s, vr, md


def read(s, vr, names):
    return dict(zip(names, s.getReal([vr[n] for n in names])))


def assert_members(got, expected, scale, what):
    for name in MEMBERS:
        tol = 1e-9 * scale * (0.3 if name.startswith("bending") else 1.0)
        assert abs(got[name] - expected[name]) <= tol, f"{what}: {name} = {got[name]} vs {expected[name]}"


def test_value_references_and_dependencies():
    stroke = fmpy.read_model_description(str(STROKE_FMU))
    load = fmpy.read_model_description(str(LOAD_FMU))
    for md, first, inputs in ((stroke, 28, ["stroke", "strokeRate"]), (load, 23, ["mass", "load"])):
        variables = {v.name: v for v in md.modelVariables}
        outputs = {u.variable.name: u for u in md.outputs}
        for i, name in enumerate(MEMBERS):
            v = variables[name]
            assert (v.valueReference, v.causality, v.variability) == (first + i, "output", "continuous")
            assert v.unit == ("N.m" if name.startswith("bending") else "N")
            assert sorted(d.name for d in outputs[name].dependencies) == sorted(inputs)


@pytest.mark.parametrize(
    "a, b, l0, c_d",
    [(0.2, 0.3, 0.24, 1500.0), (0.2, 0.4, 0.35, 800.0), (0.3, 0.2, 0.25, 0.0)],
)
def test_stroke_driven_loads_are_the_free_body_of_the_stroke(tmp_path, a, b, l0, c_d):
    """Exact law: h = h0 - x, sin^2(alpha) = (h^2 - q^2) / (p^2 - q^2) with p = 3a/2 + b,
    q = 3a/2 - b; T = k_s (L - L0) + c_d (h / (3L)) strokeRate."""
    s, vr, _ = slave(STROKE_FMU, "stroke", tmp_path, {"a": a, "b": b, "L0": l0, "c_d": c_d})
    p, q = 1.5 * a + b, 1.5 * a - b
    cos2_0 = (l0**2 - (b - a / 2) ** 2) / (2 * a * b)
    h0 = np.sqrt(p**2 - 6 * a * b * cos2_0)
    travel = read(s, vr, ["travel"])["travel"]
    assert travel == pytest.approx(h0 - abs(q), rel=1e-12)
    t = 0.0
    for frac, rate in ((0.05, 0.6), (0.2, -0.3), (0.45, 0.0), (0.7, 0.25), (0.95, 0.1)):
        x = frac * travel
        s.setReal([vr["stroke"], vr["strokeRate"]], [x, rate])
        s.doStep(currentCommunicationPoint=t, communicationStepSize=1e-3)
        t += 1e-3
        h = h0 - x
        alpha = np.arcsin(np.sqrt((h**2 - q**2) / (p**2 - q**2)))
        length = np.sqrt((b - a / 2) ** 2 + 2 * a * b * np.cos(alpha) ** 2)
        tension = K_S * (length - l0) + c_d * h / (3 * length) * rate
        got = read(s, vr, ["alpha", "force", *MEMBERS])
        assert got["alpha"] == pytest.approx(alpha, rel=1e-9)
        expected, w = free_body(a, b, alpha, tension)
        if w > 0:
            assert got["force"] == pytest.approx(w, rel=1e-9)
        assert_members(got, expected, abs(tension), f"x = {x}")
    s.terminate()
    s.freeInstance()


def test_load_driven_free_body_carries_the_load_and_the_nominal_numbers(tmp_path):
    s, vr, _ = slave(LOAD_FMU, "load", tmp_path, {"mass": 0.0})
    a, b, l0 = 0.2, 0.3, 0.24
    t = 0.0
    for w in (300.0, 40 * 9.81, 1608.82, 3000.0, 3550.0):
        s.setReal([vr["load"]], [w])
        s.doStep(currentCommunicationPoint=t, communicationStepSize=0.01)
        t += 0.01
        got = read(s, vr, ["alpha", "beta", *MEMBERS])
        alpha = got["alpha"]
        length = np.sqrt(a**2 / 4 + b**2 + a * b * np.cos(2 * alpha))
        expected, carried = free_body(a, b, alpha, K_S * (length - l0))
        assert carried == pytest.approx(w, rel=1e-9), "the free body carries the applied load"
        assert_members(got, expected, w / np.sin(alpha), f"W = {w}")
        if w == 1608.82:
            # physics.md's nominal numbers at beta = 120 deg (to their rounding)
            assert np.degrees(got["beta"]) == pytest.approx(120.0, abs=1e-4)
            assert got["axialForceBC"] == pytest.approx(-1857.71, abs=0.01)
            assert got["pinForceB"] == pytest.approx(928.85, abs=0.01)
            assert got["pinForceD"] == pytest.approx(928.85, abs=0.01)
            assert got["bendingMomentDE"] == pytest.approx(80.44, abs=0.01)
    s.terminate()
    s.freeInstance()


def test_off_the_ground_and_on_the_stop(tmp_path):
    s, vr, _ = slave(STROKE_FMU, "edges", tmp_path)
    s.setReal([vr["stroke"]], [-0.01])
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    assert all(v == 0.0 for v in read(s, vr, MEMBERS).values())
    # beyond the travel: the frozen spring (16 kN) in the flat links, the stop between E and F
    s.setReal([vr["stroke"]], [0.6])
    s.doStep(currentCommunicationPoint=1e-3, communicationStepSize=1e-3)
    got = read(s, vr, ["springForce", "alpha", *MEMBERS])
    tension = got["springForce"]
    assert got["alpha"] == 0.0 and tension == pytest.approx(K_S * (0.4 - 0.24), rel=1e-12)
    # With the links flat the free body is statically indeterminate; the links hold its limit
    # from alpha > 0 (docs/model.md): with L = b + a/2, BC = AD = -2 b T / (3 L), the pins of the
    # three-force links T (a/2 + b/3) / L, no bending.
    length = 0.4
    axial = -2 * 0.3 * tension / (3 * length)
    expected = dict(zip(MEMBERS, [axial, axial, -axial, tension * (0.1 + 0.1) / length, -axial]))
    expected.update(pinForceD=expected["pinForceB"], bendingMomentDE=0.0, bendingMomentBF=0.0)
    assert_members(got, expected, tension, "bottomed")
    s.terminate()
    s.freeInstance()
