"""The README as a user reads it: its examples run and print what it shows
(headless: matplotlib's Agg backend), on the packaged FMUs; every FMU carries
the licence texts; and its parameter table gives every Real parameter of every
packaged FMU the unit, default and bounds of the modelDescription, which
declares a bound for each."""

import os
import re
import subprocess
import sys
import zipfile

import pytest
from conftest import REPO

FMU_DIR = REPO / os.environ.get("FMU_DIR", "target/fmu")
FMUS = {"L": "FourBarLandingGear", "S": "FourBarLandingGearStroke", "R": "DropTestRig", "W": "LandingWheel"}
LICENCES = {
    "documentation/licenses/license.txt": "LICENSE",
    "documentation/licenses/LICENSE-MIT.txt": "LICENSE-MIT",
    "documentation/licenses/LICENSE-APACHE.txt": "LICENSE-APACHE",
}
# FMI has no exclusive bound: a strictly positive parameter's min is the least
# positive normal double, which the README writes "> 0".
POSITIVE_MIN = 2.2250738585072014e-308


def readme_section(title):
    text = (REPO / "README.md").read_text()
    start = text.index(f"## {title}\n")
    end = text.find("\n## ", start + 1)
    return text[start : end if end > 0 else len(text)]


def python_examples(title):
    """(code, shown output or None) of each ```python block of a section; the
    output is the ```text block that follows the code, if one does."""
    body = readme_section(title)
    found = re.findall(r"```python\n(.*?)```(?:\n\n[^`]*?```text\n(.*?)```)?", body, re.S)
    assert found, f"README section {title!r} has no python block"
    return [(code, shown or None) for code, shown in found]


def run_example(code, tmp_path):
    """Runs a README example at a copy of the repository's layout: its paths
    (target/fmu/..., target/ssp/...) are those of the packaged files."""
    script = tmp_path / "readme_example.py"
    script.write_text(code)
    env = dict(os.environ, MPLBACKEND="Agg")
    env.pop("DISPLAY", None)
    run = subprocess.run([sys.executable, str(script)], cwd=REPO, env=env, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    return run.stdout


@pytest.fixture(scope="module")
def readme_fmu():
    """The FMU the README's examples name, target/fmu's whatever FMU_DIR says."""
    fmu = REPO / "target" / "fmu" / "FourBarLandingGear.fmu"
    if not fmu.is_file():
        pytest.fail(f"{fmu} not found: run `cargo build --release` first", pytrace=False)
    return fmu


def shown_lines(shown):
    return [line for line in shown.splitlines() if line.strip()]


def test_the_first_fmpy_run_prints_what_the_readme_shows(readme_fmu, tmp_path):
    [(code, shown)] = python_examples("A first run with fmpy")
    assert shown, "the README shows no output for its first example"
    assert len(code.strip().splitlines()) <= 10, "the first example is meant to stay ten lines"
    printed = run_example(code, tmp_path).splitlines()
    assert printed == shown_lines(shown), f"the README shows\n{shown}\nbut the example printed\n{printed}"


def test_the_fmi3_example_prints_what_the_readme_shows_and_what_fmi2_gives(readme_fmu, tmp_path):
    """The README says FMI 3.0 is for fmpy: its FMI 3.0 example loads the FMI
    3.0 FMU and prints what it shows, the same equilibrium as the FMI 2.0
    FMU's first run (the other FMU as the oracle)."""
    [(code, shown)] = python_examples("The same with FMI 3.0 in fmpy")
    assert shown and "target/fmu/fmi3/" in code
    printed = run_example(code, tmp_path).splitlines()
    assert printed == shown_lines(shown), f"the README shows\n{shown}\nbut the example printed\n{printed}"
    assert printed[0] == "FMI 3.0"
    [(first, _)] = python_examples("A first run with fmpy")
    assert printed[1] == run_example(first, tmp_path).splitlines()[0]


def test_the_ssp_example_prints_what_the_readme_shows(tmp_path):
    ssp = REPO / "target" / "ssp" / "DropTest.ssp"
    if not ssp.is_file():
        pytest.fail(f"{ssp} not found: run `cargo run --release` first", pytrace=False)
    [(code, shown)] = python_examples("Coupling to an airframe: the step size")
    assert shown, "the README shows no output for its SSP example"
    printed = run_example(code, tmp_path).splitlines()
    # fmpy prints the FMUs' log lines before the example's own line.
    assert printed[-len(shown_lines(shown)) :] == shown_lines(shown), printed


def test_the_load_ramp_and_its_matplotlib_plot_run(readme_fmu, tmp_path):
    code = "\n".join(code for code, _ in python_examples("More with fmpy: a load ramp and a plot"))
    code = code.replace('fig.savefig("load_deflection.png")', f"fig.savefig({str(tmp_path / 'load_deflection.png')!r})")
    printed = run_example(code, tmp_path)
    # the example prints the last deflection in m: 40 kg plus ~3000 N on k_s = 1.2e5 N/m
    assert 0.0 < float(printed.split()[-1]) < 0.2, printed
    png = tmp_path / "load_deflection.png"
    assert png.is_file() and png.read_bytes().startswith(b"\x89PNG"), "the plot was not written"


@pytest.mark.parametrize("name", FMUS.values())
def test_every_fmu_carries_the_licence_texts(name):
    with zipfile.ZipFile(FMU_DIR / f"{name}.fmu") as fmu:
        for entry, source in LICENCES.items():
            assert fmu.read(entry) == (REPO / source).read_bytes(), f"{name}: {entry}"


def readme_parameters():
    """{(name, FMU letter): (unit, default, bounds)} from the README's table."""
    rows = {}
    for line in readme_section("Parameters").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 6 and cells[0].startswith("`"):
            name = cells[0].strip("`")
            for letter in cells[1].split(","):
                rows[(name, letter.strip())] = (cells[2], float(cells[3]), cells[4])
    return rows


def said(minimum, maximum):
    """The bounds as the README says them (before any ';' and relation)."""
    if minimum is not None and maximum is not None:
        return f"{minimum:g} to {maximum:g}"
    if minimum == POSITIVE_MIN:
        return "> 0"
    if minimum is not None:
        return f">= {minimum:g}"
    return f"<= {maximum:g}"


@pytest.mark.parametrize("letter", FMUS)
def test_every_real_parameter_has_bounds_and_the_readme_gives_them(letter):
    from fmpy import read_model_description

    md = read_model_description(str(FMU_DIR / f"{FMUS[letter]}.fmu"))
    table = readme_parameters()
    parameters = [v for v in md.modelVariables if v.causality == "parameter" and v.type == "Real"]
    assert parameters
    for v in parameters:
        assert v.min is not None or v.max is not None, f"{FMUS[letter]}: {v.name} has no min or max"
        assert (v.name, letter) in table, f"the README's parameter table has no row for {v.name} ({letter})"
        unit, default, bounds = table[(v.name, letter)]
        minimum = None if v.min is None else float(v.min)
        maximum = None if v.max is None else float(v.max)
        assert unit == v.unit, f"{v.name} ({letter}): unit {unit!r} in the README, {v.unit!r} in the FMU"
        assert default == float(v.start), f"{v.name} ({letter}): default {default} in the README, {v.start} in the FMU"
        assert bounds.split(";")[0].strip() == said(minimum, maximum), (v.name, letter, bounds, v.min, v.max)
        assert v.start is None or minimum is None or float(v.start) >= minimum
    names = {v.name for v in parameters}
    assert {name for name, fmu in table if fmu == letter} <= names | {"forceLaw", "warnOnOverload", "damperLaw"}


def test_the_citation_names_the_workspace_version_and_the_paper():
    """CITATION.cff's version is Cargo.toml's (the FMUs' version), and it
    references the paper by its DOI."""
    import tomllib

    cargo = tomllib.loads((REPO / "Cargo.toml").read_text())
    citation = (REPO / "CITATION.cff").read_text()
    assert "cff-version: 1.2.0" in citation
    assert f'\nversion: "{cargo["workspace"]["package"]["version"]}"\n' in citation
    assert 'doi: "10.14716/ijtech.v10i8.3486"' in citation
