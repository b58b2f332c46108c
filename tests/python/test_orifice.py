"""The orifice damper (damperLaw = 2) and its rebound factor through the packaged FMUs.

- single-mass and two-mass landings (the reference master of
  tests/python/oracle/cosim.py) against accurate solutions of physics.md's
  equations: scipy's solve_ivp at rtol 1e-10, the gear's force written here
  from the contract's closed form (the joint positions of docs/model.md), not
  from the FMUs, balance.py or the oracle's figures (oracle/figures.py);
- the dissipation balance: what the drop lost is the spring energy still held
  plus the damper's dissipation (the oracle's figures and the campaign engine);
- Model Exchange (the gear's FMU integrated by classic Runge-Kutta here) against
  Co-Simulation and the oracle, and the two interfaces' outputs bit for bit;
- the rebound factor: the bounce falls, the peak load does not change.
"""

import ctypes
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy.fmi2 import FMU2Model, FMU2Slave
from oracle.cosim import Session
from oracle.figures import summary

REPO = Path(__file__).resolve().parents[2]
GEAR_FMU = REPO / "target" / "fmu" / "FourBarLandingGearStroke.fmu"
RIG_FMU = REPO / "target" / "fmu" / "DropTestRig.fmu"
SSP = REPO / "target" / "ssp" / "DropTest.ssp"

A, B, L0, K_S, K_STOP = 0.2, 0.3, 0.24, 1e5, 1e7
M, G, V0 = 40.0, 9.81, 2.0
M2, K_T = 1.0, 1.5e5


@pytest.fixture(scope="module", autouse=True)
def built():
    for path in (GEAR_FMU, RIG_FMU, SSP):
        if not path.is_file():
            pytest.fail(f"{path} not found: run `cargo build --release` at the repository root first", pytrace=False)


@pytest.fixture(scope="module")
def session():
    with Session(RIG_FMU, GEAR_FMU) as s:
        yield s


# --------------------------------------------------------------------------
# the contract (physics.md, "Stroke-driven gear"), exact law, nominal gear

SUM, DIFF = 1.5 * A + B, B - A / 2.0
COS2_0 = (L0**2 - DIFF**2) / (2 * A * B)  # L^2 = (b - a/2)^2 + 2ab cos^2(alpha)
H0 = np.sqrt(SUM**2 - 6 * A * B * COS2_0)  # h^2 = (3a/2 + b)^2 - 6ab cos^2(alpha)


def spring(x):
    """(L, G = dL/dx = h / (3 L)) at the stroke x = h0 - h."""
    h = H0 - x
    length = np.sqrt(DIFF**2 + 2 * A * B * (SUM**2 - h**2) / (6 * A * B))
    return length, h / (3.0 * length)


def linkage_force(x, xdot, c_q, rebound):
    """W = k_s (L - L0) G + c G^3 xdot |xdot|, c = c_q (compression) or rebound * c_q."""
    length, g = spring(x)
    c = c_q * (rebound if xdot < 0 else 1.0)
    return K_S * (length - L0) * g + c * g**3 * xdot * abs(xdot)


def spring_energy(x):
    return 0.5 * K_S * (spring(x)[0] - L0) ** 2 if x > 0 else 0.0


def landing_oracle(c_q, rebound, lift=0.0, t_end=0.3):
    """The single-mass drop on the massless wheel, m dv/dt = max(0, W) - m g (1 - lambda),
    to the lift-off (W = 0 at a positive stroke, or the stroke back to 0), then ballistic.
    Returns the largest stroke and its time, the peak force, the lift-off speed and height,
    the bounce height, the dissipation c |dL/dt|^3 integrated to the lift-off and the energy
    the mass lost by then."""
    from scipy.integrate import solve_ivp

    def force(z, v):
        x = -z
        return max(0.0, linkage_force(x, -v, c_q, rebound)) if x > 0 else 0.0

    def rhs(_, y):
        z, v, _e = y
        x, xdot = -y[0], -y[1]
        _, g = spring(x) if x > 0 else (0.0, 0.0)
        c = c_q * (rebound if xdot < 0 else 1.0)
        power = c * abs(g * xdot) ** 3 if force(z, v) > 0 else 0.0
        return [v, force(z, v) / M - G * (1 - lift), power]

    def lift_off(t, y):
        return linkage_force(-y[0], -y[1], c_q, rebound) if t > 1e-9 else 1.0

    def top(_, y):
        return y[1]

    def ground(t, y):
        return y[0] if t > 1e-9 else -1.0

    lift_off.terminal, lift_off.direction = True, -1
    ground.terminal, ground.direction = True, 1
    top.direction = 1
    sol = solve_ivp(
        rhs,
        (0.0, t_end),
        [0.0, -V0, 0.0],
        method="DOP853",
        rtol=1e-10,
        atol=1e-12,
        events=[lift_off, top, ground],
        dense_output=True,
        max_step=1e-4,
    )
    assert sol.success and sol.status == 1, "the mass lifts off before t_end"
    t = np.linspace(1e-12, sol.t[-1], 100001)
    z, v, _ = sol.sol(t)
    z_lo, v_lo, dissipated = sol.y[:, -1]
    return {
        "max_stroke": -sol.y_events[1][0][0],
        "time_of_max_stroke": sol.t_events[1][0],
        "peak_force": max(force(a, b) for a, b in zip(z, v)),
        "lift_off_time": sol.t[-1],
        "lift_off_speed": v_lo,
        "lift_off_height": z_lo,
        "bounce_height": z_lo + max(v_lo, 0.0) ** 2 / (2 * G * (1 - lift)),
        "dissipation": dissipated,
        "lost": 0.5 * M * V0**2 - (0.5 * M * v_lo**2 + M * G * (1 - lift) * z_lo),
    }


def test_the_oracle_force_integrates_to_the_spring_energy_and_its_damping_is_the_contracts():
    """physics.md: the static force's work is 1/2 k_s (L - L0)^2; dW/dxdot = 2 c_q G^3 |xdot|."""
    from scipy.integrate import quad

    for x in (0.02, 0.07, 0.15):
        work, _ = quad(lambda s: linkage_force(s, 0.0, 0.0, 1.0), 0.0, x, epsabs=1e-12)
        assert work == pytest.approx(spring_energy(x), rel=1e-9)
        _, g = spring(x)
        for xdot, factor in ((1.3, 1.0), (-0.4, 3.0)):
            d = 1e-6
            fd = (linkage_force(x, xdot + d, 2000.0, 3.0) - linkage_force(x, xdot - d, 2000.0, 3.0)) / (2 * d)
            assert fd == pytest.approx(2 * factor * 2000.0 * g**3 * abs(xdot), rel=1e-7)
    # G0 = 0.7698 at the unloaded state (physics.md)
    assert spring(0.0)[1] == pytest.approx(0.7698, abs=5e-5)


ORIFICES = [(1500.0, 4.0), (800.0, 5.0)]


@pytest.fixture(scope="module")
def oracles():
    return {p: landing_oracle(*p) for p in ORIFICES}


def test_the_numbers_the_docs_quote(oracles):
    """docs/model.md and the FMU's page: c_q = 1500 lands 40 kg at 2 m/s in 45.69 mm at
    2737.1 N (6.98 g); the rebound factor 4 lowers the bounce from 39.7 mm to 4.17 mm and the
    lift-off speed from 0.993 to 0.643 m/s."""
    stiff, soft = oracles[(1500.0, 4.0)], landing_oracle(1500.0, 1.0)
    assert round(stiff["max_stroke"] * 1e3, 2) == 45.69 == round(soft["max_stroke"] * 1e3, 2)
    assert round(stiff["peak_force"], 1) == 2737.1 and round(stiff["peak_force"] / (M * G), 2) == 6.98
    assert round(soft["bounce_height"] * 1e3, 1) == 39.7 and round(stiff["bounce_height"] * 1e3, 2) == 4.17
    assert round(soft["lift_off_speed"], 3) == 0.993 and round(stiff["lift_off_speed"], 3) == 0.643


@pytest.mark.parametrize("c_q, rebound", ORIFICES)
def test_single_mass_orifice_landing_against_the_oracle(session, oracles, c_q, rebound):
    """The reference master at 1e-5 s within the zero-order hold's first-order error (the
    undamped landing's is 1.5e-4 in x_max at this step, docs/model.md), which halves with h."""
    o = oracles[(c_q, rebound)]
    params = {"damperLaw": 2, "c_q": c_q, "reboundFactor": rebound}
    fine = summary(session.land(1e-5, 0.2, **params), M, G)
    coarse = summary(session.land(2e-5, 0.2, **params), M, G)
    err = {k: fine[k] / o[k] - 1 for k in ("max_stroke", "peak_force", "lift_off_speed", "bounce_height")}
    assert abs(err["max_stroke"]) < 4e-4, err
    assert abs(err["peak_force"]) < 5e-4, err
    assert abs(err["lift_off_speed"]) < 1e-3, err
    assert abs(err["bounce_height"]) < 5e-3, err
    assert fine["time_of_max_stroke"] == pytest.approx(o["time_of_max_stroke"], abs=2e-5)
    ratio = (coarse["max_stroke"] / o["max_stroke"] - 1) / err["max_stroke"]
    assert 1.7 < ratio < 2.3, ratio


def test_a_stiffer_rebound_lowers_the_bounce_and_not_the_load(session, oracles):
    """physics.md: what a real damper buys is a stiffer rebound: the bounce falls without
    raising n. The compression is the same to the bit (the factor acts on extension only)."""
    soft = session.land(1e-5, 0.2, damperLaw=2, c_q=1500.0, reboundFactor=1.0)
    stiff = session.land(1e-5, 0.2, damperLaw=2, c_q=1500.0, reboundFactor=4.0)
    s, t = summary(soft, M, G), summary(stiff, M, G)
    i_max = int(np.argmax(soft.stroke))
    assert np.array_equal(soft.force[: i_max + 1], stiff.force[: i_max + 1])
    assert t["peak_force"] == s["peak_force"]
    assert t["bounce_height"] < 0.5 * s["bounce_height"]
    assert oracles[(1500.0, 4.0)]["bounce_height"] < landing_oracle(1500.0, 1.0)["bounce_height"]


def test_the_dissipation_balance(session, oracles):
    """Energy in = spring energy + damper dissipation: at every point of the contact the
    rig's loss of energy is the spring energy held plus the dissipation so far (the oracle's
    damping strokeRate^2 / 2 for the orifice), to the master's first-order error (below 0.1 %
    of the drop's energy at 1e-5 s, halving with h); damping strokeRate^2, the linear law's
    power, would count it twice. A rebound damper that pulls the massless wheel off at a
    positive stroke leaves the spring energy held there with the wheel: after the lift-off the
    balance is short by exactly that."""
    drop = 0.5 * M * V0**2
    worst, after = [], []
    for step in (1e-5, 2e-5):
        landing = session.land(step, 0.2, damperLaw=2, c_q=1500.0, reboundFactor=4.0)
        s = summary(landing, M, G)
        power = landing.damping * landing.strokeRate**2 / 2
        dissipated = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * step)])
        assert dissipated[-1] == pytest.approx(s["damperDissipation"], rel=1e-12)
        held = np.array([spring_energy(x) for x in landing.stroke])
        lost = landing.energy[0] - landing.energy
        i_max = int(np.argmax(landing.stroke))
        i_lo = i_max + int(np.nonzero(landing.force[i_max:] <= 0)[0][0])
        x_lo = landing.stroke[i_lo]
        assert x_lo > 0.01, "the rebound damper lifts the wheel off at a positive stroke"
        residual = lost - held - dissipated
        worst.append(np.abs(residual[: i_lo + 1]).max())
        after.append(residual[-1] - spring_energy(x_lo))
        twice = lost[i_lo] - held[i_lo] - 2 * dissipated[i_lo]
        assert abs(twice) > 0.3 * drop, "damping strokeRate^2 is twice the orifice's power"
    assert worst[0] < 1e-3 * drop, worst
    assert 1.6 < worst[1] / worst[0] < 2.4, worst
    assert abs(after[0]) < 2e-3 * drop, after
    # And the oracle's own balance at the lift-off: the contract's c |dL/dt|^3 and the spring.
    o = oracles[(1500.0, 4.0)]
    assert o["dissipation"] + spring_energy(-o["lift_off_height"]) == pytest.approx(o["lost"], rel=1e-8)


# --------------------------------------------------------------------------
# Model Exchange


def gear_instance(kind, params, tmp_path, name):
    md = fmpy.read_model_description(str(GEAR_FMU))
    unzipped = fmpy.extract(str(GEAR_FMU), unzipdir=str(tmp_path / name))
    cls, ident = (FMU2Model, md.modelExchange) if kind == "ME" else (FMU2Slave, md.coSimulation)
    f = cls(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=ident.modelIdentifier, instanceName=name)
    f.instantiate()
    f.setupExperiment(startTime=0.0)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    for k, v in params.items():
        if k == "damperLaw":
            f.setInteger([vr[k]], [v])
        else:
            f.setReal([vr[k]], [v])
    f.enterInitializationMode()
    f.exitInitializationMode()
    return f, vr


ORIFICE = {"damperLaw": 2, "c_q": 1500.0, "reboundFactor": 4.0}
OUTPUTS = ("force", "stiffness", "damping", "damperForce", "springForce", "alpha", "theta4")


def test_model_exchange_and_co_simulation_give_the_same_outputs(tmp_path):
    me, vr = gear_instance("ME", ORIFICE, tmp_path, "me")
    cs, _ = gear_instance("CS", ORIFICE, tmp_path, "cs")
    me.enterContinuousTimeMode()
    rng = np.random.default_rng(3)
    out = [vr[n] for n in OUTPUTS]
    z = (ctypes.c_double * 4)()
    for i in range(300):
        x, v = rng.uniform(-0.02, 0.5), rng.uniform(-3.0, 3.0)
        me.setTime(i * 1e-3)
        me.setReal([vr["stroke"], vr["strokeRate"]], [x, v])
        cs.setReal([vr["stroke"], vr["strokeRate"]], [x, v])
        cs.doStep(i * 1e-3, 1e-3)
        a, b = me.getReal(out), cs.getReal(out)
        assert [np.float64(p).tobytes() for p in a] == [np.float64(q).tobytes() for q in b], (x, v)
        me.getEventIndicators(z, 4)
        force = linkage_force(x, v, 1500.0, 4.0) if 0 < x else None
        if force is not None:
            assert z[3] == pytest.approx(force, rel=1e-9, abs=1e-6), "the lift-off indicator is W"
    for f in (me, cs):
        f.terminate()
        f.freeInstance()


def test_a_model_exchange_landing_against_the_oracle_and_co_simulation(session, oracles, tmp_path):
    """The gear's ME interface as the force of a mass integrated here by classic Runge-Kutta
    at 1e-5 s (fourth order between the kinks of touchdown and lift-off): the largest stroke
    and the lift-off speed within 1e-4 of the oracle, closer than the co-simulation's hold."""
    me, vr = gear_instance("ME", ORIFICE, tmp_path, "landing")
    me.enterContinuousTimeMode()
    ins, out = [vr["stroke"], vr["strokeRate"]], [vr["force"]]

    def accel(t, z, v):
        me.setTime(t)
        me.setReal(ins, [-z, -v])
        return me.getReal(out)[0] / M - G

    h, t, z, v = 1e-5, 0.0, 0.0, -V0
    x_max, v_lo = 0.0, None
    while t < 0.15:
        k1z, k1v = v, accel(t, z, v)
        k2z, k2v = v + 0.5 * h * k1v, accel(t + 0.5 * h, z + 0.5 * h * k1z, v + 0.5 * h * k1v)
        k3z, k3v = v + 0.5 * h * k2v, accel(t + 0.5 * h, z + 0.5 * h * k2z, v + 0.5 * h * k2v)
        k4z, k4v = v + h * k3v, accel(t + h, z + h * k3z, v + h * k3v)
        z += h / 6 * (k1z + 2 * k2z + 2 * k3z + k4z)
        v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        t += h
        x_max = max(x_max, -z)
        me.setReal(ins, [-z, -v])
        if x_max > 0.01 and me.getReal(out)[0] == 0.0:
            v_lo = v
            break
    me.terminate()
    me.freeInstance()
    o = oracles[ORIFICES[0]]
    assert x_max == pytest.approx(o["max_stroke"], rel=1e-4)
    assert v_lo == pytest.approx(o["lift_off_speed"], rel=1e-3)
    cs = summary(session.land(1e-5, 0.2, **ORIFICE), M, G)
    assert abs(x_max / o["max_stroke"] - 1) < abs(cs["max_stroke"] / o["max_stroke"] - 1)
    assert x_max == pytest.approx(cs["max_stroke"], rel=5e-4)


# --------------------------------------------------------------------------
# the two-mass drop test


def two_mass_oracle(c_q, rebound, c_t, t_end=0.1):
    """physics.md's "Strut, wheel and tyre" with the orifice strut: two-sided W in the
    travel, the top-out stop below 0; the one-sided tyre."""
    from scipy.integrate import solve_ivp

    def strut(x, xdot):
        return K_STOP * x if x < 0 else linkage_force(x, xdot, c_q, rebound)

    def rhs(_, y):
        y1, v1, y2, v2 = y
        f_s = strut(y2 - y1, v2 - v1)
        d = -y2
        f_t = max(0.0, K_T * d - c_t * v2) if d > 0 else 0.0
        return [v1, f_s / M - G, v2, (f_t - f_s) / M2 - G]

    t = np.linspace(0.0, t_end, int(round(t_end / 1e-5)) + 1)
    sol = solve_ivp(
        rhs, (0.0, t_end), [0.0, -V0, 0.0, -V0], method="Radau", t_eval=t, rtol=1e-10, atol=1e-12, max_step=2e-5
    )
    assert sol.success, sol.message
    y1, v1, y2, v2 = sol.y
    f_s = np.array([strut(a - b, c - d) for a, b, c, d in zip(y2, y1, v2, v1)])
    f_t = np.array([max(0.0, K_T * -b - c_t * d) if b < 0 else 0.0 for b, d in zip(y2, v2)])
    return y2 - y1, f_s, f_t


def test_two_mass_orifice_landing_against_the_oracle(session):
    """The tyre starts the stroke rate from 0, so the orifice force has no step; the master at
    1e-5 s within 5e-4 (measured: 9e-5 in the stroke, 4e-5 and 3e-5 in the forces)."""
    x, f_s, f_t = two_mass_oracle(1500.0, 3.0, 50.0)
    landing = session.land(
        1e-5,
        0.1,
        wheelMass=M2,
        tyreStiffness=K_T,
        tyreDamping=50.0,
        strutOnly=True,
        damperLaw=2,
        c_q=1500.0,
        reboundFactor=3.0,
    )
    assert landing.stroke.max() == pytest.approx(x.max(), rel=5e-4)
    assert landing.force.max() == pytest.approx(f_s.max(), rel=5e-4)
    assert landing.tyreForce.max() == pytest.approx(f_t.max(), rel=5e-4)
    assert np.abs(landing.stroke - x).max() < 3e-3 * x.max()


# --------------------------------------------------------------------------
# the campaign engine


def test_the_campaign_engines_figures_of_an_orifice_landing(oracles, tmp_path):
    from fourbar import _engine as engine  # built into .venv by scripts/python-env

    system = engine.System(str(SSP), str(tmp_path / "unpacked"))
    params = [("gear.damperLaw", 2.0), ("gear.c_q", 1500.0), ("gear.reboundFactor", 4.0)]
    r = system.run(params, 0.2, 1e-5, early_stop=False, record=True)
    assert r["status"] == "ok", r["message"]
    d, xd = np.array(r["damping"]), np.array(r["strokeRate"])
    # the orifice's power is half of damping strokeRate^2
    assert r["damperDissipation"] == pytest.approx(np.trapezoid(d * xd**2, dx=1e-5) / 2, rel=1e-12)
    with Session() as s:
        m = summary(s.land(1e-5, 0.2, **ORIFICE), M, G)
    assert r["damperDissipation"] == pytest.approx(m["damperDissipation"], rel=1e-12)
    assert r["bounceHeight"] == m["bounce_height"]
    o = oracles[(1500.0, 4.0)]
    assert r["bounceHeight"] == pytest.approx(o["bounce_height"], rel=5e-3)
    assert r["liftOffSpeed"] == pytest.approx(o["lift_off_speed"], rel=1e-3)
