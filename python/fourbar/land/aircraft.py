"""The aircraft of a landing: where its JSBSim file is, its contacts, the copy whose
BOGEY contacts are replaced by one external force and one external moment (the gear
units' totals), the units' static loads and their sizing.

JSBSim's structural frame: inches, x aft, y right, z up. Body axes: x forward, y right,
z down, origin at the centre of gravity (JSBSim's own, read after loading)."""

from __future__ import annotations

import os
import shutil
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import jsbsim

METRE_PER_INCH = 0.0254
METRE_PER_FOOT = 0.3048
NEWTON_PER_POUND = 4.4482216152605
STANDARD_GRAVITY = 9.80665
# The paper's gear carries 40 kg on k_s = 1e5 N/m: the units are sized on it.
PAPER_UNIT_MASS_KG = 40.0
PAPER_K_S = 1.0e5
# The linear damper of the default units for the 40 kg unit (N s/m), scaled like k_s.
PAPER_UNIT_C_D = 1500.0
# The UAV main wheel of the LandingWheel FMU's defaults (inertia kg m2, radius m).
PAPER_WHEEL_INERTIA = 4.0e-3
PAPER_WHEEL_RADIUS = 0.1
FORCE_NAME = "fourbar_gear_force"
MOMENT_NAME = "fourbar_gear_moment"
OWN_AIRCRAFT = Path(__file__).resolve().parent / "aircraft"
DEFAULT_AIRCRAFT = "fourbar_uav"

_UNIT_TO_INCH = {"IN": 1.0, "FT": 12.0, "M": 1.0 / METRE_PER_INCH}


class LandingError(Exception):
    """A bad input: the command prints its message as one line and exits with status 2."""


@dataclass
class Contact:
    name: str
    kind: str
    # Structural frame, inches.
    location: tuple[float, float, float]


@dataclass
class Aircraft:
    name: str
    # The folder holding NAME.xml (and its Engines/, Systems/).
    folder: Path
    contacts: list[Contact] = field(default_factory=list)

    @property
    def file(self) -> Path:
        return self.folder / f"{self.name}.xml"

    @property
    def bogeys(self) -> list[Contact]:
        return [c for c in self.contacts if c.kind == "BOGEY"]

    @property
    def structures(self) -> list[Contact]:
        return [c for c in self.contacts if c.kind != "BOGEY"]


def _location(element: ET.Element) -> tuple[float, float, float]:
    loc = element.find("location")
    if loc is None:
        raise LandingError(f"contact {element.get('name')} has no location")
    scale = _UNIT_TO_INCH.get((loc.get("unit") or "IN").upper())
    if scale is None:
        raise LandingError(f"contact {element.get('name')}: unknown unit {loc.get('unit')}")
    x, y, z = (float((loc.findtext(a) or "0").strip()) * scale for a in ("x", "y", "z"))
    return (x, y, z)


def find(name: str) -> Aircraft:
    """The aircraft NAME (the project's own, then JSBSim's set) or the file at PATH."""
    path = Path(name)
    if path.suffix == ".xml" and path.is_file():
        folder, stem = path.resolve().parent, path.stem
    elif path.is_dir() and (path / f"{path.name}.xml").is_file():
        folder, stem = path.resolve(), path.name
    else:
        folder, stem = Path(), name
        for base in (OWN_AIRCRAFT, Path(jsbsim.get_default_root_dir()) / "aircraft"):
            if (base / name / f"{name}.xml").is_file():
                folder = base / name
                break
        else:
            raise LandingError(
                f"unknown aircraft {name!r}: neither a JSBSim aircraft file nor a name of the "
                f"project's aircraft ({DEFAULT_AIRCRAFT}) or of JSBSim's set (e.g. c172p, J3Cub)"
            )
    try:
        tree = ET.parse(folder / f"{stem}.xml")
    except ET.ParseError as e:
        raise LandingError(f"{folder / (stem + '.xml')}: not a readable XML file: {e}") from None
    root = tree.getroot()
    if root.tag != "fdm_config":
        raise LandingError(f"{folder / (stem + '.xml')} is not a JSBSim aircraft file")
    aircraft = Aircraft(stem, folder)
    for c in root.iter("contact"):
        kind = (c.get("type") or "BOGEY").upper()
        aircraft.contacts.append(Contact(c.get("name") or f"contact{len(aircraft.contacts)}", kind, _location(c)))
    if not aircraft.bogeys:
        raise LandingError(f"aircraft {stem} has no BOGEY contact to put a gear unit at")
    return aircraft


def external_reactions_xml() -> ET.Element:
    """One force at the centre of gravity and one moment, both in body axes: the units' totals."""
    ext = ET.Element("external_reactions")
    force = ET.SubElement(ext, "force", name=FORCE_NAME, frame="BODY")
    # The location is set to JSBSim's centre of gravity after loading.
    loc = ET.SubElement(force, "location", unit="IN")
    direction = ET.SubElement(force, "direction")
    moment = ET.SubElement(ext, "moment", name=MOMENT_NAME, frame="BODY")
    mdir = ET.SubElement(moment, "direction")
    for e, values in ((loc, (0, 0, 0)), (direction, (0, 0, 1)), (mdir, (0, 0, 1))):
        for axis, v in zip(("x", "y", "z"), values):
            ET.SubElement(e, axis).text = str(v)
    return ext


def write_copy(
    aircraft: Aircraft,
    where: Path,
    keep_bogeys: bool = False,
    earth_rotation: bool = True,
    added_weight: tuple[float, tuple[float, float, float]] | None = None,
) -> Path:
    """A copy of the aircraft's folder under `where` (JSBSim's aircraft path) whose file has
    its BOGEY contacts removed (unless keep_bogeys) and the units' external reactions added;
    without earth_rotation a planet element stops the Earth (its Coriolis force on the sink
    speed is the one force of a symmetric landing that is not symmetric). added_weight = (lbs,
    structural location in inches): a point mass there (negative: lighter), which at the
    centre of gravity changes neither it nor the inertias about it."""
    target = where / aircraft.name
    shutil.copytree(aircraft.folder, target, dirs_exist_ok=True)
    tree = ET.parse(aircraft.file)
    root = tree.getroot()
    ground = root.find("ground_reactions")
    if ground is not None and not keep_bogeys:
        for c in list(ground.findall("contact")):
            if (c.get("type") or "BOGEY").upper() == "BOGEY":
                ground.remove(c)
    if not keep_bogeys:
        old = root.find("external_reactions")
        ext = external_reactions_xml()
        if old is not None:
            for child in ext:
                old.append(child)
        else:
            # JSBSim reads the sections in any order; before the FCS like its own files.
            index = list(root).index(ground) + 1 if ground is not None else len(root)
            root.insert(index, ext)
    if added_weight is not None:
        balance = root.find("mass_balance")
        if balance is None:
            raise LandingError(f"aircraft {aircraft.name} has no mass_balance to change the mass of")
        point = ET.SubElement(balance, "pointmass", name="fourbar landing mass")
        ET.SubElement(point, "weight", unit="LBS").text = repr(added_weight[0])
        loc = ET.SubElement(point, "location", unit="IN")
        for axis, v in zip(("x", "y", "z"), added_weight[1]):
            ET.SubElement(loc, axis).text = repr(v)
    if not earth_rotation:
        planet = ET.Element("planet", name="Earth without rotation")
        ET.SubElement(planet, "rotation_rate", unit="RAD/SEC").text = "0"
        metrics = root.find("metrics")
        root.insert(list(root).index(metrics) + 1 if metrics is not None else 0, planet)
    tree.write(target / f"{aircraft.name}.xml", encoding="utf-8", xml_declaration=True)
    return where


def load(aircraft_path: Path, name: str, dt: float) -> jsbsim.FGFDMExec:
    """An FGFDMExec with the aircraft NAME of `aircraft_path` loaded, quiet."""
    # JSBSim's banner goes to stdout unless its debug level is 0 before the first instance
    os.environ.setdefault("JSBSIM_DEBUG", "0")
    fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
    fdm.set_debug_level(0)
    fdm.set_aircraft_path(str(aircraft_path))
    if not fdm.load_model(name):
        raise LandingError(f"JSBSim cannot load aircraft {name}")
    fdm.set_dt(dt)
    # the mass properties (the centre of gravity) are computed by the first run_ic
    fdm["ic/h-agl-ft"] = 1000.0
    if not fdm.run_ic():
        raise LandingError(f"JSBSim cannot initialize aircraft {name}")
    return fdm


def node(fdm: jsbsim.FGFDMExec, name: str) -> jsbsim.FGPropertyNode:
    """JSBSim's property node `name` (for fast reads and writes in the loop)."""
    n = fdm.get_property_manager().get_node(name)
    if n is None:
        raise LandingError(f"JSBSim has no property {name}")
    return n


def body_location(contact: Contact, cg_in: tuple[float, float, float]) -> tuple[float, float, float]:
    """The contact point relative to the centre of gravity in body axes, m."""
    x, y, z = contact.location
    return (
        (cg_in[0] - x) * METRE_PER_INCH,
        (y - cg_in[1]) * METRE_PER_INCH,
        (cg_in[2] - z) * METRE_PER_INCH,
    )


@dataclass
class Layout:
    """The units' places: body locations (m), the ground attitude (rad) where every unit
    touches at zero stroke, and which units are the main gear."""

    names: list[str]
    locations: list[tuple[float, float, float]]
    ground_pitch: float
    main: list[str]
    nose: list[str]
    tail_wheel: bool


def layout(aircraft: Aircraft, cg_in: tuple[float, float, float]) -> Layout:
    names = [c.name for c in aircraft.bogeys]
    locs = [body_location(c, cg_in) for c in aircraft.bogeys]
    front = [i for i, p in enumerate(locs) if p[0] > 0.0]
    rear = [i for i, p in enumerate(locs) if p[0] <= 0.0]
    if not front or not rear:
        raise LandingError(
            f"aircraft {aircraft.name}: its BOGEY contacts must lie both ahead of and behind the "
            "centre of gravity to stand"
        )

    def mean(ix: list[int], k: int) -> float:
        return sum(locs[i][k] for i in ix) / len(ix)

    # -x sin(theta) + z cos(theta) equal for the two groups.
    import math

    ground_pitch = math.atan2(mean(front, 2) - mean(rear, 2), mean(front, 0) - mean(rear, 0))
    tail_wheel = len(front) >= 2 and len(rear) == 1
    main_ix, nose_ix = (front, rear) if tail_wheel else (rear, front)
    return Layout(
        names,
        locs,
        ground_pitch,
        [names[i] for i in main_ix],
        [names[i] for i in nose_ix],
        tail_wheel,
    )


def static_loads(lay: Layout, weight: float, pitch: float) -> dict[str, float]:
    """Each unit's vertical static load (N) for the weight at rest in the attitude `pitch`:
    the moment balance about the centre of gravity on the horizontal distances, the front
    (or rear) group shared by the lateral moment balance of its units (two) or equally."""
    import math

    horizontal = [p[0] * math.cos(pitch) + p[2] * math.sin(pitch) for p in lay.locations]
    front = [i for i, x in enumerate(horizontal) if x > 0.0]
    rear = [i for i, x in enumerate(horizontal) if x <= 0.0]
    xf = sum(horizontal[i] for i in front) / len(front)
    xr = sum(horizontal[i] for i in rear) / len(rear)
    shares = {"front": weight * (-xr) / (xf - xr), "rear": weight * xf / (xf - xr)}
    loads: dict[str, float] = {}
    for group, ix in (("front", front), ("rear", rear)):
        total = shares[group]
        if len(ix) == 2 and lay.locations[ix[0]][1] != lay.locations[ix[1]][1]:
            y0, y1 = lay.locations[ix[0]][1], lay.locations[ix[1]][1]
            loads[lay.names[ix[0]]] = total * (y1 - 0.0) / (y1 - y0)
            loads[lay.names[ix[1]]] = total * (0.0 - y0) / (y1 - y0)
        else:
            for i in ix:
                loads[lay.names[i]] = total / len(ix)
    return loads


def sized_parameters(static_load: float) -> tuple[dict[str, float], dict[str, float]]:
    """The sizing rule: the paper's linkage with k_s and c_d scaled by the unit's static load
    over the paper's 40 kg (so every unit sits at the paper's static stroke under its static load,
    the same fraction of its travel, with the same damping ratio), and a wheel
    geometrically similar to the UAV main wheel with its mass proportional to the load
    (radius as the cube root, inertia as the 5/3 power)."""
    ratio = static_load / (PAPER_UNIT_MASS_KG * STANDARD_GRAVITY)
    gear = {"k_s": PAPER_K_S * ratio, "c_d": PAPER_UNIT_C_D * ratio}
    wheel = {
        "inertia": PAPER_WHEEL_INERTIA * ratio ** (5.0 / 3.0),
        "rollingRadius": PAPER_WHEEL_RADIUS * ratio ** (1.0 / 3.0),
    }
    return gear, wheel
