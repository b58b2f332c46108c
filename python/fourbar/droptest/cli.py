"""Drop tests of the four-bar landing gear, co-simulated through the packaged
FMUs: DropTestRig (a 40 kg mass) on FourBarLandingGearStroke (DropTest.ssp),
coupled by the compiled master (crates/campaign-engine). Writes the figures
docs/figures/drop_test_*.png and docs/drop-test.md (its prose is the template
templates/drop-test.md).

Usage: fourbar drop-test [DOCS_DIR] [--step SECONDS]   (default: docs/ of a
source checkout, else the current folder; 1e-5 s)
Importable: generate(docs_dir, step_size) writes everything and returns the numbers.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ..cli import Parser
from ..fmus import REPO
from . import figures, markdown, runs
from .landing import Session

PROG = "fourbar drop-test"
# the command a page names: the repository's own pages are regenerated with scripts/drop-test
PAGE_COMMAND = "scripts/drop-test" if REPO else PROG
DEFAULT_DOCS = REPO / "docs" if REPO else Path(".")


def generate(
    docs_dir: str | Path = DEFAULT_DOCS,
    step_size: float = runs.STEP,
    progress: Callable[[str], object] = print,
    command: str = PAGE_COMMAND,
) -> dict[str, Any]:
    """Writes docs_dir/figures/drop_test_*.png and docs_dir/drop-test.md;
    returns the numbers behind them. step_size (s) is the communication step
    of the landings and hard landings (the convergence and stop tables have
    their own steps)."""
    docs_dir = Path(docs_dir)
    figs = docs_dir / "figures"
    figs.mkdir(parents=True, exist_ok=True)
    r: dict[str, Any] = {
        "command": command,
        "step_size": step_size,
        "stop_time": runs.STOP_TIME,
        "sink_speeds": runs.SINK_SPEEDS,
        "dampers": runs.DAMPERS,
    }
    with Session() as session:
        r["landings"] = runs.landings(session, step_size=step_size)
        progress(
            f"drop-test: {len(r['landings'])} landings, sink speeds {runs.SINK_SPEEDS} m/s, "
            f"c_d {runs.DAMPERS} N.s/m, step {step_size:g} s"
        )
        r["balance"] = runs.energy_balance(r["landings"])
        r["convergence"] = runs.convergence(session)
        r["hard"] = runs.hard_landings(session, step_size=step_size)
        r["stop"] = runs.stop_steps(session)
        progress("drop-test: convergence, hard landings and the stop")
        travel = next(iter(r["hard"].values()))[0].limits["travel"]
        strokes = np.concatenate([np.linspace(0.0, 0.2, 401)[:-1], np.linspace(0.2, travel, 401)])
        r["static"] = strokes, session.static_force(strokes)
        r["steps"] = session.steps
        unexpected = [m for m in session.messages if m[2] != "logEvents" and m[1] >= 1]
        if unexpected:
            raise RuntimeError(f"the FMUs logged warnings or errors: {unexpected[:5]}")
    r["spike_force"] = markdown.spike_force(max(runs.DAMPERS), max(runs.SINK_SPEEDS))
    figures.time_histories(r["landings"], figs / figures.TIME)
    figures.loops(r["landings"], r["static"], figs / figures.LOOPS)
    figures.hard(r["hard"], next(iter(r["hard"].values()))[0].limits, figs / figures.HARD)
    progress(f"drop-test: {', '.join(figures.FIGURES)} in {figs}")
    (docs_dir / "drop-test.md").write_text(markdown.render(r))
    progress(f"drop-test: {docs_dir / 'drop-test.md'}")
    return r


def main(argv: list[str] | None = None) -> int:
    """`fourbar drop-test`: argv the arguments after the subcommand (default sys.argv[1:])."""
    argv = sys.argv[1:] if argv is None else argv
    parser = Parser(prog=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "docs",
        nargs="?",
        default=str(DEFAULT_DOCS),
        help="output folder (default: docs/ of a source checkout, else the current folder)",
    )
    parser.add_argument("--step", type=float, default=runs.STEP, help="communication step, s (default 1e-5)")
    args = parser.parse_args(argv)
    command = PAGE_COMMAND + ("" if args.step == runs.STEP else f" --step {args.step:g}")
    try:
        generate(args.docs, args.step, command=command)
    except FileNotFoundError as e:
        print(f"drop-test: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
