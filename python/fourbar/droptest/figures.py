"""The figures of docs/drop-test.md (docs/figures/drop_test_*.png), drawn
from co-simulated landings and, for the static curve, from the stroke-driven
FMU at strokeRate 0."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from .landing import Landing
    from .runs import Summary

TIME = "drop_test_time.png"
LOOPS = "drop_test_loops.png"
HARD = "drop_test_hard.png"
FIGURES = (TIME, LOOPS, HARD)
DAMPER_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple")


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig: Any, path: str | Path) -> str | Path:
    fig.savefig(path, dpi=100, metadata={"Software": None})
    _plt().close(fig)
    return path


def _by_speed(results: Mapping[tuple[float, float], tuple[Landing, Summary]]) -> tuple[list[float], list[float]]:
    speeds = sorted({v0 for v0, _ in results})
    dampers = sorted({c for _, c in results})
    return speeds, dampers


AIRBORNE = "stroke < 0: wheel in the air"


def _shade_airborne(ax: Any, label: bool = True) -> None:
    """Shades the negative strokes of a stroke axis (mm), where the wheel is
    off the ground, and says so."""
    low, high = ax.get_ylim()
    if low < 0.0:
        ax.axhspan(low, 0.0, color="0.93", zorder=0)
        ax.set_ylim(low, high)
        if label:
            ax.text(0.02, 0.03, AIRBORNE, transform=ax.transAxes, fontsize=8.5, color="0.3")


def _damper_label(c_d: float) -> str:
    return "c_d = 0 (no damper)" if c_d == 0 else f"c_d = {c_d:g} N·s/m"


def time_histories(
    results: Mapping[tuple[float, float], tuple[Landing, Summary]], path: str | Path, t_end: float = 0.2
) -> str | Path:
    """Stroke (top) and force (bottom) against time, one column per sink speed."""
    plt = _plt()
    speeds, dampers = _by_speed(results)
    fig, axes = plt.subplots(2, len(speeds), figsize=(4.2 * len(speeds) + 0.6, 6.4), sharex=True, squeeze=False)
    for j, v0 in enumerate(speeds):
        ax_x, ax_f = axes[0, j], axes[1, j]
        for c_d, color in zip(dampers, DAMPER_COLORS):
            landing, s = results[(v0, c_d)]
            keep = landing.t <= t_end
            ax_x.plot(landing.t[keep], landing.stroke[keep] * 1e3, color=color, label=_damper_label(c_d))
            ax_f.plot(landing.t[keep], landing.force[keep], color=color)
            ax_x.plot(s["time_of_max_stroke"], s["max_stroke"] * 1e3, "o", color=color, ms=4)
        ax_x.axhline(0.0, color="0.5", lw=0.8)
        ax_x.set_title(f"sink speed {v0:g} m/s")
        _shade_airborne(ax_x)
        ax_f.set_xlabel("time (s)")
        for ax in (ax_x, ax_f):
            ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel("stroke (mm)")
    axes[1, 0].set_ylabel("gear force (N)")
    axes[0, 0].legend(loc="upper right", fontsize=8)
    fig.suptitle(
        "40 kg drop on the nominal gear, co-simulated (DropTestRig + FourBarLandingGearStroke): "
        "stroke and force against time",
        fontsize=10.5,
    )
    fig.tight_layout()
    return _save(fig, path)


def loops(
    results: Mapping[tuple[float, float], tuple[Landing, Summary]],
    static: tuple[NDArray[np.float64], NDArray[np.float64]],
    path: str | Path,
) -> str | Path:
    """Force against stroke over the first cycle (loading and unloading), over
    the static curve; one panel per sink speed. static = (strokes, forces)."""
    plt = _plt()
    speeds, dampers = _by_speed(results)
    fig, axes = plt.subplots(1, len(speeds), figsize=(4.2 * len(speeds) + 0.6, 4.2), squeeze=False)
    xs, fs = static
    for ax, v0 in zip(axes[0], speeds):
        x_top = max(results[(v0, c)][1]["max_stroke"] for c in dampers) * 1.08
        keep = xs <= x_top
        ax.plot(xs[keep] * 1e3, fs[keep], color="0.3", lw=2.5, alpha=0.45, label="static (strokeRate 0)")
        for c_d, color in zip(dampers, DAMPER_COLORS):
            landing, s = results[(v0, c_d)]
            end = int(np.searchsorted(landing.t, s["end_of_cycle_time"])) + 1
            ax.plot(landing.stroke[:end] * 1e3, landing.force[:end], color=color, lw=1.2, label=_damper_label(c_d))
        ax.set_title(f"sink speed {v0:g} m/s")
        ax.set_xlabel("stroke (mm)")
        ax.set_xlim(left=-1.0)
        ax.set_ylim(bottom=0.0)
        ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel("gear force (N)")
    axes[0, 0].legend(loc="lower right", fontsize=8)
    fig.suptitle(
        "Force against stroke over the first cycle: loading (stroke growing) and unloading, "
        "over the gear's static curve",
        fontsize=10.5,
    )
    fig.tight_layout()
    return _save(fig, path)


def hard(
    hard_results: Mapping[float, tuple[Landing, Summary]], limits: Mapping[str, float], path: str | Path
) -> str | Path:
    """Undamped landings around snap-through and bottoming: force and stroke
    against time."""
    plt = _plt()
    fig, (ax_f, ax_x) = plt.subplots(1, 2, figsize=(12.0, 4.6))
    top = 1.25 * limits["capacity"]
    for (v0, (landing, s)), color in zip(sorted(hard_results.items()), DAMPER_COLORS):
        ax_f.plot(landing.t, landing.force, color=color, lw=1.2, label=f"{v0:g} m/s")
        ax_x.plot(landing.t, landing.stroke * 1e3, color=color, label=f"{v0:g} m/s")
        if s["peak_force"] > top:
            t_peak = landing.t[int(np.argmax(landing.force))]
            ax_f.annotate(
                f"on the stop: {s['peak_force'] / 1e3:.1f} kN",
                (t_peak, top),
                xytext=(8, -14),
                textcoords="offset points",
                color=color,
                fontsize=9,
            )
    ax_f.axhline(limits["capacity"], color="tab:red", ls="--", lw=0.9, label=f"capacity {limits['capacity']:.1f} N")
    ax_x.axhline(
        limits["strokeAtCapacity"] * 1e3,
        color="tab:red",
        ls="--",
        lw=0.9,
        label=f"snap-through {limits['strokeAtCapacity'] * 1e3:.1f} mm",
    )
    ax_x.axhline(
        limits["travel"] * 1e3, color="k", ls=":", lw=0.9, label=f"end of travel {limits['travel'] * 1e3:.1f} mm"
    )
    ax_f.set_ylim(0.0, top)
    ax_f.set_ylabel("gear force (N)")
    ax_f.set_title("gear force (the capacity: the peak of the static curve)", fontsize=10)
    ax_f.legend(loc="center right", fontsize=8)
    ax_x.set_ylabel("stroke (mm)")
    ax_x.set_title("stroke", fontsize=10)
    _shade_airborne(ax_x)
    ax_x.legend(handles=ax_x.get_lines()[-2:], loc="upper left", fontsize=8)
    for ax in (ax_f, ax_x):
        ax.set_xlabel("time (s)")
        ax.grid(alpha=0.3)
    fig.suptitle(
        "Hard landings, 40 kg, c_d = 0: past the peak (snap-through) and onto the stop (bottomed)", fontsize=10.5
    )
    fig.tight_layout()
    return _save(fig, path)
