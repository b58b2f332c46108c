"""The fourbar wheel (scripts/wheel) as a user without the repository gets
it: installed with pip into a clean venv (no system site packages; pip takes
the dependencies from the registry or its cache), run from a folder outside
the repository. `fourbar --help` lists the subcommands, `fourbar certify`
and `fourbar campaign` run on the FMUs and the SSP inside the package, and
their results are those of the same commands in this checkout, bit for bit.

The wheel is built here (scripts/wheel: quick when nothing changed), so the
test runs what the sources give; it never skips."""

import json
import os
import struct
import subprocess
import venv
import zipfile
from pathlib import Path

import pyarrow.parquet as pq
import pytest

REPO = Path(__file__).resolve().parents[2]
CHECKOUT_PYTHON = REPO / ".venv" / "bin" / "python"
# a quick limit drop of the nominal gear, at the step rule's coarsest step for it
CERTIFY = ["--aircraft-mass", "40", "--wing-area", "1.2", "--limit-load-factor", "6", "--step", "5e-5"]
SPEC = """name = "wheel"
system = "{system}"
stop_time = 0.1
step = 1e-5
samples = 6
seed = 3
sampler = "sobol"
batch_size = 3
[vary]
"rig.sinkSpeed" = {{ uniform = [1.0, 3.0] }}
"gear.c_d"      = {{ uniform = [0.0, 2000.0] }}
[limits]
inertiaLoadFactor = 8.0
"""


def clean_env():
    """The environment without anything that would point Python at this checkout."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV")}
    env["PATH"] = os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep) if str(REPO) not in p)
    return env


@pytest.fixture(scope="module")
def wheel():
    r = subprocess.run([str(REPO / "scripts" / "wheel")], capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, r.stderr
    path = REPO / r.stdout.strip().splitlines()[-1]
    assert path.is_file(), path
    return path


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory):
    """(the venv's bin folder, a working folder outside the repository)."""
    root = tmp_path_factory.mktemp("wheel")
    env_dir = root / "venv"
    venv.EnvBuilder(with_pip=True, system_site_packages=False).create(env_dir)
    cfg = (env_dir / "pyvenv.cfg").read_text()
    assert "include-system-site-packages = false" in cfg
    r = subprocess.run(
        [str(env_dir / "bin" / "python"), "-m", "pip", "install", "--quiet", "--disable-pip-version-check", str(wheel)],
        capture_output=True,
        text=True,
        timeout=1800,
        env=clean_env(),
    )
    assert r.returncode == 0, r.stdout + r.stderr
    work = root / "work"
    work.mkdir()
    return env_dir / "bin", work


def run(cmd, cwd, timeout=900):
    return subprocess.run(
        list(map(str, cmd)), capture_output=True, text=True, timeout=timeout, cwd=cwd, env=clean_env()
    )


def test_the_wheel_is_abi3_for_cpython_3_11_and_carries_the_fmus(wheel):
    version = next(
        line.split('"')[1] for line in (REPO / "Cargo.toml").read_text().splitlines() if line.startswith("version")
    )
    assert wheel.name.startswith(f"fourbar-{version}-cp311-abi3-")
    names = set(zipfile.ZipFile(wheel).namelist())
    for fmu in sorted((REPO / "target" / "fmu").glob("*.fmu")):
        assert f"fourbar/data/fmu/{fmu.name}" in names, fmu.name
    for fmu in sorted((REPO / "target" / "fmu" / "fmi3").glob("*.fmu")):
        assert f"fourbar/data/fmu/fmi3/{fmu.name}" in names, fmu.name
    for ssp in sorted((REPO / "target" / "ssp").glob("*.ssp")):
        assert f"fourbar/data/ssp/{ssp.name}" in names, ssp.name
    metadata = zipfile.ZipFile(wheel).read(f"fourbar-{version}.dist-info/METADATA").decode()
    assert "Requires-Python: >=3.11" in metadata
    assert "Requires-Dist: jsbsim==1.3.3" in metadata


def test_the_installed_package_is_not_the_checkout(installed):
    bin_dir, work = installed
    code = "import fourbar, fourbar.fmus as f; print(fourbar.__file__); print(f.REPO); print(f.ssp('DropTest'))"
    r = run([bin_dir / "python", "-c", code], work)
    assert r.returncode == 0, r.stderr
    package, repo, ssp = r.stdout.splitlines()
    assert Path(package).is_relative_to(bin_dir.parent) and repo == "None"
    assert (
        Path(ssp).is_relative_to(bin_dir.parent)
        and Path(ssp).read_bytes() == (REPO / "target/ssp/DropTest.ssp").read_bytes()
    )


def test_fourbar_help_lists_the_subcommands(installed):
    bin_dir, work = installed
    r = run([bin_dir / "fourbar", "--help"], work)
    assert r.returncode == 0, r.stderr
    for name in ("certify", "campaign", "drop-test", "report", "land"):
        assert f"\n  {name} " in r.stdout, name
    r = run([bin_dir / "fourbar", "nonsense"], work)
    assert r.returncode == 2 and len(r.stderr.splitlines()) == 1 and "unknown subcommand" in r.stderr


def test_land_from_the_wheel_is_the_checkouts_bit_for_bit(installed, wheel, tmp_path):
    """The wheel carries fourbar land and the project's UAV (package data): the same
    landing from outside the repository, every number of its summary the same float."""
    assert "fourbar/land/aircraft/fourbar_uav/fourbar_uav.xml" in zipfile.ZipFile(wheel).namelist()
    bin_dir, work = installed
    land = ["land", "--stop-time", "0.2", "--no-report"]
    r = run([bin_dir / "fourbar", *land, "--out", "landed"], work)
    assert r.returncode == 0, r.stderr
    r = run([CHECKOUT_PYTHON, "-m", "fourbar", *land, "--out", "landed"], tmp_path)
    assert r.returncode == 0, r.stderr
    from_wheel = json.loads((work / "landed" / "summary.json").read_text())
    in_repo = json.loads((tmp_path / "landed" / "summary.json").read_text())
    assert [u["name"] for u in from_wheel["units"]] == ["NOSE", "LEFT_MAIN", "RIGHT_MAIN"]
    assert all(u["peakVerticalForce"] > 0 for u in from_wheel["units"])
    assert from_wheel == in_repo


def comparable(result):
    """The certify JSON less where its FMU files are (the package's SSP, or target/ssp's)."""
    out = json.loads(json.dumps(result))
    for role in ("rig", "gear"):
        out["fmus"][role].pop("file")
    return out


def test_certify_from_the_wheel_is_the_checkouts_bit_for_bit(installed, tmp_path):
    bin_dir, work = installed
    r = run([bin_dir / "fourbar", "certify", *CERTIFY, "--json", "wheel.json"], work)
    assert r.returncode in (0, 1), r.stderr
    assert r.stderr == ""
    from_wheel = json.loads((work / "wheel.json").read_text())
    assert Path(from_wheel["fmus"]["gear"]["file"]).is_relative_to(bin_dir.parent)

    # the same command line (its JSON records it), with this checkout's package
    r = run([CHECKOUT_PYTHON, "-m", "fourbar", "certify", *CERTIFY, "--json", "wheel.json"], tmp_path)
    assert r.returncode in (0, 1), r.stderr
    in_repo = json.loads((tmp_path / "wheel.json").read_text())
    assert in_repo["fmus"]["gear"]["file"] == "target/ssp/DropTest.ssp:resources/FourBarLandingGearStroke.fmu"

    limit = [d for d in from_wheel["drops"] if d["name"] == "limit"]
    assert limit and all(d["inertiaLoadFactor"] > 1 for d in limit)
    assert [d["inertiaLoadFactor"] for d in from_wheel["drops"]] == [d["inertiaLoadFactor"] for d in in_repo["drops"]]
    assert comparable(from_wheel) == comparable(in_repo)  # every number, the same float


def bits(values):
    """A column's values with each float as its 8 bytes: equal means bit for bit (NaN too)."""
    return [struct.pack("<d", v) if isinstance(v, float) else v for v in values]


def test_campaign_from_the_wheel_is_the_checkouts_bit_for_bit(installed, tmp_path):
    bin_dir, work = installed
    r = run([bin_dir / "python", "-c", "import fourbar.fmus as f; print(f.ssp('DropTest'))"], work)
    (work / "spec.toml").write_text(SPEC.format(system=r.stdout.strip()))
    r = run([bin_dir / "fourbar", "campaign", "spec.toml", "--out", "out", "--workers", "1"], work, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    from_wheel = pq.read_table(work / "out" / "results.parquet")
    assert from_wheel.num_rows == 6 and set(from_wheel.column("status").to_pylist()) == {"ok"}
    assert (work / "out" / "report.md").is_file()

    (tmp_path / "spec.toml").write_text(SPEC.format(system=REPO / "target" / "ssp" / "DropTest.ssp"))
    r = run(
        [
            CHECKOUT_PYTHON,
            "-m",
            "fourbar",
            "campaign",
            tmp_path / "spec.toml",
            "--out",
            tmp_path / "out",
            "--workers",
            "1",
        ],
        REPO,
        timeout=600,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    in_repo = pq.read_table(tmp_path / "out" / "results.parquet")
    assert from_wheel.column_names == in_repo.column_names
    for name in in_repo.column_names:
        assert bits(from_wheel.column(name).to_pylist()) == bits(in_repo.column(name).to_pylist()), name
