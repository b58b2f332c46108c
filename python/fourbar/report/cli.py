"""Reproduces the seed paper's figures and tables by driving the packaged FMU.

Every equilibrium number comes from target/fmu/FourBarLandingGear.fmu through
fmpy's FMU2Slave (the product path). Only two things are closed forms of
docs/model.md, evaluated with the parameters read back from the FMU: joint
positions (not FMU outputs) and configurations beyond the snap-through, which
no load can reach. Those are labelled "geometric". The work is done by the
modules of this package (see its __init__.py); the prose of
docs/validation.md is its template, templates/validation.md.

Usage: fourbar report [DOCS_DIR]   (default: docs/ of a source checkout, else
the current folder)
Importable: generate(docs_dir) writes everything and returns the numbers.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..cli import Parser
from ..fmus import REPO
from . import figures, markdown, tables
from .fmu import FMI2_ERROR, FMI2_WARNING, FMU_PATH, Session

PROG = "fourbar report"
DEFAULT_DOCS = REPO / "docs" if REPO else Path(".")


def generate(
    docs_dir: str | Path = DEFAULT_DOCS, fmu_path: str | Path = FMU_PATH, progress: Callable[[str], object] = print
) -> dict[str, Any]:
    """Writes docs_dir/figures/*.png and docs_dir/validation.md; returns the
    numbers behind them."""
    docs_dir = Path(docs_dir)
    figs = docs_dir / "figures"
    figs.mkdir(parents=True, exist_ok=True)
    r: dict[str, Any] = {}
    with Session(fmu_path) as session:
        r["nominal"] = tables.nominal_states(session)
        r["table4"] = tables.table4(session)
        r["table3"] = tables.table3(session)
        r["full_range_fit"] = tables.full_range_fit(session)
        r["full_range_fit_fine"] = tables.full_range_fit(session, tables.FULL_RANGE_FINE_BETAS_DEG)
        r["law_ratio"] = tables.law_ratio(session)
        r["energy"] = tables.energy_check(session)
        r["other"] = tables.other_proportions(session)
        r["fixed_l0"] = tables.fixed_l0_models(session)
        r["models_40kg"] = tables.models_at_40kg(session)
        r["softening"] = tables.softening(session)

        names = figures.FIGURES
        _, c1 = figures.fig1_linkage(session, figs / names[0])
        progress(f"report: figure 1/5 {names[0]}: linkage at beta0, 120, 135, snap-through, 150 deg")
        _, c2 = figures.fig2_angles(session, figs / names[1])
        progress(f"report: figure 2/5 {names[1]}: alpha and beta against theta3, 120-160 deg")
        figures.fig3_load_deflection(session, figs / names[2])
        progress(f"report: figure 3/5 {names[2]}: load-deflection of Models 1-5, both laws")
        _, r["ks_caps"] = figures.fig4_ks(session, figs / names[3])
        progress(f"report: figure 4/5 {names[3]}: load-deflection of Model 1 for k_s = 0.6-1.4 k_s0")
        figures.fig5_stiffness(session, figs / names[4], r["table3"][(2, 3)]["slope"])
        progress(f"report: figure 5/5 {names[4]}: tangent stiffness of the nominal gear")
        figures.fmu_figure(session, figs / figures.FMU_FIGURE)
        progress(f"report: {figures.FMU_FIGURE}: the FMU's documentation figure (nominal gear)")

        checks = c1 + c2
        r["n_checked"] = len(checks)
        r["kinematics"] = tables.kinematics(checks)
        r["steps"] = session.total_steps
        r["beta_solves"] = session.beta_solves
        errors = session.log.at_least(FMI2_ERROR)
        r["fmu_errors"] = errors
        r["fmu_warnings"] = [m for m in session.log.records if m[1] == FMI2_WARNING]
    (docs_dir / "validation.md").write_text(markdown.render(r))
    progress(f"report: {docs_dir.name}/validation.md: Tables 3 and 4, nominal states, checks")
    # the only errors expected are the refused fixed-L0 models, the only
    # warnings those of the loads exactly at a capacity
    unexpected = [m for m in r["fmu_warnings"] if "at or above the capacity" not in m[3]]
    if any("L0" not in m[3] for m in errors) or unexpected:
        raise RuntimeError(f"unexpected FMU messages: {errors + unexpected}")
    return r


def main(argv: list[str] | None = None) -> int:
    """`fourbar report [DOCS_DIR]`: argv the arguments after the subcommand (default sys.argv[1:])."""
    argv = sys.argv[1:] if argv is None else argv
    parser = Parser(prog=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "docs",
        nargs="?",
        default=str(DEFAULT_DOCS),
        help="output folder (default: docs/ of a source checkout, else the current folder)",
    )
    docs = Path(parser.parse_args(argv).docs)
    try:
        generate(docs)
    except FileNotFoundError as e:
        print(f"report: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
