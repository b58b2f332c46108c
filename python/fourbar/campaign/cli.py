"""fourbar campaign SPEC.toml --out DIR [--workers N | --scheduler tcp://HOST:PORT] [--allow-coarse-step]

Exit status (README, "Landing campaigns"):
- 0: the campaign ran and at least one landing is ok;
- 1: a campaign that cannot go on (the cluster, a part on disk): one line;
- 2: bad input, one line per problem: an option, the spec, or a step past the
  step rule (without --allow-coarse-step); nothing runs;
- 3: the campaign ran but every landing failed (results and report written);
- 130: interrupted (Ctrl-C): the batches written are kept, rerun the same
  command to finish.

For tests only: FOURBAR_CAMPAIGN_TEST_STOP_AFTER=k stops after k new parts as
if interrupted (exit 130), so that a test of the resume knows where it stopped."""

from __future__ import annotations

import argparse
import os
import shlex
import sys
from pathlib import Path
from typing import Any, NoReturn

PROG = "fourbar campaign"
ALL_FAILED = 3
STOP_AFTER = "FOURBAR_CAMPAIGN_TEST_STOP_AFTER"


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        sys.stderr.write(f"{PROG}: {message} (try --help)\n")
        sys.exit(2)


def _variables(ssp: str | Path) -> list[dict[str, Any]]:
    import tempfile

    from .._engine import System
    from .worker import cache_root

    cache_root().mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=cache_root()) as d:
        system = System(str(ssp), d)
        bound = dict(system.bindings())
        variables = system.variables()
    for v in variables:
        key = f"{v['component']}.{v['name']}"
        if key in bound:
            v["bound"] = bound[key]
    return variables


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    p = _Parser(prog=PROG, description="Runs a landing campaign on Dask (see README, 'Landing campaigns').")
    p.add_argument("spec", help="the campaign spec (TOML)")
    p.add_argument("--out", required=True, help="the results folder")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--workers", type=int, help="workers of the local cluster (default: every core)")
    g.add_argument("--scheduler", help="an existing Dask scheduler, tcp://HOST:PORT")
    p.add_argument(
        "--allow-coarse-step",
        action="store_true",
        help="run landings whose step is past the step rule (omega h <= 0.05) and mark their rows coarseStep",
    )
    args = p.parse_args(argv)
    if args.workers is not None and args.workers < 1:
        p.error("--workers must be at least 1")
    stop_after_text = os.environ.get(STOP_AFTER)
    stop_after = None
    if stop_after_text is not None:
        if not stop_after_text.isdigit() or int(stop_after_text) < 1:
            p.error(f"{STOP_AFTER} = {stop_after_text!r}: must be a positive integer")
        stop_after = int(stop_after_text)

    from . import campaign, report
    from . import spec as spec_mod
    from .landing_spec import LandingSpec

    try:
        spec = spec_mod.load_any(args.spec, _variables)
    except spec_mod.SpecError as e:
        for line in e.errors:
            sys.stderr.write(f"{PROG}: {args.spec}: {line}\n")
        return 2
    try:
        table, facts = campaign.run(
            spec,
            args.out,
            workers=args.workers,
            scheduler=args.scheduler,
            log=lambda m: print(m, flush=True),
            stop_after=stop_after,
            allow_coarse_step=args.allow_coarse_step,
        )
        command = " ".join([PROG, *map(shlex.quote, argv)])
        if isinstance(spec, LandingSpec):
            report.write_landings(spec, table, facts, args.out, command=command)
        else:
            report.write(spec, table, facts, args.out, command=command)
    except KeyboardInterrupt:
        sys.stderr.write(
            f"\n{PROG}: interrupted: the batches written are kept in {args.out}; rerun the same command to finish\n"
        )
        return 130
    except campaign.CoarseStep as e:
        sys.stderr.write(f"{PROG}: {args.spec}: {e}\n")
        return 2
    except campaign.CampaignError as e:
        sys.stderr.write(f"{PROG}: {e}\n")
        return 1
    except Exception as e:  # one line, never a traceback
        sys.stderr.write(f"{PROG}: {type(e).__name__}: {e}\n")
        return 1
    ok = sum(1 for s in table.column("status").to_pylist() if s == "ok")
    print(
        f"{table.num_rows} landings ({ok} ok, {table.num_rows - ok} failed) in {facts['wall_time']:.1f} s: "
        f"{args.out}/results.parquet, {args.out}/report.md"
    )
    if ok == 0:
        sys.stderr.write(
            f"{PROG}: every landing failed: see the message column of {args.out}/results.parquet "
            f"or {args.out}/report.md (exit status {ALL_FAILED})\n"
        )
        return ALL_FAILED
    return 0


if __name__ == "__main__":
    sys.exit(main())
