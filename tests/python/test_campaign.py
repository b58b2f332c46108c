"""`fourbar campaign` (scripts/campaign) on a real Dask cluster started here: a `dask scheduler`
and `dask worker` processes on 127.0.0.1 (bounded: the scheduler stops when
idle, the workers when it is gone, and the test ends them), one of them in a
mount namespace where the checkout's target/ is an empty tmpfs.

- the campaign's rows on the cluster: complete, the refused landings failed
  rows with the FMU's message and null figures and flags, the limits each row
  exceeds, the SSP's bound parameters, each field's unit, the same bits as
  cosim.py's master;
- the worker without target/ ran batches from the FMU bytes the campaign sent;
- the same file whatever the number of workers (cluster of 2, local of 1);
- a worker killed while it holds a batch: every row once;
- a campaign stopped after k parts (the test-only setting) and rerun: only the
  missing batches, the same final file as an uninterrupted run; and a real
  SIGINT mid-run, which cannot race: a worker that never finishes its batch
  holds the campaign open, by construction;
- the step rule: a coarse step refused with the largest step allowed, or run
  with --allow-coarse-step and marked; an unstable landing a failed row;
- exit status 3 when every landing failed, and the report then;
- spec refusals: one line per problem, no traceback (bounds, samples = 0, a
  missing system with the path looked for).

No test here depends on the machine's speed: where a test must catch a
campaign mid-run, a worker that hangs in its batch keeps it there."""

import json
import os
import signal
import subprocess
import time
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest

try:
    import fourbar._engine  # noqa: F401
    import pyarrow.parquet as pq
except ImportError as error:
    raise ImportError(
        f"{error}: run scripts/python-env (it installs pyarrow and builds the campaign engine)"
    ) from error

REPO = Path(__file__).resolve().parents[2]
SSP = REPO / "target" / "ssp" / "DropTest.ssp"
TWO_MASS_SSP = REPO / "target" / "ssp" / "DropTestTwoMass.ssp"
VENV = REPO / ".venv" / "bin"
SMOKE = REPO / "tests" / "campaign" / "smoke.toml"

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
        [PYTHON, "-m", "fourbar", "campaign", *map(str, args)], capture_output=True, text=True, timeout=300, **kw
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

    def worker(self, name, hide_target=False, hide=None):
        """A worker; hide_target: the checkout's target/ is an empty tmpfs for it
        (hide: that folder instead)."""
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
        hidden = REPO / "target" if hide_target else hide
        if hidden is not None:
            # A worker that cannot see the checkout's target/ (or `hide`): a tmpfs
            # over it in a mount namespace of its own.
            cmd = [
                "unshare",
                "--mount",
                "sh",
                "-c",
                f'mount -t tmpfs tmpfs "{hidden}" && exec "$0" "$@"',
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


def hang_batches(cluster, name):
    """Makes worker `name` hang in every batch it is given, until it is
    killed: while it holds one, no campaign can finish. (The task names
    fourbar.campaign.worker.run_batch, which the worker looks up when the task
    arrives: patched here before any does.)"""

    def patch():
        import threading

        from fourbar.campaign import worker

        def hanging(*args, **kwargs):
            threading.Event().wait()

        worker.run_batch = hanging
        return True

    with cluster.client() as c:
        address = next(a for a, w in c.scheduler_info()["workers"].items() if w["name"] == name)
        assert c.run(patch, workers=[address]) == {address: True}
    return address


def holds_a_batch(cluster, address):
    with cluster.client() as c:
        return bool(c.processing([address])[address])


def parts_of(out):
    return sorted((out / "parts").glob("batch-*.parquet"))


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    if not SSP.is_file():
        pytest.fail(f"{SSP} not found: run `cargo run --release` first", pytrace=False)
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
    from fourbar.campaign import worker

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
        # nothing was computed: null, not False or NaN
        assert d["snapThrough"][i] is None and d["bottomed"][i] is None
        assert d["maxStroke"][i] is None and d["failedLimits"][i] is None
    for i, s in enumerate(d["status"]):
        if s == "ok":
            assert d["inertiaLoadFactor"][i] == d["peakLoadFactor"][i] + 0.5
            assert d["pass"][i] == (d["inertiaLoadFactor"][i] <= 8.0)
            assert d["failedLimits"][i] == ([] if d["inertiaLoadFactor"][i] <= 8.0 else ["inertiaLoadFactor"])
            assert isinstance(d["snapThrough"][i], bool) and isinstance(d["bottomed"][i], bool)
    assert any(d["failedLimits"][i] for i in range(40)), "some landings exceed n = 8"

    meta = json.loads(t.schema.metadata[b"fourbar.campaign"])
    assert [c["name"] for c in meta["components"]] == ["rig", "gear"]
    assert all(c["guid"].startswith("{") for c in meta["components"])
    assert meta["project_version"]
    assert (out / "report.md").is_file() and (out / "figures" / "exceedance.png").is_file()
    assert "pass_map.png" not in (out / "report.md").read_text() or (out / "figures" / "pass_map.png").is_file()


def ssd_bindings(ssp):
    """{component.variable: value} of the SSD's parameter bindings, read with
    ElementTree (not the engine)."""
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    out = {}
    for c in root.iter("{http://ssp-standard.org/SSP1/SystemStructureDescription}Component"):
        for p in c.iter("{http://ssp-standard.org/SSP1/SystemStructureParameterValues}Parameter"):
            (v,) = list(p)
            tag, text = v.tag.split("}")[1], v.get("value")
            out[f"{c.get('name')}.{p.get('name')}"] = (
                text == "true" if tag == "Boolean" else int(text) if tag == "Integer" else float(text)
            )
    return out


def model_units(ssp):
    """{component.variable: unit} from the FMUs' modelDescription.xml in the SSP."""
    units = {}
    with zipfile.ZipFile(ssp) as z:
        ssd = ET.fromstring(z.read("SystemStructure.ssd"))
        for c in ssd.iter("{http://ssp-standard.org/SSP1/SystemStructureDescription}Component"):
            import io

            with zipfile.ZipFile(io.BytesIO(z.read(c.get("source")))) as fmu:
                md = ET.fromstring(fmu.read("modelDescription.xml"))
            for sv in md.iter("ScalarVariable"):
                real = sv.find("Real")
                if real is not None and real.get("unit"):
                    units[f"{c.get('name')}.{sv.get('name')}"] = real.get("unit")
    return units


def test_rows_carry_the_bound_parameters_and_every_unit(on_cluster):
    """The SSP's bound parameters (geometry, the rig's nominal landing) the
    spec neither fixes nor varies are columns with the file's value; every
    parameter's field has its modelDescription unit, every figure its own."""
    from fourbar.campaign import columns, worker

    out, _ = on_cluster
    t = pq.read_table(out / "results.parquet")
    bound = ssd_bindings(SSP)
    spec_names = {"rig.liftFactor", "rig.sinkSpeed", "rig.mass", "gear.c_d"}
    assert set(bound) - spec_names == {"gear.a", "gear.b", "gear.L0", "gear.k_s"}, bound
    for k, v in bound.items():
        if k not in spec_names:
            assert set(t.column(k).to_pylist()) == {v}, k
    units = model_units(SSP)
    for k in set(bound) | spec_names:
        assert t.schema.field(k).metadata[b"unit"].decode() == units[k], k
    assert units["gear.k_s"] == "N/m" and units["rig.sinkSpeed"] == "m/s"
    for k in worker.FIGURES:
        assert t.schema.field(k).metadata[b"unit"].decode() == columns.FIGURE_UNITS[k], k
    assert t.schema.field("maxStroke").metadata[b"unit"] == b"m"
    assert t.schema.field("peakForce").metadata[b"unit"] == b"N"
    assert t.schema.field("omegaH").metadata[b"unit"] == b"1"
    report = (out / "report.md").read_text()
    assert "| rig.sinkSpeed (m/s) | rig.mass (kg) | gear.c_d (N.s/m) | maxStroke (m) | peakForce (N) |" in report


def test_every_figure_has_a_unit():
    from fourbar.campaign import columns, worker

    assert set(worker.FIGURES) <= set(columns.FIGURE_UNITS)


def test_rows_bit_for_bit_with_cosim(on_cluster):
    from oracle.cosim import Session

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


def wait_until(condition, p, what, timeout=120):
    """Polls condition() while the campaign p runs (the timeout only guards
    against a hang: nothing here is timed)."""
    deadline = time.monotonic() + timeout
    while not condition():
        assert p.poll() is None, f"the campaign ended before {what}: " + "".join(p.communicate())
        assert time.monotonic() < deadline, f"no {what} in {timeout} s"
        time.sleep(0.02)


def test_worker_killed_mid_run(cluster, tmp_path):
    """A worker that hangs in its batch (so it still holds it when killed, and
    the campaign cannot end before: no race) is killed once two parts are
    written: Dask runs its batches elsewhere, and every row is there once."""
    spec = write(
        tmp_path,
        spec_text(samples="40", batch_size="2").replace("normal = [40.0, 30.0]", "uniform = [35.0, 45.0]"),
    )
    victim = cluster.worker("victim")
    try:
        cluster.wait_for(3)
        address = hang_batches(cluster, "victim")
        out = tmp_path / "out"
        p = subprocess.Popen(
            [PYTHON, "-m", "fourbar", "campaign", str(spec), "--out", str(out), "--scheduler", cluster.address],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        wait_until(lambda: len(parts_of(out)) >= 2 and holds_a_batch(cluster, address), p, "victim's batch")
        assert p.poll() is None and len(parts_of(out)) < 20
    finally:
        cluster.kill("victim")
    assert victim.poll() is not None
    assert victim.returncode == -signal.SIGKILL, f"the victim ended by itself ({victim.returncode})"
    stdout, stderr = p.communicate(timeout=300)
    assert p.returncode == 0, stdout + stderr
    d = pq.read_table(out / "results.parquet").to_pydict()
    assert d["sample"] == list(range(40))
    assert all(s == "ok" for s in d["status"])
    assert len(parts_of(out)) == 20


def test_interrupted_campaign_resumes_to_the_same_file(cluster, tmp_path):
    """Stopped after 3 parts as if interrupted (the test-only setting, so the
    point is known), the rerun runs only the 5 missing batches and writes the
    file of an uninterrupted run."""
    spec = write(tmp_path, spec_text())
    out = tmp_path / "out"
    env = dict(os.environ, FOURBAR_CAMPAIGN_TEST_STOP_AFTER="3")
    r = campaign(spec, "--out", out, "--scheduler", cluster.address, check=False, env=env)
    parts = parts_of(out)
    assert r.returncode == 130, r.stdout + r.stderr
    assert "Traceback" not in r.stderr and "rerun the same command" in r.stderr
    assert len(parts) == 3 and not (out / "results.parquet").exists()
    before = {q.name: q.stat().st_mtime_ns for q in parts}
    r = campaign(spec, "--out", out, "--scheduler", cluster.address)
    assert "3 already done" in r.stdout and "5 of 8 batches run" in (out / "report.md").read_text()
    for q in parts:
        assert q.stat().st_mtime_ns == before[q.name], f"{q.name} was run again"
    whole = tmp_path / "whole"
    campaign(spec, "--out", whole, "--scheduler", cluster.address)
    assert (out / "results.parquet").read_bytes() == (whole / "results.parquet").read_bytes()


def test_sigint_mid_run_keeps_the_parts_and_the_rerun_finishes(cluster, tmp_path):
    """A real Ctrl-C: sent once the first part is written, while a worker that
    hangs in its batch holds the campaign open (it cannot have ended: by
    construction, not by timing). Exit 130, one line, the parts kept; with that
    worker gone, the same command finishes the campaign."""
    spec = write(tmp_path, spec_text())
    victim = cluster.worker("stuck")
    out = tmp_path / "out"
    try:
        cluster.wait_for(3)
        address = hang_batches(cluster, "stuck")
        p = subprocess.Popen(
            [PYTHON, "-m", "fourbar", "campaign", str(spec), "--out", str(out), "--scheduler", cluster.address],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        wait_until(lambda: len(parts_of(out)) >= 1 and holds_a_batch(cluster, address), p, "first part")
        p.send_signal(signal.SIGINT)
        stdout, stderr = p.communicate(timeout=120)
    finally:
        cluster.kill("stuck")
    assert victim.poll() is not None
    parts = parts_of(out)
    assert p.returncode == 130, f"exit {p.returncode}, {len(parts)} parts:\n{stdout}{stderr}"
    assert "Traceback" not in stderr and "rerun the same command" in stderr
    assert 1 <= len(parts) < 8 and not (out / "results.parquet").exists()
    r = campaign(spec, "--out", out, "--scheduler", cluster.address)
    assert f"{len(parts)} already done" in r.stdout
    d = pq.read_table(out / "results.parquet").to_pydict()
    assert d["sample"] == list(range(40))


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
    from fourbar.campaign import cli
    from fourbar.campaign import spec as spec_mod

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
    from fourbar.campaign import cli, sampling
    from fourbar.campaign import spec as spec_mod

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


# --------------------------------------------------------------------------
# the step rule, unstable landings, every landing failed


def two_mass_spec(tmp_path, step, samples=8, extra=""):
    """The user's campaign: DropTestTwoMass.ssp (its 1 kg wheel on the 1.5e5
    N/m tyre, the strut's top-out stop k_stop = 1e7 N/m under 35 to 45 kg)."""
    return write(
        tmp_path,
        f'name = "two-mass"\nsystem = "{TWO_MASS_SSP}"\nstop_time = 0.3\nstep = {step}\nsamples = {samples}\n'
        'seed = 1\nbatch_size = 4\n[vary]\n"rig.sinkSpeed" = { uniform = [1.0, 3.0] }\n'
        '"rig.mass" = { uniform = [35.0, 45.0] }\n' + extra + "[limits]\ninertiaLoadFactor = 8.0\nmaxStroke = 0.15\n",
    )


def test_the_step_rule_against_the_eigenfrequencies_of_the_two_mass_rig():
    """The rule's pairs against the eigenfrequencies of the linearised
    two-mass system (numpy's eigenvalues of M^-1 K): the wheel hanging on the
    top-out stop and the single mass on the stop exactly, the wheel on its tyre
    and the bottomed strut (the airframe held) exactly, and the fully coupled
    bottomed landing within 7 % (step_rule's docstring); and the README's and
    docs/model.md's numbers: 1e-4 s for 40 kg on the default stop, 3202 rad/s
    for the 1 kg wheel under 40 kg on the top-out stop."""
    from fourbar.campaign import step_rule

    assert step_rule.largest_step(40.0, 1e7) == pytest.approx(1e-4)
    omega, which = step_rule.fastest(40.0, 1e7, 1.0, 1.5e5)
    assert omega == pytest.approx(3202, abs=1) and step_rule.PAIRS[which] == "the two masses on the top-out stop"

    def fastest_mode(mass, stiffness):
        return np.sqrt(np.linalg.eigvals(np.linalg.solve(np.diag(mass), stiffness)).real.max())

    rng = np.random.default_rng(7)
    for _ in range(200):
        m2 = rng.uniform(0.2, 5)
        m1 = m2 * rng.uniform(5, 200)
        k, k_t = 10 ** rng.uniform(5, 8), 10 ** rng.uniform(4, 7)
        stop, tyre, top_out = step_rule.pairs(m1, k, m2, k_t)
        assert top_out == pytest.approx(fastest_mode([m1, m2], np.array([[k, -k], [-k, k]])), rel=1e-9)
        assert tyre == pytest.approx(np.sqrt((k_t + k) / m2), rel=1e-15)
        coupled = fastest_mode([m1, m2], np.array([[k, -k], [-k, k + k_t]]))
        assert coupled / 1.07 <= step_rule.fastest(m1, k, m2, k_t)[0] <= coupled
        assert stop == pytest.approx(fastest_mode([m1], np.array([[k]])), rel=1e-12)
    # per landing: arrays in, arrays out
    omega, _ = step_rule.fastest(np.array([35.0, 45.0]), 1e7, np.array([0.0, 1.0]), 1.5e5)
    assert omega.shape == (2,) and omega[0] == pytest.approx(np.sqrt(1e7 / 35)) and omega[1] > 3000


def test_a_coarse_step_is_refused_with_the_largest_step_allowed(tmp_path):
    r = campaign(two_mass_spec(tmp_path, "2e-3"), "--out", tmp_path / "out", check=False)
    assert r.returncode == 2, r.stdout + r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    # the lightest mass (35 kg) on the 1 kg wheel rings fastest: sqrt(k_stop (1/m1 + 1/m2))
    from fourbar.campaign import cli, sampling, spec

    s = spec.load(two_mass_spec(tmp_path, "2e-3"), cli._variables)
    _, values = sampling.draw(s)
    m1 = values[:, 1].min()
    largest = 0.05 / np.sqrt(1e7 * (1 / m1 + 1 / 1.0))
    assert "step = 0.002 s is too coarse for 8 of 8 landings" in lines[0], lines[0]
    assert f"allows at most {np.floor(largest * 1e7) / 1e7:.3g} s" in lines[0], (lines[0], largest)
    assert "--allow-coarse-step" in lines[0] and "use step = 1.5e-05 or less" in lines[0]
    assert not (tmp_path / "out").exists()
    # the step it names runs
    r = campaign(two_mass_spec(tmp_path, "1.5e-05", samples=2), "--out", tmp_path / "fine", "--workers", "1")
    assert "2 landings (2 ok, 0 failed)" in r.stdout


def test_coarse_step_allowed_marks_the_rows_and_unstable_landings_fail(tmp_path):
    """The user's campaign at 2e-3 s with --allow-coarse-step: every row says
    coarseStep and its omega h; the landings blow up (at 2e-3 s the stroke
    reached 9e74 m) and are failed rows with the reason, not ok; every landing
    failed: exit status 3, and the report shows the failed landings."""
    out = tmp_path / "out"
    r = campaign(two_mass_spec(tmp_path, "2e-3"), "--out", out, "--workers", "1", "--allow-coarse-step", check=False)
    assert r.returncode == 3, r.stdout + r.stderr
    assert "warning: step = 0.002 s is too coarse for 8 of 8 landings" in r.stdout
    assert "every landing failed" in r.stderr and "Traceback" not in r.stderr
    t = pq.read_table(out / "results.parquet")
    d = t.to_pydict()
    assert d["coarseStep"] == [True] * 8
    m1 = np.array(d["rig.mass"])
    np.testing.assert_allclose(d["omegaH"], 2e-3 * np.sqrt(1e7 * (1 / m1 + 1.0)), rtol=1e-12)
    assert d["status"] == ["failed"] * 8
    for i in range(8):
        assert "left the physical range" in d["message"][i], d["message"][i]
        assert "travel" in d["message"][i] or "top-out" in d["message"][i]
        assert d["maxStroke"][i] is None and d["peakForce"][i] is None and d["snapThrough"][i] is None
    report = (out / "report.md").read_text()
    worst = report.split("## Worst landings")[1].split("##")[0]
    assert "every one of the 8 landings failed" in worst and "|" not in worst, worst
    assert "## Failed landings (8)" in report and "left the physical range" in report
    assert "8 landings ran with a step coarser than the rule allows" in report


def test_a_campaign_where_every_landing_fails_exits_3(tmp_path):
    """Within the declared bounds (L0 > 0) but a geometry the gear refuses
    (L0 below b - a/2): every landing is a failed row with the FMU's reason."""
    text = spec_text(samples="4").replace("[fixed]", '[fixed]\n"gear.L0" = 0.05')
    out = tmp_path / "out"
    r = campaign(write(tmp_path, text), "--out", out, "--workers", "1", check=False)
    assert r.returncode == 3, r.stdout + r.stderr
    d = pq.read_table(out / "results.parquet").to_pydict()
    assert d["status"] == ["failed"] * 4 and all("L0" in m for m in d["message"])
    report = (out / "report.md").read_text()
    assert "every one of the 4 landings failed" in report and "L0 = 0.05 m must be at least" in report


def test_an_unstable_landing_is_a_failed_row_in_the_engine(tmp_path):
    """The engine alone: the two-mass landing at 2e-3 s stops where its state
    leaves the physical range, with the reason; at 1e-5 s it is ok."""
    from fourbar._engine import System

    s = System(str(TWO_MASS_SSP), str(tmp_path / "unpacked"))
    r = s.run([], 0.3, 2e-3)
    assert r["status"] == "failed" and r["steps"] == 0
    assert r["message"].startswith("t = ") and "left the physical range" in r["message"], r["message"]
    assert np.isnan(r["maxStroke"]) and r["snapThrough"] is None and r["bottomed"] is None
    ok = s.run([], 0.3, 1e-5)
    assert ok["status"] == "ok" and ok["maxStroke"] < 0.1 and ok["snapThrough"] is False


def test_report_counts_each_limit(on_cluster):
    out, _ = on_cluster
    d = pq.read_table(out / "results.parquet").to_pydict()
    over = sum(1 for i, s in enumerate(d["status"]) if s == "ok" and d["inertiaLoadFactor"][i] > 8.0)
    assert over > 0
    report = (out / "report.md").read_text()
    assert f"| `inertiaLoadFactor` (1) | 8 | {over} |" in report, report


def test_pass_map_ticks_do_not_run_together():
    """The design sweep's k_s axis (6e4 to 1.4e5 N/m): a few ticks in
    engineering notation, each label short."""
    from fourbar.campaign import report

    plt = report._plt()
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.scatter(np.linspace(6e4, 1.4e5, 9), np.linspace(0, 3000, 9))
    report._engineering_axis(ax.xaxis)
    report._engineering_axis(ax.yaxis)
    fig.canvas.draw()
    for axis in (ax.xaxis, ax.yaxis):
        labels = [t.get_text() for t in axis.get_ticklabels() if t.get_text()]
        assert 3 <= len(labels) <= 7 and all(len(x) <= 6 for x in labels), labels
    assert "100 k" in [t.get_text() for t in ax.xaxis.get_ticklabels()]
    plt.close(fig)


# --------------------------------------------------------------------------
# spec refusals and the README


def test_a_range_wholly_outside_the_bounds_is_refused_and_one_across_them_runs(tmp_path):
    text = spec_text().replace("[limits]", '"rig.liftFactor" = { uniform = [1.5, 2.0] }\n[limits]')
    text = text.replace('[fixed]\n"rig.liftFactor" = 0.5\n', "")
    r = campaign(write(tmp_path, text), "--out", tmp_path / "out", check=False)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    (line,) = r.stderr.strip().splitlines()
    assert "vary: rig.liftFactor: uniform [1.5, 2.0] is wholly outside its declared bounds (0 to 1" in line, line
    assert not (tmp_path / "out").exists()
    # across the bound: it runs, and the landings beyond it say why
    text = text.replace("uniform = [1.5, 2.0]", "uniform = [0.5, 1.5]").replace(
        "normal = [40.0, 30.0]", "uniform = [35.0, 45.0]"
    )
    out = tmp_path / "across"
    campaign(write(tmp_path, text), "--out", out, "--workers", "1")
    d = pq.read_table(out / "results.parquet").to_pydict()
    beyond = [i for i, x in enumerate(d["rig.liftFactor"]) if x > 1]
    assert beyond and all(d["status"][i] == "failed" and "liftFactor" in d["message"][i] for i in beyond)
    assert all(d["status"][i] == "ok" for i, x in enumerate(d["rig.liftFactor"]) if x <= 1)


def test_samples_zero_is_one_line(tmp_path):
    r = campaign(write(tmp_path, spec_text(samples="0")), "--out", tmp_path / "out", check=False)
    assert r.returncode == 2
    assert r.stderr.strip().splitlines() == [
        f"fourbar campaign: {tmp_path / 'spec.toml'}: samples = 0: must be a positive integer (the number of landings)"
    ]


def test_a_missing_system_names_the_path_it_looked_for(tmp_path):
    from fourbar.campaign import cli
    from fourbar.campaign import spec as spec_mod

    (tmp_path / "sub").mkdir()
    spec = write(tmp_path / "sub", spec_text(system='"../../target/ssp/DropTest.ssp"'))
    with pytest.raises(spec_mod.SpecError) as e:
        spec_mod.load(spec, cli._variables)
    (line,) = [x for x in e.value.errors if x.startswith("system:")]
    looked = (tmp_path / "sub" / "../../target/ssp/DropTest.ssp").resolve()
    assert f"looked for {looked}" in line and "resolved from the spec's folder" in line, line
    assert "cargo" not in line, "no build makes that file"
    # in a checkout whose build makes it: the command that does
    checkout = tmp_path / "checkout"
    (checkout / "docs").mkdir(parents=True)
    (checkout / "Cargo.toml").write_text("")
    spec = write(checkout / "docs", spec_text(system='"../target/ssp/DropTest.ssp"'))
    with pytest.raises(spec_mod.SpecError) as e:
        spec_mod.load(spec, cli._variables)
    (line,) = [x for x in e.value.errors if x.startswith("system:")]
    assert f"looked for {checkout / 'target' / 'ssp' / 'DropTest.ssp'}" in line
    assert f"`cargo run --release` in {checkout} builds it" in line, line


def readme_campaign_spec():
    text = (REPO / "README.md").read_text()
    section = text[text.index("## Landing campaigns\n") :]
    return section.split("```toml\n", 1)[1].split("```", 1)[0]


def test_the_readme_spec_saved_at_the_repository_root_loads():
    """The README's inline spec, saved as SPEC.toml at the repository root as
    it says (under another name here, not to clobber a user's), is a valid
    campaign: its system resolves from the spec's folder."""
    import tempfile

    from fourbar.campaign import cli
    from fourbar.campaign import spec as spec_mod

    text = readme_campaign_spec()
    assert "save it as SPEC.toml at the repository root" in (REPO / "README.md").read_text()
    with tempfile.NamedTemporaryFile("w", dir=REPO, prefix=".readme-spec-", suffix=".toml", delete=False) as f:
        f.write(text)
    try:
        s = spec_mod.load(Path(f.name), cli._variables)
    finally:
        os.unlink(f.name)
    assert s.system == SSP and s.samples == 2000 and set(s.vary) == {"rig.sinkSpeed", "rig.mass", "gear.k_s"}


def test_docs_campaigns_names_the_installed_version_and_the_exit_statuses():
    """docs/campaigns.md is generated with the installed fourbar package,
    whose version is the workspace's (Cargo.toml, the one place), and says the
    exit statuses."""
    import re
    import tomllib

    import fourbar

    workspace = tomllib.loads((REPO / "Cargo.toml").read_text())["workspace"]["package"]["version"]
    assert fourbar.__version__ == workspace
    page = (REPO / "docs" / "campaigns.md").read_text()
    assert re.search(r"`fourbar` (\S+) ", page).group(1) == workspace
    # the exit statuses, as the README and cli.py give them
    assert "3 when it ran but every landing failed" in page
    readme = (REPO / "README.md").read_text()
    assert "3 the campaign ran but every landing failed" in readme
