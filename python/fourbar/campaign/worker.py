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


# A JSBSim landing campaign's task (fourbar.campaign.landing_spec): the aircraft's folder as
# the bytes of a tar, unpacked once per worker under their hash; each landing is
# `fourbar land`'s (fourbar.land.coupling.land), on the FMUs of the worker's own package.

# per unit, from the landing's summary (fourbar.land.summary): the row's column UNIT.NAME
UNIT_FIGURES = (
    "peakVerticalForce",
    "peakDragForce",
    "peakSideForce",
    "maxStroke",
    "spinUpTime",
    "finalVerticalForce",
    "snapThrough",
    "bottomed",
)
# of the airframe, from the summary
LANDING_FIGURES = ("weight", "step", "peakLoadFactor", "finalPitch")
# the run's: a STRUCTURE contact on the ground, any unit snapped through or bottomed, the
# landing left the gear's range (an FMU refused a step: it stopped there)
LANDING_FLAGS = ("crash", "snapThrough", "bottomed", "leftRange")


def pack_aircraft(folder: Path) -> bytes:
    """The aircraft's folder as a tar, the same bytes for the same files (sorted, no times,
    owners or modes of this machine)."""
    import io
    import tarfile

    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode="w", format=tarfile.PAX_FORMAT) as tar:
        for p in sorted(q for q in folder.rglob("*") if q.is_file()):
            info = tarfile.TarInfo(p.relative_to(folder).as_posix())
            data = p.read_bytes()
            info.size, info.mode, info.mtime = len(data), 0o644, 0
            tar.addfile(info, io.BytesIO(data))
    return buf.getvalue()


def unpack_aircraft(data: bytes, name: str) -> Path:
    """The aircraft's file NAME.xml in this worker's cache, unpacked from `data` once."""
    import shutil
    import tarfile

    digest = hashlib.sha256(data).hexdigest()[:32]
    root = cache_root()
    folder = root / f"aircraft-{digest}" / name
    if not (folder / f"{name}.xml").is_file():
        tmp = root / f"aircraft-{digest}.tmp-{os.getpid()}-{threading.get_ident()}"
        import io

        with tarfile.open(fileobj=io.BytesIO(data)) as tar:
            tar.extractall(tmp / name, filter="data")
        try:
            os.replace(tmp, folder.parent)
        except OSError:  # another process put it there first
            shutil.rmtree(tmp, ignore_errors=True)
    return folder / f"{name}.xml"


def landing_setup(base: dict[str, Any], conditions: Sequence[str], values: dict[str, float]) -> Any:
    """The fourbar.land Setup of one landing: base (stop_time, step) with the row's values
    (the airframe's inputs, UNIT.gear|wheel.NAME, the condition's index)."""
    from ..land.coupling import Setup

    overrides: dict[str, dict[tuple[str, str], float]] = {}
    airframe: dict[str, float] = {}
    for k, v in values.items():
        unit, _, rest = k.partition(".")
        if rest:
            kind, _, par = rest.partition(".")
            overrides.setdefault(unit, {})[(kind, par)] = v
        elif k != "condition":
            airframe[k] = v
    condition = conditions[int(values["condition"])] if "condition" in values else conditions[0]
    return Setup(
        condition=condition,
        sink_speed=airframe.get("sinkSpeed"),
        airspeed=airframe.get("airspeed"),
        pitch_deg=airframe.get("pitch"),
        roll_deg=airframe.get("roll"),
        mass=airframe.get("mass"),
        stop_time=base["stop_time"],
        step=base["step"],
        overrides=overrides,
    )


def landing_row(aircraft_xml: Path, setup: Any, units: Sequence[str]) -> dict[str, Any]:
    """One landing as a row: status, message, the figures and flags (None where failed)."""
    from ..land import coupling, summary
    from ..land.aircraft import LandingError

    row: dict[str, Any] = {"status": "ok", "message": None}
    try:
        s = summary.summary(coupling.land(str(aircraft_xml), setup))
    except LandingError as e:
        return {"status": "failed", "message": str(e)}
    except Exception as e:  # a landing that cannot run is a row that says why
        return {"status": "failed", "message": f"{type(e).__name__}: {e}"}
    for k in LANDING_FIGURES:
        row[k] = s[k]
    by_name = {u["name"]: u for u in s["units"]}
    for n in units:
        for k in UNIT_FIGURES:
            row[f"{n}.{k}"] = by_name[n][k]
    row["crash"] = bool(s["structureContacts"])
    row["snapThrough"] = any(u["snapThrough"] for u in s["units"])
    row["bottomed"] = any(u["bottomed"] for u in s["units"])
    row["leftRange"] = s["stopped"] is not None
    if s["stopped"]:
        row["message"] = s["stopped"]
    return row


def run_landings(
    aircraft_bytes: bytes,
    aircraft: str,
    units: Sequence[str],
    base: dict[str, Any],
    conditions: Sequence[str],
    fixed: Iterable[tuple[str, float]],
    names: Sequence[str],
    rows: Iterable[Iterable[float]],
) -> list[dict[str, Any]]:
    """JSBSim landings of the aircraft with the values fixed and rows[i] (in the order of
    names): one dict per landing (landing_row)."""
    xml = unpack_aircraft(aircraft_bytes, aircraft)
    pairs = [(k, float(v)) for k, v in fixed]
    return [
        landing_row(xml, landing_setup(base, conditions, dict(pairs + list(zip(names, map(float, r))))), units)
        for r in rows
    ]
