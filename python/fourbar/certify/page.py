"""docs/certification.md: the certification drops of FAR/CS 23.725-23.727 for the
nominal gear (40 kg on one gear, wing area 1.2 m2), the changes a designer
makes to meet a lower limit load factor and the damper study (the best linear
and orifice dampers of small campaigns, fourbar/droptest/damper_study.py),
every number from a run of fourbar/droptest/certification.py (the core of
scripts/certify) through the packaged FMUs.

Usage: scripts/certification-report [DOCS_DIR]   (default: docs/)
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from .. import fmus
from ..droptest import balance, certification, damper_study
from ..droptest.landing import Session

REPO = fmus.repository()

MASS, WING_AREA = 40.0, 1.2
# the aeroplane of 40 kg on a single gear unit: the unit carries the whole aeroplane
WEIGHTS = [certification.Weight(name, MASS, MASS, "the whole aeroplane") for name in ("landing", "take-off")]
LIMIT = 6.0  # the limit load factor the nominal gear is held to
LOWER = 5.0  # the lower one a designer must meet
WHEEL = {"rig.wheelMass": 1.0}  # the contract's example wheel: 1 kg on a 1.5e5 N/m tyre
NOMINAL = [
    ("undamped (the paper's gear)", {}),
    ("damper c_d = 1500 N·s/m", {"gear.c_d": 1500.0}),
    ("damper c_d = 1500 N·s/m, wheel and tyre (two-mass)", {"gear.c_d": 1500.0, **WHEEL}),
    ("undamped, wheel and tyre (two-mass)", WHEEL),
]
DESIGN = [
    (
        "k_s",
        [
            ("k_s = 1e5 N/m (nominal)", {}),
            ("k_s = 7e4 N/m", {"gear.k_s": 7e4}),
            ("k_s = 5e4 N/m", {"gear.k_s": 5e4}),
            ("k_s = 4e4 N/m", {"gear.k_s": 4e4}),
        ],
    ),
    (
        "c_d",
        [
            ("c_d = 750 N·s/m", {"gear.c_d": 750.0}),
            ("c_d = 1500 N·s/m", {"gear.c_d": 1500.0}),
            ("c_d = 3000 N·s/m", {"gear.c_d": 3000.0}),
        ],
    ),
    (
        "geometry",
        [
            ("L0 = 0.25 m", {"gear.L0": 0.25}),
            ("L0 = 0.26 m", {"gear.L0": 0.26}),
            ("a, b, L0 × 1.25", {"gear.a": 0.25, "gear.b": 0.375, "gear.L0": 0.3}),
        ],
    ),
    (
        "combined",
        [
            ("k_s = 5e4 N/m, c_d = 500 N·s/m", {"gear.k_s": 5e4, "gear.c_d": 500.0}),
            ("k_s = 5e4 N/m, c_d = 500 N·s/m, wheel and tyre", {"gear.k_s": 5e4, "gear.c_d": 500.0, **WHEEL}),
        ],
    ),
]


DROP_NAMES = {
    "limit": "limit",
    "reserve": "reserve",
    "ground-load": "2.25 h",
    "ground-load-1.5n": "1.5 n height",
}


def by_name(result: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """The landing weight's drops by name (the take-off weight is the same here)."""
    return {d["name"]: d for d in result["drops"] if d["weight"] == "landing"}


def compared(a: float, b: float) -> str:
    """How n = a compares with n = b, to the table's 0.01."""
    return "the same to 0.01 as" if abs(a - b) < 0.01 else ("lower than" if a < b else "higher than")


def holds(d: Mapping[str, Any]) -> bool:
    """A drop the gear holds: its verdict where it has one, else neither a snap-through,
    nor bottoming, nor a failed landing (the 23.726 drops, reported only)."""
    if d.get("dropHeight") is None:
        return True  # the 1.5 n height is not reached: nothing to hold
    if d["pass"] is not None:
        return d["pass"]
    return not (d["failed"] or d["snapThrough"] or d["bottomed"])


def met(result: Mapping[str, Any]) -> list[str]:
    """The drops the gear meets, by the page's names."""
    return [DROP_NAMES[name] for name, d in by_name(result).items() if holds(d)]


def limitations(result: Mapping[str, Any]) -> list[tuple[str, str]]:
    """(drop name, "snaps through" / "bottoms" / both) for each drop that reaches a limit of the gear."""
    found = []
    for name, d in by_name(result).items():
        if d.get("dropHeight") is None or d["failed"]:
            continue
        what = [w for w, hit in (("snaps through", d["snapThrough"]), ("bottoms", d["bottomed"])) if hit]
        if what:
            found.append((DROP_NAMES[name], " and ".join(what)))
    return found


def limited_in(result: Mapping[str, Any]) -> str:
    """The table's cell: which drops snap through or bottom."""
    return "; ".join(f"{name}: {what}" for name, what in limitations(result)) or "none"


def cell(value: float | None, spec: str, scale: float = 1.0) -> str:
    """A number of the table, or "failed" where the drop's landing left the physical range."""
    return "failed" if value is None else format(value * scale, spec)


def height_cell(d: Mapping[str, Any]) -> str:
    if d["failed"]:
        return "failed"
    if d.get("dropHeight") is None:
        return f"not reached (n ≤ {d['highestLoadFactor']:.2f} up to {d['highestDropHeight']:.2f} m)"
    return f"{d['dropHeight']:.3f} (n = {d['inertiaLoadFactor']:.2f})"


def row(label: str, result: Mapping[str, Any]) -> str:
    d = by_name(result)
    lim, res, gnd, high = d["limit"], d["reserve"], d["ground-load"], d["ground-load-1.5n"]
    every = len(met(result)) == len(DROP_NAMES)
    return (
        f"| {label} | {cell(lim['inertiaLoadFactor'], '.2f')} | {cell(lim.get('groundLoadFactor'), '.2f')} | "
        f"{cell(lim['maxStroke'], '.1f', 1e3)} | {cell(lim['peakForce'], '.0f')} | "
        f"{cell(lim.get('efficiency'), '.2f')} | {cell(res['inertiaLoadFactor'], '.2f')} | "
        f"{cell(gnd['inertiaLoadFactor'], '.2f')} | {height_cell(high)} | {limited_in(result)} | "
        f"{'all' if every else ', '.join(met(result)) or 'none'} | {result['verdict']} |"
    )


HEADER = (
    "| gear | limit n | limit F_t,max/W_g | stroke (mm) | F_max (N) | efficiency | reserve n | 2.25 h n | "
    "1.5 n height (m) | snaps through or bottoms | drops met | verdict |\n"
    "|---|---|---|---|---|---|---|---|---|---|---|---|"
)
METHODS_HEADER = (
    "| gear | n, mechanical lift | n, effective weight | We (N) | d (mm) | drops to converge |\n"
    "|---|---|---|---|---|---|"
)


def generate(
    docs_dir: str | Path = REPO / "docs", progress: Callable[[str], object] = print
) -> dict[tuple[str, float], dict[str, Any]]:
    results: dict[tuple[str, float], dict[str, Any]] = {}
    methods: dict[str, dict[str, Any]] = {}
    with Session() as session:
        runs = [(label, sets, LIMIT) for label, sets in NOMINAL]
        runs += [(label, sets, LOWER) for _, group in DESIGN for label, sets in group]
        for label, sets, limit in runs:
            results[label, limit] = certification.run(session, WEIGHTS, WING_AREA, limit, sets=sets)
            n = by_name(results[label, limit])["limit"]["inertiaLoadFactor"]
            progress(f"certification-report: {label} against {limit:g}: n = {n:.2f}")
        for label, sets in NOMINAL:
            rig, gear = certification.split_sets(sets)
            if rig.get("wheelMass", 0.0) > 0.0:
                gear.setdefault("strutOnly", True)
            method_drops = certification.Drops(session, rig, gear)
            h = by_name(results[label, LIMIT])["limit"]["dropHeight"]
            methods[label] = method_drops.drop("effective-weight", WEIGHTS[0], "limit", h, certification.MAX_LIFT)
        study = damper_study.run(session, WEIGHTS[0], WING_AREA, log=progress)
        unexpected = [m for m in session.messages if m[2] != "logEvents" and m[1] >= 1]
        if unexpected:
            raise RuntimeError(f"the FMUs logged warnings or errors: {unexpected[:5]}")
    first = results[NOMINAL[0][0], LIMIT]
    inputs, weight = first["inputs"], first["weights"][0]
    drops = by_name(first)
    clamp = weight["dropHeightClamped"] or "within the rule's 9.2-18.7 in, not clamped"
    n = {label: by_name(r)["limit"]["inertiaLoadFactor"] for (label, _), r in results.items()}
    lines = [
        "# Certification drop tests: the nominal gear",
        "",
        "Generated by `scripts/certification-report` (do not edit by hand): every number below is a run of "
        "`scripts/certify`'s core (`python/fourbar/droptest/certification.py`) through the packaged FMUs "
        "`DropTestRig.fmu` and `FourBarLandingGearStroke.fmu` (`target/ssp/DropTest.ssp`), on the compiled master "
        f"`crates/campaign-engine` at {inputs['stepSize']:g} s (version {first['productVersion']}).",
        "",
        f"The rule's basis: {first['ruleBasis']}.",
        "",
        "## The drops",
        "",
        f"An aeroplane of {MASS:g} kg on a single gear unit (the unit carries the whole aeroplane), wing area "
        f"{WING_AREA:g} m²: W/S = {inputs['wingLoading']:.0f} Pa = {inputs['wingLoadingPsf']:.2f} lb/ft², so the "
        f"limit drop of 23.725 is h = 3.6 (W/S)^½ = {inputs['limitDropHeightRuleInches']:.2f} in = "
        f"{drops['limit']['dropHeight']:.3f} m ({clamp}), "
        f"touching down at v0 = sqrt(2 g h) = {drops['limit']['sinkSpeed']:.3f} m/s with the wing lift "
        f"L = {drops['limit']['liftFactor']:g} applied mechanically from touchdown: the rig's lift device carries "
        "L W_g on the carriage. The reserve-energy drop of 23.727 is 1.44 h = "
        f"{drops['reserve']['dropHeight']:.3f} m ({drops['reserve']['sinkSpeed']:.3f} m/s) with L = 1; the "
        f"ground-load dynamic drops of 23.726 are 2.25 h = {drops['ground-load']['dropHeight']:.3f} m "
        f"({drops['ground-load']['sinkSpeed']:.3f} m/s) and the height that develops 1.5 times the limit load "
        f"factor (bisection on the height to {certification.HEIGHT_TOLERANCE:g} of it), both reported only. The "
        "design landing and take-off weights are the same here, so each drop is run once. In the two-mass rows "
        "(the contract's example wheel, 1 kg on a 1.5e5 N/m tyre, the gear as its strut) the carriage and the "
        f"wheel together weigh the share: m1 = W_g/g − m2 = {MASS - 1:g} kg.",
        "",
        "n is the limit inertia load factor with the lift applied mechanically, the carriage's deceleration in g "
        "plus 1: (F_s + L W_g)/(m1 g), the rig's `inertiaLoadFactor` (F/(m g) + L on the single-mass rig); "
        "F_t,max/W_g is the ground reaction. The limit drop passes where n ≤ the limit load factor and the gear "
        "neither snaps through nor bottoms; the reserve drop fails on a snap-through (the linkage's collapse), "
        "while bottoming on the stop is allowed and reported with the stop's force. The 23.726 drops have no "
        "verdict (`pass` null in the JSON); *drops met* lists the drops the gear holds: the limit and reserve "
        "drops by their verdicts, the 23.726 drops where it neither snaps through nor bottoms. The verdict is "
        "the limit and reserve drops'. The limit load factor is the designer's (23.473 asks at least 2.67).",
        "",
        "Reproduce any row with `scripts/certify --aircraft-mass 40 --wing-area 1.2 --limit-load-factor 6 "
        "[--set gear.c_d=1500] [--set rig.wheelMass=1]`.",
        "",
        f"## The nominal gear against n = {LIMIT:g}",
        "",
        HEADER,
    ]
    for label, _ in NOMINAL:
        lines.append(row(label, results[label, LIMIT]))
    undamped, damped, tyre, tyre0 = (label for label, _ in NOMINAL)
    lines += [
        "",
        f"The paper's undamped gear reaches n = {n[undamped]:.2f} in the limit drop: it "
        f"{'meets' if n[undamped] <= LIMIT else 'fails'} n = {LIMIT:g}. A damper of 1500 N·s/m "
        f"{'lowers' if n[damped] < n[undamped] else 'raises'} it to {n[damped]:.2f} and shortens the stroke. "
        f"With the wheel and tyre (two-mass rig, the carriage and the wheel weighing the share) the damped gear's n "
        f"is {n[tyre]:.2f} ({compared(n[tyre], n[damped])} on the massless wheel), the undamped one's "
        f"{n[tyre0]:.2f} ({compared(n[tyre0], n[undamped])} on the massless wheel): the wheel and tyre change n "
        "little once the wheel is part of the dropped weight, and the ground reaction F_t,max/W_g differs from "
        "n − L because the tyre also decelerates the wheel.",
        "",
        "### Both lift methods",
        "",
        "The limit drop again by 23.725(d)'s effective weight: a free drop (no lift) of "
        "We = W_g [h + (1 − L) d]/(h + d), d the carriage's travel below touchdown at its lowest point in that "
        f"drop, iterated until d agrees to {certification.CONVERGENCE:g}; n = n_j We/W_g + L.",
        "",
        METHODS_HEADER,
    ]
    for label, _ in NOMINAL:
        e = methods[label]
        lines.append(
            f"| {label} | {n[label]:.3f} | {e['inertiaLoadFactor']:.3f} | {e['effectiveWeight']:.1f} | "
            f"{e['deflection'] * 1e3:.2f} | {e['iterations']} |"
        )

    def gap(label: str) -> float:
        return abs(methods[label]["inertiaLoadFactor"] - n[label])

    x_mech = {label: by_name(results[label, LIMIT])["limit"]["maxStroke"] for label, _ in NOMINAL}
    lines += [
        "",
        f"On the massless wheel the two methods agree to {max(gap(undamped), gap(damped)):.3f} in n: undamped "
        f"they store the same energy over the same stroke (We is built so: {gap(undamped):.1e} is the "
        "co-simulation's error), and the damper changes the stroke by "
        f"{abs(methods[damped]['maxStroke'] - x_mech[damped]) * 1e3:.2f} mm between the lifted drop and the free "
        f"drop of We. With the wheel they differ by up to {max(gap(tyre), gap(tyre0)):.3f}: the free drop's carriage "
        "is lighter by W_g − We while the wheel is not, so the two masses share the landing otherwise. "
        "`--lift-method effective-weight` runs every drop this way.",
        "",
        *member_section(first),
        f"## What a designer changes to meet n = {LOWER:g}",
        "",
        f"Each table changes one thing of the nominal gear and runs the four drops again, against n = {LOWER:g} "
        f"(so the 1.5 n height is the one that develops {1.5 * LOWER:g}).",
    ]
    every: list[str] = []
    limit_only: list[str] = []
    for title, group in DESIGN:
        lines += ["", f"### {title}", "", HEADER]
        for label, _ in group:
            r = results[label, LOWER]
            lines.append(row(label, r))
            if r["verdict"] == "pass":
                (every if len(met(r)) == len(DROP_NAMES) else limit_only).append(label)
    ks = [label for label, _ in DESIGN[0][1]]
    limited = [
        f"{label} {what} in the {name} drop" for label in ks for name, what in limitations(results[label, LOWER])
    ]
    limits = (
        "; ".join(limited) + ": the capacity falls with k_s"
        if limited
        else "none of them snaps through or bottoms in any of the drops"
    )
    cds = [label for label, _ in DESIGN[1][1]]
    x = {label: by_name(r)["limit"]["maxStroke"] * 1e3 for (label, _), r in results.items()}
    lines += [
        "",
        f"- **Spring k_s**: the force is linear in k_s at a given stroke, so a softer spring lowers n "
        f"({', '.join(f'{n[k]:.2f}' for k in ks)} for {', '.join(k.split(' (')[0] for k in ks)}) and lengthens "
        f"the stroke ({', '.join(f'{x[k]:.0f}' for k in ks)} mm); {limits}.",
        f"- **Damper c_d**: {cds[0]} and {cds[1]} "
        f"{'lower' if max(n[cds[0]], n[cds[1]]) < n[ks[0]] else 'do not lower'} n ({n[cds[0]]:.2f}, "
        f"{n[cds[1]]:.2f} against {n[ks[0]]:.2f}), but not below {LOWER:g}; {cds[2]} "
        f"{'raises' if n[cds[2]] > n[ks[0]] else 'lowers'} it to {n[cds[2]]:.2f}: its force at touchdown, "
        f"c_d G0² v0, becomes the peak (a linear damper is tuned for one sink speed).",
        "- **Geometry**: a longer free spring length L0 lowers the stiffness at touchdown, k_s (dL/dx)², and n "
        f"({', '.join(f'{n[label]:.2f}' for label, _ in DESIGN[2][1][:2])}); scaling the linkage by 1.25 with the "
        f"same spring gives {n[DESIGN[2][1][2][0]]:.2f}.",
        "- **Combined**: a softer spring with a light damper, on the massless wheel and with the tyre: "
        + "; ".join(f"{label}: n = {n[label]:.2f}" for label, _ in DESIGN[3][1])
        + ".",
        "",
        f"Meeting n = {LOWER:g} in every drop (the limit and reserve verdicts, and neither a snap-through nor "
        f"bottoming in the 23.726 drops): {'; '.join(every) if every else 'none of these'}.",
        "",
        f"Passing the limit and reserve drops at n = {LOWER:g} but snapping through or bottoming in a 23.726 drop: "
        + (
            "; ".join(f"{label} ({limited_in(results[label, LOWER])})" for label in limit_only)
            if limit_only
            else "none of these"
        )
        + ".",
        "",
    ]
    lines += damper_section(study)
    path = Path(docs_dir) / "certification.md"
    path.write_text("\n".join(lines))
    progress(f"certification-report: {path}")
    return results


# --------------------------------------------------------------------------
# the member loads of the nominal gear


def member_section(result: Mapping[str, Any]) -> list[str]:
    """The member loads' peaks of the nominal gear in every drop, and the spring's tension
    over the ground load against the closed form's 3L/h at the capacity."""
    drops = [d for d in by_name(result).values() if d.get("memberLoads")]
    names = [n for n in certification.MEMBER_LOADS if n in drops[0]["memberLoads"]]
    units = result["units"]
    gear = balance.Gear()
    x_cap = result["gear"]["strokeAtCapacity"]
    at_capacity = 3.0 * gear.spring_length(x_cap) / (gear.h0 - x_cap)
    lines = [
        "### Member loads",
        "",
        "The peaks over each drop of the paper's undamped gear (certify's `memberLoads`, read off the gear FMU's "
        f'outputs at every communication point; docs/model.md, "Member loads", gives their closed forms): '
        f"{certification.PEAK_SIGN}. The bending moments are DE's at C and BF's at A, positive under a "
        "compressing load. T/F_max is the spring's peak tension over the peak ground load (the gear force).",
        "",
        "| drop | F_max (N) | T/F_max | " + " | ".join(f"{n} ({units[f'memberLoads.{n}']})" for n in names) + " |",
        "|---|---|---|" + "---|" * len(names),
    ]
    ratios = {}
    for d in drops:
        ratios[d["name"]] = d["memberLoads"]["springForce"] / d["peakForce"]
        cells = " | ".join(f"{d['memberLoads'][n]:.1f}" for n in names)
        lines.append(f"| {DROP_NAMES[d['name']]} | {d['peakForce']:.1f} | {ratios[d['name']]:.3f} | {cells} |")
    closed = {d["name"]: 3.0 * gear.spring_length(d["maxStroke"]) / (gear.h0 - d["maxStroke"]) for d in drops}
    agree = max(abs(ratios[k] / closed[k] - 1.0) for k in ratios)
    reached = [DROP_NAMES[d["name"]] for d in drops if d["snapThrough"]]
    where = f"which the {', '.join(reached)} drop reaches" if reached else "which no drop here reaches"
    how = (
        f"3L/h at the largest stroke (the exact law's W = T h/(3L), to {agree:.0e}: undamped, every peak is at the "
        "largest stroke)"
        if agree < 1e-6
        else f"within {agree:.1e} of 3L/h at the largest stroke (the exact law's W = T h/(3L))"
    )
    lines += [
        "",
        "The spring's tension is "
        + ", ".join(
            f"{ratios[k]:.3f}" + (" times the ground load" if not i else "") + f" in the {DROP_NAMES[k]} drop"
            for i, k in enumerate(ratios)
        )
        + f": {how}, rising as the links flatten, to {at_capacity:.3f} at the capacity (the snap-through, at a "
        f"stroke of {x_cap * 1e3:.2f} mm), {where}.",
        "",
    ]
    return lines


# --------------------------------------------------------------------------
# the damper study (fourbar/droptest/damper_study.py)

GEARS = ("undamped", "linear", "orifice")
GEAR_LABEL = {"undamped": "undamped", "linear": "linear, c_d", "orifice": "orifice, c_q and reboundFactor"}


def mm(value: float | None) -> str:
    """A bounce in mm, or "stays down" where the carriage never leaves the ground."""
    return "stays down" if value is None else f"{value * 1e3:.0f}"


def parameters(damper: str, gear: Mapping[str, Any]) -> str:
    if damper == "linear":
        return f"c_d = {gear['c_d']:g} N·s/m"
    if damper == "orifice":
        return f"c_q = {gear['c_q']:g} N·s²/m², reboundFactor {gear['reboundFactor']:g}"
    return "-"


def flags_of(drops: Iterable[Mapping[str, Any]]) -> str:
    hits = [
        f"{v0:g} m/s: "
        + " and ".join(w for w, hit in (("snaps through", d["snapThrough"]), ("bottoms", d["bottomed"])) if hit)
        for v0, d in zip(damper_study.SINK_SPEEDS, drops)
        if d["snapThrough"] or d["bottomed"]
    ]
    return "; ".join(hits) or "none"


def higher(a: float, b: float) -> str:
    return "higher" if a > b else "lower"


def span(values: Iterable[float]) -> str:
    """ "0.72 to 0.95", or "0.85 at each" where they agree to the page's digits."""
    lo, hi = format(min(values), ".2f"), format(max(values), ".2f")
    return f"{lo} at each" if lo == hi else f"{lo} to {hi}"


def raises(a: float, b: float) -> str:
    """The verb for n going from b to a."""
    return "raises" if a > b else "lowers"


def grid_text(values: Sequence[float]) -> str:
    """A campaign's levels: "0 to 4000 every 100" where evenly spaced, else the list."""
    steps = {round(b - a, 9) for a, b in zip(values, values[1:])}
    if len(values) > 2 and len(steps) == 1:
        return f"{values[0]:g} to {values[-1]:g} every {steps.pop():g}"
    return ", ".join(f"{v:g}" for v in values)


UNITS_OF = {"c_d": "N·s/m", "c_q": "N·s²/m²", "reboundFactor": ""}


def touchdown_load_factor(best: damper_study.Best, v0: float, m1: float, g: float = certification.DEFAULT_G) -> float:
    """n of the orifice's force at touchdown alone on the massless wheel, c_q G0^3 v0^2/(m1 g) + L,
    from the closed forms of the linkage (balance.Gear: G0 = h0/(3 L0))."""
    gear = balance.Gear()
    g0 = gear.h0 / (3.0 * gear.L0)
    return best.gear["c_q"] * g0**3 * v0**2 / (m1 * g) + certification.MAX_LIFT


def damper_section(study: Mapping[str, Any]) -> list[str]:
    bests = {(b.rig, b.damper): b for b in study["bests"]}
    sweeps, undamped = study["sweeps"], study["undamped"]
    speeds = " / ".join(f"{v:g}" for v in damper_study.SINK_SPEEDS)
    rigs = [name for name, _, _ in damper_study.RIGS]
    limit = undamped[rigs[0]]
    checked = sum(b.checked for b in study["bests"])
    orifice = bests[rigs[0], "orifice"].gear
    lines = [
        "",
        "## The damper study",
        "",
        "What a damper buys the nominal gear in n, efficiency and bounce: (a) the paper's undamped gear, (b) the "
        "best linear damper, T_d = c_d L̇, and (c) the best orifice damper, T_d = c_q L̇ |L̇|, the oil forced "
        "through an orifice of Milwitzky and Cook (NACA Report 1154, *Analysis of Landing-Gear Behavior*, 1953), "
        'with a stiffer rebound, reboundFactor · c_q on extension (docs/model.md, "Damper"). Each best is found '
        f"by a small campaign of the limit drop above (v0 = {limit['sinkSpeed']:.3f} m/s, L = "
        f"{certification.MAX_LIFT:g} from touchdown) on the massless wheel (`DropTest.ssp`) and with the wheel "
        "and tyre (`DropTestTwoMass.ssp`, 1 kg on 1.5e5 N/m, undamped; the dropped weight is the unit's "
        f"{MASS:g} kg, carriage and wheel, and the lift acts on it). The grids of `docs/campaigns/damper-*.toml`: "
        + "; ".join(
            " by ".join(f"{name} {grid_text(values)} {UNITS_OF[name]}".rstrip() for name, values in b.grid.items())
            + f" ({b.landings} landings)"
            for b in study["bests"][:2]
        )
        + ", on either rig (a rebound factor of 1 to 10 is about the range of real dampers), run by the campaign "
        "engine (`fourbar.campaign`) on a local Dask cluster of 2 workers. Reproduce one with `scripts/campaign "
        "docs/campaigns/damper-orifice.toml --out target/campaigns/damper-orifice`.",
        "",
        f"**Best**: among the landings that neither snap through nor bottom and bounce at most h/2 = "
        f"{study['cap'] * 1e3:.0f} mm, the lowest n; among the same n to 0.001, the lowest bounce. The bounce is "
        "the carriage's rise above its touchdown point after its first rebound, ballistic from the lift-off under "
        "the net gravity g (1 − L) (certify's `bounceHeight`; a landing that stays on the ground meets the cap). "
        "The campaign's rows give n and the flags, and the bounce on the massless wheel; with the tyre, whose rows "
        "have no bounce (their stroke is the strut's), certify drops the rows in the order of n until "
        f"one meets the cap ({checked} drops). The campaign's n is the rig's, (F_s + L W_g)/(m1 g). Every number "
        "below is certify's drop of that gear "
        "(`certification.Drops`, on the compiled master at 1e-5 s); the campaigns only rank. The last column is "
        "the campaign's lowest n without the bounce cap, with the bounce it has. A best's limit drop again: "
        f"`scripts/certify --aircraft-mass {MASS:g} --wing-area {WING_AREA:g} --limit-load-factor {LIMIT:g} "
        f"--set gear.damperLaw=orifice --set gear.c_q={orifice['c_q']:g} "
        f"--set gear.reboundFactor={orifice['reboundFactor']:g}` (with `--set rig.wheelMass=1` and that rig's "
        "best on the wheel and tyre).",
        "",
        "| rig | gear | best of | best | limit n | efficiency | bounce (mm) | stroke (mm) | lowest n without the cap |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for rig in rigs:
        d = undamped[rig]
        lines.append(
            f"| {rig} | undamped | - | - | {d['inertiaLoadFactor']:.2f} | {d['efficiency']:.2f} | "
            f"{mm(d['bounceHeight'])} | {d['maxStroke'] * 1e3:.1f} | - |"
        )
        for damper in ("linear", "orifice"):
            b = bests[rig, damper]
            d, low = b.limit, b.lowest
            lines.append(
                f"| {rig} | {damper} | {b.landings} landings (`{b.campaign}`) | {parameters(damper, b.gear)} | "
                f"{d['inertiaLoadFactor']:.2f} | {d['efficiency']:.2f} | {mm(d['bounceHeight'])} | "
                f"{d['maxStroke'] * 1e3:.1f} | {low['limit']['inertiaLoadFactor']:.2f} at "
                f"{parameters(damper, low['gear'])}, bounce {mm(low['limit']['bounceHeight'])} mm |"
            )
    lines += [
        "",
        f"Each gear at the sink speeds {speeds} m/s (L = {certification.MAX_LIFT:g}, the unit's {MASS:g} kg), "
        "the best of its own rig:",
        "",
        f"| rig | gear | n at {speeds} m/s | efficiency | bounce (mm) | snaps through or bottoms |",
        "|---|---|---|---|---|---|",
    ]
    for rig in rigs:
        for gear in GEARS:
            drops = sweeps[rig, gear]
            label = "undamped" if gear == "undamped" else f"{gear}, {parameters(gear, bests[rig, gear].gear)}"
            n = " / ".join(format(d["inertiaLoadFactor"], ".2f") for d in drops)
            efficiency = " / ".join(format(d["efficiency"], ".2f") for d in drops)
            bounce = " / ".join(mm(d["bounceHeight"]) for d in drops)
            lines.append(f"| {rig} | {label} | {n} | {efficiency} | {bounce} | {flags_of(drops)} |")
    lines += ["", "What each buys:", ""]
    for rig in rigs:
        u, lin, ori = undamped[rig], bests[rig, "linear"], bests[rig, "orifice"]
        n_u, n_l, n_o = (x["inertiaLoadFactor"] for x in (u, lin.limit, ori.limit))
        low = lin.lowest["limit"]
        rebound_n = [n for _, n, _ in ori.rebound]
        first, last = ori.rebound[0], ori.rebound[-1]
        spread = max(rebound_n) - min(rebound_n)
        same_n = "not at all" if spread == 0.0 else f"by at most {spread:.0e}"
        lines.append(
            f"- **{rig.capitalize()}, linear**: {parameters('linear', lin.gear)} {raises(n_l, n_u)} the limit "
            f"drop's n from {n_u:.2f} to {n_l:.2f}, the efficiency from {u['efficiency']:.2f} to "
            f"{lin.limit['efficiency']:.2f} and the bounce from {mm(u['bounceHeight'])} to "
            f"{mm(lin.limit['bounceHeight'])} mm. Its lowest n, {low['inertiaLoadFactor']:.2f} at "
            f"{parameters('linear', lin.lowest['gear'])}, bounces {mm(low['bounceHeight'])} mm: holding the "
            f"bounce to h/2 costs {n_l - low['inertiaLoadFactor']:.2f} in n, because its rebound coefficient is "
            "its compression's: more damping on the way back is more on the way in."
        )
        lines.append(
            f"- **{rig.capitalize()}, orifice**: {parameters('orifice', ori.gear)} gives n = {n_o:.2f} "
            f"({abs(n_o - n_l):.2f} {higher(n_o, n_l)} than the linear damper's under the same cap), efficiency "
            f"{ori.limit['efficiency']:.2f}, bounce {mm(ori.limit['bounceHeight'])} mm. At that c_q the rebound "
            f"factor changes n {same_n} and takes the bounce from {mm(first[2])} mm (factor {first[0]:g}) to "
            f"{mm(last[2])} mm (factor {last[0]:g}): the stiffer rebound buys the bounce without touching the "
            "compression."
        )
    (lin0, ori0), (lin1, ori1) = ((bests[rig, "linear"], bests[rig, "orifice"]) for rig in rigs)
    k_tyre = 1.5e5  # DropTestTwoMass.ssp's
    stored = [b.limit["peakTyreForce"] ** 2 / (2.0 * k_tyre) for b in (lin1, ori1)]
    touchdown = 0.5 * MASS * limit["sinkSpeed"] ** 2
    lines.append(
        "- **With the tyre**: the undamped tyre stores F_t,max²/(2 k_t) at its peak force "
        f"({stored[0]:.0f} J and {stored[1]:.0f} J under the two bests, of the {touchdown:.0f} J of the touchdown) "
        "and gives it back elastically in the rebound, so the same bounce cap asks more damping: c_d "
        f"{lin0.gear['c_d']:g} → {lin1.gear['c_d']:g} N·s/m and c_q {ori0.gear['c_q']:g} → {ori1.gear['c_q']:g} "
        f"N·s²/m², at n = {lin1.limit['inertiaLoadFactor']:.2f} and {ori1.limit['inertiaLoadFactor']:.2f}."
    )
    n_of = {(b.rig, b.damper): b.limit["inertiaLoadFactor"] for b in study["bests"]}
    meets = [f"{damper} on the {rig} ({n:.2f})" for (rig, damper), n in n_of.items() if n <= LIMIT]
    closest = min(n_of, key=lambda k: n_of[k])
    lines.append(
        f"- **Against n = {LIMIT:g}** (the nominal gear's limit load factor above): "
        + (
            "the " + "; the ".join(meets) + " meets it under the bounce cap."
            if meets
            else f"no best meets it under the bounce cap; the closest is the {closest[1]} on the {closest[0]}, "
            f"n = {n_of[closest]:.2f}, {n_of[closest] - LIMIT:.2f} over."
        )
    )
    hard = damper_study.SINK_SPEEDS[-1]
    soft = damper_study.SINK_SPEEDS[0]
    for rig in rigs:
        n_l = [d["inertiaLoadFactor"] for d in sweeps[rig, "linear"]]
        n_o = [d["inertiaLoadFactor"] for d in sweeps[rig, "orifice"]]
        n_u = [d["inertiaLoadFactor"] for d in sweeps[rig, "undamped"]]
        eff = {gear: [d["efficiency"] for d in sweeps[rig, gear]] for gear in ("linear", "orifice")}
        text = (
            f"- **Over the sink speeds, {rig}**: at {soft:g} m/s the orifice's n is {n_o[0]:.2f} against the "
            f"linear's {n_l[0]:.2f} and the undamped {n_u[0]:.2f}; at {hard:g} m/s {n_o[-1]:.2f} against "
            f"{n_l[-1]:.2f} and {n_u[-1]:.2f}."
        )
        if rig == rigs[0]:
            ori = bests[rig, "orifice"]
            n_td = touchdown_load_factor(ori, hard, MASS)
            if abs(n_td - n_o[-1]) <= 0.02 * n_o[-1]:
                text += (
                    f" There the orifice's peak is its force at touchdown, c_q G0³ v0² (n = {n_td:.2f} from the "
                    "closed form, G0 = h0/(3 L0)), which grows with the square of the sink speed: an orifice sized "
                    "for the limit drop is stiff at a harder landing on a massless wheel."
                )
            else:
                text += " The orifice's force grows with the square of the rate, the linear's with the rate."
        elif n_o[-1] < n_l[-1]:
            text += (
                " The tyre starts the strut's rate from 0, which smooths the orifice's step at touchdown: here it "
                "stays below the linear damper at the harder landing."
            )
        text += (
            f" The efficiency over the three is {span(eff['linear'])} with the linear damper and "
            f"{span(eff['orifice'])} with the orifice."
        )
        lines.append(text)
    lines.append("")
    return lines


def main(argv: list[str] | None = None) -> int:
    """scripts/certification-report [DOCS_DIR]: argv the arguments (default sys.argv[1:])."""
    argv = sys.argv[1:] if argv is None else argv
    try:
        generate(Path(argv[0]) if argv else REPO / "docs")
    except FileNotFoundError as e:
        print(f"certification-report: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
