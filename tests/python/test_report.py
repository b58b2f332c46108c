"""The report (scripts/report.py): the paper's tables and figures computed by
driving the packaged FMU through fmpy, checked against the printed values and
the closed forms of physics.md."""

import importlib.util
import math
import time

import numpy as np
import pytest

from conftest import REPO

SCALES = (0.5, 0.75, 1.0, 1.25, 1.5)
REL = 1e-9


def _load_report():
    spec = importlib.util.spec_from_file_location("fourbar_report", REPO / "scripts" / "report.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def report():
    return _load_report()


@pytest.fixture(scope="module")
def run(report, fmu_path, fmu_log, tmp_path_factory):
    """One full report generation into a temporary docs directory."""
    docs = tmp_path_factory.mktemp("docs")
    lines = []
    start = time.monotonic()
    results = report.generate(docs, fmu_path=fmu_path, progress=lines.append)
    elapsed = time.monotonic() - start
    fmu_log.reinstall()  # the report re-pointed fmpy's global logger proxy
    return {"r": results, "docs": docs, "lines": lines, "elapsed": elapsed}


@pytest.fixture
def session(report, fmu_path, fmu_log):
    with report.Session(fmu_path) as s:
        yield s
    fmu_log.reinstall()


def _half_unit(text):
    return 0.5 * 10.0 ** -len(text.split(".")[1])


# --------------------------------------------------------------------------
# files


def test_every_figure_written_with_one_progress_line(run, report):
    figures = run["docs"] / "figures"
    for name in report.FIGURES:
        path = figures / name
        assert path.is_file(), f"{name} not written"
        data = path.read_bytes()
        assert data.startswith(b"\x89PNG\r\n\x1a\n"), f"{name} is not a PNG"
        assert len(data) > 20_000, f"{name} is only {len(data)} bytes"
    for name in report.FIGURES:
        assert sum(name in line for line in run["lines"]) == 1, f"progress lines for {name}: {run['lines']}"
    assert run["elapsed"] < 45, f"report took {run['elapsed']:.1f} s"


def test_validation_md_embeds_figures_with_relative_links(run, report):
    text = (run["docs"] / "validation.md").read_text()
    for name in report.FIGURES:
        assert f"](figures/{name})" in text, f"validation.md does not embed {name}"
    for needle in ("Table 3", "Table 4", "3425.8", "569.72", "0.314", "141.6586", "112.5178"):
        assert needle in text, f"validation.md lacks {needle!r}"
    assert str(REPO) not in text, "validation.md contains an absolute path of this machine"


# --------------------------------------------------------------------------
# Table 4


def test_table4_within_printed_rounding(run, report):
    for i, row in run["r"]["table4"].items():
        xm, dx = report.PRINTED_TABLE4[i]
        assert abs(row["xm_max"] - float(xm)) <= _half_unit(xm), (i, row["xm_max"], xm)
        assert abs(row["deflection"] - float(dx)) <= _half_unit(dx), (i, row["deflection"], dx)


def test_table4_matches_closed_form(run):
    for i, (s, row) in enumerate(zip(SCALES, run["r"]["table4"].values()), start=1):
        assert row["s"] == s
        assert row["beta120"] == pytest.approx(math.radians(120.0), abs=1e-12)
        # X_m = (3a/2 + b) sin(alpha) = 0.6 s sin(alpha) for a = 0.2 s, b = 0.3 s
        xm_max = 0.6 * s * math.sin(math.radians(60.0))
        stroke = 0.6 * s * (math.sin(math.radians(60.0)) - math.sin(math.radians(20.0)))  # 0.3144 s
        assert row["xm_max"] == pytest.approx(xm_max, rel=REL), f"model {i}"
        assert row["deflection"] == pytest.approx(stroke, rel=REL), f"model {i}"
        assert row["deflection"] / s == pytest.approx(0.3144, abs=5e-5)
        # the exact law's height |EF| is X_m for b = 1.5 a
        assert row["height120_law1"] == pytest.approx(row["xm_max"], rel=REL), f"model {i}"


def test_beyond_snap_through_is_unreachable(session, report):
    for law in (1, 2):
        gear = session.gear(law=law)
        for beta in (150.0, 160.0, 110.0):
            with pytest.raises(report.Unreachable):
                gear.at_beta(math.radians(beta))
    # Probing the peak loads W = capacity, which the FMU flags as the limit (a
    # warning); nothing else may be logged.
    others = [m for m in session.log.at_least(1) if "at or above the capacity" not in m[3]]
    assert not others, others


def test_load_solve_hits_prescribed_beta(session):
    for law in (1, 2):
        gear = session.gear(report_params(), law=law)
        # 0.01 deg below the peak k_t is ~8 N/m: a whole range of loads maps to one
        # double beta there, so the solve resolves beta to a few 1e-12 rad only.
        for beta, tol in ((113.0, 1e-12), (120.0, 1e-12), (135.0, 1e-12), (141.0, 1e-12), (141.65, 1e-11)):
            out = gear.at_beta(math.radians(beta))
            assert out["beta"] == pytest.approx(math.radians(beta), abs=tol)
            assert not out["overloaded"]
            assert 0.0 < out["verticalLoad"] < gear.capacity


def report_params():
    return {"a": 0.2, "b": 0.3, "L0": 0.24, "k_s": 1e5}


# --------------------------------------------------------------------------
# Table 3


@pytest.mark.parametrize("law", [1, 2])
def test_table3_slopes_equal_and_intercepts_proportional(run, law):
    t3 = run["r"]["table3"]
    slopes = np.array([t3[(law, i)]["slope"] for i in range(1, 6)])
    per_s = np.array([t3[(law, i)]["intercept"] / s for i, s in enumerate(SCALES, start=1)])
    np.testing.assert_allclose(slopes, slopes[2], rtol=REL, atol=0)
    np.testing.assert_allclose(per_s, per_s[2], rtol=REL, atol=0)
    assert all(t3[(law, i)]["n"] == 22 for i in range(1, 6))
    assert all(t3[(law, i)]["beta_last"] < t3[(law, i)]["beta_peak"] for i in range(1, 6))


def test_table3_laws_differ_by_two(run):
    t3 = run["r"]["table3"]
    for i in range(1, 6):
        assert t3[(1, i)]["slope"] == pytest.approx(2 * t3[(2, i)]["slope"], rel=REL)
        assert t3[(1, i)]["intercept"] == pytest.approx(2 * t3[(2, i)]["intercept"], rel=REL)


def test_table3_fit_matches_closed_form(run, report):
    """The FMU fit against the same fit of physics.md's closed forms."""
    p = report_params()
    for law in (1, 2):
        al = [math.pi - math.radians(b) for b in report.FIT_BETAS_DEG]
        x = [report.x_m(al[0], p["a"], p["b"]) - report.x_m(a, p["a"], p["b"]) for a in al]
        W = [report.load_closed_form(a, p["a"], p["b"], p["L0"], p["k_s"], law) for a in al]
        slope, intercept = np.polyfit(x, W, 1)
        row = run["r"]["table3"][(law, 3)]
        assert row["slope"] == pytest.approx(slope, rel=1e-8)
        assert row["intercept"] == pytest.approx(intercept, rel=1e-8)


def test_physics_md_reading_numbers(run):
    slope, intercept = run["r"]["physics_md"]
    assert slope == pytest.approx(3643, abs=0.5)
    assert intercept == pytest.approx(1171, abs=0.5)


# --------------------------------------------------------------------------
# nominal gear, eq. 8, kinematics


def test_nominal_states(run):
    n = run["r"]["nominal"]
    for law in (1, 2):
        assert math.degrees(n[law]["unloaded"]["beta"]) == pytest.approx(112.52, abs=0.005)
        assert math.degrees(n[law]["peak"]["beta"]) == pytest.approx(141.66, abs=0.005)
        assert n[law]["40 kg"]["verticalLoad"] == pytest.approx(392.4, rel=1e-12)
        assert 0 < n[law]["40 kg"]["deflection"] < n[law]["peak"]["deflection"]
    assert n[1]["peak"]["verticalLoad"] == pytest.approx(3580.9, abs=0.05)
    assert n[2]["peak"]["verticalLoad"] == pytest.approx(0.5 * n[1]["peak"]["verticalLoad"], rel=1e-12)
    assert n[1]["unloaded"]["stiffness"] == pytest.approx(n[1]["k_t0 formula"], rel=REL)


def test_eq8_is_half_and_exact_law_conserves_energy(run):
    for _, (w1, w2, q) in run["r"]["law_ratio"].items():
        assert q == pytest.approx(0.5, rel=1e-12)
    e = run["r"]["energy"]
    assert e[1]["ratio"] == pytest.approx(1.0, abs=1e-6)
    assert e[2]["ratio"] == pytest.approx(0.5, abs=1e-6)


def test_joints_agree_with_fmu_outputs(run):
    kin = run["r"]["kinematics"]
    assert {"|DB| - springLength", "|EF| - height", "E_y - F_y - height", "theta3 - eq. 5"} <= set(kin)
    bad = {k: v for k, v in kin.items() if not v < 1e-12}
    assert not bad, bad


def test_ks_scaling_and_fixed_l0_models(run):
    caps = run["r"]["ks_caps"]
    for law in (1, 2):
        per_ks = [caps[(law, f)][0] / f for f in (0.6, 0.8, 1.0, 1.2, 1.4)]
        np.testing.assert_allclose(per_ks, per_ks[2], rtol=REL, atol=0)
    refused = {i for i, (ok, _) in run["r"]["fixed_l0"].items() if not ok}
    assert refused == {1, 4, 5}
    assert all(msgs and all("L0" in m for m in msgs) for ok, msgs in run["r"]["fixed_l0"].values() if not ok)
    assert all("at or above the capacity" in m[3] for m in run["r"]["fmu_warnings"])


def test_missing_fmu_says_how_to_build(report, tmp_path):
    with pytest.raises(FileNotFoundError, match="cargo build --release"):
        report.generate(tmp_path, fmu_path=tmp_path / "missing.fmu")
