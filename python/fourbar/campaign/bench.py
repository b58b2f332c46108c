"""The campaign engine's figures for scripts/bench (docs/performance.md, section
"Landing campaigns"), all measured in the same run on the same FMUs
(target/ssp/DropTest.ssp):

- the nominal landing (40 kg at 2 m/s, undamped, 0 to 0.3 s at 1e-5 s) through
  the fastest Python loop: ctypes on the FMUs' C functions, preallocated
  buffers, one fmi2GetReal of stroke and strokeRate, no status checks;
- the same landing through the compiled master in process, to 0.3 s and with
  its stop after the lift-off;
- the same landing's marginal cost on one Dask worker: (T(N2) - T(N1)) / (N2 - N1)
  for two campaigns of N1 and N2 nominal landings on a LocalCluster of 1;
- libcosim (from_ssp_file, pinned to one core) on the same SSP;
- the scaling from 1 to 2 workers on a 2000-landing campaign (the envelope of
  docs/campaigns.md): T1 / (2 T2) of the compute times.

Usage: .venv/bin/python -m fourbar.campaign.bench [--markdown docs/performance.md]"""

from __future__ import annotations

import argparse
import ctypes
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
import zipfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .. import fmus
from ..docs_section import write_section

SSP = fmus.SSP_DIR / "DropTest.ssp"
STEP, STOP = 1e-5, 0.3
BEGIN, END = "<!-- campaign-bench:begin -->", "<!-- campaign-bench:end -->"


def unpack(tmp: Path) -> dict[str, tuple[Path, str]]:
    with zipfile.ZipFile(SSP) as z:
        z.extractall(tmp / "ssp")
    out = {}
    for name, fmu in (("rig", "DropTestRig"), ("gear", "FourBarLandingGearStroke")):
        d = tmp / name
        with zipfile.ZipFile(tmp / "ssp" / "resources" / f"{fmu}.fmu") as z:
            z.extractall(d)
        out[name] = (d, fmu)
    return out


def python_loop(fmus: Mapping[str, tuple[Path, str]], steps: int) -> tuple[float, float]:
    """The fastest Python master: (wall, CPU) seconds per landing, the best of 5."""
    import xml.etree.ElementTree as ET

    LOGGER = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p)
    ALLOC = ctypes.CFUNCTYPE(ctypes.c_void_p, ctypes.c_size_t, ctypes.c_size_t)
    FREE = ctypes.CFUNCTYPE(None, ctypes.c_void_p)
    libc = ctypes.CDLL(None)
    libc.calloc.restype = ctypes.c_void_p

    class Callbacks(ctypes.Structure):
        _fields_ = [
            ("logger", LOGGER),
            ("allocateMemory", ALLOC),
            ("freeMemory", FREE),
            ("stepFinished", ctypes.c_void_p),
            ("componentEnvironment", ctypes.c_void_p),
        ]

    keep = [
        LOGGER(lambda *a: None),
        ALLOC(lambda n, s: libc.calloc(n, s)),
        FREE(lambda p: libc.free(ctypes.c_void_p(p))),
    ]
    cb = Callbacks(keep[0], keep[1], keep[2], None, None)
    inst: dict[str, tuple[Any, dict[str, int], bytes, bytes]] = {}
    for name, (d, ident) in fmus.items():
        md: Any = ET.parse(d / "modelDescription.xml").getroot()
        vr = {v.get("name"): int(v.get("valueReference")) for v in md.iter("ScalarVariable")}
        lib = ctypes.CDLL(str(d / "binaries" / "linux64" / f"{ident}.so"), mode=os.RTLD_LOCAL)
        lib.fmi2Instantiate.restype = ctypes.c_void_p
        lib.fmi2Instantiate.argtypes = [
            ctypes.c_char_p,
            ctypes.c_int,
            ctypes.c_char_p,
            ctypes.c_char_p,
            ctypes.c_void_p,
            ctypes.c_int,
            ctypes.c_int,
        ]
        for f in ("fmi2SetReal", "fmi2GetReal"):
            getattr(lib, f).argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p]
        lib.fmi2DoStep.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
        for f in ("fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2FreeInstance"):
            getattr(lib, f).argtypes = [ctypes.c_void_p]
        lib.fmi2SetupExperiment.argtypes = [
            ctypes.c_void_p,
            ctypes.c_int,
            ctypes.c_double,
            ctypes.c_double,
            ctypes.c_int,
            ctypes.c_double,
        ]
        inst[name] = (lib, vr, md.get("guid").encode(), (d / "resources").as_uri().encode())
    times: list[tuple[float, float]] = []
    for _ in range(5):
        comps: dict[str, Any] = {}
        for name, (lib, _vr, guid, uri) in inst.items():
            c = lib.fmi2Instantiate(name.encode(), 1, guid, uri, ctypes.byref(cb), 0, 0)
            lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)
            lib.fmi2EnterInitializationMode(c)
            lib.fmi2ExitInitializationMode(c)
            comps[name] = c
        rl, rvr, _, _ = inst["rig"]
        gl, gvr, _, _ = inst["gear"]
        rc, gc = comps["rig"], comps["gear"]
        rig_in = (ctypes.c_uint * 1)(rvr["gearForce"])
        rig_out = (ctypes.c_uint * 2)(rvr["stroke"], rvr["strokeRate"])
        gear_in = (ctypes.c_uint * 2)(gvr["stroke"], gvr["strokeRate"])
        gear_out = (ctypes.c_uint * 1)(gvr["force"])
        force = (ctypes.c_double * 1)()
        x = (ctypes.c_double * 2)()
        rset, rstep, rget = rl.fmi2SetReal, rl.fmi2DoStep, rl.fmi2GetReal
        gset, gstep, gget = gl.fmi2SetReal, gl.fmi2DoStep, gl.fmi2GetReal
        t0, c0 = time.perf_counter(), time.process_time()
        rget(rc, rig_out, 2, x)
        gset(gc, gear_in, 2, x)
        gget(gc, gear_out, 1, force)
        h = STEP
        for n in range(steps):
            t = n * h
            rset(rc, rig_in, 1, force)
            rstep(rc, t, h, 1)
            rget(rc, rig_out, 2, x)
            gset(gc, gear_in, 2, x)
            gstep(gc, t, h, 1)
            gget(gc, gear_out, 1, force)
        times.append((time.perf_counter() - t0, time.process_time() - c0))
        for name, c in comps.items():
            inst[name][0].fmi2Terminate(c)
            inst[name][0].fmi2FreeInstance(c)
    return min(t[0] for t in times), min(t[1] for t in times)


LIBCOSIM = """
import os, sys, time
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
if hasattr(os, "sched_setaffinity"):
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
log_output_level(CosimLogLevel.ERROR)
best = None
for _ in range(2):
    ex = CosimExecution.from_ssp_file(ssp_path=sys.argv[1], step_size=int(sys.argv[2]))
    t0 = time.perf_counter()
    ex.step(int(sys.argv[3]))
    dt = time.perf_counter() - t0
    best = dt if best is None else min(best, dt)
print(best)
"""


def libcosim(tmp: Path, steps: int) -> float | None:
    r = subprocess.run(
        [sys.executable, "-c", LIBCOSIM, str(tmp / "ssp"), str(int(round(STEP * 1e9))), str(steps)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    if r.returncode != 0:
        return None
    return float(r.stdout.strip().splitlines()[-1])


def engine(tmp: Path) -> dict[str, tuple[float, int, float]]:
    from .._engine import System

    s = System(str(SSP), str(tmp / "engine"))
    out = {}
    for key, early in (("full", False), ("early", True)):
        times, cpus, steps = [], [], 0
        for _ in range(30):
            t0, c0 = time.perf_counter(), time.process_time()
            r = s.run([], STOP, STEP, early)
            times.append(time.perf_counter() - t0)
            cpus.append(time.process_time() - c0)
            steps = r["steps"]
        out[key] = (statistics.median(times), steps, statistics.median(cpus))
    return out


def spec_file(tmp: Path, name: str, samples: int, vary: str, batch_size: int = 50, limits: str = "") -> Path:
    p = tmp / f"{name}.toml"
    p.write_text(
        f'name = "{name}"\nsystem = "{SSP}"\nstop_time = {STOP}\nstep = {STEP}\nsamples = {samples}\n'
        f'seed = 1\nsampler = "sobol"\nbatch_size = {batch_size}\n[vary]\n{vary}\n{limits}'
    )
    return p


def campaign_time(tmp: Path, spec_path: Path, workers: int) -> tuple[float, float]:
    """(compute time, CPU seconds of the workers) of the campaign on a local
    cluster of `workers` started here (so that its start is not counted)."""
    from dask.distributed import Client, LocalCluster

    from . import campaign, cli, spec

    s = spec.load(spec_path, cli._variables)
    out = Path(tempfile.mkdtemp(prefix=f"out-{spec_path.stem}-{workers}-", dir=tmp))  # a fresh run, not a resume
    with (
        LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None, host="127.0.0.1"
        ) as cluster,
        Client(cluster) as client,
    ):
        cpu0 = sum(client.run(time.process_time).values())
        _, facts = campaign.run(
            s, out, scheduler=cluster.scheduler_address, log=lambda m: None, progress_out=open(os.devnull, "w")
        )
        cpu1 = sum(client.run(time.process_time).values())
    return facts["compute_time"], cpu1 - cpu0


ENVELOPE = """"rig.sinkSpeed" = { uniform = [1.0, 3.0] }
"rig.mass" = { uniform = [35.0, 45.0] }
"rig.liftFactor" = { uniform = [0.0, 0.667] }
"gear.c_d" = { uniform = [0.0, 2000.0] }"""


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--markdown", help="rewrite the campaign section of this file")
    ap.add_argument("--repeats", type=int, default=3, help="runs of each scaling campaign (the fastest counts)")
    args = ap.parse_args()
    steps = int(round(STOP / STEP))
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        fmus = unpack(tmp)
        py, py_cpu = python_loop(fmus, steps)
        print(
            f"python ctypes loop: {py * 1e3:.1f} ms per landing ({py / steps * 1e6:.2f} us/step), "
            f"CPU {py_cpu * 1e3:.1f} ms",
            file=sys.stderr,
        )
        eng = engine(tmp)
        for k, (t, n, _) in eng.items():
            print(f"engine in process ({k}): {t * 1e3:.2f} ms, {n} steps ({t / n * 1e9:.0f} ns/step)", file=sys.stderr)
        cosim = libcosim(tmp, steps)
        print(f"libcosim: {cosim}", file=sys.stderr)
        nominal = '"rig.sinkSpeed" = { values = [2.0] }'
        n1, n2 = 100, 600
        t1, cpu1 = campaign_time(tmp, spec_file(tmp, "nominal-a", n1, nominal), 1)
        t2, cpu2 = campaign_time(tmp, spec_file(tmp, "nominal-b", n2, nominal), 1)
        marginal = (t2 - t1) / (n2 - n1)
        marginal_cpu = (cpu2 - cpu1) / (n2 - n1)
        print(
            f"marginal on one worker: {marginal * 1e3:.2f} ms ({t1:.2f} s for {n1}, {t2:.2f} s for {n2})",
            file=sys.stderr,
        )
        env = spec_file(tmp, "envelope", 2000, ENVELOPE)
        # interleaved repeats, the fastest of each: the machine's other jobs come and go
        runs: dict[int, list[tuple[float, float]]] = {1: [], 2: []}
        for _ in range(args.repeats):
            for w in (1, 2):
                runs[w].append(campaign_time(tmp, env, w))
        (w1, c1), (w2, c2) = min(runs[1]), min(runs[2])
        eff = w1 / (2 * w2)
        work = c1 / c2
        print(
            f"2000 landings: {w1:.2f} s on 1 worker, {w2:.2f} s on 2: efficiency {eff * 100:.1f} %; "
            f"workers' CPU {c1:.2f} s and {c2:.2f} s",
            file=sys.stderr,
        )

    load_after = os.getloadavg()[0]
    ratio = marginal / py
    ratio_cpu = marginal_cpu / py_cpu
    cpu = next(
        (
            line.split(":", 1)[1].strip()
            for line in Path("/proc/cpuinfo").read_text().splitlines()
            if line.startswith("model name")
        ),
        platform.processor(),
    )
    rows = [
        ("Python ctypes loop (fastest: preallocated buffers, no checks), one landing", py, steps, py_cpu),
        ("compiled master in process, to 0.3 s", *eng["full"]),
        ("compiled master in process, stopped after the lift-off (the campaign's default)", *eng["early"]),
    ]
    lines = [
        BEGIN,
        "## Landing campaigns",
        "",
        "Written by `scripts/bench` (`python -m fourbar.campaign.bench`): the nominal landing (40 kg at 2 m/s, "
        "undamped, 0 to 0.3 s at 1e-5 s, 30000 steps) of `target/ssp/DropTest.ssp`, each master measured "
        "in the same run on the same FMUs.",
        "",
        "| master | per landing, ms | steps | per step, us | CPU per landing, ms |",
        "|---|---:|---:|---:|---:|",
    ]
    for name, t, n, c in rows:
        lines.append(f"| {name} | {t * 1e3:.2f} | {n} | {t / n * 1e6:.3f} | {c * 1e3:.2f} |")
    if cosim is not None:
        lines.append(
            f"| libcosim 0.0.6 (`from_ssp_file`, one core), one landing | {cosim * 1e3:.1f} | {steps} | "
            f"{cosim / steps * 1e6:.2f} | |"
        )
    lines += [
        f"| **campaign on one Dask worker, marginal cost of a landing** ((T({n2}) - T({n1})) / {n2 - n1}) | "
        f"**{marginal * 1e3:.2f}** | | | {marginal_cpu * 1e3:.2f} (the worker's) |",
        "",
        f"- Marginal cost on one worker / Python loop: **{ratio:.3f}x** in wall time, {ratio_cpu:.3f}x in CPU "
        f"time (goal <= 0.1x): **{'met' if max(ratio, ratio_cpu) <= 0.1 else 'not met'}**. The campaign "
        "stops a landing once the mass has left the ground for good; to 0.3 s the compiled master is "
        f"{eng['full'][0] / py:.3f}x of the loop.",
        f"- Scaling on the 2000-landing envelope of docs/campaigns.md (sobol; sink speed 1-3 m/s, mass "
        f"35-45 kg, lift 0-0.667, c_d 0-2000 N s/m): {w1:.2f} s on 1 worker, {w2:.2f} s on 2 (compute time, "
        f"cluster start excluded; the fastest of {args.repeats} interleaved runs each): "
        f"efficiency T1 / (2 T2) = **{eff * 100:.1f} %** (goal >= 80 %): "
        f"**{'met' if eff >= 0.8 else 'not met'}**. The workers' CPU time for the same 2000 landings: "
        f"{c1:.2f} s on 1, {c2:.2f} s on 2 together (ratio {work * 100:.1f} %): the workers got "
        f"{c1 / w1 * 100:.0f} % and {c2 / w2 * 100:.0f} % of one core over those runs, the rest going to "
        "the other jobs of the machine (the 2 cores are shared: a share below 100 % of one core, or 200 % of "
        "two, slows that run, and the efficiency moves with it).",
        f"- Machine: `nproc` {os.cpu_count()}, {cpu}, Python {platform.python_version()}; 1-minute load "
        f"average {load_before:.1f} before and {load_after:.1f} after the run (other jobs on the machine "
        "take cores from the workers: the scaling needs an otherwise idle machine).",
        "- Command: `scripts/bench` (this section alone: `.venv/bin/python -m fourbar.campaign.bench "
        "--markdown docs/performance.md`).",
        END,
    ]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.markdown:
        write_section(args.markdown, text, BEGIN, END)


if __name__ == "__main__":
    main()
