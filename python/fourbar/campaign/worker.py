"""What runs on a Dask worker: a batch of landings through the compiled master.

The SSP file travels with the campaign as bytes (scattered to the workers
once). Each worker writes it to its temporary folder under the bytes' SHA-256,
unpacks its FMUs there once (fourbar._engine.System, which renames a
complete folder into place, so processes sharing the folder never see half an
FMU) and keeps one System per thread: instantiated once, reset between
landings. Nothing on the worker comes from the user's checkout."""

from __future__ import annotations

import hashlib
import os
import tempfile
import threading
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

# FIGURES, FLAGS: the row's figures and flags, in the results file's order.
from .._engine import FIGURES, FLAGS, System  # noqa: F401

_local = threading.local()
_opened: list[tuple[str, str]] = []  # (sha256, folder) of every System this process opened


def opened() -> list[tuple[str, str]]:
    """What this worker process unpacked and opened: [(sha256, folder)]."""
    return list(_opened)


def cache_root() -> Path:
    return Path(os.environ.get("FOURBAR_CAMPAIGN_CACHE", Path(tempfile.gettempdir()) / "fourbar-campaign"))


def unpack(ssp_bytes: bytes) -> tuple[Path, Path]:
    """The SSP's bytes as a file of the worker's cache, and the folder its FMUs
    unpack into: (ssp_path, folder), both named by the bytes' hash."""
    digest = hashlib.sha256(ssp_bytes).hexdigest()[:32]
    root = cache_root()
    root.mkdir(parents=True, exist_ok=True)
    path = root / f"{digest}.ssp"
    if not path.is_file():
        tmp = root / f"{digest}.ssp.tmp-{os.getpid()}-{threading.get_ident()}"
        tmp.write_bytes(ssp_bytes)
        os.replace(tmp, path)
    return path, root / digest


def system(ssp_bytes: bytes) -> System:
    """This thread's System for the SSP, opened once."""
    digest = hashlib.sha256(ssp_bytes).digest()
    cache: dict[bytes, System] | None = getattr(_local, "systems", None)
    if cache is None:
        cache = _local.systems = {}
    if digest not in cache:
        path, folder = unpack(ssp_bytes)
        cache[digest] = System(str(path), str(folder))
        _opened.append((digest.hex(), str(folder)))
    return cache[digest]


def run_batch(
    ssp_bytes: bytes,
    fixed: Iterable[tuple[str, float]],
    names: Sequence[str],
    rows: Iterable[Iterable[float]],
    stop_time: float,
    step: float,
    early_stop: bool = True,
) -> dict[str, list[Any]]:
    """Landings with the parameters fixed (name, value pairs) and rows[i]
    (values in the order of names): a dict of columns, 'status', 'message',
    'steps' and the figures, one entry per row."""
    s = system(ssp_bytes)
    pairs = [(k, float(v)) for k, v in fixed]
    out: dict[str, list[Any]] = {k: [] for k in ("status", "message", "steps", *FIGURES, *FLAGS)}
    for values in rows:
        r = s.run(pairs + list(zip(names, map(float, values))), stop_time, step, early_stop)
        for k in out:
            out[k].append(r[k])
    return out
