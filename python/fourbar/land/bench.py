"""The JSBSim landing's figures for scripts/bench (docs/performance.md, section "Landing in
JSBSim"), measured in one run: a 0.5 s level landing of each aircraft on the gear units
(fourbar land's loop: per JSBSim step nine property reads, one engine call stepping the
units' FMUs, six property writes, FGFDMExec.run) against the same landing (same initial
condition, same step) on JSBSim's own BOGEY gear, and what each part of the loop costs.

Usage: python -m fourbar.land.bench [--markdown docs/performance.md]"""

from __future__ import annotations

import argparse
import os
import platform
import tempfile
import time
from pathlib import Path
from typing import Any, Callable

from ..docs_section import write_section
from . import aircraft as ac
from . import coupling

BEGIN, END = "<!-- land-bench:begin -->", "<!-- land-bench:end -->"
STOP = 0.5
REPEAT = 5


# CPU time of this process: on a machine whose cores other jobs share, the wall time of a
# run measures the others too.
clock = time.process_time


def best(f: Callable[[], object], repeat: int = REPEAT) -> tuple[float]:
    """(CPU seconds of f(),), the fastest of `repeat` runs."""
    out = []
    for _ in range(repeat):
        c = clock()
        f()
        out.append((clock() - c,))
    return min(out)


def measure(name: str) -> dict[str, Any]:
    setup = coupling.Setup(condition="level", stop_time=STOP)
    with tempfile.TemporaryDirectory() as tmp:
        tmp_path = Path(tmp)
        figures: dict[str, Any] = {"aircraft": name}

        def with_units() -> coupling.Prepared:
            p = coupling.prepare(name, setup, tmp_path / "units")
            t = clock()
            coupling._run(p.fdm, p.units, p.step, STOP, setup.record_every, p.plane)
            figures.setdefault("units", []).append(clock() - t)
            figures["step"] = p.step
            return p

        p = with_units()
        steps = int(round(STOP / p.step))
        figures["steps"] = steps
        h = p.step
        # the same landing on JSBSim's own gear: the original BOGEY contacts, same state and step
        own_path = ac.write_copy(p.plane, tmp_path / "own", keep_bogeys=True)
        own = ac.load(own_path, p.plane.name, h)
        run = own.run

        def own_loop() -> float:
            coupling._initial(own, p.airspeed, p.sink, p.pitch, p.roll, p.height)
            c = clock()
            for _ in range(steps):
                run()
            return clock() - c

        own_times = [own_loop()]
        for _ in range(REPEAT - 1):  # interleaved, so that both see the same machine
            p = with_units()
            own_times.append(own_loop())
        figures["units"] = min(figures["units"])
        figures["own"] = min(own_times)
        # the parts, each alone over as many steps: JSBSim stepping the copy (no gear force),
        # the reads, the writes, and the engine calls replayed with the landing's own states
        q = coupling.prepare(name, setup, tmp_path / "parts")
        pm = q.fdm.get_property_manager()
        gets = [pm.get_node(x).get_double_value for x in coupling.READS]
        sets = [pm.get_node(x).set_double_value for x in coupling.WRITES]
        states = []
        for _ in range(steps):
            state = [g() for g in gets]
            states.append(state)
            for s, v in zip(sets, q.units.step_jsbsim(*state, h)):
                s(v)
            q.fdm.run()
        run = q.fdm.run

        def reads() -> None:
            for _ in range(steps):
                [g() for g in gets]

        def engine() -> float:
            fresh = coupling.prepare(name, setup, tmp_path / "replay")
            step = fresh.units.step_jsbsim
            t = clock()
            for state in states:
                step(*state, h)
            return clock() - t

        def writes() -> None:
            zero = (0.0,) * 6
            for _ in range(steps):
                for s, v in zip(sets, zero):
                    s(v)

        def jsbsim_alone() -> None:
            for _ in range(steps):
                run()

        figures["reads"] = best(reads)[0]
        figures["engine"] = min(engine() for _ in range(REPEAT))
        figures["writes"] = best(writes)[0]
        figures["jsbsim"] = best(jsbsim_alone)[0]
        figures["n_units"] = len(q.lay.names)
    return figures


def table(results: list[dict[str, Any]]) -> str:
    us = lambda x, n: 1e6 * x / n  # noqa: E731
    lines = [
        BEGIN,
        "## Landing in JSBSim",
        "",
        "Written by `scripts/bench` (`python -m fourbar.land.bench`): a 0.5 s level landing (`fourbar land`'s "
        "default condition) of each aircraft on the gear units against the same landing (same initial "
        "state, same step) on JSBSim's own BOGEY gear, in the same run: CPU time of the process, the "
        f"fastest of {REPEAT} interleaved runs each. The parts are each timed alone over as many steps.",
        "",
        "| aircraft | units | step, s | steps | on the gear units, ms | on JSBSim's gear, ms | ratio "
        "| JSBSim step, us | reads, us | engine call, us | writes, us |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in results:
        n = r["steps"]
        lines.append(
            f"| {r['aircraft']} | {r['n_units']} | {r['step']:.3g} | {n} | {1e3 * r['units']:.1f} | "
            f"{1e3 * r['own']:.1f} | **{r['units'] / r['own']:.2f}x** | {us(r['jsbsim'], n):.2f} | "
            f"{us(r['reads'], n):.2f} | {us(r['engine'], n):.2f} | {us(r['writes'], n):.2f} |"
        )
    worst = max(r["units"] / r["own"] for r in results)
    lines += [
        "",
        f"- Goal: at most 1.5x JSBSim's own gear. Measured: {worst:.2f}x at worst: "
        + ("**met**." if worst <= 1.5 else "**not met**.")
        + " Per step the loop pays JSBSim's own step, nine property reads and six writes through the "
        "jsbsim module's property nodes (about 0.2 us each), and one call into the compiled engine, which "
        "steps two FMUs per unit through their C API (set the inputs, fmi2DoStep, read the outputs: seven "
        "calls per unit); the rest is the Python loop itself and its record of the airframe every 1 ms.",
        f"- Machine: `nproc` {os.cpu_count()}, {platform.processor() or platform.machine()}, Python "
        f"{platform.python_version()}; 1-minute load average {os.getloadavg()[0]:.1f} after the run (the "
        "cores are shared with other jobs).",
        "- Command: `scripts/bench` (this section alone: `scripts/bench --land-only --write`, or "
        "`.venv/bin/python -m fourbar.land.bench --markdown docs/performance.md`).",
        END,
    ]
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    ap.add_argument("--markdown", help="rewrite the JSBSim landing section of this file")
    args = ap.parse_args()
    results = [measure(name) for name in ("fourbar_uav", "c172p")]
    text = table(results)
    print(text)
    if args.markdown:
        write_section(args.markdown, text, BEGIN, END)


if __name__ == "__main__":
    main()
