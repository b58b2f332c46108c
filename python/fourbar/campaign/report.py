"""DIR/report.md and its figures from a campaign's results table.

- the exceedance curve of the inertia load factor n: the share of landings
  whose n is above each value;
- the maximum stroke against the sink speed;
- where two design parameters vary (the gear's first, else any two), a
  pass/fail map over them;
- with limits, how many landings exceed each;
- the table of the worst landings (largest n) and of the failed ones with
  their reasons.

Every table header and axis names its unit (fourbar.campaign.columns, and the
modelDescription for parameters)."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from . import columns, step_rule

if TYPE_CHECKING:
    import pyarrow as pa

    from .landing_spec import LandingSpec
    from .spec import Spec


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _fmt(x: object) -> str:
    if x is None:
        return "-"
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    if isinstance(x, float):
        if np.isnan(x):
            return "-"
        return f"{x:.4g}"
    if isinstance(x, list):
        return ", ".join(x) if x else "none"
    return str(x)


def _cell(x: object) -> str:
    return _fmt(x).replace("|", "/")


def design_pair(spec: Spec) -> list[str] | None:
    varied = list(spec.vary)
    gear = [k for k in varied if not k.startswith("rig.")]
    pair = gear[:2] if len(gear) >= 2 else varied[:2]
    return pair if len(pair) == 2 else None


def _engineering_axis(axis: Any) -> None:
    """Ticks of a parameter's axis: at most 6, in engineering notation
    (60 k, 100 k; the unit is in the axis label), so that the labels of a
    wide range never run together."""
    from matplotlib.ticker import EngFormatter, MaxNLocator

    axis.set_major_locator(MaxNLocator(nbins=6, steps=[1, 2, 2.5, 5, 10]))
    axis.set_major_formatter(EngFormatter(sep=" "))


def _table(header: Sequence[str], rows: Iterable[Iterable[object]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in rows]
    return lines


def _facts(facts: Mapping[str, Any]) -> list[str]:
    """The run's wall time and batches, where this call ran any."""
    if not facts.get("batches_run"):
        return []
    return [
        f"Wall time **{facts['wall_time']:.1f} s** on {facts['workers']} workers, "
        f"{facts['compute_time']:.1f} s of it from sending the FMUs to the last batch back (the rest: "
        f"starting the cluster, merging) ({facts['batches_run']} of {facts['batches']} batches run in "
        "this call).",
        "",
    ]


def write_landings(
    spec: LandingSpec, table: pa.Table, facts: Mapping[str, Any], out_dir: str | Path, command: str | None = None
) -> None:
    """DIR/report.md of a JSBSim landing campaign: what ran, per unit the largest of each
    peak over the landings, how many crashed, snapped through, bottomed or left the range,
    and the failed landings with their reasons."""
    from .landing_spec import unit_of
    from .worker import LANDING_FLAGS, UNIT_FIGURES

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows = table.to_pylist()
    ok = [r for r in rows if r["status"] == "ok"]
    lines = [f"# Campaign `{spec.name}`", ""]
    if command:
        lines += [f"Command: `{command}`", ""]
    step = f"{spec.step} s" if spec.step else "fourbar land's step rule"
    lines += [
        f"JSBSim landings of `{spec.aircraft}` (`fourbar land`'s, docs/landing.md), condition "
        f"{' / '.join(spec.conditions)}, {len(rows)} landings ({spec.sampler} sampler, seed {spec.seed}), "
        f"0 to {spec.stop_time} s at {step}; {len(ok)} ok, {len(rows) - len(ok)} failed.",
        "",
        *_facts(facts),
    ]

    def named(k: str) -> str:
        u = unit_of(spec, k)
        return f"`{k}`" + (f" ({u})" if u else "")

    if spec.fixed:
        lines += ["Fixed: " + ", ".join(f"{named(k)} = {v:g}" for k, v in spec.fixed.items()) + ".", ""]
    varied = [f"{named(k)} {kind} {v}" for k, (kind, v) in spec.vary.items() if k != "condition"]
    if varied:
        lines += ["Varied: " + ", ".join(varied) + ".", ""]
    figures = [k for k in UNIT_FIGURES if columns.LANDING_UNITS.get(k)]
    header = ["unit"] + [f"{k} ({columns.LANDING_UNITS[k]})" for k in figures]

    def largest(n: str, k: str) -> object:
        xs = [r[f"{n}.{k}"] for r in ok if r[f"{n}.{k}"] is not None]
        return max(xs) if xs else None

    lines += ["Per unit, the largest over the landings that ran:", ""]
    lines += _table(header, [[n] + [largest(n, k) for k in figures] for n in spec.units])
    lines += [""]
    lines += [", ".join(f"`{k}`: {sum(1 for r in ok if r[k])}" for k in LANDING_FLAGS) + " landings.", ""]
    failed = [r for r in rows if r["status"] != "ok"]
    if failed:
        lines += ["Failed landings:", ""]
        lines += _table(["sample", "message"], [[r["sample"], r["message"]] for r in failed])
        lines += [""]
    (out / "report.md").write_text("\n".join(lines))


def write(
    spec: Spec, table: pa.Table, facts: Mapping[str, Any], out_dir: str | Path, command: str | None = None
) -> None:
    out = Path(out_dir)
    figs = out / "figures"
    figs.mkdir(parents=True, exist_ok=True)
    plt = _plt()
    variables = spec.variables
    label = lambda name: columns.label(name, variables)  # noqa: E731
    rows = table.to_pylist()
    d = {k: table.column(k).to_numpy(zero_copy_only=False) for k in table.column_names}
    ok = d["status"] == "ok"
    n_ok = int(ok.sum())
    lines = [f"# Campaign `{spec.name}`", ""]
    if command:
        lines += [f"Command: `{command}`", ""]
    lines += [
        f"System `{spec.system.name}`, {len(ok)} landings ({spec.sampler} sampler, seed {spec.seed}), "
        f"0 to {spec.stop_time} s at {spec.step} s; {n_ok} ok, {len(ok) - n_ok} failed.",
        "",
    ]
    lines += _facts(facts)
    bound = [
        (k, v["bound"]) for k, v in variables.items() if "bound" in v and k not in spec.fixed and k not in spec.vary
    ]

    def head_unit(k: str) -> str:
        u = columns.unit(k, variables)
        return f" ({u})" if u else ""

    def prose_unit(k: str) -> str:
        u = columns.unit(k, variables)
        return f" {u}" if u and u != "1" else ""

    def value(k: str, v: object) -> str:
        return f"`{k}` = {_fmt(v) if not isinstance(v, float) else f'{v:g}'}{prose_unit(k)}"

    if bound:
        lines += ["Bound in the SSP: " + ", ".join(value(k, v) for k, v in bound) + ".", ""]
    if spec.fixed:
        lines += ["Fixed: " + ", ".join(value(k, v) for k, v in spec.fixed.items()) + ".", ""]

    def varied(k: str, kind: str, v: Sequence[float]) -> str:
        return f"`{k}` {kind} {v}{prose_unit(k)}"

    lines += ["Varied: " + ", ".join(varied(k, kind, v) for k, (kind, v) in spec.vary.items()) + ".", ""]
    omega_h = d[columns.OMEGA_H].astype(float)
    if np.isfinite(omega_h).any():
        coarse = int(d[columns.COARSE_STEP].sum())
        worst = float(np.nanmax(omega_h))
        lines += [
            f"Step rule (omega h <= {step_rule.OMEGA_H_MAX}, `{columns.OMEGA_H}` in the rows): largest omega h "
            f"{worst:.3g}; "
            + (
                f"**{coarse} landings ran with a step coarser than the rule allows** (`{columns.COARSE_STEP}`, "
                "`--allow-coarse-step`): their figures are not to be trusted."
                if coarse
                else "every landing within it."
            ),
            "",
        ]
    if spec.limits:
        p = d["pass"]
        lines += [
            "Limits: "
            + ", ".join(
                f"`{k}` <= {v}{prose_unit(k)}" if v is not False else f"no `{k}`" for k, v in spec.limits.items()
            )
            + f". **{int(p.sum())} of {len(p)} landings pass** ({100 * p.mean():.1f} %).",
            "",
        ]
        over = {k: 0 for k in spec.limits}
        for r in rows:
            for k in r["failedLimits"] or ():
                over[k] += 1
        lines += ["## Landings over each limit", ""]
        lines += _table(
            ["limit", "largest allowed", "landings over it"],
            [[f"`{k}`{head_unit(k)}", "false" if v is False else f"{v:g}", over[k]] for k, v in spec.limits.items()],
        )
        lines += ["", "A landing may exceed several."]
        if n_ok < len(ok):
            lines[-1] += f" The {len(ok) - n_ok} failed landings (nothing computed) are not counted."
        lines.append("")

    n = d["inertiaLoadFactor"][ok].astype(float)
    if n_ok:
        fig, ax = plt.subplots(figsize=(6, 4))
        s = np.sort(n)
        share = 1.0 - np.arange(1, len(s) + 1) / len(s)
        ax.step(s, np.maximum(share, 0.5 / len(s)), where="post")
        ax.set_yscale("log")
        ax.set_xlabel(f"inertia load factor n, {label('inertiaLoadFactor')}")
        ax.set_ylabel("share of landings above n (1)")
        if "inertiaLoadFactor" in spec.limits:
            ax.axvline(spec.limits["inertiaLoadFactor"], color="r", ls="--", label="limit")
            ax.legend()
        ax.grid(True, which="both", alpha=0.3)
        fig.tight_layout()
        fig.savefig(figs / "exceedance.png", dpi=100)
        plt.close(fig)
        q = np.quantile(n, [0.5, 0.9, 0.99])
        lines += [
            "## Exceedance of the inertia load factor",
            "",
            f"n (1): median {q[0]:.3f}, 90 % {q[1]:.3f}, 99 % {q[2]:.3f}, largest {n.max():.3f}.",
            "",
            "![exceedance](figures/exceedance.png)",
            "",
        ]

    sink = "rig.sinkSpeed"
    if sink in d and n_ok:
        fig, ax = plt.subplots(figsize=(6, 4))
        x, y = d[sink][ok].astype(float), d["maxStroke"][ok].astype(float) * 1e3
        if spec.limits:
            pas = d["pass"][ok]
            ax.scatter(x[pas], y[pas], s=6, c="tab:green", label="pass")
            ax.scatter(x[~pas], y[~pas], s=6, c="tab:red", label="fail")
            ax.legend()
        else:
            ax.scatter(x, y, s=6)
        if "maxStroke" in spec.limits:
            ax.axhline(spec.limits["maxStroke"] * 1e3, color="r", ls="--")
        ax.set_xlabel(f"sink speed, {label(sink)}")
        ax.set_ylabel("max stroke, maxStroke (mm)")
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(figs / "stroke_vs_sink.png", dpi=100)
        plt.close(fig)
        lines += ["## Maximum stroke against sink speed", "", "![stroke](figures/stroke_vs_sink.png)", ""]

    pair = design_pair(spec)
    if pair and spec.limits and n_ok:
        a, b = pair
        fig, ax = plt.subplots(figsize=(6, 4.5))
        pas = d["pass"]
        # share passing per design point (several landings per point in a sweep)
        keys = np.stack([d[a].astype(float), d[b].astype(float)], axis=1)
        uniq, inv = np.unique(keys, axis=0, return_inverse=True)
        inv = inv.reshape(-1)
        share = np.bincount(inv, weights=pas.astype(float)) / np.bincount(inv)
        sc = ax.scatter(uniq[:, 0], uniq[:, 1], c=share, cmap="RdYlGn", vmin=0, vmax=1, s=40 if len(uniq) < 400 else 8)
        fig.colorbar(sc, label="share of landings passing (1)")
        ax.set_xlabel(label(a))
        ax.set_ylabel(label(b))
        _engineering_axis(ax.xaxis)
        _engineering_axis(ax.yaxis)
        fig.tight_layout()
        fig.savefig(figs / "pass_map.png", dpi=100)
        plt.close(fig)
        lines += [
            f"## Pass/fail over `{a}` and `{b}`",
            "",
            f"{len(uniq)} points of (`{a}`, `{b}`); colour: the share of the landings there that pass.",
            "",
            "![pass map](figures/pass_map.png)",
            "",
        ]

    lines += ["## Worst landings", ""]
    params = list(spec.vary)
    if n_ok:
        cols = [*params, "maxStroke", "peakForce", "inertiaLoadFactor", "snapThrough", "bottomed"]
        if spec.limits:
            cols += ["pass", "failedLimits"]
        order = np.argsort(-np.where(ok, d["inertiaLoadFactor"].astype(float), -np.inf), kind="stable")
        lines += _table(
            ["sample", *map(label, cols)], [[rows[i]["sample"], *(rows[i][c] for c in cols)] for i in order[:10]]
        )
        lines.append("")
    else:
        lines += [f"None: every one of the {len(ok)} landings failed (their reasons below).", ""]
    failed = np.nonzero(~ok)[0]
    if len(failed):
        lines += [f"## Failed landings ({len(failed)})", ""]
        shown = failed[:10]
        lines += _table(
            ["sample", *map(label, params), "message"],
            [[rows[i]["sample"], *(rows[i][c] for c in params), rows[i]["message"]] for i in shown],
        )
        if len(failed) > len(shown):
            lines += ["", f"The first {len(shown)} of {len(failed)}: every row's message is in results.parquet."]
        lines.append("")
    (out / "report.md").write_text("\n".join(lines))
