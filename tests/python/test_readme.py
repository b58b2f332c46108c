"""The README's fmpy example and its matplotlib plot run as printed
(headless: matplotlib's Agg backend), on the packaged FMU."""

import os
import re
import subprocess
import sys

from conftest import REPO

README_FMU = '"target/fmu/FourBarLandingGear.fmu"'


def _section_code(title):
    text = (REPO / "README.md").read_text()
    start = text.index(f"## {title}\n")
    end = text.find("\n## ", start + 1)
    blocks = re.findall(r"```python\n(.*?)```", text[start:end], re.S)
    assert blocks, f"README section {title!r} has no python block"
    return "\n".join(blocks)


def test_fmpy_example_and_matplotlib_plot_run(fmu_path, tmp_path):
    code = _section_code("Using it from fmpy")
    assert README_FMU in code, "the README example no longer names the FMU as the test expects"
    script = tmp_path / "readme_example.py"
    script.write_text(code.replace(README_FMU, repr(fmu_path)))
    env = dict(os.environ, MPLBACKEND="Agg")
    env.pop("DISPLAY", None)
    run = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env,
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    # the example prints the last deflection in m: 40 kg plus ~3000 N on k_s = 1.2e5 N/m
    assert 0.0 < float(run.stdout.split()[-1]) < 0.2, run.stdout
    png = tmp_path / "load_deflection.png"
    assert png.is_file() and png.read_bytes().startswith(b"\x89PNG"), "the plot was not written"
