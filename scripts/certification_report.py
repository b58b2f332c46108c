"""docs/certification.md: the certification drops of FAR/CS 23.725-23.727 for the
nominal gear (40 kg on one gear, wing area 1.2 m2) and the changes a designer
makes to meet a lower limit load factor, every number from a run of
drop_test_report/certification.py (the core of scripts/certify) through the
packaged FMUs.

Usage: scripts/certification-report [DOCS_DIR]   (default: docs/)
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from drop_test_report import certification  # noqa: E402
from drop_test_report.cosim import REPO, Session  # noqa: E402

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


def by_name(result):
    """The landing weight's drops by name (the take-off weight is the same here)."""
    return {d["name"]: d for d in result["drops"] if d["weight"] == "landing"}


def compared(a, b):
    """How n = a compares with n = b, to the table's 0.01."""
    return "the same to 0.01 as" if abs(a - b) < 0.01 else ("lower than" if a < b else "higher than")


def holds(d):
    """A drop the gear holds: its verdict where it has one, else neither a snap-through,
    nor bottoming, nor a failed landing (the 23.726 drops, reported only)."""
    if d.get("dropHeight") is None:
        return True  # the 1.5 n height is not reached: nothing to hold
    if d["pass"] is not None:
        return d["pass"]
    return not (d["failed"] or d["snapThrough"] or d["bottomed"])


def met(result):
    """The drops the gear meets, by the page's names."""
    return [DROP_NAMES[name] for name, d in by_name(result).items() if holds(d)]


def limitations(result):
    """(drop name, "snaps through" / "bottoms" / both) for each drop that reaches a limit of the gear."""
    found = []
    for name, d in by_name(result).items():
        if d.get("dropHeight") is None or d["failed"]:
            continue
        what = [w for w, hit in (("snaps through", d["snapThrough"]), ("bottoms", d["bottomed"])) if hit]
        if what:
            found.append((DROP_NAMES[name], " and ".join(what)))
    return found


def limited_in(result):
    """The table's cell: which drops snap through or bottom."""
    return "; ".join(f"{name}: {what}" for name, what in limitations(result)) or "none"


def cell(value, spec, scale=1.0):
    """A number of the table, or "failed" where the drop's landing left the physical range."""
    return "failed" if value is None else format(value * scale, spec)


def height_cell(d):
    if d["failed"]:
        return "failed"
    if d.get("dropHeight") is None:
        return f"not reached (n ≤ {d['highestLoadFactor']:.2f} up to {d['highestDropHeight']:.2f} m)"
    return f"{d['dropHeight']:.3f} (n = {d['inertiaLoadFactor']:.2f})"


def row(label, result):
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


def generate(docs_dir=REPO / "docs", progress=print):
    results, methods = {}, {}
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
            drops = certification.Drops(session, rig, gear)
            h = by_name(results[label, LIMIT])["limit"]["dropHeight"]
            methods[label] = drops.drop("effective-weight", WEIGHTS[0], "limit", h, certification.MAX_LIFT)
        unexpected = [m for m in session.log.records if m[2] != "logEvents" and m[1] >= 1]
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
        "`scripts/certify`'s core (`scripts/drop_test_report/certification.py`) through the packaged FMUs "
        "`DropTestRig.fmu` and `FourBarLandingGearStroke.fmu`, with the reference master "
        f"`scripts/drop_test_report/cosim.py` at {inputs['stepSize']:g} s (version {first['productVersion']}).",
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

    def gap(label):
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
        f"## What a designer changes to meet n = {LOWER:g}",
        "",
        f"Each table changes one thing of the nominal gear and runs the four drops again, against n = {LOWER:g} "
        f"(so the 1.5 n height is the one that develops {1.5 * LOWER:g}).",
    ]
    every, limit_only = [], []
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
    path = Path(docs_dir) / "certification.md"
    path.write_text("\n".join(lines))
    progress(f"certification-report: {path}")
    return results


if __name__ == "__main__":
    generate(Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "docs")
