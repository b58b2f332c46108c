"""The landing's report page: DIR/report.md with DIR/landing_units.png (each unit's stroke,
vertical, drag and side force) and DIR/landing_airframe.png (load factor, pitch, roll)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .coupling import Landing
from .summary import events


def _num(x: float | None) -> str:
    return "-" if x is None else f"{x:.2f}"


def _plots(landing: Landing, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = landing.trace["time"]
    fig, axes = plt.subplots(4, 1, figsize=(8, 10), sharex=True)
    for n in landing.units:
        tr = landing.trace[n]
        axes[0].plot(t, [1000 * x for x in tr["stroke"]], label=n)
        axes[1].plot(t, tr["verticalForce"], label=n)
        axes[2].plot(t, tr["dragForce"], label=n)
        axes[3].plot(t, tr["sideForce"], label=n)
    for ax, label in zip(axes, ("stroke (mm)", "vertical force (N)", "drag (N)", "side force (N)")):
        ax.set_ylabel(label)
        ax.grid(True)
    axes[0].legend()
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(out / "landing_units.png", dpi=90)
    plt.close(fig)
    a = landing.airframe
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for ax, key, label in zip(
        axes, ("loadFactor", "pitch", "roll"), ("load factor at the c.g.", "pitch (deg)", "roll (deg)")
    ):
        ax.plot(a["time"], a[key])
        ax.set_ylabel(label)
        ax.grid(True)
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(out / "landing_airframe.png", dpi=90)
    plt.close(fig)


def write(landing: Landing, s: dict[str, Any], out: Path) -> Path:
    _plots(landing, out)
    lines = [
        f"# Landing of {landing.aircraft} on the four-bar gear units",
        "",
        f"Condition {landing.condition or 'as given'}: sink speed {landing.sink_speed:.3f} m/s, airspeed "
        f"{landing.airspeed:.2f} m/s, pitch {landing.pitch_deg:.2f} deg, roll {landing.roll_deg:.2f} deg; "
        f"weight {landing.weight:.1f} N; JSBSim step {landing.step:.3g} s to {landing.stop_time} s.",
        "",
        "The strut is taken as rigid fore and aft and sideways: the drag and side forces pass to the "
        "airframe at the contact point.",
        "",
    ]
    for e in events(s):
        lines += [f"**{e}**", ""]
    lines += [
        "| unit | static load (N) | capacity (N) | peak vertical (N) | peak drag (N) | peak side (N) "
        "| max stroke (mm) | spin-up (s) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for u in s["units"]:
        spin = "-" if u["spinUpTime"] is None else f"{u['spinUpTime']:.4f}"
        lines.append(
            f"| {u['name']} | {u['staticLoad']:.1f} | {u['capacity']:.1f} | {u['peakVerticalForce']:.1f} | "
            f"{u['peakDragForce']:.1f} | {u['peakSideForce']:.1f} | {1000 * u['maxStroke']:.1f} | {spin} |"
        )
    lines += [
        "",
        f"Peak load factor at the centre of gravity {_num(s['peakLoadFactor'])}; final pitch "
        f"{_num(s['finalPitch'])} deg.",
        "",
    ]
    drop = s.get("limitDrop")
    if drop:
        from .limit_drop import explanation

        lines += [explanation(drop, landing), ""]
    bogey = s.get("bogeyComparison")
    if bogey:
        lines += [
            "**Against JSBSim's own gear.** The same aircraft and landing on JSBSim's BOGEY contacts fitted "
            "to each unit's static stiffness dF/dx and damping dF/dx' at its static stroke (a linear "
            "spring-damper, JSBSim's friction model, no spin-up), in the same run:",
            "",
            "| unit | static stroke (mm) | spring (N/m) | damping (N s/m) | peak vertical, gear (N) "
            "| peak vertical, BOGEY (N) | max stroke, gear (mm) | max compression, BOGEY (mm) |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for u in bogey["units"]:
            lines.append(
                f"| {u['name']} | {1000 * u['staticStroke']:.2f} | {u['springCoeff']:.0f} | {u['dampingCoeff']:.0f} "
                f"| {u['gearPeakVerticalForce']:.1f} | {u['bogeyPeakVerticalForce']:.1f} "
                f"| {1000 * u['gearMaxStroke']:.1f} | {1000 * u['bogeyMaxCompression']:.1f} |"
            )
        lines += [
            "",
            f"Peak total drag: {bogey['gearPeakTotalDrag']:.1f} N on the units (the wheels' spin-up at mu_max) "
            f"against {bogey['bogeyPeakTotalDrag']:.1f} N on JSBSim's gear (rolling friction: its wheels need no "
            "spin-up). The four-bar unit softens with the stroke (its stiffness falls to zero at the snap-through "
            "peak) and its damper acts through G = dL/dx: the linear fit holds both at their static values.",
            "",
        ]
    lines += [
        "![units](landing_units.png)",
        "",
        "![airframe](landing_airframe.png)",
        "",
    ]
    page = out / "report.md"
    page.write_text("\n".join(lines))
    return page
