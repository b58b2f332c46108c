"""A campaign run on Dask: the samples cut into batches, one task per batch,
each batch's rows written as its own parquet part as soon as it finishes, the
parts merged into results.parquet.

- DIR/campaign.json names the campaign (the spec's canonical form with the
  SSP's hash): a rerun with the same spec does only the batches without a part,
  and a different spec in the same DIR is refused.
- Parts are written by the client, atomically (a temporary file renamed), one
  per batch: a batch Dask reruns after a lost worker still gives one part, so
  no row is missing or doubled.
- results.parquet is the parts' rows sorted by sample, with the FMUs' GUIDs,
  the project version and the spec in its metadata and each field's unit in
  the field's; it depends on the spec alone, so an interrupted and resumed
  campaign writes the same file.
- Before anything runs, every landing's step is checked against the step rule
  (fourbar.campaign.step_rule, with that landing's parameters): a campaign
  with a landing past it is refused (CoarseStep) unless allow_coarse_step,
  and every row says its omegaH and coarseStep."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import sys
import threading
import time
import uuid
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
from numpy.typing import NDArray

from . import __version__, columns, sampling, step_rule, worker
from .landing_spec import LandingSpec

if TYPE_CHECKING:
    from .spec import Spec

PARTS = "parts"
RESULTS = "results.parquet"
# Figures stored as null, not NaN, where they have no value: the bounce height of
# a landing that never lifts off (no bounce) or lifts off with the lift at or
# above the weight (it never comes back), or of a rig with a wheel of its own.
NULL_WHEN_MISSING = ("bounceHeight",)


class CampaignError(Exception):
    """A campaign that cannot go on: one line for the user."""


class CoarseStep(CampaignError):
    """A spec whose step the step rule refuses: bad input, one line."""


def batches(n: int, size: int) -> list[tuple[int, int, int]]:
    return [(b, lo, min(lo + size, n)) for b, lo in enumerate(range(0, n, size))]


def bound_parameters(spec: Spec) -> list[tuple[str, Any]]:
    """The parameters the SSP binds and the spec neither fixes nor varies:
    [(name, the file's value)], in the order of the system's variables."""
    return [
        (k, v["bound"])
        for k, v in spec.variables.items()
        if "bound" in v and k not in spec.fixed and k not in spec.vary
    ]


def _arrow_type(value: object) -> pa.DataType:
    if isinstance(value, bool):
        return pa.bool_()
    if isinstance(value, int):
        return pa.int64()
    return pa.float64()


def _field(spec: Spec, name: str, type_: pa.DataType) -> pa.Field:
    u = columns.unit(name, spec.variables)
    return pa.field(name, type_, metadata={b"unit": u.encode()} if u else None)


def schema(spec: Spec, names: Sequence[str]) -> pa.Schema:
    fields = [pa.field("sample", pa.int64())]
    fields += [_field(spec, k, _arrow_type(v)) for k, v in bound_parameters(spec)]
    fields += [_field(spec, k, pa.float64()) for k in spec.fixed]
    fields += [_field(spec, k, pa.float64()) for k in names]
    fields += [_field(spec, columns.OMEGA_H, pa.float64()), pa.field(columns.COARSE_STEP, pa.bool_())]
    fields += [_field(spec, k, pa.float64()) for k in worker.FIGURES]
    fields += [pa.field(k, pa.bool_()) for k in worker.FLAGS]
    if spec.limits:
        fields += [pa.field("pass", pa.bool_()), pa.field("failedLimits", pa.list_(pa.string()))]
    fields += [pa.field("status", pa.string()), pa.field("message", pa.string())]
    return pa.schema(fields)


def exceeded(spec: Spec, cols: Mapping[str, Sequence[Any]], i: int) -> list[str] | None:
    """The names of the limits landing i exceeds, in the spec's order (a
    flag's limit: the flag set); None for a failed landing (nothing computed)."""
    if cols["status"][i] != "ok":
        return None
    out = []
    for k, limit in spec.limits.items():
        v = cols[k][i]
        if limit is False:
            if v:
                out.append(k)
        elif k == "bounceHeight" and v != v:
            # No bounce height: a landing that never lifts off does not bounce (it
            # passes); one that lifts off and never comes back fails.
            if cols["liftOffSpeed"][i] == cols["liftOffSpeed"][i]:
                out.append(k)
        elif not (v <= limit):
            out.append(k)
    return out


def parameter_values(
    spec: Spec, names: list[str], values: NDArray[np.float64], name: str
) -> NDArray[np.float64] | float | None:
    """Parameter `name` in each landing: its column where varied, else the
    spec's fixed value, the SSP's binding or the modelDescription's start;
    None where the system has no such variable."""
    if name in names:
        return values[:, names.index(name)]
    if name in spec.fixed:
        return spec.fixed[name]
    v = spec.variables.get(name)
    if v is None:
        return None
    return float(v["bound"]) if "bound" in v else v["start"]


def step_check(
    spec: Spec, names: list[str], values: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """(omega h, index into step_rule.PAIRS) of every landing's fastest pair;
    NaN where the system lacks the rule's parameters, or a landing's values
    have no frequency (a mass the FMU will refuse)."""
    n = len(values)
    args = {k: parameter_values(spec, names, values, name) for k, name in step_rule.PARAMETERS.items()}
    if args["mass"] is None or args["k_stop"] is None:
        return np.full(n, np.nan), np.zeros(n, dtype=np.int64)
    given: dict[str, Any] = {k: 0.0 if v is None else v for k, v in args.items()}
    with np.errstate(invalid="ignore", divide="ignore"):
        omega, which = step_rule.fastest(**given)
    shape = (n,)
    return np.broadcast_to(omega * spec.step, shape).copy(), np.broadcast_to(which, shape).copy()


def _down(x: float, digits: int = 3) -> float:
    """x rounded down to `digits` significant digits."""
    e = int(np.floor(np.log10(x))) - digits + 1
    return float(np.floor(x / 10.0**e) * 10.0**e)


def coarse_step_line(spec: Spec, omega_h: NDArray[np.float64], which: NDArray[np.int64], allowed: bool) -> str:
    """The one line that says how many landings are past the step rule and
    the largest step that it allows for all of them."""
    coarse = omega_h > step_rule.OMEGA_H_MAX
    i = int(np.nanargmax(omega_h))
    largest = spec.step * step_rule.OMEGA_H_MAX / omega_h[i]
    nice = step_rule.nice_step(largest, spec.stop_time)
    where = (
        f"the step rule (omega h <= {step_rule.OMEGA_H_MAX}) allows at most {_down(largest):.3g} s "
        f"(sample {i}: {step_rule.PAIRS[which[i]]} at {omega_h[i] / spec.step:.0f} rad/s, omega h = {omega_h[i]:.3g})"
    )
    head = f"step = {spec.step:g} s is too coarse for {int(coarse.sum())} of {len(coarse)} landings: {where}"
    if allowed:
        return head + "; run anyway (--allow-coarse-step): their rows say coarseStep = true"
    return (
        head
        + (f"; use step = {nice:g} or less" if nice else "")
        + ", or --allow-coarse-step to run them anyway (their rows say coarseStep = true)"
    )


def batch_table(
    spec: Spec,
    names: list[str],
    values: NDArray[np.float64],
    lo: int,
    hi: int,
    cols: Mapping[str, Sequence[Any]],
    omega_h: NDArray[np.float64],
) -> pa.Table:
    n = hi - lo
    failed = np.array([s != "ok" for s in cols["status"]], dtype=bool)
    data = {"sample": pa.array(np.arange(lo, hi, dtype=np.int64))}
    for k, v in bound_parameters(spec):
        data[k] = pa.array([v] * n, type=_arrow_type(v))
    for k, v in spec.fixed.items():
        data[k] = pa.array(np.full(n, v, dtype=np.float64))
    for j, k in enumerate(names):
        data[k] = pa.array(values[lo:hi, j])
    w = omega_h[lo:hi]
    data[columns.OMEGA_H] = pa.array(w, mask=np.isnan(w))
    data[columns.COARSE_STEP] = pa.array(w > step_rule.OMEGA_H_MAX, type=pa.bool_())
    # A failed landing computed nothing: its figures and flags are null.
    for k in worker.FIGURES:
        values = np.asarray(cols[k], dtype=np.float64)
        missing = failed | np.isnan(values) if k in NULL_WHEN_MISSING else failed
        data[k] = pa.array(values, mask=missing)
    for k in worker.FLAGS:
        data[k] = pa.array(cols[k], type=pa.bool_())
    if spec.limits:
        over = [exceeded(spec, cols, i) for i in range(n)]
        data["pass"] = pa.array([o == [] for o in over], type=pa.bool_())
        data["failedLimits"] = pa.array(over, type=pa.list_(pa.string()))
    data["status"] = pa.array(cols["status"], type=pa.string())
    data["message"] = pa.array(cols["message"], type=pa.string())
    return pa.table(data, schema=schema(spec, names))


def _task(spec: Spec | LandingSpec, payload: Any, names: list[str], rows: list[list[float]]) -> tuple[Any, ...]:
    """The function and arguments of one batch's task."""
    if isinstance(spec, LandingSpec):
        base = {"stop_time": spec.stop_time, "step": spec.step}
        fixed = list(spec.fixed.items())
        return (worker.run_landings, payload, spec.aircraft, spec.units, base, spec.conditions, fixed, names, rows)
    return (worker.run_batch, payload, list(spec.fixed.items()), names, rows, spec.stop_time, spec.step)


def landing_columns(spec: LandingSpec) -> list[tuple[str, pa.DataType, str | None]]:
    """The figures and flags of a JSBSim landing's row: (name, type, unit)."""
    out: list[tuple[str, pa.DataType, str | None]] = []
    out += [(k, pa.float64(), columns.LANDING_UNITS[k]) for k in worker.LANDING_FIGURES]
    for n in spec.units:
        for k in worker.UNIT_FIGURES:
            u = columns.LANDING_UNITS.get(k)
            out.append((f"{n}.{k}", pa.float64() if u else pa.bool_(), u))
    out += [(k, pa.bool_(), None) for k in worker.LANDING_FLAGS]
    return out


def _landing_inputs(spec: LandingSpec, names: Sequence[str]) -> list[pa.Field]:
    from .landing_spec import CONDITION, unit_of

    def f(k: str) -> pa.Field:
        u = unit_of(spec, k)
        return pa.field(k, pa.float64(), metadata={b"unit": u.encode()} if u else None)

    return [pa.field(CONDITION, pa.string())] + [f(k) for k in spec.fixed] + [f(k) for k in names if k != CONDITION]


def landing_schema(spec: LandingSpec, names: Sequence[str]) -> pa.Schema:
    fields = [pa.field("sample", pa.int64()), *_landing_inputs(spec, names)]
    for k, t, u in landing_columns(spec):
        fields.append(pa.field(k, t, metadata={b"unit": u.encode()} if u else None))
    fields += [pa.field("status", pa.string()), pa.field("message", pa.string())]
    return pa.schema(fields)


def landing_table(
    spec: LandingSpec,
    names: list[str],
    values: NDArray[np.float64],
    lo: int,
    hi: int,
    rows: Sequence[Mapping[str, Any]],
) -> pa.Table:
    """A batch of JSBSim landings: the inputs, then each row's figures and flags (null where
    the landing failed, or a figure has no value: a wheel that never spun up)."""
    from .landing_spec import CONDITION

    n = hi - lo
    data: dict[str, Any] = {"sample": pa.array(np.arange(lo, hi, dtype=np.int64))}
    if CONDITION in names:
        data[CONDITION] = pa.array([spec.conditions[int(x)] for x in values[lo:hi, names.index(CONDITION)]])
    else:
        data[CONDITION] = pa.array([spec.conditions[0]] * n, type=pa.string())
    for k, v in spec.fixed.items():
        data[k] = pa.array(np.full(n, v, dtype=np.float64))
    for j, k in enumerate(names):
        if k != CONDITION:
            data[k] = pa.array(values[lo:hi, j])
    for k, t, _ in landing_columns(spec):
        data[k] = pa.array([r.get(k) for r in rows], type=t)
    data["status"] = pa.array([r["status"] for r in rows], type=pa.string())
    data["message"] = pa.array([r["message"] for r in rows], type=pa.string())
    return pa.table(data, schema=landing_schema(spec, names))


def metadata(spec: Spec | LandingSpec, components: Iterable[tuple[str, str, str]]) -> dict[bytes, bytes]:
    return {
        b"fourbar.campaign": json.dumps(
            {
                "name": spec.name,
                "project_version": __version__,
                "components": [{"name": c, "model": m, "guid": g} for c, m, g in components],
                "spec": json.loads(spec.canonical()),
                "step_rule": {"omega_h_max": step_rule.OMEGA_H_MAX, "pairs": list(step_rule.PAIRS)},
            },
            sort_keys=True,
        ).encode()
    }


class Progress:
    """A one-line bar with the rate and the ETA on stderr."""

    def __init__(self, total: int, done: int, rows_per_batch: int, out: TextIO = sys.stderr) -> None:
        self.total, self.done, self.start_done = total, done, done
        self.rows = rows_per_batch
        self.t0 = time.monotonic()
        self.out = out
        self.tty = out.isatty()
        self.last = -1.0

    def update(self, k: int = 1) -> None:
        self.done += k
        now = time.monotonic()
        if not self.tty and self.done < self.total and now - self.last < 5:
            return
        self.last = now
        elapsed = now - self.t0
        new = self.done - self.start_done
        eta = elapsed / new * (self.total - self.done) if new else float("nan")
        width = 30
        fill = int(width * self.done / max(self.total, 1))
        line = (
            f"[{'#' * fill}{'.' * (width - fill)}] {self.done}/{self.total} batches, {elapsed:.1f} s, ETA {eta:.1f} s"
        )
        self.out.write(("\r" + line) if self.tty else (line + "\n"))
        if self.tty and self.done >= self.total:
            self.out.write("\n")
        self.out.flush()


def _client(workers: int | None, scheduler: str | None, log: Callable[[str], object]) -> tuple[Any, Any]:
    from dask.distributed import Client, LocalCluster

    if scheduler:
        try:
            client = Client(scheduler, timeout="20s")
        except Exception as e:  # OSError, TimeoutError: no scheduler there
            raise CampaignError(f"cannot reach the Dask scheduler at {scheduler}: {e}") from None
        return client, None
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(
        n_workers=n, threads_per_worker=1, processes=True, dashboard_address="127.0.0.1:0", host="127.0.0.1"
    )
    return Client(cluster), cluster


def _dashboard(client: Any) -> str | None:
    try:
        if "dashboard" in client.scheduler_info().get("services", {}):
            return client.dashboard_link
    except Exception:
        pass
    return None


def run(
    spec: Spec | LandingSpec,
    out_dir: str | Path,
    workers: int | None = None,
    scheduler: str | None = None,
    log: Callable[[str], object] = print,
    progress_out: TextIO = sys.stderr,
    stop_after: int | None = None,
    allow_coarse_step: bool = False,
) -> tuple[pa.Table, dict[str, Any]]:
    """Runs (or finishes) the campaign into out_dir; returns the results
    table and the run's facts (workers, wall time, batches run, coarse-step
    landings). Refuses a step past the step rule (CoarseStep, before anything
    is written) unless allow_coarse_step.
    stop_after: stop after that many new batches as if interrupted (tests)."""
    names, values = sampling.draw(spec)
    # a JSBSim landing takes fourbar land's own step rule (or the spec's step)
    omega_h, coarse = np.full(len(values), np.nan), 0
    if not isinstance(spec, LandingSpec):
        omega_h, which = step_check(spec, names, values)
        coarse = int((omega_h > step_rule.OMEGA_H_MAX).sum())
        if coarse and not allow_coarse_step:
            raise CoarseStep(coarse_step_line(spec, omega_h, which, allowed=False))
        if coarse:
            log("warning: " + coarse_step_line(spec, omega_h, which, allowed=True))
    out = Path(out_dir)
    parts = out / PARTS
    parts.mkdir(parents=True, exist_ok=True)
    manifest = out / "campaign.json"
    canonical = spec.canonical()
    if manifest.is_file():
        if json.loads(manifest.read_text()).get("spec") != json.loads(canonical):
            raise CampaignError(
                f"{out} holds another campaign (its campaign.json differs from this spec): "
                "use another --out or delete it"
            )
    else:
        manifest.write_text(json.dumps({"spec": json.loads(canonical)}, indent=1, sort_keys=True) + "\n")

    n = len(values)
    all_batches = batches(n, spec.batch_size)
    todo = [b for b in all_batches if not (parts / f"batch-{b[0]:06d}.parquet").is_file()]
    components = spec.components if isinstance(spec, LandingSpec) else worker.system(spec.ssp_bytes).components()
    # wall_time: the whole call (cluster start included); compute_time: from
    # sending the FMUs to the last batch back.
    facts: dict[str, Any] = {
        "samples": n,
        "batches": len(all_batches),
        "batches_run": 0,
        "workers": 0,
        "wall_time": 0.0,
        "compute_time": 0.0,
        "dashboard": None,
        "coarse_step": coarse,
    }
    log(
        f"campaign {spec.name}: {n} landings in {len(all_batches)} batches of {spec.batch_size}, "
        f"{len(all_batches) - len(todo)} already done"
    )
    t0 = time.monotonic()
    if todo:
        client, cluster = _client(workers, scheduler, log)
        try:
            facts["workers"] = len(client.scheduler_info()["workers"])
            facts["dashboard"] = _dashboard(client)
            where = scheduler or f"a local cluster of {facts['workers']} workers"
            log(
                f"running on {where}"
                + (f"; dashboard: {facts['dashboard']}" if facts["dashboard"] else "; the scheduler has no dashboard")
            )
            t_submit = time.monotonic()
            data = spec.aircraft_bytes if isinstance(spec, LandingSpec) else spec.ssp_bytes
            # Keys unique to this run: a key shared with an earlier client on the same
            # scheduler can be forgotten under this one when that client's release lands late.
            payload = client.scatter(data, broadcast=True, hash=False)
            tag = f"{spec.digest()[:12]}-{uuid.uuid4().hex[:8]}"
            futures = {}
            for b, lo, hi in todo:
                f = client.submit(
                    *_task(spec, payload, names, values[lo:hi].tolist()),
                    key=f"landings-{tag}-{b:06d}",
                    pure=False,
                    retries=2,
                )
                futures[f] = (b, lo, hi)
            bar = Progress(len(all_batches), len(all_batches) - len(todo), spec.batch_size, progress_out)
            written = 0
            with _interrupt() as interrupted:
                for f in _completed(futures, interrupted):
                    b, lo, hi = futures.pop(f)
                    try:
                        cols = f.result()
                    except Exception as e:
                        raise CampaignError(f"batch {b} (samples {lo}-{hi - 1}) failed on the cluster: {e}") from None
                    if isinstance(spec, LandingSpec):
                        table = landing_table(spec, names, values, lo, hi, cols)
                    else:
                        table = batch_table(spec, names, values, lo, hi, cols, omega_h)
                    path = parts / f"batch-{b:06d}.parquet"
                    tmp = path.with_suffix(f".tmp-{os.getpid()}")
                    pq.write_table(table, tmp)
                    os.replace(tmp, path)
                    bar.update()
                    written += 1
                    if stop_after is not None and written >= stop_after:
                        for g in futures:
                            g.cancel()
                        raise KeyboardInterrupt
            facts["batches_run"] = written
            facts["compute_time"] = time.monotonic() - t_submit
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    facts["wall_time"] = time.monotonic() - t0
    table = merge(spec, names, out, all_batches, components)
    return table, facts


@contextlib.contextmanager
def _interrupt() -> Iterator[threading.Event]:
    """While the batches come back, Ctrl-C sets an event that the loop reads
    at its next poll: a KeyboardInterrupt raised by the signal itself can land
    inside a finalizer (a dask Future's __del__), where Python ignores it and
    the campaign would go on waiting. A second Ctrl-C interrupts at once."""
    interrupted = threading.Event()
    if threading.current_thread() is not threading.main_thread():
        yield interrupted
        return

    def handler(signum: int, frame: object) -> None:
        interrupted.set()
        signal.signal(signal.SIGINT, signal.default_int_handler)

    previous = signal.signal(signal.SIGINT, handler)
    try:
        yield interrupted
    finally:
        signal.signal(signal.SIGINT, previous)


def _completed(futures: Iterable[Any], interrupted: threading.Event, poll: float = 0.1) -> Iterator[Any]:
    """The futures as they complete; KeyboardInterrupt once `interrupted` is set."""
    from dask.distributed import as_completed

    pending = as_completed(futures)
    while not pending.is_empty():
        if interrupted.is_set():
            raise KeyboardInterrupt
        ready = pending.next_batch(block=False)
        if not ready:
            interrupted.wait(poll)
        yield from ready


def merge(
    spec: Spec | LandingSpec,
    names: Sequence[str],
    out: Path,
    all_batches: Iterable[tuple[int, int, int]],
    components: Iterable[tuple[str, str, str]],
) -> pa.Table:
    tables = []
    for b, lo, hi in all_batches:
        t = pq.read_table(out / PARTS / f"batch-{b:06d}.parquet")
        if t.num_rows != hi - lo or t.column("sample").to_pylist() != list(range(lo, hi)):
            raise CampaignError(f"part of batch {b} does not hold samples {lo}-{hi - 1}: delete it and rerun")
        tables.append(t)
    table = pa.concat_tables(tables).sort_by("sample")
    full = landing_schema(spec, names) if isinstance(spec, LandingSpec) else schema(spec, names)
    table = table.cast(full).replace_schema_metadata(metadata(spec, components))
    tmp = out / (RESULTS + ".tmp")
    pq.write_table(table, tmp)
    os.replace(tmp, out / RESULTS)
    return table
