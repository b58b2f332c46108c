"""The FMI Cross-Check packages (`scripts/cross-check`, which runs
`fourbar-landing-gear cross-check`), checked the way the cross-check checks a
vendor's submission, with fmpy's own functions:

- `fmpy.cross_check.validate_vendor_repo.validate_test_fmu` accepts every
  folder (layout, file sizes, modelDescription, `_ref.opt`, CSV names);
- fmpy simulates each folder's FMU with its `_in.csv` and `_ref.opt`, and
  `fmpy.cross_check.validate_result` finds the result within the reference's
  band; beyond that loose band, the result equals `_ref.csv` to 1e-9 at the
  reference's time points;
- the FMU Compliance Checker (rule 9.1.2) runs each folder with its `_in.csv`
  without an error, and its result agrees with the reference too;
- controls: the same checks reject a perturbed reference, a late result and
  malformed files.

`_ref.csv` comes from the model core (the Rust crate), not from the FMU, so
these tests compare the packaged FMU against it. The packages are written into
a temporary folder by the release binary.
"""

import os
import re
import shutil
import subprocess
import tomllib
from pathlib import Path

import fmpy
import numpy as np
import pytest
from conftest import REPO, RTOL
from fmpy.cross_check import validate_result
from fmpy.cross_check.validate_vendor_repo import validate_repo, validate_test_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.util import read_csv, read_ref_opt_file

# fmpy's validate_result imports scipy.ndimage.filters, a namespace that SciPy deprecates.
pytestmark = pytest.mark.filterwarnings("ignore:Please import .* from the `scipy.ndimage` namespace")

MODEL = "FourBarLandingGear"
DIST_FMU = REPO / "target" / "dist" / f"{MODEL}.fmu"
FILES = {f"{MODEL}.fmu", f"{MODEL}_in.csv", f"{MODEL}_ref.csv", f"{MODEL}_ref.opt", "ReadMe.md"}
INTERFACES = {"cs": "CoSimulation", "me": "ModelExchange"}
README_TITLES = {"cs": "Co-Simulation", "me": "Model Exchange"}


def exporting_tool():
    """(name, version) of the exporting tool: this package, from Cargo.toml."""
    cargo = tomllib.loads((REPO / "Cargo.toml").read_text())
    return cargo["package"]["name"], cargo["workspace"]["package"]["version"]


class Packages:
    """The cross-check tree written for one FMU."""

    def __init__(self, fmu, root):
        self.fmu = fmu
        self.root = root
        self.folders = sorted(p.parent for p in root.glob(f"fmus/*/*/*/*/*/{MODEL}/{MODEL}.fmu"))

    def folder(self, interface, platform=fmpy.platform):
        tool, version = exporting_tool()
        return self.root / "fmus" / "2.0" / interface / platform / tool / version / MODEL


@pytest.fixture(scope="module", params=["target/fmu", "target/dist"])
def packages(request, reference_bin, tmp_path_factory):
    """Runs the cross-check command on the host FMU and, when it has been built
    (scripts/dist), on the all-platform FMU."""
    if request.param == "target/fmu":
        fmu = Path(request.getfixturevalue("fmu_path"))  # fails when the FMU is not built
    elif DIST_FMU.is_file():
        fmu = DIST_FMU
    else:
        reason = f"{DIST_FMU.relative_to(REPO)} is not built (run scripts/dist)"
        if os.environ.get("CI") == "true":
            pytest.fail(f"{reason} (CI=true: nothing may be skipped)", pytrace=False)
        pytest.skip(reason)
    root = tmp_path_factory.mktemp("cross-check")
    proc = subprocess.run(
        [reference_bin, "cross-check", "--out", str(root), str(fmu)], capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0, f"cross-check failed ({proc.returncode}): {proc.stderr}"
    return Packages(fmu, root)


def read_folder(folder):
    """(_ref.opt options, _in.csv signals, _ref.csv reference) as fmpy reads them."""
    opt = read_ref_opt_file(str(folder / f"{MODEL}_ref.opt"))
    return opt, read_csv(folder / f"{MODEL}_in.csv"), read_csv(folder / f"{MODEL}_ref.csv")


def simulate(folder, **options):
    """The folder's FMU in fmpy, as fmpy's cross-check runs it (simulate_fmu with
    the input file, the _ref.opt times and the reference's variables), in the
    folder's interface; the _ref.opt StepSize is also the communication step."""
    opt, signals, ref = read_folder(folder)
    interface = INTERFACES[folder.parts[-5]]
    if interface == "CoSimulation":
        options.setdefault("output_interval", opt["StepSize"])
    return fmpy.simulate_fmu(
        str(folder / f"{MODEL}.fmu"),
        validate=False,
        fmi_type=interface,
        start_time=opt["StartTime"],
        stop_time=opt["StopTime"],
        step_size=opt["StepSize"],
        relative_tolerance=opt["RelTol"],
        input=signals,
        output=list(ref.dtype.names[1:]),
        **options,
    )


def at_times(result, times):
    """The rows of `result` at `times`; at an event time, the row after the event."""
    rows = []
    for t in times:
        hits = np.nonzero(np.isclose(result["time"], t, rtol=0, atol=1e-12))[0]
        assert hits.size, f"the result has no row at t = {t}"
        rows.append(hits[-1])
    return result[rows]


def assert_equal_to_reference(actual, ref, label):
    """Every reference variable to RTOL (floor RTOL times its largest magnitude);
    Booleans exactly."""
    problems = []
    for name in ref.dtype.names[1:]:
        a, e = np.asarray(actual[name], dtype=float), ref[name]
        tol = RTOL * np.abs(e) + RTOL * np.max(np.abs(e))
        for i in np.nonzero(~(np.abs(a - e) <= tol))[0]:
            problems.append(f"  t = {ref['time'][i]:.6g}: {name} = {a[i]!r}, reference {e[i]!r}")
    assert not problems, f"{label}: {len(problems)} values differ from _ref.csv:\n" + "\n".join(problems[:20])


def test_layout(packages, model_description):
    """One folder per interface and platform of the FMU, each with the five files
    and a copy of the FMU."""
    platforms = set(fmpy.supported_platforms(str(packages.fmu))) - {"c-code"}
    expected = {packages.folder(i, p) for i in INTERFACES for p in platforms}
    assert set(packages.folders) == expected
    fmu_bytes = packages.fmu.read_bytes()
    for folder in packages.folders:
        assert {p.name for p in folder.iterdir()} == FILES, folder
        assert (folder / f"{MODEL}.fmu").read_bytes() == fmu_bytes, folder
        readme = (folder / "ReadMe.md").read_text()
        assert f"FMI 2.0 {README_TITLES[folder.parts[-5]]}, {folder.parts[-4]}" in readme.splitlines()[0]


def test_validate_test_fmu_accepts_every_folder(packages):
    for folder in packages.folders:
        assert validate_test_fmu(str(folder)) == [], folder
    # What `python -m fmpy.cross_check.validate_vendor_repo DIR` runs: every folder found, no problem.
    fmu_count, result_count, problems = validate_repo(str(packages.root))
    assert (fmu_count, result_count, problems) == (len(packages.folders), 0, [])


def test_input_ramps_through_the_capacity_and_back(packages, model_description, reference):
    opt, signals, ref = read_folder(packages.folder("cs"))
    inputs = [v.name for v in model_description.modelVariables if v.causality == "input"]
    assert list(signals.dtype.names) == ["time"] + inputs
    assert signals["time"][0] == opt["StartTime"] and signals["time"][-1] == opt["StopTime"]
    assert np.all(np.diff(signals["time"]) > 0)
    start = {v.name: float(v.start) for v in model_description.modelVariables if v.name in ("mass", "g")}
    assert np.all(signals["mass"] == start["mass"])
    w = start["mass"] * start["g"] + signals["load"]
    capacity = reference.capacity()
    peak = int(np.argmax(w))
    assert w[0] < capacity and w[-1] < capacity and w[peak] > 1.1 * capacity
    assert np.all(np.diff(w[: peak + 1]) > 0) and np.all(np.diff(w[peak:]) < 0)
    # The reference holds that load at each of its rows (verticalLoad is the total W).
    np.testing.assert_array_equal(ref["time"], signals["time"])
    np.testing.assert_allclose(ref["verticalLoad"], w, rtol=1e-15)


def test_reference_holds_every_output(packages, model_description):
    """fmpy's cross-check reads every output of the modelDescription from _ref.csv."""
    opt, _, ref = read_folder(packages.folder("cs"))
    outputs = [v.name for v in model_description.modelVariables if v.causality == "output"]
    assert list(ref.dtype.names) == ["time"] + outputs
    assert ref["time"][0] == opt["StartTime"] and ref["time"][-1] == opt["StopTime"]
    header = (packages.folder("cs") / f"{MODEL}_ref.csv").read_text().splitlines()[0]
    assert header == ",".join(f'"{n}"' for n in ["time"] + outputs)  # names quoted, as the rules ask
    # overloaded is 0/1: off, on through the middle of the ramp, off again.
    flags = ref["overloaded"]
    assert set(np.unique(flags)) == {0.0, 1.0}
    on = np.nonzero(flags)[0]
    assert np.all(np.diff(on) == 1) and flags[0] == 0 and flags[-1] == 0


@pytest.mark.parametrize("interface", INTERFACES)
def test_fmpy_reproduces_the_reference(packages, interface):
    folder = packages.folder(interface)
    opt, _, ref = read_folder(folder)
    result = simulate(folder)
    assert validate_result(result, ref, opt["StartTime"], opt["StopTime"]) is None
    if interface == "me":
        # Outputs follow the input at once; the two overload events add rows between.
        assert_equal_to_reference(at_times(result, ref["time"]), ref, "fmpy ME")
    else:
        # fmpy holds the input over each step: the outputs at t_k+1 belong to the input at t_k.
        assert np.array_equal(result["time"], ref["time"])
        assert_equal_to_reference(result[1:], ref[:-1], "fmpy CS, one step late")


def test_cs_with_input_derivatives_gives_the_reference_at_every_point(packages, model_description):
    """A master that passes the input's slope over each step
    (fmi2SetRealInputDerivatives, the FMU declares canInterpolateInputs) gets
    the reference at every communication point: the lag above is the master's."""
    folder = packages.folder("cs")
    opt, signals, ref = read_folder(folder)
    vr = {v.name: v.valueReference for v in model_description.modelVariables}
    inputs = [vr["mass"], vr["load"]]
    reals = [vr[n] for n in ref.dtype.names[1:] if n != "overloaded"]
    unzipdir = fmpy.extract(str(folder / f"{MODEL}.fmu"))
    slave = FMU2Slave(
        guid=model_description.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=model_description.coSimulation.modelIdentifier,
        instanceName="cross-check",
    )
    rows = []
    try:
        slave.instantiate()
        slave.setupExperiment(startTime=opt["StartTime"], stopTime=opt["StopTime"])
        slave.enterInitializationMode()
        slave.setReal(inputs, [signals["mass"][0], signals["load"][0]])
        slave.exitInitializationMode()
        t = signals["time"]

        def sample():
            rows.append(tuple(slave.getReal(reals)) + tuple(slave.getBoolean([vr["overloaded"]])))

        sample()
        for k in range(len(t) - 1):
            h = t[k + 1] - t[k]
            slave.setReal(inputs, [signals["mass"][k], signals["load"][k]])
            slopes = [(signals[n][k + 1] - signals[n][k]) / h for n in ("mass", "load")]
            slave.setRealInputDerivatives(inputs, [1, 1], slopes)
            slave.doStep(currentCommunicationPoint=t[k], communicationStepSize=h)
            sample()
        slave.terminate()
    finally:
        slave.freeInstance()
        shutil.rmtree(unzipdir, ignore_errors=True)
    names = [n for n in ref.dtype.names[1:] if n != "overloaded"] + ["overloaded"]
    result = np.array(rows, dtype=[(n, np.float64) for n in names])
    assert_equal_to_reference(result, ref, "CS with input derivatives")


def test_validate_result_rejects_a_wrong_result(packages):
    """Controls: fmpy's band check is loose (10 % of the range, about a hundredth
    of the run sideways) but not blind."""
    folder = packages.folder("me")
    opt, _, ref = read_folder(folder)
    result = simulate(folder)
    t0, t1 = opt["StartTime"], opt["StopTime"]

    wrong = ref.copy()
    wrong["deflection"] *= 1.3
    assert validate_result(result, wrong, t0, t1) == (
        'More than 10% of the samples outside epsilon band for variable "deflection"'
    )
    flipped = ref.copy()
    flipped["overloaded"] = 1 - flipped["overloaded"]
    assert validate_result(result, flipped, t0, t1) == (
        'More than 10% of the samples outside epsilon band for variable "overloaded"'
    )
    # A result three steps late misses the jump into the snap-through configuration.
    late = at_times(result, ref["time"]).copy()
    for name in ref.dtype.names[1:]:
        late[name] = np.concatenate([late[name][:1].repeat(3), late[name][:-3]])
    # fmpy names the first column, in the result's order, with more than 10 %
    # outliers: the earlier ones (verticalLoad to theta3) stay within its band.
    assert validate_result(late, ref, t0, t1) == (
        'More than 10% of the samples outside epsilon band for variable "theta4"'
    )
    missing = ref[[n for n in ref.dtype.names if n != "stiffness"]]
    assert validate_result(missing, ref, t0, t1) == 'Variable "stiffness" is missing'


def test_validate_test_fmu_rejects_malformed_files(packages, tmp_path):
    """Controls: a reference column the FMU does not have, a _ref.opt without RelTol."""
    folder = tmp_path / packages.folder("cs").relative_to(packages.root)
    shutil.copytree(packages.folder("cs"), folder)
    ref_csv = folder / f"{MODEL}_ref.csv"
    ref_csv.write_text(ref_csv.read_text().replace('"stiffness"', '"stifness"', 1))
    opt_file = folder / f"{MODEL}_ref.opt"
    opt_file.write_text("".join(line for line in opt_file.read_text().splitlines(True) if "RelTol" not in line))
    problems = validate_test_fmu(str(folder))
    assert len(problems) == 2, problems
    assert "Missing element 'RelTol'" in problems[0] and "Variable 'stifness' does not exist" in problems[1]


def fmu_check():
    """The FMU Compliance Checker: $FMUCHECK, or fmuCheck.linux64 on PATH
    (.ci/run points FMUCHECK at ../shared/tools/). Absent: skipped, or failed
    when CI=true."""
    path = os.environ.get("FMUCHECK") or shutil.which("fmuCheck.linux64") or shutil.which("fmuCheck")
    if path and Path(path).is_file():
        return path
    reason = "the FMU Compliance Checker is not found: set FMUCHECK or put fmuCheck.linux64 on PATH"
    if os.environ.get("CI") == "true":
        pytest.fail(reason, pytrace=False)
    pytest.skip(reason)


@pytest.mark.parametrize("interface", INTERFACES)
def test_fmu_compliance_checker_runs_each_folder_with_its_input(packages, interface, tmp_path):
    """Rule 9.1.2 of the cross-check: every submitted FMU goes through the FMU
    Compliance Checker with its _in.csv, without an error (and, through the
    overload, without a warning). Its result agrees with the reference like
    fmpy's."""
    folder = packages.folder(interface)
    opt, _, ref = read_folder(folder)
    out, log = tmp_path / "out.csv", tmp_path / "log.txt"
    # fmuCheck takes the step (-h) and the stop time (-s); it starts at the DefaultExperiment's start.
    args = [fmu_check(), "-k", interface, "-h", repr(opt["StepSize"]), "-s", repr(opt["StopTime"])]
    args += ["-i", str(folder / f"{MODEL}_in.csv"), "-o", str(out), "-e", str(log), str(folder / f"{MODEL}.fmu")]
    proc = subprocess.run(args, capture_output=True, text=True, timeout=120)
    text = log.read_text()
    assert proc.returncode == 0, f"{' '.join(args)}: exit {proc.returncode}\n{text[-2000:]}"
    assert re.search(r"Checker reported:\s+\d+ Warning\(s\)\s+0 Error\(s\)", text), text[-2000:]
    # By default an overload returns no warning status (overloaded is the signal): the FMU's
    # one warning is its message where the overload begins.
    assert re.search(r"FMU reported:\s+1 warning\(s\) and error\(s\)", text), text[-2000:]
    result = read_csv(out)
    assert validate_result(result, ref, opt["StartTime"], opt["StopTime"]) is None
    # fmuCheck adds up its steps (t = 0.38000000000000017 for 0.38): the rows, not the times, pair up.
    assert len(result) == len(ref) and np.allclose(result["time"], ref["time"], rtol=0, atol=1e-12)
    if interface == "me":
        assert_equal_to_reference(result, ref, "fmuCheck ME")
    else:  # like fmpy, it holds the input over each step
        assert_equal_to_reference(result[1:], ref[:-1], "fmuCheck CS, one step late")
