"""The certification drop tests of FAR/CS 23.723-23.727 for the gear as
configured, through the packaged FMUs (DropTestRig on FourBarLandingGearStroke,
DropTest.ssp) on the compiled master (crates/campaign-engine), at --step
(1e-5 s).

Usage: fourbar certify --aircraft-mass KG --wing-area M2 --limit-load-factor N
                       [--takeoff-mass KG] [--lift L] [--lift-method mechanical|effective-weight]
                       [--unit-mass KG [--takeoff-unit-mass KG]
                        | --x-nose M --x-main M --x-cg M [--takeoff-x-cg M]
                          [--unit main|nose] [--main-units N] [--cg-height M]]
                       [--ssp FILE] [--set component.variable=VALUE ...] [--step S] [--json PATH]

Prints the unit's share, a table and writes JSON (default
target/certification/certification.json in a source checkout, else
certification.json in the current folder). Exit status: 0 pass, 1 fail (the
JSON is written), 2 bad input or a run that could not be made (one line on
stderr, nothing written).
"""

from __future__ import annotations

import argparse
import json
import math
import shlex
import sys
from pathlib import Path
from typing import Any, NoReturn

from ..droptest import certification, ssp, weights
from ..droptest.landing import SSP, SSP_REL, Session
from ..fmus import REPO

PROG = "fourbar certify"
DEFAULT_JSON = REPO / "target" / "certification" / "certification.json" if REPO else Path("certification.json")
POSITIONS = ("x_nose", "x_main", "x_cg")
GONE = (
    "--mass is gone: give the aeroplane's --aircraft-mass KG and --wing-area M2, and the unit's share "
    "with --unit-mass KG or --x-nose M --x-main M --x-cg M (without a share the unit carries the whole aeroplane)"
)


class Parser(argparse.ArgumentParser):
    """argparse, with its errors as one line and exit status 2."""

    def error(self, message: str) -> NoReturn:
        raise certification.InputError(message)


def parse(argv: list[str]) -> argparse.Namespace:
    if any(a == "--mass" or a.startswith("--mass=") for a in argv):
        raise certification.InputError(GONE)
    parser = Parser(prog=PROG, description=__doc__.split("\n\n")[0], allow_abbrev=False)
    parser.add_argument(
        "--aircraft-mass", type=float, required=True, help="the design landing mass of the aeroplane, kg"
    )
    parser.add_argument(
        "--takeoff-mass", type=float, help="the design take-off mass of the aeroplane, kg (default: the landing mass)"
    )
    parser.add_argument("--wing-area", type=float, required=True, help="the aeroplane's wing area, m2")
    parser.add_argument("--limit-load-factor", type=float, required=True, help="the limit inertia load factor n")
    parser.add_argument(
        "--lift",
        type=float,
        default=certification.MAX_LIFT,
        help="wing lift ratio L of the limit drop (default and at most 0.667)",
    )
    parser.add_argument(
        "--lift-method",
        default="mechanical",
        help="mechanical (the rig's lift device, default) or effective-weight (23.725(d): a free drop of We)",
    )
    share = parser.add_argument_group("the unit's share of the weight (default: the whole aeroplane)")
    share.add_argument("--unit-mass", type=float, help="the unit's share at the landing mass, kg")
    share.add_argument(
        "--takeoff-unit-mass",
        type=float,
        help="its share at the take-off mass, kg (default: --unit-mass scaled with the mass)",
    )
    share.add_argument("--x-nose", type=float, help="position of the nose gear along the aeroplane's axis, m")
    share.add_argument("--x-main", type=float, help="position of the main gear, m (same axis)")
    share.add_argument("--x-cg", type=float, help="position of the centre of gravity at the landing mass, m")
    share.add_argument("--takeoff-x-cg", type=float, help="at the take-off mass, m (default: --x-cg)")
    share.add_argument("--unit", default="main", help="main (default) or nose")
    share.add_argument("--main-units", type=int, default=2, help="the main units sharing W_M (default 2)")
    share.add_argument("--cg-height", type=float, help="the centre of gravity above the ground, m (nose unit)")
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="component.variable=VALUE",
        help="a rig or gear parameter, e.g. gear.c_d=1500, gear.forceLaw=paper or rig.wheelMass=1 (repeatable)",
    )
    parser.add_argument(
        "--ssp",
        type=Path,
        help="a drop-test SSP of your own FMUs (a rig/gear pair, e.g. like target/ssp/DropTest.ssp): its FMUs "
        "and bindings instead of target/fmu/ (--set rig.* and gear.* then name its rig's and gear's parameters)",
    )
    parser.add_argument(
        "--step", type=float, default=certification.STEP, help="the communication step, s (default 1e-5)"
    )
    parser.add_argument("--json", type=Path, default=DEFAULT_JSON, help="where to write the JSON")
    args = parser.parse_args(argv)
    certification.check_inputs(args.wing_area, args.limit_load_factor, args.lift, args.lift_method)
    if not (math.isfinite(args.step) and args.step > 0.0):
        raise certification.InputError("--step must be positive")
    args.weights = design_weights(args)
    return args


def _mass(option: str, value: float) -> float:
    if not (math.isfinite(value) and value > 0.0):
        raise certification.InputError(f"{option} must be positive")
    return value


def design_weights(args: argparse.Namespace) -> list[certification.Weight]:
    """[landing Weight, take-off Weight] from the options."""
    landing = _mass("--aircraft-mass", args.aircraft_mass)
    takeoff = landing if args.takeoff_mass is None else _mass("--takeoff-mass", args.takeoff_mass)
    given = [p for p in POSITIONS if getattr(args, p) is not None]
    if args.unit_mass is not None and given:
        raise certification.InputError("give the unit's share either as --unit-mass or by the gear positions, not both")
    if given and len(given) < 3:
        missing = [f"--{p.replace('_', '-')}" for p in POSITIONS if p not in given]
        raise certification.InputError(f"the gear positions need {' and '.join(missing)} too")
    if not given:
        for option, value, default in (
            ("--takeoff-x-cg", args.takeoff_x_cg, None),
            ("--cg-height", args.cg_height, None),
            ("--unit", args.unit, "main"),
            ("--main-units", args.main_units, 2),
        ):
            if value != default:
                raise certification.InputError(f"{option} needs the gear positions --x-nose, --x-main and --x-cg")
    if args.takeoff_unit_mass is not None and args.unit_mass is None:
        raise certification.InputError("--takeoff-unit-mass needs --unit-mass")
    try:
        if args.unit_mass is not None:
            share = weights.given(args.unit_mass, landing)
            if args.takeoff_unit_mass is None:
                takeoff_share = weights.Share(share.fraction, share.basis + ", scaled with the mass")
            else:
                takeoff_share = weights.given(args.takeoff_unit_mass, takeoff, "--takeoff-unit-mass")
        elif given:
            position = dict(unit=args.unit, main_units=args.main_units, cg_height=args.cg_height)
            share = weights.from_positions(args.x_nose, args.x_main, args.x_cg, **position)
            x_cg = args.x_cg if args.takeoff_x_cg is None else args.takeoff_x_cg
            takeoff_share = weights.from_positions(args.x_nose, args.x_main, x_cg, **position)
        else:
            share = takeoff_share = weights.whole()
    except weights.ShareError as e:
        raise certification.InputError(str(e)) from None
    return [
        certification.Weight("landing", landing, share.unit_mass(landing), share.basis),
        certification.Weight("take-off", takeoff, takeoff_share.unit_mass(takeoff), takeoff_share.basis),
    ]


def bindings(system: ssp.DropTestSsp, session: Session) -> tuple[dict[str, float | int | bool], list[str]]:
    """The SSP's parameter bindings as --set would give them, less those the drops set
    themselves: (base, ignored)."""
    base: dict[str, float | int | bool] = {}
    ignored: list[str] = []
    for role, values in (("rig", system.rig_bindings), ("gear", system.gear_bindings)):
        for name, (_, value) in values.items():
            key = f"{role}.{name}"
            if key in certification.OWN:
                ignored.append(key)
                continue
            try:
                base.update([certification.parse_set(f"{key}={value}", session)])
            except certification.InputError as e:
                raise certification.InputError(f"--ssp: the binding {e}".replace("--set ", "")) from None
    return base, ignored


def certify(args: argparse.Namespace, argv: list[str]) -> dict[str, Any]:
    """The run: the JSON's dict, or an InputError / SetupError / ValueError."""
    trace: dict[str, Any] = {"commandLine": " ".join([PROG, shlex.join(argv)]) if argv else PROG, "ssp": None}
    with Session(SSP if args.ssp is None else args.ssp) as session:
        system = session.ssp
        # the SSP's bindings are --set's base where the user gave the SSP (DropTest.ssp's are the FMUs' defaults)
        base, ignored = bindings(system, session) if args.ssp is not None else ({}, [])
        if args.ssp is not None:
            trace["ssp"] = {"file": str(args.ssp), "rig": system.rig, "gear": system.gear, "ignored": ignored}
        sets = dict(certification.parse_set(s, session) for s in args.set)
        result = certification.run(
            session,
            args.weights,
            args.wing_area,
            args.limit_load_factor,
            args.lift,
            sets,
            args.lift_method,
            args.step,
            base=base,
            trace=trace,
        )
    # the FMUs as the SSP names them, not where they were extracted
    shown = SSP_REL if args.ssp is None else str(args.ssp)
    result["fmus"]["rig"]["file"] = f"{shown}:{system.rig_source}"
    result["fmus"]["gear"]["file"] = f"{shown}:{system.gear_source}"
    return result


def main(argv: list[str] | None = None) -> int:
    """`fourbar certify`: argv the arguments after the subcommand (default sys.argv[1:])."""
    argv = sys.argv[1:] if argv is None else argv
    try:
        args = parse(argv)
    except certification.InputError as e:
        print(f"certify: {e}", file=sys.stderr)
        return 2
    try:
        result = certify(args, argv)
    except (FileNotFoundError, ValueError) as e:  # InputError, SspError and SetupError are ValueErrors
        print(f"certify: {e}", file=sys.stderr)
        return 2
    for w in result["weights"]:
        print(
            f"certify: {w['name']} weight: the unit carries {w['unitMass']:.4g} kg of the aeroplane's "
            f"{w['aircraftMass']:.4g} kg ({w['shareBasis']}); W/S = {w['wingLoading']:.1f} Pa, "
            f"h = {w['limitDropHeight']:.4f} m"
        )
    print(certification.table(result))
    members = certification.member_table(result)
    if members:
        print(members)
    try:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(result, indent=2) + "\n")
    except OSError as e:
        print(f"certify: cannot write {args.json}: {e.strerror}", file=sys.stderr)
        return 2
    print(f"certify: wrote {args.json}")
    return 0 if result["verdict"] == "pass" else 1


if __name__ == "__main__":
    sys.exit(main())
