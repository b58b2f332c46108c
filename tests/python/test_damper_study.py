"""The damper study of docs/certification.md (python/fourbar/droptest/damper_study.py).

Oracles: the best of a campaign against a brute-force reading of its definition
over random rows, and the page's best against scripts/certify run again with
those parameters (the page is reproducible from the command line)."""

import json
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest
from fourbar.droptest import damper_study

REPO = Path(__file__).resolve().parents[2]

PAGE = REPO / "docs" / "certification.md"


def brute_force(rows, bounces, cap):
    """The definition read literally: the admissible rows (no flag, bounce at most cap or
    none), the lowest n among them, then the lowest bounce within SAME_N of it."""
    ok = [
        i
        for i, r in enumerate(rows)
        if not (r["snapThrough"] or r["bottomed"]) and (bounces[i] is None or bounces[i] <= cap)
    ]
    if not ok:
        return None
    n_best = min(rows[i]["inertiaLoadFactor"] for i in ok)
    near = [i for i in ok if rows[i]["inertiaLoadFactor"] <= n_best + damper_study.SAME_N]
    return min(near, key=lambda i: (-np.inf if bounces[i] is None else bounces[i], rows[i]["inertiaLoadFactor"]))


@pytest.mark.parametrize("seed", range(40))
def test_the_best_is_the_definitions(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 40))
    # n on a coarse lattice so that ties within SAME_N happen, as the rebound factor's do
    rows = [
        {
            "inertiaLoadFactor": 6.0 + 0.0004 * int(rng.integers(0, 12)),
            "snapThrough": bool(rng.random() < 0.15),
            "bottomed": bool(rng.random() < 0.15),
        }
        for _ in range(n)
    ]
    bounces = [None if rng.random() < 0.1 else float(rng.uniform(0.0, 0.3)) for _ in range(n)]
    asked = []

    def bounce_of(i):
        asked.append(i)
        return bounces[i]

    cap = 0.12
    got = damper_study.select(rows, bounce_of, cap)
    want = brute_force(rows, bounces, cap)
    if want is None:
        assert got is None
        return
    # the same row, or one the definition cannot tell from it
    assert rows[got]["inertiaLoadFactor"] == rows[want]["inertiaLoadFactor"]
    assert bounces[got] == bounces[want]
    # lazily: never a row past SAME_N beyond the best's n
    n_first = min(rows[i]["inertiaLoadFactor"] for i in asked if bounces[i] is None or bounces[i] <= cap)
    assert all(rows[i]["inertiaLoadFactor"] <= n_first + damper_study.SAME_N for i in asked)


def test_no_row_meets_the_cap():
    rows = [{"inertiaLoadFactor": 6.0, "snapThrough": False, "bottomed": False}] * 3
    assert damper_study.select(rows, lambda i: 0.5, 0.1) is None
    flagged = [{"inertiaLoadFactor": 6.0, "snapThrough": True, "bottomed": False}]
    assert damper_study.select(flagged, lambda i: 0.0, 0.1) is None


def study_rows():
    """The page's table of the bests: {(rig, gear): cells}."""
    text = PAGE.read_text()
    section = text[text.index("## The damper study") :]
    rows = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 9 and cells[0] in ("massless wheel", "wheel and tyre"):
            rows[cells[0], cells[1]] = cells
    return rows


def test_the_page_states_the_study_and_its_source():
    text = PAGE.read_text()
    assert "## The damper study" in text
    assert "NACA Report 1154" in text and "Milwitzky and Cook" in text
    rows = study_rows()
    assert set(rows) == {
        (r, g) for r in ("massless wheel", "wheel and tyre") for g in ("undamped", "linear", "orifice")
    }
    for name in ("damper-linear", "damper-orifice", "damper-linear-two-mass", "damper-orifice-two-mass"):
        assert (REPO / "docs" / "campaigns" / f"{name}.toml").is_file()
        assert f"`{name}`" in text


@pytest.mark.parametrize("rig", ["massless wheel", "wheel and tyre"])
def test_certify_reproduces_the_pages_best_orifice(tmp_path, rig):
    """The best orifice damper's limit drop, run again by scripts/certify with the page's
    parameters: the same n, efficiency, bounce and stroke to the page's digits."""
    cells = study_rows()[rig, "orifice"]
    c_q, factor = re.fullmatch(r"c_q = (\S+) N·s²/m², reboundFactor (\S+)", cells[3]).groups()
    args = ["--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6"]
    args += ["--set", "gear.damperLaw=orifice", "--set", f"gear.c_q={c_q}", "--set", f"gear.reboundFactor={factor}"]
    if rig == "wheel and tyre":
        args += ["--set", "rig.wheelMass=1"]
    out = tmp_path / "c.json"
    proc = subprocess.run(
        [str(REPO / "scripts" / "certify"), *args, "--json", str(out)], capture_output=True, text=True, timeout=900
    )
    assert proc.returncode in (0, 1), proc.stderr
    limit = next(d for d in json.loads(out.read_text())["drops"] if d["name"] == "limit" and d["weight"] == "landing")
    assert f"{limit['inertiaLoadFactor']:.2f}" == cells[4]
    assert f"{limit['efficiency']:.2f}" == cells[5]
    assert f"{limit['bounceHeight'] * 1e3:.0f}" == cells[6]
    assert f"{limit['maxStroke'] * 1e3:.1f}" == cells[7]
    assert not (limit["snapThrough"] or limit["bottomed"])
    assert limit["bounceHeight"] <= damper_study.BOUNCE_CAP * limit["dropHeight"]
