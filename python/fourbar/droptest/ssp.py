"""A drop-test SSP of the user's own FMUs: its rig/gear pair, their FMU files
and its parameter bindings, for scripts/certify --ssp.

The pair is found by its connections, whatever the components are named: the
rig's stroke and strokeRate feed the gear's stroke and strokeRate, and the
gear's force feeds the rig's gearForce (as target/ssp/DropTest.ssp and
DropTestTwoMass.ssp connect them)."""

from __future__ import annotations

import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any


class SspError(ValueError):
    """An SSP certify cannot use: its message is the one line the user reads."""


@dataclass
class DropTestSsp:
    """The rig and gear components: their names, FMU files (extracted) and bindings
    (parameter name -> (type, value text))."""

    rig: str
    gear: str
    rig_fmu: Path
    gear_fmu: Path
    rig_bindings: dict[str, tuple[str, str]]
    gear_bindings: dict[str, tuple[str, str]]
    rig_source: str  # the FMU's path in the archive
    gear_source: str


def _bindings(component: Any) -> dict[str, tuple[str, str]]:
    out = {}
    for binding in component.parameterBindings or []:
        for parameter_set in binding.parameterValues or []:
            for p in parameter_set.parameters:
                out[p.name] = (p.type, p.value)
    return out


def read(path: str | Path, folder: str | Path) -> DropTestSsp:
    """The SSP at path, its FMUs extracted into folder."""
    from fmpy.ssp.ssd import read_ssd

    path = Path(path)
    if not path.is_file():
        raise SspError(f"--ssp {path}: no such file")
    try:
        ssd = read_ssd(str(path), validate=False)
    except Exception as e:  # fmpy raises whatever its XML reader or zipfile raises
        raise SspError(f"--ssp {path}: not an SSP file fmpy can read ({e.__class__.__name__}: {e})") from None
    system = ssd.system
    components = {e.name: e for e in system.elements if getattr(e, "source", None)}
    links = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in system.connections}
    pairs = [
        (rig, gear)
        for rig in components
        for gear in components
        if rig != gear
        and {
            (rig, "stroke", gear, "stroke"),
            (rig, "strokeRate", gear, "strokeRate"),
            (gear, "force", rig, "gearForce"),
        }
        <= links
    ]
    if len(pairs) != 1:
        raise SspError(
            f"--ssp {path}: {'no' if not pairs else 'more than one'} rig/gear pair: expected one component whose "
            "stroke and strokeRate feed another's stroke and strokeRate and whose gearForce takes its force"
        )
    rig, gear = pairs[0]
    folder = Path(folder)
    fmus = {}
    with zipfile.ZipFile(path) as archive:
        names = set(archive.namelist())
        for name in (rig, gear):
            source = components[name].source
            if source not in names:
                raise SspError(f"--ssp {path}: {name}'s FMU {source} is not in the archive")
            target = folder / name / Path(source).name
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(archive.read(source))
            fmus[name] = target
    return DropTestSsp(
        rig,
        gear,
        fmus[rig],
        fmus[gear],
        _bindings(components[rig]),
        _bindings(components[gear]),
        components[rig].source,
        components[gear].source,
    )
