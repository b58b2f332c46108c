"""The FMI 3.0 modelDescription.xml of every FMU, rendered from its FMI 2.0
declaration (landing_gear_md::render_fmi3, written by `package
--fmi3-model-descriptions`), against the FMI 3.0 schema and fmpy's rules.

The schema is the FMI 3.0 release schema that fmpy ships (fmpy/schema/fmi3).
The one in ../shared/tools/schema/fmi3 is a pre-release draft (fmiVersion
"3.0-...", a guid, no instantiationToken): no FMI 3.0 file conforms to it.
"""

import subprocess
import zipfile
from pathlib import Path

import fmpy
import pytest
from conftest import REPO
from fmi_tools import FMUSIM, require_tool
from fmpy.validation import validate_model_description
from lxml import etree

PACKAGE = REPO / "target" / "release" / "package"
SCHEMA = Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3ModelDescription.xsd"
MODELS = ["FourBarLandingGear", "FourBarLandingGearStroke", "DropTestRig", "LandingWheel"]


@pytest.fixture(scope="module")
def descriptions(tmp_path_factory) -> Path:
    if not PACKAGE.is_file():
        pytest.fail(f"{PACKAGE} not found: run `cargo run --release` first", pytrace=False)
    out = tmp_path_factory.mktemp("fmi3")
    proc = subprocess.run(
        [str(PACKAGE), "--fmi3-model-descriptions", str(out)], capture_output=True, text=True, timeout=60
    )
    assert proc.returncode == 0, proc.stderr
    assert sorted(p.stem for p in out.glob("*.xml")) == sorted(MODELS)
    return out


@pytest.fixture(scope="module")
def schema() -> etree.XMLSchema:
    return etree.XMLSchema(etree.parse(str(SCHEMA)))


@pytest.mark.parametrize("model", MODELS)
def test_the_fmi3_model_description_conforms_to_the_fmi3_schema(model, descriptions, schema):
    doc = etree.parse(str(descriptions / f"{model}.xml"))
    assert doc.getroot().get("fmiVersion") == "3.0"
    assert schema.validate(doc), "\n".join(str(e) for e in schema.error_log)


@pytest.mark.parametrize("model", MODELS)
def test_fmusim_validates_the_fmi3_model_description(model, descriptions, tmp_path):
    """The Modelica Association's fmusim on an FMU of the description alone
    (the only file FMI 3.0 requires): its schema and its rules."""
    fmusim = require_tool(FMUSIM)
    fmu = tmp_path / f"{model}.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.write(descriptions / f"{model}.xml", "modelDescription.xml")
    proc = subprocess.run([fmusim, "validate", str(fmu)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stdout + proc.stderr


@pytest.mark.parametrize("model", MODELS)
def test_fmpy_reads_and_validates_the_fmi3_model_description(model, descriptions):
    md = fmpy.read_model_description(str(descriptions / f"{model}.xml"), validate=True)
    assert md.fmiVersion == "3.0"
    problems = validate_model_description(md, validate_variable_names=True, validate_model_structure=True)
    assert problems == []
    assert md.coSimulation.modelIdentifier == md.modelExchange.modelIdentifier == model
    assert md.coSimulation.maxOutputDerivativeOrder == 1
    assert md.coSimulation.canHandleVariableCommunicationStepSize
    assert not md.coSimulation.hasEventMode
    # fmpy keeps no fields for the common flags: read them from the XML.
    root = etree.parse(str(descriptions / f"{model}.xml")).getroot()
    for element in ("ModelExchange", "CoSimulation"):
        flags = root.find(element).attrib
        for flag in (
            "canGetAndSetFMUState",
            "canSerializeFMUState",
            "providesDirectionalDerivatives",
            "providesAdjointDerivatives",
        ):
            assert flags.get(flag) == "true", f"{element}/@{flag}"


def test_the_fmi3_variables_are_the_fmi2_ones_plus_time_and_the_event_indicators(descriptions):
    """Against the packaged FMI 2.0 FMU (cargo run --release): same names,
    value references, types and start values."""
    fmu2 = REPO / "target" / "fmu" / "FourBarLandingGearStroke.fmu"
    if not fmu2.is_file():
        pytest.fail(f"{fmu2} not found: run `cargo run --release` first", pytrace=False)
    md2 = fmpy.read_model_description(str(fmu2))
    md3 = fmpy.read_model_description(str(descriptions / "FourBarLandingGearStroke.xml"))
    fmi3_type = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "Enumeration": "Enumeration"}
    v3 = {v.name: v for v in md3.modelVariables}
    for v in md2.modelVariables:
        w = v3.pop(v.name)
        assert (w.valueReference, w.type, w.causality, w.variability) == (
            v.valueReference,
            fmi3_type[v.type],
            v.causality,
            v.variability,
        ), v.name
        assert w.start == v.start and w.unit == v.unit, v.name
    assert v3.pop("time").causality == "independent"
    indicators = [u.variable.name for u in md3.eventIndicators]
    assert sorted(v3) == sorted(indicators) and len(indicators) == md2.numberOfEventIndicators == 4
