"""The `fourbar` command: one subcommand per job, each the `main(argv)` of its
module (argv: the arguments after the subcommand's name; returns the exit
status). A subcommand's module is imported only when it runs.

Exit status 2 with one line on stderr for an unknown subcommand, or for one
this build does not have (`land`, python/fourbar/land/, where it is missing)."""

from __future__ import annotations

import argparse
import importlib
import sys
from typing import NoReturn

from . import __version__

PROG = "fourbar"
SUBCOMMANDS = {
    "certify": ("fourbar.certify.cli", "the certification drop tests of FAR/CS 23.723-23.727"),
    "campaign": ("fourbar.campaign.cli", "a landing campaign on Dask through the compiled master"),
    "drop-test": ("fourbar.droptest.cli", "the drop tests of docs/drop-test.md and their figures"),
    "report": ("fourbar.report.cli", "the seed paper's figures and tables from the FMU (docs/validation.md)"),
    "land": ("fourbar.land.cli", "a landing of an airframe on the gear (JSBSim)"),
}


class Parser(argparse.ArgumentParser):
    """argparse with a bad option as one line on stderr and exit status 2."""

    def error(self, message: str) -> NoReturn:
        sys.stderr.write(f"{self.prog}: {message} (try --help)\n")
        sys.exit(2)


def usage() -> str:
    width = max(map(len, SUBCOMMANDS))
    lines = [
        f"usage: {PROG} [--version] SUBCOMMAND [ARGS ...]",
        "",
        "The four-bar landing gear's FMUs: drop tests, certification, landing campaigns.",
        "",
        "subcommands:",
        *(f"  {name:<{width}}  {what}" for name, (_, what) in SUBCOMMANDS.items()),
        "",
        f"`{PROG} SUBCOMMAND --help` lists a subcommand's options.",
    ]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if not argv:
        sys.stderr.write(usage() + "\n")
        return 2
    if argv[0] in ("-h", "--help"):
        print(usage())
        return 0
    if argv[0] == "--version":
        print(f"{PROG} {__version__}")
        return 0
    name, rest = argv[0], argv[1:]
    if name not in SUBCOMMANDS:
        sys.stderr.write(f"{PROG}: unknown subcommand {name!r} (one of {', '.join(SUBCOMMANDS)}; try --help)\n")
        return 2
    module_name = SUBCOMMANDS[name][0]
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as e:
        if e.name is not None and (module_name == e.name or module_name.startswith(e.name + ".")):
            sys.stderr.write(f"{PROG} {name}: not available in this build\n")
            return 2
        sys.stderr.write(f"{PROG} {name}: a package it needs is not installed: {e}\n")
        return 1
    status: int = module.main(rest)
    return status
