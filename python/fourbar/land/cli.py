"""fourbar land: lands a JSBSim aircraft whose BOGEY contacts are four-bar gear units
(FourBarLandingGearStroke + LandingWheel FMUs) and writes DIR/history.parquet,
DIR/summary.json and the report page DIR/report.md with its plots.

Usage: fourbar land [--aircraft NAME|PATH] [--condition level|tail-down|one-wheel|rest]
                    [--sink-speed M/S] [--airspeed M/S] [--pitch DEG] [--roll DEG] [--mass KG]
                    [--set UNIT.gear.NAME=VALUE] [--set UNIT.wheel.NAME=VALUE] ...
                    [--stop-time S] [--step S] [--out DIR] [--no-report]

Exit status: 0 landed (a crash, snap-through or bottoming is said and written too),
2 bad input (one line on stderr)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .aircraft import DEFAULT_AIRCRAFT, LandingError


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        raise LandingError(message)


def _parser() -> argparse.ArgumentParser:
    from .coupling import CONDITIONS

    p = _Parser(prog="fourbar land", description=(__doc__ or "").split("\n\n")[0], allow_abbrev=False)
    p.add_argument(
        "--aircraft", default=DEFAULT_AIRCRAFT, help="a JSBSim aircraft name or file (default: the project's UAV)"
    )
    p.add_argument("--condition", choices=CONDITIONS, help="23.479-23.485 landing condition, or rest (default level)")
    p.add_argument("--sink-speed", type=float, help="m/s (default 4.4 (W/S)^1/4 ft/s, 23.473(d))")
    p.add_argument("--airspeed", type=float, help="m/s (default: lift equal to the weight)")
    p.add_argument("--pitch", type=float, help="deg at touchdown")
    p.add_argument("--roll", type=float, help="deg at touchdown")
    p.add_argument(
        "--mass", type=float, help="kg, the all-up mass (default the aircraft file's; the units stay sized for it)"
    )
    p.add_argument("--set", action="append", default=[], metavar="UNIT.gear|wheel.NAME=VALUE")
    p.add_argument("--stop-time", type=float, default=None, help="s (default 0.5; rest 5)")
    p.add_argument("--step", type=float, help="s (default: the step rule, docs/landing.md)")
    p.add_argument("--out", type=Path, default=Path("landing"), help="output folder (default ./landing)")
    p.add_argument(
        "--no-report",
        action="store_true",
        help="only history.parquet and summary.json (no page, no limit-drop or BOGEY comparison)",
    )
    return p


def _overrides(items: list[str]) -> dict[str, dict[tuple[str, str], float]]:
    out: dict[str, dict[tuple[str, str], float]] = {}
    for item in items:
        name, eq, value = item.partition("=")
        parts = name.split(".")
        if not eq or len(parts) != 3 or parts[1] not in ("gear", "wheel") or not parts[0] or not parts[2]:
            raise LandingError(f"--set {item}: expected UNIT.gear.NAME=VALUE or UNIT.wheel.NAME=VALUE")
        try:
            v = float(value)
        except ValueError:
            raise LandingError(f"--set {item}: {value!r} is not a number") from None
        out.setdefault(parts[0], {})[(parts[1], parts[2])] = v
    return out


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    try:
        from . import coupling, summary

        args = _parser().parse_args(argv)
        explicit = [a for a in ("sink_speed", "airspeed", "pitch", "roll") if getattr(args, a) is not None]
        condition = args.condition or ("level" if not explicit else None)
        stop = args.stop_time if args.stop_time is not None else (5.0 if condition == "rest" else 0.5)
        for name, v in (("--stop-time", stop), ("--step", args.step)):
            if v is not None and not v > 0.0:
                raise LandingError(f"{name} must be positive")
        if args.sink_speed is not None and args.sink_speed < 0.0:
            raise LandingError("--sink-speed must not be negative")
        setup = coupling.Setup(
            condition=condition,
            sink_speed=args.sink_speed,
            airspeed=args.airspeed,
            pitch_deg=args.pitch,
            roll_deg=args.roll,
            stop_time=stop,
            step=args.step,
            overrides=_overrides(args.set),
            mass=args.mass,
        )
        landing = coupling.land(args.aircraft, setup)
        extra: dict[str, object] = {}
        if not args.no_report:
            from . import bogey, limit_drop

            if condition == "level":
                extra["limitDrop"] = limit_drop.compare(landing)
            extra["bogeyComparison"] = bogey.compare(landing)
        s = summary.write(landing, args.out, extra)
        if not args.no_report:
            from . import report

            report.write(landing, s, args.out)
    except LandingError as e:
        print(f"fourbar land: {e}", file=sys.stderr)
        return 2
    for line in summary.events(s):
        print(f"fourbar land: {line}")
    for u in s["units"]:
        print(
            f"{u['name']:>12}: peak vertical {u['peakVerticalForce']:8.1f} N, drag {u['peakDragForce']:8.1f} N, "
            f"side {u['peakSideForce']:7.1f} N, max stroke {1000 * u['maxStroke']:6.1f} mm"
        )
    print(f"wrote {args.out / 'summary.json'} and {args.out / 'history.parquet'}")
    return 0
