"""`fourbar campaign` of JSBSim landings (`kind = "jsbsim-landing"`, issue 22) on a real Dask
cluster started here (test_campaign's Cluster: a `dask scheduler` and `dask worker`
processes on 127.0.0.1), one worker in a mount namespace where the user's aircraft folder is
an empty tmpfs, so that it lands only from the bytes the campaign sent.

The oracle of every row is `fourbar land` itself, run as a command for the same point: the
row's figures equal its summary.json bit for bit (a landing that cannot run: the same one
line, and a failed row). A campaign stopped after k parts (the test-only setting) and rerun
writes the file of an uninterrupted one; a local cluster writes the same file as the
distributed one. A bad spec: one line per problem, exit status 2, no traceback."""

import json
import os
import shutil
import subprocess

import pyarrow.parquet as pq
import pytest
from test_campaign import CI, PYTHON, REPO, Cluster, campaign, parts_of

UAV = REPO / "python" / "fourbar" / "land" / "aircraft" / "fourbar_uav"
STOP = 0.1
# a nose unit too soft for its static load: fourbar land refuses it (a failed row)
SOFT_NOSE_K_S = 2000.0


def spec_text(aircraft, **over):
    base = {
        "kind": '"jsbsim-landing"',
        "name": '"landings"',
        "aircraft": f'"{aircraft}"',
        "stop_time": str(STOP),
        "samples": "8",
        "sampler": '"grid"',
        "batch_size": "2",
    }
    base.update(over)
    head = "\n".join(f"{k} = {v}" for k, v in base.items() if v is not None)
    return (
        head
        + f"""
[fixed]
"RIGHT_MAIN.gear.c_d" = 2000.0
[vary]
condition = {{ values = ["level", "one-wheel"] }}
"NOSE.gear.k_s" = {{ values = [25000.0, {SOFT_NOSE_K_S}] }}
sinkSpeed = {{ uniform = [1.5, 2.5] }}
mass = {{ values = [85.0] }}
"""
    )


@pytest.fixture(scope="module")
def user(tmp_path_factory):
    """The user's own aircraft: the project's UAV copied under another name into a folder
    that the hidden worker cannot see."""
    folder = tmp_path_factory.mktemp("user")
    (folder / "my_uav").mkdir()
    shutil.copy(UAV / "fourbar_uav.xml", folder / "my_uav" / "my_uav.xml")
    return folder


@pytest.fixture(scope="module")
def cluster(tmp_path_factory, user):
    if os.geteuid() != 0:
        if CI:
            pytest.fail("the hidden worker needs root (unshare --mount)")
        pytest.skip("the hidden worker needs root (unshare --mount)")
    c = Cluster(tmp_path_factory.mktemp("cluster"))
    try:
        c.worker("plain")
        c.worker("hidden", hide=user)
        c.wait_for(2)
        yield c
    finally:
        c.close()


@pytest.fixture(scope="module")
def spec(user):
    path = user / "spec.toml"
    path.write_text(spec_text("my_uav/my_uav.xml"))
    return path


@pytest.fixture(scope="module")
def on_cluster(cluster, spec, tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "out"
    r = campaign(spec, "--out", out, "--scheduler", cluster.address)
    return out, r


def rows(out):
    return pq.read_table(out / "results.parquet").to_pylist()


def land(user, row, out):
    """`fourbar land` for the row's point: (exit status, stderr, summary or None)."""
    args = [
        "--aircraft",
        str(user / "my_uav" / "my_uav.xml"),
        "--condition",
        row["condition"],
        "--sink-speed",
        repr(row["sinkSpeed"]),
        "--mass",
        repr(row["mass"]),
        "--set",
        f"NOSE.gear.k_s={row['NOSE.gear.k_s']!r}",
        "--set",
        f"RIGHT_MAIN.gear.c_d={row['RIGHT_MAIN.gear.c_d']!r}",
        "--stop-time",
        str(STOP),
        "--no-report",
        "--out",
        str(out),
    ]
    r = subprocess.run([PYTHON, "-m", "fourbar", "land", *args], capture_output=True, text=True, timeout=300)
    s = json.loads((out / "summary.json").read_text()) if r.returncode == 0 else None
    return r.returncode, r.stderr, s


def test_the_rows_are_fourbar_lands_summaries_bit_for_bit(on_cluster, user, tmp_path):
    out, _ = on_cluster
    table = rows(out)
    assert [r["sample"] for r in table] == list(range(8))
    assert {(r["condition"], r["NOSE.gear.k_s"]) for r in table} == {
        (c, k) for c in ("level", "one-wheel") for k in (25000.0, SOFT_NOSE_K_S)
    }
    for i, row in enumerate(table):
        code, err, s = land(user, row, tmp_path / f"land-{i}")
        if row["NOSE.gear.k_s"] == SOFT_NOSE_K_S:
            assert code == 2 and row["status"] == "failed"
            assert err.strip() == f"fourbar land: {row['message']}"
            assert "cannot carry its static load" in row["message"]
            assert row["NOSE.peakVerticalForce"] is None and row["crash"] is None
            continue
        assert code == 0, err
        assert row["status"] == "ok" and row["message"] is None
        for k in ("weight", "step", "peakLoadFactor", "finalPitch"):
            assert row[k] == s[k], k
        assert s["mass"] == pytest.approx(85.0, rel=1e-12)
        for u in s["units"]:
            for k in ("peakVerticalForce", "peakDragForce", "peakSideForce", "maxStroke", "spinUpTime"):
                assert row[f"{u['name']}.{k}"] == u[k], (i, u["name"], k)
            assert row[f"{u['name']}.finalVerticalForce"] == u["finalVerticalForce"]
            assert row[f"{u['name']}.snapThrough"] == u["snapThrough"]
            assert row[f"{u['name']}.bottomed"] == u["bottomed"]
        assert row["crash"] == bool(s["structureContacts"])
        assert row["snapThrough"] == any(u["snapThrough"] for u in s["units"])
        assert row["bottomed"] == any(u["bottomed"] for u in s["units"])
        assert row["leftRange"] == (s["stopped"] is not None)


def test_the_hidden_worker_landed_from_the_bytes_sent(cluster, on_cluster, user):
    def probe():
        return (user / "my_uav" / "my_uav.xml").exists()

    with cluster.client() as c:
        seen = c.run(probe)
        names = {w["name"]: a for a, w in c.scheduler_info()["workers"].items()}
    assert not seen[names["hidden"]] and seen[names["plain"]]
    unpacked = list((cluster.tmp / "cache-hidden").glob("aircraft-*/my_uav/my_uav.xml"))
    assert unpacked and unpacked[0].read_bytes() == (user / "my_uav" / "my_uav.xml").read_bytes()


def test_the_results_carry_units_and_the_fmus_guids(on_cluster):
    out, r = on_cluster
    t = pq.read_table(out / "results.parquet")
    unit = {f.name: (f.metadata or {}).get(b"unit") for f in t.schema}
    assert unit["LEFT_MAIN.peakVerticalForce"] == b"N" and unit["NOSE.maxStroke"] == b"m"
    assert unit["sinkSpeed"] == b"m/s" and unit["mass"] == b"kg" and unit["RIGHT_MAIN.gear.c_d"] == b"N.s/m"
    meta = json.loads(t.schema.metadata[b"fourbar.campaign"])
    assert [c["model"] for c in meta["components"]] == ["FourBarLandingGearStroke", "LandingWheel"]
    assert "8 landings (4 ok, 4 failed)" in r.stdout
    assert "cannot carry its static load" in (out / "report.md").read_text()


def test_a_stopped_campaign_resumes_to_the_uninterrupted_file(cluster, spec, on_cluster, tmp_path):
    """Stopped after 2 parts (the test-only setting: the point is known, no timing), the rerun
    runs only the 2 missing batches and writes the uninterrupted run's file."""
    out = tmp_path / "out"
    env = dict(os.environ, FOURBAR_CAMPAIGN_TEST_STOP_AFTER="2")
    r = campaign(spec, "--out", out, "--scheduler", cluster.address, check=False, env=env)
    assert r.returncode == 130, r.stdout + r.stderr
    assert "Traceback" not in r.stderr and "rerun the same command" in r.stderr
    parts = parts_of(out)
    assert len(parts) == 2 and not (out / "results.parquet").exists()
    before = {q.name: q.stat().st_mtime_ns for q in parts}
    r = campaign(spec, "--out", out, "--scheduler", cluster.address)
    assert "2 already done" in r.stdout and "2 of 4 batches run" in (out / "report.md").read_text()
    assert all(q.stat().st_mtime_ns == before[q.name] for q in parts)
    whole, _ = on_cluster
    assert (out / "results.parquet").read_bytes() == (whole / "results.parquet").read_bytes()


def test_a_local_cluster_writes_the_same_file(spec, on_cluster, tmp_path):
    out = tmp_path / "local"
    campaign(spec, "--out", out, "--workers", "1")
    whole, _ = on_cluster
    assert (out / "results.parquet").read_bytes() == (whole / "results.parquet").read_bytes()


@pytest.mark.parametrize(
    "over, extra, expected",
    [
        ({"aircraft": "no_such_plane"}, "", "aircraft: unknown aircraft 'no_such_plane'"),
        ({"condition": '"sideways"'}, "", "condition = 'sideways': must be one of level, tail-down"),
        ({}, '"TAIL.gear.c_d" = { values = [1.0] }\n', "aircraft fourbar_uav has no BOGEY contact 'TAIL'"),
        ({}, '"NOSE.gear.nope" = { values = [1.0] }\n', "FourBarLandingGearStroke has no parameter 'nope'"),
        ({}, "airspeed = { uniform = [0.0, 10.0] }\n", "vary: airspeed = 0: must be positive"),
        ({"kind": '"drop"'}, "", "kind = 'drop': must be 'jsbsim-landing'"),
    ],
)
def test_a_bad_spec_is_one_line_and_exit_2(tmp_path, over, extra, expected):
    over = dict(over)
    text = spec_text(over.pop("aircraft", "fourbar_uav"), **over).replace("[vary]\n", "[vary]\n" + extra)
    if "condition" in over:
        text = text.replace('condition = { values = ["level", "one-wheel"] }\n', "")
    spec = tmp_path / "bad.toml"
    spec.write_text(text)
    r = campaign(spec, "--out", tmp_path / "out", check=False)
    assert r.returncode == 2, r.stdout + r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    assert expected in lines[0], lines[0]
    assert not (tmp_path / "out").exists()


def test_the_docs_example_spec_loads():
    from fourbar.campaign import cli, spec

    s = spec.load_any(REPO / "docs" / "campaigns" / "uav-landings.toml", cli._variables)
    assert s.kind == "jsbsim-landing" and s.units == ["NOSE", "LEFT_MAIN", "RIGHT_MAIN"]
    assert s.conditions == ["level", "tail-down", "one-wheel"]
    # docs/landing.md shows it as it is (without its two lines of how to run it)
    body = "".join((REPO / "docs" / "campaigns" / "uav-landings.toml").read_text().splitlines(True)[2:])
    assert f"```toml\n{body}```" in (REPO / "docs" / "landing.md").read_text()


def test_a_landing_spec_path_is_resolved_from_the_spec_folder(tmp_path):
    from fourbar.campaign import cli, spec

    folder = tmp_path / "planes" / "my_uav"
    folder.mkdir(parents=True)
    shutil.copy(UAV / "fourbar_uav.xml", folder / "my_uav.xml")
    (tmp_path / "s.toml").write_text(spec_text("planes/my_uav/my_uav.xml"))
    s = spec.load_any(tmp_path / "s.toml", cli._variables)
    assert s.aircraft == "my_uav" and s.units == ["NOSE", "LEFT_MAIN", "RIGHT_MAIN"]
