"""The report (`fourbar report`, the package python/fourbar/report): the
paper's tables and figures computed by driving the packaged FMU through fmpy,
checked against the printed values, the closed forms of docs/model.md and the
claims its prose makes."""

import math

import numpy as np
import pytest
from conftest import REPO
from fourbar.report import figures, geometry, markdown, tables
from fourbar.report.fmu import Session, Unreachable

SCALES = (0.5, 0.75, 1.0, 1.25, 1.5)
REL = 1e-9


def _load_report():
    from fourbar.report import cli

    return cli


@pytest.fixture(scope="module")
def report():
    return _load_report()


@pytest.fixture(scope="module")
def run(report, fmu_path, fmu_log, tmp_path_factory):
    """One full report generation into a temporary docs directory."""
    docs = tmp_path_factory.mktemp("docs")
    lines = []
    results = report.generate(docs, fmu_path=fmu_path, progress=lines.append)
    fmu_log.reinstall()  # the report re-pointed fmpy's global logger proxy
    return {"r": results, "docs": docs, "lines": lines}


@pytest.fixture
def session(fmu_path, fmu_log):
    with Session(fmu_path) as s:
        yield s
    fmu_log.reinstall()


def _half_unit(text):
    return 0.5 * 10.0 ** -len(text.split(".")[1])


# --------------------------------------------------------------------------
# files


def test_every_figure_written_with_one_progress_line(run):
    written = run["docs"] / "figures"
    for name in figures.FIGURES:
        path = written / name
        assert path.is_file(), f"{name} not written"
        data = path.read_bytes()
        assert data.startswith(b"\x89PNG\r\n\x1a\n"), f"{name} is not a PNG"
        assert len(data) > 20_000, f"{name} is only {len(data)} bytes"
    for name in figures.FIGURES + (figures.FMU_FIGURE,):
        assert sum(name in line for line in run["lines"]) == 1, f"progress lines for {name}: {run['lines']}"


def test_validation_md_embeds_figures_with_relative_links(run):
    text = (run["docs"] / "validation.md").read_text()
    for name in figures.FIGURES:
        assert f"](figures/{name})" in text, f"validation.md does not embed {name}"
    for needle in ("Table 3", "Table 4", "3425.8", "569.72", "0.314", "141.6586", "112.5178"):
        assert needle in text, f"validation.md lacks {needle!r}"
    assert str(REPO) not in text, "validation.md contains an absolute path of this machine"
    # it stands alone: no design documents outside the repository, no issue's wording
    for needle in ("physics.md", "the issue"):
        assert needle not in text.lower(), f"validation.md cites {needle!r}"


def test_fmu_figure_is_readable_and_small(run):
    """The FMU's documentation figure: the packaged .fmu must stay below
    300 kB and the binary takes most of that."""
    from PIL import Image

    path = run["docs"] / "figures" / figures.FMU_FIGURE
    assert path.stat().st_size <= 40_000, f"{path.name} is {path.stat().st_size} bytes"
    with Image.open(path) as im:
        assert im.size[0] >= 750, im.size
    # 9 pt legend text at the saved resolution
    assert 9 / 72 * figures.FMU_FIGURE_DPI >= 11


def test_template_fields_and_values_must_match():
    assert markdown.fill("W = {w40:.1f} N", {"w40": 392.4}) == "W = 392.4 N"
    with pytest.raises(KeyError, match="no_such_number"):
        markdown.fill("{w40:.1f} and {no_such_number}", {"w40": 392.4})
    with pytest.raises(KeyError, match="left_over"):
        markdown.fill("{w40:.1f}", {"w40": 392.4, "left_over": 1.0})


# --------------------------------------------------------------------------
# Table 4


def test_table4_within_printed_rounding(run):
    for i, row in run["r"]["table4"].items():
        xm, dx = tables.PRINTED_TABLE4[i]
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


def test_beyond_snap_through_is_unreachable(session):
    for law in (1, 2):
        gear = session.gear(law=law)
        for beta in (150.0, 160.0, 110.0):
            with pytest.raises(Unreachable):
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


def test_table3_fit_matches_closed_form(run):
    """The FMU fit against the same fit of docs/model.md's closed forms."""
    p = report_params()
    for law in (1, 2):
        al = [math.pi - math.radians(b) for b in tables.FIT_BETAS_DEG]
        x = [geometry.x_m(al[0], p["a"], p["b"]) - geometry.x_m(a, p["a"], p["b"]) for a in al]
        W = [geometry.load_closed_form(a, p["a"], p["b"], p["L0"], p["k_s"], law) for a in al]
        slope, intercept = np.polyfit(x, W, 1)
        row = run["r"]["table3"][(law, 3)]
        assert row["slope"] == pytest.approx(slope, rel=1e-8)
        assert row["intercept"] == pytest.approx(intercept, rel=1e-8)


def test_full_range_fit_numbers(run):
    """The fit over the whole printed 120-150 deg range (geometric past the peak)."""
    slope, intercept = run["r"]["full_range_fit"]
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
    for _, (_w1, _w2, q) in run["r"]["law_ratio"].items():
        assert q == pytest.approx(0.5, rel=1e-12)
    e = run["r"]["energy"]
    assert e[1]["ratio"] == pytest.approx(1.0, abs=1e-6)
    assert e[2]["ratio"] == pytest.approx(0.5, abs=1e-6)


def test_joints_agree_with_fmu_outputs(run):
    kin = run["r"]["kinematics"]
    assert {"|DB| - springLength", "|EF| - height", "E_y - F_y - height", "theta3 - eq. 5"} <= set(kin)
    bad = {k: v for k, v in kin.items() if not v < 1e-12}
    assert not bad, bad


def _deflection_closed_form(W, s, law=1):
    """x at load W of Model s from docs/model.md's closed forms, by bisection
    on alpha over the stable branch (independent of the FMU)."""
    p = geometry.model_params(s)
    a, b, L0, k_s = p["a"], p["b"], p["L0"], p["k_s"]
    alpha0 = math.acos(math.sqrt((L0**2 - (b - a / 2) ** 2) / (2 * a * b)))
    lo, hi = alpha0, math.radians(38.0)  # W rises from 0 at alpha0; the peak is at 38.34 deg
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if geometry.load_closed_form(mid, a, b, L0, k_s, law) < W:
            lo = mid
        else:
            hi = mid
    return geometry.x_m(alpha0, a, b) - geometry.x_m(0.5 * (lo + hi), a, b)


def test_figure3_caption_larger_models_deflect_less_at_40kg(run):
    m40 = run["r"]["models_40kg"]
    for law in (1, 2):
        x = [m40[(law, i)]["deflection"] for i in range(1, 6)]
        assert all(x1 > x2 for x1, x2 in zip(x, x[1:])), (law, x)
        k0 = [m40[(law, i)]["k_t0"] for i in range(1, 6)]
        np.testing.assert_allclose(k0, k0[2], rtol=REL, atol=0)
    for i, s in ((1, 0.5), (3, 1.0), (5, 1.5)):
        assert m40[(1, i)]["deflection"] == pytest.approx(_deflection_closed_form(392.4, s), rel=1e-9)
    assert m40[(1, 3)]["deflection"] * 1e3 == pytest.approx(6.973, abs=5e-4)  # docs/model.md


def test_figure5_caption_stiff_at_the_working_point(run):
    for law in (1, 2):
        soft = run["r"]["softening"][law]
        assert soft["k_t40"] / soft["k_t0"] > 0.8, soft
        assert soft["half_stiffness"] == pytest.approx(0.5 * soft["k_t0"], rel=1e-6)
        assert 0.5 < soft["half_load"] / soft["capacity"] < 0.6, soft
    soft = run["r"]["softening"][1]
    assert soft["k_t40"] == pytest.approx(53.4e3, rel=1e-3) and soft["k_t0"] == pytest.approx(59.26e3, rel=1e-3)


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
