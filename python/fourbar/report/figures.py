"""The figures of docs/validation.md (docs/figures/*.png) and the compact
figure packaged into the FMU's documentation folder, all drawn from FMU
equilibria (geometric parts dashed and labelled)."""

from __future__ import annotations

import io
import math
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray
from PIL import Image

from .fmu import Outputs, Session
from .geometry import KS_FACTORS, LAWS, MASS, NOMINAL, SCALES, W40, deg, joints, model_params, rad, theta3
from .tables import FIT_BETAS_DEG, PRINTED_TABLE3, configuration


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig: Any, path: str | Path) -> str | Path:
    fig.savefig(path, dpi=110, metadata={"Software": None})
    _plt().close(fig)
    return path


def _zigzag(
    p: NDArray[np.float64], q: NDArray[np.float64], turns: int = 7, width: float = 0.012
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    d = q - p
    n = np.array([-d[1], d[0]]) / np.linalg.norm(d)
    t = np.linspace(0.0, 1.0, 2 * turns + 3)
    off = np.zeros_like(t)
    off[2:-2] = width * np.where(np.arange(len(t) - 4) % 2 == 0, 1.0, -1.0)
    pts = p[None, :] + t[:, None] * d[None, :] + off[:, None] * n[None, :]
    return pts[:, 0], pts[:, 1]


def fig1_linkage(session: Session, path: str | Path) -> tuple[str | Path, list[dict[str, float]]]:
    """The linkage at beta0, 120, 135, peak (FMU) and 150 deg (geometric)."""
    plt = _plt()
    g1, g2 = session.gear(law=1), session.gear(law=2)
    p = g1.geometry
    cases: list[tuple[str, Outputs | None, Outputs | None]] = [("unloaded", g1.unloaded, g2.unloaded)]
    for b in (120.0, 135.0):
        cases.append(("loaded", g1.at_beta(rad(b)), g2.at_beta(rad(b))))
    cases.append(("snap-through", g1.peak, g2.peak))
    cases.append(("150 geometric", None, None))
    fig, axes = plt.subplots(1, len(cases), figsize=(16, 6.4), sharey=True)
    checks = []
    for ax, (label, o1, o2) in zip(axes, cases):
        if o1 is None or o2 is None:  # the geometric case has neither
            alpha = math.pi - rad(150.0)
            j, style = joints(alpha, p["a"], p["b"]), "--"
            title = "geometric: $\\beta$ = 150.00°\nbeyond the snap-through:\nno static load reaches it"
        else:
            j, c = configuration(g1, o1)
            checks.append(c)
            checks.append(configuration(g2, o2)[1])
            alpha, style = o1["alpha"], "-"
            title = (
                f"{label}: $\\beta$ = {deg(o1['beta']):.2f}°\n"
                f"W = {o1['verticalLoad']:.1f} N (exact)\nW = {o2['verticalLoad']:.1f} N (eq. 8)"
            )
        shift = -j["F"]  # drawn with the wheel pin F on the ground line y = 0
        P = {k: v + shift for k, v in j.items()}
        ax.axhline(0.0, color="0.6", lw=1, label="ground (wheel pin F at y = 0)")
        ax.plot(*zip(P["D"], P["E"]), style, color="tab:blue", lw=4, label="link DE (a)")
        ax.plot(*zip(P["B"], P["F"]), style, color="tab:green", lw=4, label="link BF (a)")
        ax.plot(*zip(P["C"], P["B"]), style, color="tab:orange", lw=3, label="link BC (b)")
        ax.plot(*zip(P["D"], P["A"]), style, color="tab:purple", lw=3, label="link AD (b)")
        ax.plot(*_zigzag(P["D"], P["B"]), color="tab:red", lw=1.3, label="spring DB (L)")
        ax.plot(*P["E"], "s", color="k", ms=9, label="mass pin E")
        ax.plot(*P["F"], "o", color="k", mfc="white", ms=9, mew=2, label="wheel pin F")
        for k, v in P.items():
            ax.annotate(k, v, textcoords="offset points", xytext=(6, 4), fontsize=10)
        ax.plot([P["E"][0]] * 2, [0.0, P["E"][1]], ":", color="0.3", lw=1, label="mechanism height X_m = |EF|")
        ax.set_title(title, fontsize=10)
        ax.set_aspect("equal")
        ax.set_xlim(-0.25, 0.25)
        ax.set_xticks([-0.2, -0.1, 0.0, 0.1, 0.2])
        ax.set_xlabel("x (m)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("y (m)")
    axes[0].set_ylim(-0.05, 0.62)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=5, fontsize=9, frameon=False)
    fig.suptitle(
        "Nominal gear (a = 0.2 m, b = 0.3 m, L0 = 0.24 m, k_s = 1e5 N/m): configurations "
        "from the FMU's alpha output (solid) and at 150° from eq. 1-6 (dashed)",
        fontsize=11,
    )
    # equal-aspect panels: tight_layout misplaces the figure legend, so fixed margins
    fig.subplots_adjust(left=0.05, right=0.99, top=0.80, bottom=0.22, wspace=0.08)
    return _save(fig, path), checks


def fig2_angles(session: Session, path: str | Path) -> tuple[str | Path, list[dict[str, float]]]:
    """alpha and beta against theta3, beta 120-160 deg."""
    plt = _plt()
    g = session.gear(law=2)
    p = g.geometry
    outs = [g.at_beta(rad(b)) for b in FIT_BETAS_DEG] + [g.peak]
    checks = [configuration(g, o)[1] for o in outs]
    b_peak = deg(g.peak["beta"])
    be_in = np.linspace(120.0, b_peak, 200)
    be_out = np.linspace(b_peak, 160.0, 100)
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    for ax, name in zip(axes, ("alpha", "beta")):
        th = [deg(o["theta3"]) for o in outs]
        y = [deg(o[name]) for o in outs]
        for be, style, lab in (
            (be_in, "-", "eq. 5 closed form, reachable"),
            (be_out, "--", "eq. 5 closed form: geometric, beyond snap-through"),
        ):
            al = np.pi - np.radians(be)
            t3 = [deg(theta3(a_, p["a"], p["b"])) for a_ in al]
            ax.plot(t3, np.degrees(al) if name == "alpha" else be, style, color="0.4", lw=1.5, label=lab)
        ax.plot(th[:-1], y[:-1], "o", color="tab:blue", ms=5, label="FMU equilibria (β = 120°, 121°, …, 141°)")
        ax.plot(th[-1], y[-1], "*", color="tab:red", ms=14, label=f"FMU snap-through (β = {b_peak:.2f}°, W = capacity)")
        t3_peak = deg(g.peak["theta3"])
        left = deg(theta3(math.pi - rad(160.0), p["a"], p["b"])) - 1.0
        ax.axvspan(left, t3_peak, color="tab:red", alpha=0.07, label="unreachable: beyond snap-through")
        ax.set_xlim(left, deg(theta3(math.pi - rad(120.0), p["a"], p["b"])) + 1.0)
        ax.set_xlabel("spring inclination $\\theta_3$ (deg)")
        ax.set_ylabel(f"$\\{name}$ (deg)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=9)
    axes[0].set_title("(a) $\\alpha$ against $\\theta_3$")
    axes[1].set_title("(b) $\\beta$ against $\\theta_3$")
    fig.suptitle("Link angles of the nominal gear over β = 120°–160° (the paper's Figure 6)", fontsize=11)
    fig.tight_layout()
    return _save(fig, path), checks


def fig3_load_deflection(session: Session, path: str | Path) -> str | Path:
    """W against x for Models 1-5, both laws, capacities marked."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(11, 6.5))
    colors = plt.cm.viridis(np.linspace(0.0, 0.85, len(SCALES)))
    for i, (s, c) in enumerate(zip(SCALES, colors), start=1):
        for law, style in ((1, "-"), (2, "--")):
            g = session.gear(model_params(s), law=law)
            sw = g.sweep()
            ax.plot(
                sw["deflection"] * 1e3,
                sw["verticalLoad"],
                style,
                color=c,
                lw=1.8,
                label=f"Model {i} (s = {s:g}), {LAWS[law]}",
            )
            ax.plot(g.peak["deflection"] * 1e3, g.capacity, "x" if law == 1 else "+", color=c, ms=10, mew=2)
    ax.plot([], [], "kx", ms=10, mew=2, label="capacity (snap-through), exact")
    ax.plot([], [], "k+", ms=10, mew=2, label="capacity (snap-through), eq. 8")
    ax.axhline(W40, color="tab:red", lw=1.2, label=f"40 kg: W = {W40:.1f} N")
    ax.set_xlabel("deflection x from the unloaded state (mm)")
    ax.set_ylabel("vertical load W (N)")
    ax.set_title(
        "Load against deflection, Models 1-5 (a = 0.2·s m, b = 0.3·s m, L0 = 0.24·s m, "
        "k_s = 1e5 N/m), through the FMU (the paper's Figure 7)",
        fontsize=10,
    )
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2, loc="upper left")
    fig.tight_layout()
    return _save(fig, path)


def fig4_ks(session: Session, path: str | Path) -> tuple[str | Path, Any]:
    """W against x for k_s = 0.6-1.4 k_s0, Model 1; k_s tuned between steps."""
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(13, 6), sharey=True)
    colors = plt.cm.plasma(np.linspace(0.0, 0.85, len(KS_FACTORS)))
    caps = {}
    for ax, law in zip(axes, LAWS):
        g = session.gear(model_params(0.5), law=law)
        for f, c in zip(KS_FACTORS, colors):
            g.set_k_s(f * NOMINAL["k_s"])
            sw = g.sweep()
            caps[(law, f)] = (g.capacity, g.unloaded["stiffness"])
            ax.plot(
                sw["deflection"] * 1e3,
                sw["verticalLoad"],
                color=c,
                lw=1.8,
                label=f"k_s = {f:g} k_s0 = {f * NOMINAL['k_s']:.0f} N/m",
            )
            ax.plot(g.peak["deflection"] * 1e3, g.capacity, "x", color=c, ms=10, mew=2)
        g.set_k_s(NOMINAL["k_s"])
        ax.plot([], [], "kx", ms=10, mew=2, label="capacity (snap-through)")
        ax.axhline(W40, color="tab:red", lw=1.2, label=f"40 kg: W = {W40:.1f} N")
        ax.set_title(f"({'ab'[law - 1]}) {LAWS[law]}")
        ax.set_xlabel("deflection x from the unloaded state (mm)")
        ax.set_xlim(left=0)
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=9, loc="upper left")
    axes[0].set_ylabel("vertical load W (N)")
    fig.suptitle(
        "Load against deflection of Model 1 (a = 0.1 m, b = 0.15 m, L0 = 0.12 m) for "
        "k_s = 0.6-1.4 k_s0, k_s tuned between steps of one FMU instance (the paper's Figure 8)",
        fontsize=11,
    )
    fig.tight_layout()
    return _save(fig, path), caps


def fig5_stiffness(session: Session, path: str | Path, fitted_slope: float) -> str | Path:
    """Tangent stiffness against deflection, nominal gear, both laws."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(11, 6.5))
    # Both laws snap through at the same deflection with zero stiffness: the exact law's
    # marker is a larger ring around the eq. 8 cross, and neither is clipped by the axis.
    peak_marker = {1: dict(marker="o", ms=14, mfc="none", mew=2), 2: dict(marker="x", ms=9, mew=2)}
    for law, color in ((1, "tab:blue"), (2, "tab:orange")):
        g = session.gear(law=law)
        sw = g.sweep(241)
        ax.plot(
            sw["deflection"] * 1e3, sw["stiffness"], color=color, lw=2, label=f"tangent stiffness dW/dx, {LAWS[law]}"
        )
        o = g.solve(0.0, mass=MASS)
        ax.plot(
            o["deflection"] * 1e3,
            o["stiffness"],
            "o",
            color=color,
            ms=8,
            label=f"40 kg equilibrium, {LAWS[law]}: {o['stiffness']:.0f} N/m",
        )
        ax.plot(
            g.peak["deflection"] * 1e3,
            g.peak["stiffness"],
            ls="none",
            color=color,
            clip_on=False,
            zorder=4 - law,
            label=f"snap-through, {LAWS[law]}: capacity {g.capacity:.1f} N",
            **peak_marker[law],
        )
    ax.axhline(
        PRINTED_TABLE3[3][0], color="0.3", ls=":", lw=1.5, label=f"paper's Table 3 slope {PRINTED_TABLE3[3][0]} N/m"
    )
    ax.axhline(
        fitted_slope,
        color="0.3",
        ls="-.",
        lw=1.2,
        label=f"our Table 3 slope, eq. 8 fit 120°-141°: {fitted_slope:.1f} N/m",
    )
    ax.set_xlabel("deflection x from the unloaded state (mm)")
    ax.set_ylabel("tangent stiffness $k_t$ = dW/dx (N/m)")
    ax.set_title("Softening of the nominal gear: stiffness output of the FMU from no load to the capacity", fontsize=10)
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


# The figure of the FMU's own documentation page (documentation/load_deflection.png):
# the packaging (build.rs) takes it from docs/figures. Drawn for a page about
# 800 px wide, with text of 12.5 px and more (9 pt at 100 dpi). The binary takes
# most of the .fmu's 300 kB budget, so the image is stored with a 48-colour
# palette (about 20 kB instead of 80 kB), which these flat colours survive.
FMU_FIGURE = "fmu_load_deflection.png"
FMU_FIGURE_DPI = 100
FMU_FIGURE_COLOURS = 48


def fmu_figure(session: Session, path: str | Path) -> str | Path:
    """Load and tangent stiffness against deflection of the nominal gear
    (the FMU's defaults), both laws, with the 40 kg point and the capacity."""
    plt = _plt()
    with plt.rc_context({"font.size": 10, "legend.fontsize": 9, "axes.titlesize": 10.5}):
        fig, (ax_w, ax_k) = plt.subplots(1, 2, figsize=(8.0, 3.9))
        for law, color, style in ((1, "tab:blue", "-"), (2, "tab:orange", "--")):
            g = session.gear(law=law)
            sw = g.sweep(161)
            at40 = g.solve(0.0, mass=MASS)
            x = sw["deflection"] * 1e3
            name = "forceLaw = 1, exact" if law == 1 else "forceLaw = 2, paper eq. 8"
            ax_w.plot(x, sw["verticalLoad"], style, color=color, lw=2, label=name)
            ax_w.plot(g.peak["deflection"] * 1e3, g.capacity, "x", color=color, ms=9, mew=2)
            ax_w.annotate(
                f"capacity {g.capacity:.1f} N",
                (g.peak["deflection"] * 1e3, g.capacity),
                textcoords="offset points",
                xytext=(-8, 7),
                ha="right",
                color=color,
            )
            ax_k.plot(x, sw["stiffness"] / 1e3, style, color=color, lw=2, label=name)
            for ax, y in ((ax_w, at40["verticalLoad"]), (ax_k, at40["stiffness"] / 1e3)):
                ax.plot(at40["deflection"] * 1e3, y, "o", color=color, ms=6)
        ax_w.axhline(W40, color="tab:red", lw=1, label=f"40 kg: W = {W40:.1f} N")
        ax_w.plot([], [], "kx", ms=9, mew=2, label="capacity (snap-through)")
        ax_w.set_title("(a) load against deflection")
        ax_w.set_ylabel("verticalLoad W (N)")
        ax_w.set_ylim(0, 1.15 * session.gear(law=1).capacity)
        ax_w.legend(loc="lower right")
        ax_k.plot([], [], "ko", ms=6, label="40 kg equilibrium")
        ax_k.set_title("(b) tangent stiffness dW/dx")
        ax_k.set_ylabel("stiffness (kN/m)")
        ax_k.set_ylim(bottom=0)
        ax_k.legend(loc="upper right")
        for ax in (ax_w, ax_k):
            ax.set_xlabel("deflection x (mm)")
            ax.set_xlim(left=0)
            ax.grid(alpha=0.3)
        fig.suptitle(
            "Nominal gear: a = 0.2 m, b = 0.3 m, L0 = 0.24 m, k_s = 1e5 N/m (outputs of this FMU)", fontsize=10.5
        )
        fig.tight_layout()
        png = io.BytesIO()
        fig.savefig(png, format="png", dpi=FMU_FIGURE_DPI)
    plt.close(fig)
    with Image.open(png) as im:
        small = im.convert("RGB").quantize(
            colors=FMU_FIGURE_COLOURS, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE
        )
    small.save(path, optimize=True)
    return path


FIGURES = ("fig1_linkage.png", "fig2_angles.png", "fig3_load_deflection.png", "fig4_ks.png", "fig5_stiffness.png")
