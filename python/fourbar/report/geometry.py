"""Closed forms of docs/model.md: C at the origin, y up, e = (cos alpha, sin alpha).

The report evaluates them with the parameters read back from the FMU, for the
two things the FMU does not give: joint positions (not outputs) and
configurations beyond the snap-through (no load reaches them)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

NOMINAL = {"a": 0.2, "b": 0.3, "L0": 0.24, "k_s": 1e5}  # the paper's Table 1
MASS, G = 40.0, 9.81
W40 = MASS * G  # 392.4 N
SCALES = (0.5, 0.75, 1.0, 1.25, 1.5)  # Models 1-5 (Table 2, L0 scaled too)
KS_FACTORS = (0.6, 0.8, 1.0, 1.2, 1.4)  # the paper's Figure 8
LAWS = {1: "exact (virtual work)", 2: "paper eq. 8"}


def model_params(s: float) -> dict[str, float]:
    """Model of scale s (Table 2): a, b and L0 all scaled."""
    return {"a": 0.2 * s, "b": 0.3 * s, "L0": 0.24 * s, "k_s": NOMINAL["k_s"]}


def deg(x: float) -> float:
    return math.degrees(x)


def rad(x: float) -> float:
    return math.radians(x)


def joints(alpha: float, a: float, b: float) -> dict[str, NDArray[np.float64]]:
    """Joint positions A-F as 2-vectors."""
    e = np.array([math.cos(alpha), math.sin(alpha)])
    B = b * np.array([math.cos(alpha), -math.sin(alpha)])
    D, E = -(a / 2) * e, (a / 2) * e
    return {"A": B + D, "B": B, "C": np.zeros(2), "D": D, "E": E, "F": B - a * e}


def spring_length(alpha: float, a: float, b: float) -> float:
    return math.sqrt(a * a / 4 + b * b + a * b * math.cos(2 * alpha))  # eq. 2


def x_m(alpha: float, a: float, b: float) -> float:
    return (1.5 * a + b) * math.sin(alpha)  # eq. 6


def theta3(alpha: float, a: float, b: float) -> float:
    return math.atan((b - a / 2) / (b + a / 2) * math.tan(alpha))  # eq. 5


def theta4(alpha: float, a: float, b: float) -> float:
    L, xx, c = spring_length(alpha, a, b), a * math.cos(alpha), b - a / 2  # eqs. 3, 4
    return math.acos((L * L + c * c - xx * xx) / (2 * L * c))


def load_closed_form(alpha: float, a: float, b: float, L0: float, k_s: float, law: int) -> float:
    """W of docs/model.md (exact: T h / (3L); eq. 8: T a sin(alpha) / (2L))."""
    L = spring_length(alpha, a, b)
    T = k_s * (L - L0)
    if law == 1:
        j = joints(alpha, a, b)
        return T * float(np.linalg.norm(j["E"] - j["F"])) / (3 * L)
    return T * a * math.sin(alpha) / (2 * L)


def configuration_checks(
    law: int, params: Mapping[str, float], out: Mapping[str, Any]
) -> tuple[dict[str, NDArray[np.float64]], dict[str, float]]:
    """Joints from the FMU's alpha output, and their differences to the FMU's
    other outputs (all should be at rounding level)."""
    a, b = params["a"], params["b"]
    j = joints(out["alpha"], a, b)
    checks = {
        "|DB| - springLength": float(np.linalg.norm(j["B"] - j["D"])) - out["springLength"],
        "E_y - F_y - X_m": (j["E"][1] - j["F"][1]) - x_m(out["alpha"], a, b),
        "theta3 - eq. 5": out["theta3"] - theta3(out["alpha"], a, b),
        "theta4 - eq. 4": out["theta4"] - theta4(out["alpha"], a, b),
        "alpha + beta - pi": out["alpha"] + out["beta"] - math.pi,
    }
    if law == 1:
        checks["|EF| - height"] = float(np.linalg.norm(j["E"] - j["F"])) - out["height"]
    else:
        checks["E_y - F_y - height"] = (j["E"][1] - j["F"][1]) - out["height"]
    return j, checks
