"""The numbers behind docs/validation.md, each from FMU equilibria (through a
fmu.Session) unless its name says geometric."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .fmu import Gear, Outputs, Session, Unreachable
from .geometry import LAWS, MASS, SCALES, W40, configuration_checks, load_closed_form, model_params, rad, x_m

# The paper's printed tables: model -> (slope N/m, intercept N) and
# model -> (X_m maximum m, static deflection m), as printed (strings keep the digits).
PRINTED_TABLE3 = {
    1: (3425.8, 284.86),
    2: (3425.8, 427.29),
    3: (3425.8, 569.72),
    4: (3425.8, 712.15),
    5: (3425.8, 854.57),
}
PRINTED_TABLE4 = {
    1: ("0.26", "0.157"),
    2: ("0.39", "0.236"),
    3: ("0.52", "0.314"),
    4: ("0.65", "0.393"),
    5: ("0.78", "0.472"),
}

# Table 3 fit: deflection from beta = 120 deg, 1-degree grid; the paper's
# 120-150 deg range cut at the last grid point below the snap-through.
FIT_BETAS_DEG = tuple(range(120, 142))
# The same fit over the whole printed range, which needs geometric points.
FULL_RANGE_BETAS_DEG = tuple(range(120, 151))
FULL_RANGE_FINE_BETAS_DEG = tuple(np.round(np.arange(120, 150.05, 0.1), 1))


def configuration(gear: Gear, out: Outputs) -> tuple[dict[str, NDArray[np.float64]], dict[str, float]]:
    """Joints from the FMU's alpha output, checked against its outputs."""
    return configuration_checks(gear.law, gear.geometry, out)


def nominal_states(session: Session) -> dict[Any, dict[str, Any]]:
    """Unloaded, 40 kg and snap-through states of the Table 1 gear, both laws."""
    rows = {}
    for law in LAWS:
        g = session.gear(law=law)
        p = g.geometry
        at40 = g.solve(0.0, mass=MASS)
        # k_s (dL/dx)^2 at no load (docs/model.md), dL/dx = a sin(alpha) / L for b = 1.5 a
        dl_dx = p["a"] * math.sin(g.unloaded["alpha"]) / g.unloaded["springLength"]
        rows[law] = {"unloaded": g.unloaded, "40 kg": at40, "peak": g.peak, "k_t0 formula": p["k_s"] * dl_dx**2}
    return rows


def table4(session: Session) -> dict[Any, dict[str, Any]]:
    """X_m at beta = 120 deg through the FMU (paper's law, height = X_m) and
    X_m at 160 deg from eq. 6 (beyond the snap-through: geometric)."""
    rows = {}
    for i, s in enumerate(SCALES, start=1):
        g = session.gear(model_params(s), law=2)
        out = g.at_beta(rad(120.0))
        out1 = session.gear(model_params(s), law=1).at_beta(rad(120.0))
        p = g.geometry
        xm160 = x_m(math.pi - rad(160.0), p["a"], p["b"])
        try:
            g.at_beta(rad(160.0))
            raise AssertionError("beta = 160 deg should be unreachable")
        except Unreachable:
            pass
        k = 1.5 * p["a"] + p["b"]
        rows[i] = {
            "s": s,
            "load120": out["verticalLoad"],
            "beta120": out["beta"],
            "xm_max": out["height"],
            "height120_law1": out1["height"],
            "xm160": xm160,
            "deflection": out["height"] - xm160,
            "xm_max_exact": k * math.sin(rad(60.0)),
            "deflection_exact": k * (math.sin(rad(60.0)) - math.sin(rad(20.0))),
        }
    return rows


def fit_rows(
    gear: Gear, betas_deg: Iterable[float] = FIT_BETAS_DEG
) -> tuple[NDArray[np.float64], NDArray[np.float64], list[Outputs]]:
    """(x, W, outputs) with x = h(120 deg) - h, W the FMU's load, for each beta."""
    outs = [gear.at_beta(rad(b)) for b in betas_deg]
    h0 = outs[0]["height"]
    return np.array([h0 - o["height"] for o in outs]), np.array([o["verticalLoad"] for o in outs]), outs


def table3(session: Session) -> dict[Any, dict[str, Any]]:
    """Straight-line fits of W against x over the reachable part of the
    paper's range, for each model and law."""
    rows = {}
    for law in LAWS:
        for i, s in enumerate(SCALES, start=1):
            g = session.gear(model_params(s), law=law)
            x, W, outs = fit_rows(g)
            slope, intercept = np.polyfit(x, W, 1)
            # same line with x from the unloaded state (the FMU's deflection output)
            x_unl = np.array([o["deflection"] for o in outs])
            slope_u, intercept_u = np.polyfit(x_unl, W, 1)
            rows[(law, i)] = {
                "s": s,
                "slope": slope,
                "intercept": intercept,
                "slope_unloaded": slope_u,
                "intercept_unloaded": intercept_u,
                "k_t0": g.unloaded["stiffness"],
                "capacity": g.capacity,
                "beta_peak": g.peak["beta"],
                "n": len(x),
                "beta_last": outs[-1]["beta"],
            }
    return rows


def full_range_fit(
    session: Session, betas_deg: Iterable[float] = FULL_RANGE_BETAS_DEG, law: int = 2
) -> tuple[float, ...]:
    """The Table 3 fit (eq. 8, x from 120 deg) over the paper's whole 120-150
    deg range: geometric (closed form with the FMU's parameters), since
    141.66-150 deg is beyond the snap-through. (slope, intercept), s = 1."""
    p = session.gear(law=law).geometry
    al = [math.pi - rad(b) for b in betas_deg]
    x = np.array([x_m(al[0], p["a"], p["b"]) - x_m(a_, p["a"], p["b"]) for a_ in al])
    W = np.array([load_closed_form(a_, p["a"], p["b"], p["L0"], p["k_s"], law) for a_ in al])
    return tuple(np.polyfit(x, W, 1))


def energy_check(session: Session) -> dict[Any, dict[str, Any]]:
    """Work of the load, integrated over the FMU's sweep with its own
    stiffness (cubic Hermite rule), against the spring energy k_s (L-L0)^2 / 2:
    the energy-consistent law gives the ratio 1."""
    rows = {}
    for law in LAWS:
        g = session.gear(law=law)
        sw = g.sweep(401)
        x, W, k = sw["deflection"], sw["verticalLoad"], sw["stiffness"]
        dx = np.diff(x)
        work = float(np.sum(dx * (W[1:] + W[:-1]) / 2 + dx**2 * (k[:-1] - k[1:]) / 12))
        energy = 0.5 * g.geometry["k_s"] * (sw["springLength"][-1] - g.geometry["L0"]) ** 2
        rows[law] = {"work": work, "energy": energy, "ratio": work / energy}
    return rows


def law_ratio(
    session: Session, betas_deg: Iterable[float] = (120.0, 130.0, 140.0)
) -> dict[float, tuple[float, float, float]]:
    """W(eq. 8) / W(exact) at the same beta, both through the FMU."""
    out = {}
    for b in betas_deg:
        w1 = session.gear(law=1).at_beta(rad(b))["verticalLoad"]
        w2 = session.gear(law=2).at_beta(rad(b))["verticalLoad"]
        out[b] = (w1, w2, w2 / w1)
    return out


OTHER_PROPORTIONS = ({"a": 0.2, "b": 0.4, "L0": 0.35, "k_s": 1e5}, {"a": 0.2, "b": 0.2, "L0": 0.2, "k_s": 1e5})


def other_proportions(session: Session) -> list[dict[Any, Any]]:
    """b != 1.5 a: the two laws share the unloaded state but not the
    snap-through angle. Per gear and law: (capacity, beta0, beta_peak)."""
    rows = []
    for p in OTHER_PROPORTIONS:
        r: dict[Any, Any] = {"params": p}
        for law in LAWS:
            g = session.gear(p, law=law)
            r[law] = (g.capacity, g.unloaded["beta"], g.peak["beta"])
        rows.append(r)
    return rows


def fixed_l0_models(session: Session) -> dict[int, tuple[bool, list[str]]]:
    """Table 2 with L0 kept at 0.24 m: which models the FMU accepts."""
    rows = {}
    for i, s in enumerate(SCALES, start=1):
        rows[i] = session.try_initialize(dict(model_params(s), L0=0.24))
    return rows


def models_at_40kg(session: Session) -> dict[Any, dict[str, Any]]:
    """Models 1-5 under the same 40 kg load, both laws: deflection, tangent
    stiffness and the load's share of the capacity."""
    rows = {}
    for law in LAWS:
        for i, s in enumerate(SCALES, start=1):
            g = session.gear(model_params(s), law=law)
            o = g.solve(0.0, mass=MASS)
            rows[(law, i)] = {
                "s": s,
                "deflection": o["deflection"],
                "stiffness": o["stiffness"],
                "k_t0": g.unloaded["stiffness"],
                "capacity": g.capacity,
                "share": W40 / g.capacity,
            }
    return rows


def load_at_stiffness_fraction(gear: Gear, fraction: float, iterations: int = 100) -> Outputs:
    """The load at which the FMU's stiffness output falls to `fraction` of its
    no-load value (bisection: the stiffness falls monotonically with the load
    on the stable branch). Returns the FMU's outputs there."""
    target = fraction * gear.unloaded["stiffness"]
    lo, hi = 0.0, gear.capacity
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        if gear.solve(mid)["stiffness"] > target:
            lo = mid
        else:
            hi = mid
    return gear.solve(0.5 * (lo + hi))


def softening(session: Session) -> dict[Any, dict[str, Any]]:
    """Where the nominal gear is stiff and where it is soft, both laws: the
    stiffness at the 40 kg working point against no load, the secant W/x there,
    and the load at which the stiffness has halved."""
    rows = {}
    for law in LAWS:
        g = session.gear(law=law)
        if not np.all(np.diff(g.sweep(241)["stiffness"]) < 0):
            raise RuntimeError(f"{g.name}: the stiffness does not fall monotonically with the load")
        at40 = g.solve(0.0, mass=MASS)
        half = load_at_stiffness_fraction(g, 0.5)
        rows[law] = {
            "k_t0": g.unloaded["stiffness"],
            "k_t40": at40["stiffness"],
            "secant40": at40["verticalLoad"] / at40["deflection"],
            "x40": at40["deflection"],
            "capacity": g.capacity,
            "half_load": half["verticalLoad"],
            "half_deflection": half["deflection"],
            "half_stiffness": half["stiffness"],
        }
    return rows


def kinematics(checks: Iterable[Mapping[str, float]]) -> dict[str, float]:
    """Largest absolute difference per check over many configurations."""
    keys = sorted({k for c in checks for k in c})
    return {k: max(abs(c[k]) for c in checks if k in c) for k in keys}
