"""scripts/campaign on a real Dask cluster started here: a `dask scheduler`
and `dask worker` processes on 127.0.0.1 (bounded: the scheduler stops when
idle, the workers when it is gone, and the test ends them), one of them in a
mount namespace where the checkout's target/ is an empty tmpfs.

- the campaign's rows on the cluster: complete, the refused landings failed
  rows with the FMU's message, the same bits as cosim.py's master;
- the worker without target/ ran batches from the FMU bytes the campaign sent;
- the same file whatever the number of workers (cluster of 2, local of 1);
- a worker killed mid-run: every row once;
- a campaign interrupted (SIGINT) and rerun: only the missing batches, the
  same final file as an uninterrupted run;
- spec refusals: one line per problem, no traceback."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

try:
    import fourbar_campaign._engine  # noqa: F401
    import pyarrow.parquet as pq
except ImportError as error:
    raise ImportError(
        f"{error}: run scripts/python-env (it installs pyarrow and builds the campaign engine)"
    ) from error

REPO = Path(__file__).resolve().parents[2]
SSP = REPO / "target" / "ssp" / "DropTest.ssp"
VENV = REPO / ".venv" / "bin"
SMOKE = REPO / "tests" / "campaign" / "smoke.toml"
sys.path.insert(0, str(REPO / "scripts"))

CI = os.environ.get("CI") == "true"
PYTHON = str(VENV / "python")


def spec_text(**over):
    base = {
        "name": '"t"',
        "system": f'"{SSP}"',
        "stop_time": "0.05",
        "step": "1e-5",
        "samples": "40",
        "seed": "3",
        "sampler": '"sobol"',
        "batch_size": "5",
    }
    base.update(over)
    head = "\n".join(f"{k} = {v}" for k, v in base.items() if v is not None)
    return (
        head
        + """
[fixed]
"rig.liftFactor" = 0.5
[vary]
"rig.sinkSpeed" = { uniform = [1.0, 3.0] }
"rig.mass"      = { normal = [40.0, 30.0] }
"gear.c_d"      = { values = [0.0, 1000.0, 2000.0] }
[limits]
inertiaLoadFactor = 8.0
"""
    )


def write(tmp_path, text, name="spec.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def campaign(*args, check=True, **kw):
    r = subprocess.run(
        [PYTHON, "-m", "fourbar_campaign.cli", *map(str, args)], capture_output=True, text=True, timeout=300, **kw
    )
    if check:
        assert r.returncode == 0, r.stdout + r.stderr
    return r


class Cluster:
    """A dask scheduler and workers, started and ended by the test."""

    def __init__(self, tmp):
        self.tmp = tmp
        self.procs = {}
        sched_file = tmp / "scheduler.json"
        self.procs["scheduler"] = subprocess.Popen(
            [
                str(VENV / "dask"),
                "scheduler",
                "--host",
                "127.0.0.1",
                "--port",
                "0",
                "--no-dashboard",
                "--scheduler-file",
                str(sched_file),
                "--idle-timeout",
                "300",
            ],
            stdout=subprocess.DEVNULL,
            stderr=open(tmp / "scheduler.log", "w"),
            start_new_session=True,
        )
        deadline = time.monotonic() + 60
        while not sched_file.is_file() and time.monotonic() < deadline:
            time.sleep(0.2)
        import json

        self.address = json.loads(sched_file.read_text())["address"]

    def worker(self, name, hide_target=False):
        env = dict(os.environ, FOURBAR_CAMPAIGN_CACHE=str(self.tmp / f"cache-{name}"))
        cmd = [
            str(VENV / "dask"),
            "worker",
            self.address,
            "--name",
            name,
            "--nthreads",
            "1",
            "--no-nanny",
            "--no-dashboard",
            "--death-timeout",
            "30",
            "--local-directory",
            str(self.tmp / f"dask-{name}"),
        ]
        if hide_target:
            # A worker that cannot see the checkout's target/: a tmpfs over it
            # in a mount namespace of its own.
            cmd = [
                "unshare",
                "--mount",
                "sh",
                "-c",
                f'mount -t tmpfs tmpfs "{REPO / "target"}" && exec "$0" "$@"',
                *cmd,
            ]
        p = subprocess.Popen(
            cmd, stdout=subprocess.DEVNULL, stderr=open(self.tmp / f"{name}.log", "w"), env=env, start_new_session=True
        )
        self.procs[name] = p
        return p

    def client(self):
        from dask.distributed import Client

        return Client(self.address, timeout="30s")

    def wait_for(self, n):
        with self.client() as c:
            c.wait_for_workers(n, timeout=60)

    def kill(self, name):
        p = self.procs.pop(name)
        os.killpg(p.pid, signal.SIGKILL)
        p.wait(timeout=30)

    def close(self):
        for name in list(self.procs)[::-1]:
            p = self.procs.pop(name)
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    os.killpg(p.pid, signal.SIGKILL)
                    p.wait()


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    if not SSP.is_file():
        pytest.fail(f"{SSP} not found: run `cargo build --release` first", pytrace=False)
    if os.geteuid() != 0:
        if CI:
            pytest.fail("the hidden-target worker needs root (unshare --mount)")
        pytest.skip("the hidden-target worker needs root (unshare --mount)")
    c = Cluster(tmp_path_factory.mktemp("cluster"))
    try:
        c.worker("plain")
        c.worker("hidden", hide_target=True)
        c.wait_for(2)
        yield c
    finally:
        c.close()


@pytest.fixture(scope="module")
def on_cluster(cluster, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("run")
    spec = write(tmp, spec_text())
    r = campaign(spec, "--out", tmp / "out", "--scheduler", cluster.address)
    return tmp / "out", r


def test_hidden_worker_sees_no_target_and_runs_batches(cluster, on_cluster):
    from fourbar_campaign import worker

    def probe():
        return (REPO / "target" / "fmu").exists(), worker.opened()

    with cluster.client() as c:
        info = c.run(probe)
        names = {w["name"]: a for a, w in c.scheduler_info()["workers"].items()}
    seen, opened = info[names["hidden"]]
    assert not seen, "the hidden worker sees target/"
    assert opened and all("cache-hidden" in folder for _, folder in opened), opened
    assert info[names["plain"]][0]


def test_rows_complete_failed_rows_and_metadata(on_cluster):
    out, r = on_cluster
    t = pq.read_table(out / "results.parquet")
    d = t.to_pydict()
    assert d["sample"] == list(range(40))
    assert "dashboard" in r.stdout  # its address, or that the scheduler has none
    assert "ETA" in r.stderr and "8/8 batches" in r.stderr, r.stderr
    failed = [i for i, s in enumerate(d["status"]) if s == "failed"]
    assert failed, "normal(40, 30) reaches below 0 kg"
    for i in failed:
        assert d["rig.mass"][i] <= 0 and "mass" in d["message"][i] and "must be positive" in d["message"][i]
        assert d["pass"][i] is False
    for i, s in enumerate(d["status"]):
        if s == "ok":
            assert d["inertiaLoadFactor"][i] == d["peakLoadFactor"][i] + 0.5
            assert d["pass"][i] == (d["inertiaLoadFactor"][i] <= 8.0)
    import json

    meta = json.loads(t.schema.metadata[b"fourbar.campaign"])
    assert [c["name"] for c in meta["components"]] == ["rig", "gear"]
    assert all(c["guid"].startswith("{") for c in meta["components"])
    assert meta["project_version"]
    assert (out / "report.md").is_file() and (out / "figures" / "exceedance.png").is_file()
    assert "pass_map.png" not in (out / "report.md").read_text() or (out / "figures" / "pass_map.png").is_file()


def test_rows_bit_for_bit_with_cosim(on_cluster):
    from drop_test_report.cosim import Session

    out, _ = on_cluster
    d = pq.read_table(out / "results.parquet").to_pydict()
    ok = [i for i, s in enumerate(d["status"]) if s == "ok"][:3]
    with Session() as s:
        for i in ok:
            ref = s.land(
                step_size=1e-5,
                stop_time=0.05,
                liftFactor=0.5,
                sinkSpeed=d["rig.sinkSpeed"][i],
                mass=d["rig.mass"][i],
                c_d=d["gear.c_d"][i],
            )
            k = int(np.argmax(ref.stroke))
            assert d["maxStroke"][i] == ref.stroke[k]
            assert d["timeOfMaxStroke"][i] == ref.t[k]
            assert d["peakForce"][i] == ref.force.max()
            assert d["peakLoadFactor"][i] == ref.force.max() / (d["rig.mass"][i] * 9.81)


def test_same_file_whatever_the_workers(on_cluster, tmp_path):
    out, _ = on_cluster
    spec = write(tmp_path, spec_text())
    r = campaign(spec, "--out", tmp_path / "one", "--workers", "1")
    assert "a local cluster of 1 workers; dashboard: http://127.0.0.1:" in r.stdout, r.stdout
    assert (tmp_path / "one" / "results.parquet").read_bytes() == (out / "results.parquet").read_bytes()


def test_worker_killed_mid_run(cluster, tmp_path):
    # 120 landings of 0.3 s with a damper (no early stop), in 40 batches of 3
    spec = write(
        tmp_path,
        spec_text(samples="120", stop_time="0.3", batch_size="3")
        .replace("{ values = [0.0, 1000.0, 2000.0] }", "{ values = [3000.0] }")
        .replace("normal = [40.0, 30.0]", "uniform = [35.0, 45.0]"),
    )
    victim = cluster.worker("victim")
    cluster.wait_for(3)
    out = tmp_path / "out"
    p = subprocess.Popen(
        [PYTHON, "-m", "fourbar_campaign.cli", str(spec), "--out", str(out), "--scheduler", cluster.address],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    with cluster.client() as c:
        address = next(a for a, w in c.scheduler_info()["workers"].items() if w["name"] == "victim")
        deadline = time.monotonic() + 120
        # kill it while it runs a batch, once some batches are written
        while (
            time.monotonic() < deadline
            and p.poll() is None
            and not (len(list((out / "parts").glob("batch-*.parquet"))) >= 2 and c.processing([address])[address])
        ):
            time.sleep(0.01)
        busy = c.processing([address])[address]
        done_at_kill = len(list((out / "parts").glob("batch-*.parquet")))
        cluster.kill("victim")
    assert busy, "the victim had a batch when killed"
    assert victim.returncode == -signal.SIGKILL, f"the victim ended by itself ({victim.returncode})"
    stdout, stderr = p.communicate(timeout=300)
    assert p.returncode == 0, stdout + stderr
    assert done_at_kill < 40, "the worker was killed before the campaign ended"
    d = pq.read_table(out / "results.parquet").to_pydict()
    assert d["sample"] == list(range(120))
    assert all(s == "ok" for s in d["status"])
    assert len(list((out / "parts").glob("batch-*.parquet"))) == 40


def test_interrupted_campaign_resumes_to_the_same_file(cluster, tmp_path):
    # 200 batches: enough that the interrupt lands mid-run on an idle machine too
    # (120 landings could all finish between the second part and the signal).
    text = spec_text(samples="600", stop_time="0.3", batch_size="3").replace(
        "{ values = [0.0, 1000.0, 2000.0] }", "{ values = [3000.0] }"
    )
    spec = write(tmp_path, text)
    out = tmp_path / "out"
    p = subprocess.Popen(
        [PYTHON, "-m", "fourbar_campaign.cli", str(spec), "--out", str(out), "--scheduler", cluster.address],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 120
    while len(list((out / "parts").glob("batch-*.parquet"))) < 2 and time.monotonic() < deadline and p.poll() is None:
        time.sleep(0.01)
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=120)
    parts = sorted((out / "parts").glob("batch-*.parquet"))
    assert p.returncode == 130, f"exit {p.returncode}, {len(parts)} parts:\n{stdout}{stderr}"
    assert "Traceback" not in stderr and "rerun the same command" in stderr
    assert 2 <= len(parts) < 200 and not (out / "results.parquet").exists()
    before = {q.name: q.stat().st_mtime_ns for q in parts}
    r = campaign(spec, "--out", out, "--scheduler", cluster.address)
    assert f"{len(parts)} already done" in r.stdout
    for q in parts:
        assert q.stat().st_mtime_ns == before[q.name], f"{q.name} was run again"
    whole = tmp_path / "whole"
    campaign(spec, "--out", whole, "--scheduler", cluster.address)
    assert (out / "results.parquet").read_bytes() == (whole / "results.parquet").read_bytes()


def test_scripts_campaign_smoke(tmp_path):
    """The README's command on the repository's small campaign."""
    r = subprocess.run(
        [str(REPO / "scripts" / "campaign"), str(SMOKE), "--out", str(tmp_path / "smoke"), "--workers", "2"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    assert "40 landings" in r.stdout


@pytest.mark.parametrize(
    "over,extra,expected",
    [
        ({}, '"rig.nosuch" = { uniform = [1, 2] }', "vary: rig.nosuch: rig has no variable 'nosuch'"),
        ({}, '"wing.mass" = { uniform = [1, 2] }', "vary: wing.mass: no component 'wing'"),
        ({}, '"rig.stroke" = { uniform = [1, 2] }', "vary: rig.stroke is an output, not a parameter"),
        ({}, '"gear.k_s" = { uniform = [2e5, 1e5] }', "lo > hi"),
        ({}, '"gear.k_s" = { uniform = [1e5, inf] }', "not a finite number"),
        ({}, '"gear.k_s" = { uniform = [1e5] }', "needs 2 numbers"),
        ({}, '"gear.k_s" = { normal = [1e5, 0] }', "normal sigma = 0 must be > 0"),
        ({}, '"gear.k_s" = { values = [] }', "values is an empty list"),
        ({"system": '"nowhere/none.ssp"'}, "", "system: nowhere/none.ssp: no such file"),
        ({"sampler": '"halton"'}, "", "sampler = 'halton': must be one of sobol, random, lhs, grid"),
    ],
)
def test_spec_refusals(tmp_path, over, extra, expected):
    from fourbar_campaign import cli
    from fourbar_campaign import spec as spec_mod

    text = spec_text(**over).replace("[limits]", extra + "\n[limits]")
    with pytest.raises(spec_mod.SpecError) as e:
        spec_mod.load(write(tmp_path, text), cli._variables)
    assert any(expected in line for line in e.value.errors), e.value.errors
    assert all("\n" not in line for line in e.value.errors)


def test_spec_refusal_on_the_command_line(tmp_path):
    text = spec_text(stop_time="-1").replace("[limits]", '"gear.k_s" = { uniform = [2e5, 1e5] }\n[limits]\nnope = 1')
    r = campaign(write(tmp_path, text), "--out", tmp_path / "out", check=False)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 3, r.stderr
    assert "stop_time = -1" in lines[0] and "lo > hi" in lines[1] and "unknown figure 'nope'" in lines[2]
    assert "Traceback" not in r.stderr and not (tmp_path / "out").exists()


def test_samplers_deterministic_from_the_seed(tmp_path):
    from fourbar_campaign import cli, sampling
    from fourbar_campaign import spec as spec_mod

    for sampler in ("sobol", "random", "lhs", "grid"):
        s = spec_mod.load(write(tmp_path, spec_text(sampler=f'"{sampler}"')), cli._variables)
        names, a = sampling.draw(s)
        _, b = sampling.draw(s)
        assert names == ["rig.sinkSpeed", "rig.mass", "gear.c_d"]
        assert np.array_equal(a, b)
        assert ((a[:, 0] >= 1.0) & (a[:, 0] <= 3.0)).all()
        assert set(a[:, 2]) <= {0.0, 1000.0, 2000.0}
        if sampler == "grid":
            # 3 c_d values x L x L within 40 landings: L = 3
            assert len(a) == 27 and set(a[:, 0]) == {1.0, 2.0, 3.0}
        else:
            assert len(a) == 40
