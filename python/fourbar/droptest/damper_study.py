"""The damper study of docs/certification.md: the undamped gear, the best linear
damper and the best orifice damper with a stiffer rebound, each best found by a
small campaign of the limit drop (docs/campaigns/damper-*.toml, run by the
campaign engine on a local Dask cluster), then dropped by certify's core
(certification.Drops) at three sink speeds, on the massless wheel and with the
wheel and tyre.

"Best", in the limit drop of the nominal unit (40 kg on 1.2 m2, lift 0.667):
among the campaign's landings that neither snap through nor bottom and bounce
at most h/2 (the carriage's rise above its touchdown point after its first
rebound; a landing that stays on the ground meets it), the lowest n; where
several have the same n to 0.001 (the rebound factor does not change the
compression), the lowest bounce. The campaign's rows give n and the flags; the
bounce is the row's on the single-mass rig and, on the two-mass rig (whose rows
have none: their stroke is the strut's), certify's drop (certification.Drops), taken in
the order of n until one meets the cap. Every number the page prints is a drop
of certification.Drops (certify's semantics: the unit's weight dropped, the lift
on it), the campaign's only rank."""

from __future__ import annotations

import shutil
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import fmus
from . import certification

if TYPE_CHECKING:
    from ..campaign.spec import Spec
    from .landing import Session

REPO = fmus.repository()

SPECS = REPO / "docs" / "campaigns"
OUT = REPO / "target" / "campaigns"
SINK_SPEEDS = (1.5, 2.2, 3.0)  # m/s
BOUNCE_CAP = 0.5  # of the limit drop height h
SAME_N = 5e-4  # two n the same to the tables' 0.001
WHEEL = {"wheelMass": 1.0}  # the two-mass SSP's wheel on its 1.5e5 N/m tyre
RIGS: tuple[tuple[str, str, dict[str, float]], ...] = (
    ("massless wheel", "DropTest.ssp", {}),
    ("wheel and tyre", "DropTestTwoMass.ssp", WHEEL),
)
# (damper, the campaign of each rig, the gear parameters its rows vary)
CAMPAIGNS = (
    ("linear", ("damper-linear", "damper-linear-two-mass"), ("c_d",)),
    ("orifice", ("damper-orifice", "damper-orifice-two-mass"), ("c_q", "reboundFactor")),
)
ORIFICE = 2  # damperLaw


@dataclass
class Best:
    """One campaign's best landing: its gear parameters, and what the selection ran."""

    damper: str
    rig: str
    campaign: str
    gear: dict[str, float]  # gear parameters (without strutOnly)
    landings: int  # the campaign's
    admissible: int  # neither flag set
    checked: int  # certify's drops run for the bounce (two-mass)
    limit: dict[str, Any]  # certify's limit drop of this gear
    lowest: dict[str, Any]  # the campaign's lowest n without the bounce cap: {"gear", "limit"}
    rebound: list[tuple[float, float, float | None]]  # orifice: (reboundFactor, n, bounce) of the rows at the best c_q
    grid: dict[str, list[float]]  # gear parameter -> the sorted values its campaign lands


def gear_of(damper: str, row: Mapping[str, Any], names: Iterable[str]) -> dict[str, float]:
    gear = {name: float(row[f"gear.{name}"]) for name in names}
    if damper == "orifice":
        gear["damperLaw"] = ORIFICE
    return gear


def select(rows: Sequence[Mapping[str, Any]], bounce_of: Callable[[int], float | None], cap: float) -> int | None:
    """The best row (index) of rows (dicts with inertiaLoadFactor, snapThrough,
    bottomed): among those with neither flag and bounce_of(i) at most cap (None:
    stays down, meets it), the lowest n; among those within SAME_N of it, the
    lowest bounce (None lowest). bounce_of is called in the order of n, only up
    to SAME_N past the first row that meets the cap. None where no row meets it."""
    order = sorted(
        (i for i, r in enumerate(rows) if not (r["snapThrough"] or r["bottomed"])),
        key=lambda i: rows[i]["inertiaLoadFactor"],
    )
    meets: dict[int, float] = {}
    n_best = None
    for i in order:
        n = rows[i]["inertiaLoadFactor"]
        if n_best is not None and n > n_best + SAME_N:
            break
        bounce = bounce_of(i)
        if bounce is None or bounce <= cap:
            meets[i] = -np.inf if bounce is None else bounce
            if n_best is None:
                n_best = n
    return min(meets, key=lambda i: meets[i]) if meets else None


def run_campaigns(
    workers: int = 2, log: Callable[[str], object] = print
) -> dict[str, tuple[Spec, list[dict[str, Any]]]]:
    """Every campaign of CAMPAIGNS on one local cluster: {name: (spec, rows)}, rows a
    list of dicts (the results table's, failed rows refused)."""
    from dask.distributed import LocalCluster

    from ..campaign import campaign, cli, spec

    names = [name for _, pair, _ in CAMPAIGNS for name in pair]
    specs = {name: spec.load(SPECS / f"{name}.toml", cli._variables) for name in names}
    out: dict[str, tuple[Spec, list[dict[str, Any]]]] = {}
    cluster = LocalCluster(
        n_workers=workers, threads_per_worker=1, processes=True, dashboard_address="127.0.0.1:0", host="127.0.0.1"
    )
    try:
        for name in names:
            folder = OUT / name
            shutil.rmtree(folder, ignore_errors=True)  # the FMUs may have changed
            table, _ = campaign.run(specs[name], folder, scheduler=cluster.scheduler_address, log=log)
            rows = table.to_pylist()
            failed = [r for r in rows if r["status"] != "ok"]
            if failed:
                raise RuntimeError(f"campaign {name}: {len(failed)} landings failed: {failed[0]['message']}")
            out[name] = (specs[name], rows)
    finally:
        cluster.close()
    return out


def check_spec(spec: Spec, weight: certification.Weight, h: float, g: float, rig: Mapping[str, float]) -> None:
    """The campaign is the limit drop: its mass, sink speed and lift are certify's."""
    want = {
        "rig.mass": weight.unit_mass - rig.get("wheelMass", 0.0),
        "rig.sinkSpeed": float(np.sqrt(2.0 * g * h)),
        "rig.liftFactor": certification.MAX_LIFT,
    }
    for key, value in want.items():
        if abs(spec.fixed[key] - value) > 1e-5 * value:
            raise RuntimeError(f"{spec.path}: {key} = {spec.fixed[key]}, the limit drop's is {value:.6g}")


class Study:
    """The drops of the study on one session, for the unit `weight`."""

    def __init__(self, session: Session, weight: certification.Weight, wing_area: float) -> None:
        self.session, self.weight = session, weight
        self.g = certification.DEFAULT_G
        self.h = certification.limit_drop_height(weight.aircraft_mass, wing_area, self.g)[0]
        self.drops = 0

    def drop(
        self, rig: Mapping[str, float], gear: Mapping[str, Any], sink_speed: float | None = None
    ) -> dict[str, Any]:
        """certify's mechanical drop of this gear at sink_speed (default: the limit drop's)."""
        gear = dict(gear, strutOnly=True) if rig.get("wheelMass", 0.0) > 0.0 else dict(gear)
        height = self.h if sink_speed is None else sink_speed**2 / (2.0 * self.g)
        self.drops += 1
        drops = certification.Drops(self.session, rig, gear)
        return drops.drop("mechanical", self.weight, "limit", height, certification.MAX_LIFT)

    def best(
        self,
        damper: str,
        campaign: str,
        names: Sequence[str],
        spec: Spec,
        rows: Sequence[dict[str, Any]],
        rig: Mapping[str, float],
    ) -> Best:
        """The campaign's best (select) with certify's limit drop of it."""
        check_spec(spec, self.weight, self.h, self.g, rig)
        before = self.drops
        cache: dict[int, dict[str, Any]] = {}

        def limit_of(i: int) -> dict[str, Any]:
            if i not in cache:
                cache[i] = self.drop(rig, gear_of(damper, rows[i], names))
            return cache[i]

        def bounce_of(i: int) -> float | None:
            if rig:  # the two-mass rows have no bounce: certify's
                return limit_of(i)["bounceHeight"]
            return None if rows[i]["bounceHeight"] is None else float(rows[i]["bounceHeight"])

        cap = BOUNCE_CAP * self.h
        i = select(rows, bounce_of, cap)
        if i is None:
            raise RuntimeError(f"campaign {campaign}: no landing meets the bounce cap {cap * 1e3:.0f} mm")
        checked = self.drops - before
        limit = limit_of(i)
        if limit["failed"] or limit["snapThrough"] or limit["bottomed"] or (limit["bounceHeight"] or 0.0) > cap:
            raise RuntimeError(f"campaign {campaign}: certify's drop of its best misses the criterion")
        lowest = select(rows, lambda i: None, cap)  # no bounce cap
        assert lowest is not None  # row i meets the cap, so some row meets no cap
        rebound: list[tuple[float, float, float | None]] = []
        if damper == "orifice":
            same = [j for j, r in enumerate(rows) if r["gear.c_q"] == rows[i]["gear.c_q"]]
            rebound = [
                (rows[j]["gear.reboundFactor"], limit_of(j)["inertiaLoadFactor"], limit_of(j)["bounceHeight"])
                for j in sorted(same, key=lambda j: rows[j]["gear.reboundFactor"])
            ]
        return Best(
            damper=damper,
            rig=rig_name(rig),
            campaign=campaign,
            gear=gear_of(damper, rows[i], names),
            landings=len(rows),
            admissible=sum(1 for r in rows if not (r["snapThrough"] or r["bottomed"])),
            checked=checked,
            limit=limit,
            lowest={"gear": gear_of(damper, rows[lowest], names), "limit": limit_of(lowest)},
            rebound=rebound,
            grid={name: sorted({r[f"gear.{name}"] for r in rows}) for name in names},
        )

    def sweep(self, rig: Mapping[str, float], gear: Mapping[str, Any]) -> list[dict[str, Any]]:
        """The drops at SINK_SPEEDS."""
        return [self.drop(rig, gear, v0) for v0 in SINK_SPEEDS]


def rig_name(rig: Mapping[str, float]) -> str:
    return next(name for name, _, r in RIGS if r == rig)


def run(
    session: Session,
    weight: certification.Weight,
    wing_area: float,
    workers: int = 2,
    log: Callable[[str], object] = print,
) -> dict[str, Any]:
    """The study: {"bests": [Best], "undamped": {rig name: its limit drop}, "sweeps": {(rig
    name, "undamped" / "linear" / "orifice"): [drop at each of SINK_SPEEDS]}, "h", "cap", "drops"}."""
    campaigns = run_campaigns(workers, log)
    study = Study(session, weight, wing_area)
    bests: list[Best] = []
    sweeps: dict[tuple[str, str], list[dict[str, Any]]] = {}
    undamped: dict[str, dict[str, Any]] = {}
    for k, (rig_label, _, rig) in enumerate(RIGS):
        undamped[rig_label] = study.drop(rig, {})
        sweeps[rig_label, "undamped"] = study.sweep(rig, {})
        for damper, pair, names in CAMPAIGNS:
            spec, rows = campaigns[pair[k]]
            best = study.best(damper, pair[k], names, spec, rows, rig)
            log(f"damper study: {rig_label}, {damper}: {best.gear}, n = {best.limit['inertiaLoadFactor']:.3f}")
            bests.append(best)
            sweeps[rig_label, damper] = study.sweep(rig, best.gear)
    return {
        "bests": bests,
        "undamped": undamped,
        "sweeps": sweeps,
        "h": study.h,
        "cap": BOUNCE_CAP * study.h,
        "drops": study.drops,
    }
