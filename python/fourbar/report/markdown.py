"""docs/validation.md: templates/validation.md filled with the report's numbers.

The template holds all the prose, with str.format fields ({name:.4f}); this
module turns the numbers into those fields and renders the table rows. Every
field of the template must be given and every value given must be used, so
the two cannot drift apart silently."""

from __future__ import annotations

import string
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .fmu import FMU_REL
from .geometry import KS_FACTORS, LAWS, SCALES, W40, deg
from .tables import PRINTED_TABLE3, PRINTED_TABLE4

TEMPLATE = Path(__file__).resolve().parent / "templates" / "validation.md"


def rel(ours: float, printed: float) -> float:
    return (ours - printed) / printed


def half_unit(text: str) -> float:
    """Half a unit of the last printed digit of a number printed as `text`."""
    decimals = len(text.split(".")[1]) if "." in text else 0
    return 0.5 * 10.0 ** (-decimals)


def spread(values: Sequence[float]) -> float:
    return float((max(values) - min(values)) / np.mean(values))


def versions() -> str:
    import fmpy
    import matplotlib

    return f"fmpy {fmpy.__version__}, numpy {np.__version__}, matplotlib {matplotlib.__version__}"


def cell(text: object) -> str:
    return str(text).replace("|", "\\|")


def nominal_rows(n: Mapping[Any, Any]) -> list[str]:
    rows = []
    for state in ("unloaded", "40 kg", "peak"):
        for law in LAWS:
            o = n[law][state]
            name = {"peak": "snap-through (W = capacity)"}.get(state, state)
            rows.append(
                f"| {name} | {LAWS[law]} | {o['verticalLoad']:.2f} | {deg(o['beta']):.4f} | "
                f"{deg(o['alpha']):.4f} | {deg(o['theta3']):.4f} | {o['height']:.6f} | "
                f"{o['deflection'] * 1e3:.3f} | {o['springLength']:.6f} | {o['springForce']:.2f} | "
                f"{o['stiffness']:.1f} |"
            )
    return rows


def table4_rows(t4: Mapping[int, Mapping[str, Any]]) -> tuple[list[str], float]:
    rows, worst = [], 0.0
    for i, row in t4.items():
        pm, pd = PRINTED_TABLE4[i]
        rm, rd = rel(row["xm_max"], float(pm)), rel(row["deflection"], float(pd))
        worst = max(worst, abs(rm), abs(rd))
        ok = abs(row["xm_max"] - float(pm)) <= half_unit(pm) and abs(row["deflection"] - float(pd)) <= half_unit(pd)
        rows.append(
            f"| {i} | {row['s']:g} | {row['load120']:.3f} | {pm} | {row['xm_max']:.6f} | {rm:+.2e} | "
            f"{row['xm160']:.6f} | {pd} | {row['deflection']:.6f} | {rd:+.2e} | "
            f"{'yes' if ok else 'NO'} |"
        )
    return rows, worst


def table3_rows(t3: Mapping[tuple[int, int], Mapping[str, Any]]) -> list[str]:
    rows = []
    for i, s in enumerate(SCALES, start=1):
        pk, pc = PRINTED_TABLE3[i]
        a2, a1 = t3[(2, i)], t3[(1, i)]
        rows.append(
            f"| {i} | {s:g} | {pk} | {pc} | {a2['slope']:.2f} | {a2['intercept']:.2f} | "
            f"{a2['intercept'] / s:.2f} | {rel(a2['slope'], pk):+.3f} | {rel(a2['intercept'], pc):+.3f} | "
            f"{a1['slope']:.2f} | {a1['intercept']:.2f} | {a2['k_t0']:.2f} |"
        )
    return rows


def other_rows(other: Iterable[Mapping[Any, Any]]) -> list[str]:
    rows = []
    for row in other:
        p = row["params"]
        (c1, b01, bp1), (c2, b02, bp2) = row[1], row[2]
        beta0 = f"{deg(b01):.4f}" if b01 == b02 else f"{deg(b01):.4f} (exact) / {deg(b02):.4f} (eq. 8)"
        rows.append(
            f"| {p['a']:g} | {p['b']:g} | {p['L0']:g} | {beta0} | {deg(bp1):.4f} | {deg(bp2):.4f} | "
            f"{c1:.1f} | {c2:.1f} | {c2 / c1:.4f} |"
        )
    return rows


def fixed_l0_rows(fixed: Mapping[int, tuple[bool, list[str]]]) -> list[str]:
    rows = []
    for i, (ok, msgs) in fixed.items():
        s = SCALES[i - 1]
        msg = "; ".join(cell(m) for m in msgs)
        rows.append(f"| {i} | {0.2 * s:g} | {0.3 * s:g} | {'accepted' if ok else 'refused'} | {msg} |")
    return rows


def fields(r: Mapping[str, Any]) -> dict[str, Any]:
    """The template's fields from the numbers of fourbar.report.cli.generate()."""
    n, t3, t4 = r["nominal"], r["table3"], r["table4"]
    c1, c2 = n[1]["peak"]["verticalLoad"], n[2]["peak"]["verticalLoad"]
    t4_rows, t4_worst = table4_rows(t4)
    su = t3[(2, 3)]
    full_k, full_c = r["full_range_fit"]
    fine_k, fine_c = r["full_range_fit_fine"]
    e = r["energy"]
    caps = r["ks_caps"]
    q = {law: [caps[(law, f)][0] / f for f in KS_FACTORS] for law in LAWS}
    k = {law: [caps[(law, f)][1] / f for f in KS_FACTORS] for law in LAWS}
    m40, soft = r["models_40kg"], r["softening"]
    f = {
        "fmu_path": FMU_REL,
        "versions": versions(),
        "steps": r["steps"],
        "beta_solves": r["beta_solves"][0],
        "beta_error": r["beta_solves"][1],
        "nominal_rows": "\n".join(nominal_rows(n)),
        "beta0": deg(n[1]["unloaded"]["beta"]),
        "beta_peak": deg(n[1]["peak"]["beta"]),
        "capacity_exact": c1,
        "capacity_eq8": c2,
        "capacity_ratio": c2 / c1,
        "w40": W40,
        "x40_exact": n[1]["40 kg"]["deflection"] * 1e3,
        "x40_eq8": n[2]["40 kg"]["deflection"] * 1e3,
        "share40_exact": W40 / c1 * 100,
        "share40_eq8": W40 / c2 * 100,
        "kt0_exact": n[1]["unloaded"]["stiffness"],
        "kt0_eq8": n[2]["unloaded"]["stiffness"],
        "kt0_formula": n[1]["k_t0 formula"],
        "table4_rows": "\n".join(t4_rows),
        "table4_exact_error": max(
            max(abs(row["xm_max"] / row["xm_max_exact"] - 1), abs(row["deflection"] / row["deflection_exact"] - 1))
            for row in t4.values()
        ),
        "table4_law_error": max(abs(row["height120_law1"] / row["xm_max"] - 1) for row in t4.values()),
        "table4_worst": t4_worst,
        "fit_points": su["n"],
        "table3_rows": "\n".join(table3_rows(t3)),
        "slope_spread": spread([t3[(2, i)]["slope"] for i in range(1, 6)]),
        "intercept_spread": spread([t3[(2, i)]["intercept"] / s for i, s in enumerate(SCALES, start=1)]),
        "fit_slope": su["slope"],
        "fit_intercept": su["intercept"],
        "fit_slope_rel": rel(su["slope"], 3425.8),
        "fit_intercept_rel": rel(su["intercept"], 569.72),
        "fit_intercept_unloaded": su["intercept_unloaded"],
        "full_slope": full_k,
        "full_intercept": full_c,
        "full_slope_rel": rel(full_k, 3425.8),
        "full_intercept_rel": rel(full_c, 569.72),
        "full_fine_slope": fine_k,
        "full_fine_intercept": fine_c,
        "x_peak": n[2]["peak"]["deflection"] * 1e3,
        "secant_peak_eq8": n[2]["peak"]["verticalLoad"] / n[2]["peak"]["deflection"],
        "law_ratio_rows": "\n".join(
            f"| {b:g} | {w1:.4f} | {w2:.4f} | {ratio:.12f} |" for b, (w1, w2, ratio) in r["law_ratio"].items()
        ),
        "energy_ratio_exact": e[1]["ratio"],
        "energy_ratio_eq8": e[2]["ratio"],
        "work_exact": e[1]["work"],
        "energy_exact": e[1]["energy"],
        "kinematics_count": r["n_checked"],
        "kinematics_rows": "\n".join(f"| {cell(name)} | {v:.1e} |" for name, v in r["kinematics"].items()),
        "other_rows": "\n".join(other_rows(r["other"])),
        "fixed_l0_rows": "\n".join(fixed_l0_rows(r["fixed_l0"])),
        "ks_capacity_exact": np.mean(q[1]),
        "ks_capacity_eq8": np.mean(q[2]),
        "ks_capacity_spread": max(spread(q[1]), spread(q[2])),
        "ks_kt0_exact": np.mean(k[1]),
        "ks_kt0_eq8": np.mean(k[2]),
        "ks_kt0_spread": max(spread(k[1]), spread(k[2])),
        "kt40_exact": soft[1]["k_t40"],
        "kt40_eq8": soft[2]["k_t40"],
        "kt40_share_exact": soft[1]["k_t40"] / soft[1]["k_t0"] * 100,
        "kt40_share_eq8": soft[2]["k_t40"] / soft[2]["k_t0"] * 100,
        "secant40_exact": soft[1]["secant40"],
        "half_load_exact": soft[1]["half_load"],
        "half_share_exact": soft[1]["half_load"] / soft[1]["capacity"] * 100,
        "half_x_exact": soft[1]["half_deflection"] * 1e3,
        "half_load_eq8": soft[2]["half_load"],
        "half_share_eq8": soft[2]["half_load"] / soft[2]["capacity"] * 100,
    }
    for i in (1, 3, 5):
        for law, name in ((1, "exact"), (2, "eq8")):
            f[f"m{i}_x40_{name}"] = m40[(law, i)]["deflection"] * 1e3
        f[f"m{i}_share_exact"] = m40[(1, i)]["share"] * 100
    return f


def template_fields(template: str) -> set[str]:
    return {name for _, name, _, _ in string.Formatter().parse(template) if name}


def fill(template: str, values: Mapping[str, Any]) -> str:
    """template.format_map(values), refusing a field without a value and a
    value without a field."""
    names = template_fields(template)
    missing, unused = names - set(values), set(values) - names
    if missing or unused:
        raise KeyError(f"template fields without values {sorted(missing)}, values without fields {sorted(unused)}")
    return template.format_map(values)


def render(r: Mapping[str, Any], template_path: Path = TEMPLATE) -> str:
    return fill(template_path.read_text(), fields(r))
