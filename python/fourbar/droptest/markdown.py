"""docs/drop-test.md: templates/drop-test.md filled with the landings' numbers.

The template holds the prose, with str.format fields; this module computes the
fields and renders the table rows. Every field must be given and every value
used. The prose makes claims about the numbers (the damper raises the
efficiency, the stiff damper's peak is at touchdown, ...): check_claims
verifies each against the numbers, so a change in the FMUs that falsified the
prose fails the script instead of publishing it."""

from __future__ import annotations

import math
import string
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from . import balance
from .figures import HARD, LOOPS, TIME
from .landing import SSP_REL
from .runs import MASS

if TYPE_CHECKING:
    from .landing import Landing
    from .runs import Summary

TEMPLATE = Path(__file__).resolve().parent / "templates" / "drop-test.md"
CRITICAL_C_D = 5196.2  # N.s/m, docs/model.md: critical damping of 40 kg on the unloaded gear


def versions() -> str:
    import fmpy
    import matplotlib

    return f"fmpy {fmpy.__version__}, numpy {np.__version__}, matplotlib {matplotlib.__version__}"


def template_fields(template: str) -> set[str]:
    return {name for _, name, _, _ in string.Formatter().parse(template) if name}


def fill(template: str, values: Mapping[str, Any]) -> str:
    """template.format_map(values), refusing a field without a value and a
    value without a field."""
    names = template_fields(template)
    missing, unused = names - set(values), set(values) - names
    if missing or unused:
        raise KeyError(f"template fields without values {sorted(missing)}, values without fields {sorted(unused)}")
    return template.format_map(values)


def condition(message: str) -> str:
    """'contact begins' out of 'fmi2DoStep: t = 0.1 s: contact begins: the wheel ...'."""
    parts = message.split(": ")
    return parts[2] if len(parts) > 2 else message


def lift_off(s: Summary) -> str:
    return f"{s['lift_off_speed']:.3f}" if s["lifts_off"] else "stays on the ground"


def yes_no(flag: NDArray[np.bool_]) -> str:
    return "yes" if flag.any() else "no"


def landing_rows(results: Mapping[tuple[float, float], tuple[Landing, Summary]]) -> list[str]:
    rows = []
    for (v0, c_d), (_, s) in sorted(results.items()):
        # undamped, the loop's area is rounding of either sign: shown as its size
        net_work = abs(s["net_work"]) if c_d == 0 else s["net_work"]
        rows.append(
            f"| {v0:g} | {c_d:g} | {s['peak_force']:.1f} | {s['peak_load_factor']:.2f} | "
            f"{s['max_stroke'] * 1e3:.3f} | {s['time_of_max_stroke'] * 1e3:.1f} | "
            f"{s['absorbed_energy']:.2f} | {s['efficiency']:.3f} | {net_work:.2f} | "
            f"{s['damperDissipation']:.2f} | {lift_off(s)} |"
        )
    return rows


def balance_rows(rows: Iterable[Mapping[str, Any]]) -> list[str]:
    return [
        f"| {r['sink_speed']:g} | {r['balance'] * 1e3:.3f} | {r['cosim'] * 1e3:.3f} | {r['error']:+.2e} | "
        f"{r['absorbed']:.3f} | {r['required']:.3f} | {r['spring_energy']:.3f} | {r['lift_off_speed']:.4f} |"
        for r in rows
    ]


def convergence_rows(rows: Iterable[Mapping[str, Any]]) -> list[str]:
    out = []
    for r in rows:
        ratio = f"{r['ratio']:.3f}" if "ratio" in r else ""
        out.append(f"| {r['step'] * 1e3:g} | {r['max_stroke'] * 1e3:.4f} | {r['error']:.3e} | {ratio} |")
    return out


def hard_rows(hard: Mapping[float, tuple[Landing, Summary]]) -> list[str]:
    rows = []
    for v0, (landing, s) in sorted(hard.items()):
        beyond = s["max_stroke"] - landing.limits["travel"]
        said = ", ".join(condition(m) for (i, _, m) in landing.events() if i == "gear")
        rows.append(
            f"| {v0:g} | {s['max_stroke'] * 1e3:.3f} | {yes_no(landing.flags['snapThrough'])} | "
            f"{yes_no(landing.flags['bottomed'])} | {f'{beyond * 1e3:.3f}' if beyond > 0 else '-'} | "
            f"{s['peak_force']:.0f} | {said} |"
        )
    return rows


def stop_rows(stop: tuple[float, Iterable[Mapping[str, Any]]], period: float) -> list[str]:
    _, rows = stop
    return [
        f"| {r['step'] * 1e3:g} | {period / r['step']:.0f} | {r['overshoot'] * 1e3:.3f} | {r['error']:+.2%} | "
        f"{r['peak_force']:.0f} |"
        for r in rows
    ]


def _claim(ok: bool, text: str) -> None:
    if not ok:
        raise AssertionError(f"docs/drop-test.md would claim what the numbers do not show: {text}")


def check_claims(r: Mapping[str, Any]) -> None:
    """Every statement of the template's prose that depends on the numbers."""
    results, dampers, speeds = r["landings"], r["dampers"], r["sink_speeds"]
    _claim(len(dampers) == 3 and dampers[0] == 0.0, "three dampers, the first c_d = 0")
    none, mid, stiff = dampers
    summary = {k: s for k, (_, s) in results.items()}
    eff0 = [summary[(v, none)]["efficiency"] for v in speeds]
    _claim(all(e > 0.5 for e in eff0), "the undamped gear fills more than a linear spring")
    _claim(all(a < b for a, b in zip(eff0, eff0[1:])), "the undamped efficiency grows with the sink speed")
    for v in speeds:
        s0, s1, s2 = summary[(v, none)], summary[(v, mid)], summary[(v, stiff)]
        _claim(s1["efficiency"] > s0["efficiency"], f"{mid:g} N.s/m raises the efficiency at {v:g} m/s")
        _claim(s1["peak_force"] < s0["peak_force"], f"{mid:g} N.s/m lowers the peak force at {v:g} m/s")
        _claim(s0["max_stroke"] > s1["max_stroke"] > s2["max_stroke"], f"dampers shorten the stroke at {v:g} m/s")
        _claim(s0["lifts_off"] and s1["lifts_off"], f"c_d = 0 and {mid:g} lift off at {v:g} m/s")
        _claim(
            s0["lift_off_speed"] > s1["lift_off_speed"] > (s2["lift_off_speed"] or 0.0),
            f"dampers cut the lift-off speed at {v:g} m/s",
        )
    v_top = max(speeds)
    eff2 = [summary[(v, stiff)]["efficiency"] for v in speeds]
    _claim(all(a > b for a, b in zip(eff2, eff2[1:])), f"the efficiency of {stiff:g} N.s/m falls with the sink speed")
    _claim(
        summary[(v_top, stiff)]["efficiency"] < summary[(v_top, mid)]["efficiency"],
        f"at {v_top:g} m/s {stiff:g} N.s/m is less efficient than {mid:g}",
    )
    landing, s = results[(v_top, stiff)]
    _claim(landing.t[int(np.argmax(landing.force))] <= 1e-3, "the stiff damper's peak force is at touchdown")
    _claim(abs(s["peak_force"] / r["spike_force"] - 1) < 0.01, "the touchdown spike is c_d G0^2 v0")
    for v0, (landing, _) in r["hard"].items():
        _claim(landing.flags["snapThrough"].any() == (v0 > 4.4869), f"snapThrough at {v0:g} m/s")
        _claim(landing.flags["bottomed"].any() == (v0 > 7.3085), f"bottomed at {v0:g} m/s")
        said = [condition(m) for (i, _, m) in landing.events() if i == "gear"]
        for flag, name in (("contact", "contact"), ("snapThrough", "snap-through"), ("bottomed", "bottomed")):
            expected = [f"{name} begins", f"{name} ends"] if landing.flags[flag].any() else []
            _claim([c for c in said if c.startswith(name)] == expected, f"one message per episode at {v0:g} m/s")
    steps = [row["step"] for row in r["stop"][1]]
    _claim(1e-4 in steps and 1e-5 in steps, "the stop table has 1e-4 and 1e-5 s")
    _claim(abs(r["convergence"][0] - 0.07062) < 5e-6, "the nominal balance is the 70.62 mm of docs/model.md")
    convergence = r["convergence"][1]
    _claim(all(1.9 < row["ratio"] < 2.1 for row in convergence if "ratio" in row), "halving the step halves the error")


def fields(r: Mapping[str, Any]) -> dict[str, Any]:
    check_claims(r)
    results, dampers, speeds = r["landings"], r["dampers"], r["sink_speeds"]
    none, mid, stiff = dampers
    summary = {k: s for k, (_, s) in results.items()}
    stop_expected, stop = r["stop"]
    by_step = {row["step"]: row for row in stop}
    period = 2 * math.pi * math.sqrt(MASS / 1e7)
    limits = next(iter(r["hard"].values()))[0].limits
    v_top = max(speeds)

    def span(c_d: float, key: str = "efficiency") -> tuple[float, float]:
        values = [summary[(v, c_d)][key] for v in speeds]
        return min(values), max(values)

    cuts = [100 * (1 - summary[(v, mid)]["peak_force"] / summary[(v, none)]["peak_force"]) for v in speeds]
    all_messages = [m for landing, _ in list(results.values()) + list(r["hard"].values()) for m in landing.events()]
    return {
        "command": r["command"],
        "versions": versions(),
        "fmu_dir": SSP_REL,
        "step_s": r["step_size"],
        "stop_time": r["stop_time"],
        "steps": r["steps"],
        "n_events": len(all_messages),
        "landing_rows": "\n".join(landing_rows(results)),
        "absorbed_vs_required": max(abs(s["absorbed_energy"] / s["required_energy"] - 1) for s in summary.values()),
        "undamped_loop": max(abs(summary[(v, none)]["net_work"]) for v in speeds),
        "eff_undamped_low": span(none)[0],
        "eff_undamped_high": span(none)[1],
        "mid_damper": mid,
        "eff_mid_low": span(mid)[0],
        "eff_mid_high": span(mid)[1],
        "peak_cut_low": min(cuts),
        "peak_cut_high": max(cuts),
        "stiff_damper": stiff,
        "stiff_share": stiff / CRITICAL_C_D,
        "spike_force": r["spike_force"],
        "spike_speed": v_top,
        "eff_stiff_first": summary[(min(speeds), stiff)]["efficiency"],
        "eff_stiff_last": summary[(v_top, stiff)]["efficiency"],
        "speed_first": min(speeds),
        "lift_speed": v_top,
        "lift_undamped": summary[(v_top, none)]["lift_off_speed"],
        "lift_mid": summary[(v_top, mid)]["lift_off_speed"],
        "lift_stiff": lift_off(summary[(v_top, stiff)]),
        "balance_rows": "\n".join(balance_rows(r["balance"])),
        "x_nominal_mm": r["convergence"][0] * 1e3,
        "convergence_rows": "\n".join(convergence_rows(r["convergence"][1])),
        "peak_mm": limits["strokeAtCapacity"] * 1e3,
        "capacity": limits["capacity"],
        "travel_mm": limits["travel"] * 1e3,
        "hard_rows": "\n".join(hard_rows(r["hard"])),
        "stop_period_ms": period * 1e3,
        "overshoot_mm": stop_expected * 1e3,
        "stop_rows": "\n".join(stop_rows(r["stop"], period)),
        "stop_error_1e4": abs(by_step[1e-4]["error"]),
        "stop_error_1e5": abs(by_step[1e-5]["error"]),
        "fig_time": TIME,
        "fig_loops": LOOPS,
        "fig_hard": HARD,
    }


def spike_force(c_d: float, sink_speed: float, gear: balance.Gear | None = None) -> float:
    """The damper's force at touchdown, c_d G0^2 v0, with G0 = dL/dx = h0 / (3 L0)
    at the unloaded state (exact law)."""
    gear = gear or balance.Gear()
    g0 = gear.h0 / (3 * gear.L0)
    return c_d * g0 * g0 * sink_speed


def render(r: Mapping[str, Any], template_path: Path = TEMPLATE) -> str:
    return fill(template_path.read_text(), fields(r))
