"""The FMI 3.0 FMUs (target/fmu/fmi3/<Model>.fmu, `cargo run --release`) in
fmpy and the Modelica Association's fmusim.

The oracle is each FMU's FMI 2.0 twin (target/fmu/<Model>.fmu) run by the same
importer through the same inputs: every recorded output must be equal bit for
bit, Co-Simulation and Model Exchange, through an overload of the load-driven
gear. fmusim 0.8.0 fails FMI 3.0 Model Exchange on every FMU (see
../shared/tools/README.md), so it validates and runs Co-Simulation only.
"""

import csv
import os
import subprocess
import zipfile
from ctypes import byref, c_int, c_size_t, c_uint
from xml.etree import ElementTree

import fmpy
import fmpy.validation
import numpy as np
import pytest
from conftest import REPO
from fmi_tools import FMUSIM, require_tool

FMU_DIR = REPO / os.environ.get("FMU_DIR", "target/fmu")
MODELS = ["FourBarLandingGear", "FourBarLandingGearStroke", "DropTestRig", "LandingWheel"]
GEAR = "FourBarLandingGear"


def fmu3(model):
    path = FMU_DIR / "fmi3" / f"{model}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} not found: run `cargo run --release` first", pytrace=False)
    return path


def load_ramp():
    """mass 40 kg, load from 0 to 8000 N over 1 s: W = m g + load passes the
    nominal gear's capacity (about 3581 N) near t = 0.4 s."""
    t = np.linspace(0.0, 1.0, 101)
    signals = np.zeros(len(t), dtype=[("time", np.float64), ("mass", np.float64), ("load", np.float64)])
    signals["time"], signals["mass"], signals["load"] = t, 40.0, 8000.0 * t
    return signals


@pytest.mark.parametrize("model", MODELS)
def test_fmpy_validates_the_fmi3_fmu(model):
    problems = fmpy.validation.validate_fmu(str(fmu3(model)))
    assert problems == [], problems


@pytest.mark.parametrize("model", MODELS)
def test_the_fmi3_fmu_has_the_fmi3_interface_and_binary(model):
    md = fmpy.read_model_description(str(fmu3(model)))
    assert md.fmiVersion == "3.0"
    assert md.coSimulation.modelIdentifier == model
    assert not md.coSimulation.hasEventMode
    # fmpy 0.3 reads FMI 3.0's providesDirectionalDerivatives under its FMI 2.0 name (and so
    # misses it): read the flags from the XML.
    with zipfile.ZipFile(fmu3(model)) as z:
        cs = ElementTree.fromstring(z.read("modelDescription.xml")).find("CoSimulation")
    assert cs.get("providesAdjointDerivatives") == cs.get("providesDirectionalDerivatives") == "true"
    assert cs.get("maxOutputDerivativeOrder") == "1"
    names = {v.name for v in md.modelVariables}
    fmi2_names = {v.name for v in fmpy.read_model_description(str(FMU_DIR / f"{model}.fmu")).modelVariables}
    assert fmi2_names <= names, "the FMI 2.0 variable names"


def api_dependencies(fmu, vr):
    """fmi3GetNumberOfVariableDependencies and fmi3GetVariableDependencies of `vr`
    (fmpy 0.3's own wrapper of the first passes the type c_size_t, not a value)."""
    n = c_size_t()
    fmu.fmi3GetNumberOfVariableDependencies(fmu.component, vr, byref(n))  # raises unless fmi3OK
    dependent, knowns = (c_size_t * n.value)(), (c_uint * n.value)()
    known_elements, kinds = (c_size_t * n.value)(), (c_int * n.value)()  # fmpy types the kind as C int
    fmu.fmi3GetVariableDependencies(fmu.component, vr, dependent, knowns, known_elements, kinds, n.value)
    assert list(dependent) == list(known_elements) == [0] * n.value, "every variable is a scalar"
    return [(k, kind) for k, kind in zip(knowns, kinds)]


# fmi3DependencyKind, as fmi3FunctionTypes.h numbers them.
KINDS = {"constant": 1, "fixed": 2, "tunable": 3, "discrete": 4, "dependent": 5}


@pytest.mark.parametrize("model", MODELS)
def test_the_variable_dependencies_through_the_api_are_the_model_structures(model, tmp_path):
    """fmi3GetVariableDependencies answers what fmpy reads from ModelStructure: the
    InitialUnknowns in Initialization Mode, then the Outputs, the state derivatives
    and the event indicators."""
    md = fmpy.read_model_description(str(fmu3(model)))
    fmu = fmpy.fmi3.FMU3Slave(
        guid=md.guid,
        unzipDirectory=fmpy.extract(str(fmu3(model)), str(tmp_path)),
        modelIdentifier=model,
        instanceName="dependencies",
    )
    fmu.instantiate()

    states = [d.variable.derivative for d in md.derivatives]

    def every_known(initializing):
        """The standard's default where an unknown declares no dependencies."""
        known = [
            v
            for v in md.modelVariables
            if v.causality in ("independent", "input")
            or v in states
            or (initializing and v.causality == "parameter" and v.variability != "constant")
        ]
        return sorted((v.valueReference, KINDS["dependent"]) for v in known)

    def declared(unknown, initializing=False):
        if unknown.dependencies is None:
            return every_known(initializing)
        kinds = unknown.dependenciesKind or ["dependent"] * len(unknown.dependencies)
        return [(v.valueReference, KINDS[k]) for v, k in zip(unknown.dependencies, kinds)]

    try:
        fmu.enterInitializationMode()
        for unknown in md.initialUnknowns:
            vr = unknown.variable.valueReference
            assert api_dependencies(fmu, vr) == declared(unknown, initializing=True), unknown.variable.name
        fmu.exitInitializationMode()
        later = md.outputs + md.derivatives + md.eventIndicators
        assert later, "the model declares unknowns"
        for unknown in later:
            assert api_dependencies(fmu, unknown.variable.valueReference) == declared(unknown), unknown.variable.name
        fmu.terminate()
        parameter = next(v for v in md.modelVariables if v.causality == "parameter")
        with pytest.raises(fmpy.fmi1.FMICallException, match="status 3"):
            fmu.fmi3GetNumberOfVariableDependencies(fmu.component, parameter.valueReference, byref(c_size_t()))
    finally:
        fmu.freeInstance()


@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_fmpy_simulates_the_load_gear_through_an_overload_as_its_fmi2_twin(fmi_type):
    kwargs = dict(
        start_time=0.0,
        stop_time=1.0,
        output_interval=0.01,
        input=load_ramp(),
        fmi_type=fmi_type,
        output=["verticalLoad", "deflection", "height", "alpha", "springForce", "stiffness", "loadRatio", "overloaded"],
    )
    if fmi_type == "ModelExchange":
        kwargs.update(solver="Euler", step_size=0.01)
    three = fmpy.simulate_fmu(str(fmu3(GEAR)), **kwargs)
    two = fmpy.simulate_fmu(str(FMU_DIR / f"{GEAR}.fmu"), **kwargs)
    assert len(three) == len(two) > 90
    assert three["overloaded"].any() and not three["overloaded"].all(), "the ramp crosses the capacity"
    assert np.all(np.isfinite(three["deflection"]))
    for name in two.dtype.names:
        assert np.array_equal(three[name], two[name]), f"{fmi_type} {name}: FMI 3.0 differs from FMI 2.0"


@pytest.mark.parametrize("model", ["FourBarLandingGearStroke", "DropTestRig", "LandingWheel"])
def test_fmpy_simulates_the_other_fmi3_fmus_as_their_fmi2_twins(model):
    kwargs = dict(start_time=0.0, stop_time=0.1, output_interval=1e-3, fmi_type="CoSimulation")
    three = fmpy.simulate_fmu(str(fmu3(model)), **kwargs)
    two = fmpy.simulate_fmu(str(FMU_DIR / f"{model}.fmu"), **kwargs)
    assert len(three) == len(two) > 90
    for name in two.dtype.names:
        assert np.array_equal(three[name], two[name]), f"{model} {name}"


@pytest.mark.parametrize("model", MODELS)
def test_fmusim_validates_the_fmi3_fmu(model):
    fmusim = require_tool(FMUSIM)
    proc = subprocess.run([fmusim, "validate", str(fmu3(model))], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_fmusim_co_simulates_the_load_gear_through_an_overload(tmp_path):
    fmusim = require_tool(FMUSIM)
    signals = load_ramp()
    inputs = tmp_path / "in.csv"
    with inputs.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", "mass", "load"])
        w.writerows((repr(float(t)), repr(float(m)), repr(float(x))) for t, m, x in signals)
    out = tmp_path / "out.csv"
    proc = subprocess.run(
        [
            fmusim,
            "simulate",
            "--interface-type",
            "cs",
            "--stop-time",
            "1",
            "--output-interval",
            "0.01",
            "--input-file",
            str(inputs),
            "--output-file",
            str(out),
            str(fmu3(GEAR)),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    rows = list(csv.DictReader(out.open()))
    assert len(rows) > 90, rows[:3]
    over = [r["overloaded"].strip().lower() in ("1", "true") for r in rows]
    assert any(over) and not all(over), "the ramp crosses the capacity"
    assert all(np.isfinite(float(r["deflection"])) for r in rows)


def test_the_fmi3_cross_check_packages_validate_and_the_fmu_meets_the_reference(reference_bin, tmp_path):
    """`cross-check` on the FMI 3.0 FMU: fmus/3.0/{cs,me}/x86_64-linux/... as fmpy's
    cross-check validates a vendor's folders; in Model Exchange (the outputs follow the
    input at once) fmpy's result equals _ref.csv (the model core's, not the FMU's) to 1e-9."""
    from fmpy.cross_check.validate_vendor_repo import validate_test_fmu
    from fmpy.util import read_csv, read_ref_opt_file

    proc = subprocess.run(
        [reference_bin, "cross-check", "--out", str(tmp_path), str(fmu3(GEAR))],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    folders = sorted(p.parent for p in tmp_path.glob(f"fmus/*/*/*/*/*/{GEAR}/{GEAR}.fmu"))
    assert [f.relative_to(tmp_path).parts[:4] for f in folders] == [
        ("fmus", "3.0", "cs", "x86_64-linux"),
        ("fmus", "3.0", "me", "x86_64-linux"),
    ]
    for folder in folders:
        assert validate_test_fmu(str(folder)) == [], folder
        assert "fmi3OK" in (folder / "ReadMe.md").read_text()
    me = folders[1]
    opt = read_ref_opt_file(str(me / f"{GEAR}_ref.opt"))
    ref = read_csv(me / f"{GEAR}_ref.csv")
    result = fmpy.simulate_fmu(
        # CVode locates the two state events (Euler would find them a step late).
        str(me / f"{GEAR}.fmu"),
        fmi_type="ModelExchange",
        start_time=opt["StartTime"],
        stop_time=opt["StopTime"],
        step_size=opt["StepSize"],
        relative_tolerance=opt["RelTol"],
        input=read_csv(me / f"{GEAR}_in.csv"),
        output=list(ref.dtype.names[1:]),
    )
    for row in ref:
        hits = np.nonzero(np.isclose(result["time"], row["time"], rtol=0, atol=1e-12))[0]
        assert hits.size, row["time"]
        got = result[hits[-1]]
        for name in ref.dtype.names[1:]:
            e = float(row[name])
            assert abs(float(got[name]) - e) <= 1e-9 * max(abs(e), 1.0), (row["time"], name, got[name], e)


def land(version, step=1e-4, stop=0.3, gear_params=None):
    """The drop test (DropTestRig on FourBarLandingGearStroke, 40 kg at 2 m/s, no lift)
    through fmpy's FMU{2,3}Slave, Gauss-Seidel with the rig first as
    tests/python/oracle/cosim.py: every sample of both FMUs' outputs. gear_params:
    the gear's Reals, and damperLaw (an Enumeration: fmi3SetInt64, fmi2SetInteger)."""
    from fmpy.fmi2 import FMU2Slave
    from fmpy.fmi3 import FMU3Slave

    folder = FMU_DIR / "fmi3" if version == 3 else FMU_DIR
    slaves = {}
    for name, model in (("rig", "DropTestRig"), ("gear", "FourBarLandingGearStroke")):
        path = str(folder / f"{model}.fmu")
        md = fmpy.read_model_description(path)
        vr = {v.name: v.valueReference for v in md.modelVariables}
        unzipped = fmpy.extract(path)
        if version == 3:
            s = FMU3Slave(guid=md.instantiationToken, unzipDirectory=unzipped, modelIdentifier=model, instanceName=name)
            s.instantiate()
            set_, get, set_enum = s.setFloat64, s.getFloat64, s.setInt64
        else:
            s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=model, instanceName=name)
            s.instantiate()
            s.setupExperiment(startTime=0.0)
            set_, get, set_enum = s.setReal, s.getReal, s.setInteger
        s.enterInitializationMode()
        if name == "rig":
            set_([vr["mass"], vr["sinkSpeed"], vr["liftFactor"]], [40.0, 2.0, 0.0])
        else:
            for k, v in (gear_params or {}).items():
                (set_enum if k == "damperLaw" else set_)([vr[k]], [v])
        s.exitInitializationMode()
        slaves[name] = (s, vr, set_, get)
    (rig, rvr, rset, rget), (gear, gvr, gset, gget) = slaves["rig"], slaves["gear"]
    rig_out = [rvr[n] for n in ("stroke", "strokeRate", "loadFactor", "energy")]
    gear_out = [gvr[n] for n in ("force", "stiffness", "damping", "alpha", "springForce")]
    rows = []
    force = 0.0
    n = round(stop / step)
    for k in range(n):
        t = k * step
        rset([rvr["gearForce"]], [force])
        rig.doStep(t, step)
        r = rget(rig_out)
        gset([gvr["stroke"], gvr["strokeRate"]], r[:2])
        gear.doStep(t, step)
        g = gget(gear_out)
        force = g[0]
        rows.append(r + g)
    for s, *_ in slaves.values():
        s.terminate()
        s.freeInstance()
    return np.array(rows)


def test_the_landing_with_both_fmi3_fmus_equals_the_fmi2_landing():
    two, three = land(2), land(3)
    assert two.shape == three.shape == (3000, 9)
    assert two[:, 0].max() > 0.05, "the gear strokes (about 70 mm at 2 m/s)"
    assert np.array_equal(two, three), np.argwhere(two != three)[:5]


def test_the_orifice_landing_with_both_fmi3_fmus_equals_the_fmi2_landing():
    """damperLaw = 2 set with fmi3SetInt64 (an FMI 3.0 Enumeration), c_q and a stiffer
    rebound: the same samples as FMI 2.0's, and not the linear damper's."""
    gear = {"damperLaw": 2, "c_q": 1500.0, "reboundFactor": 4.0}
    two, three = land(2, gear_params=gear), land(3, gear_params=gear)
    assert np.array_equal(two, three), np.argwhere(two != three)[:5]
    linear = land(2, gear_params={"c_d": 1500.0, "reboundFactor": 4.0})
    assert two[:, 0].max() < 0.05 and not np.array_equal(two, linear), "the orifice damps the drop"
