"""Each packaged FMU's page (documentation/index.html) renders in headless
Chromium (Debian's `chromium`, installed by scripts/system-deps): it loads
with no error reported by the page, and every image and every link into the
FMU resolves.

The check needs no DevTools connection: a copy of the page, in the FMU's
unpacked documentation folder, gets a first script that records every error
event (script errors, and resources that fail to load: the listener is on the
capture phase, where those arrive) and console.error call, and a last one that,
after the load event, writes what it found into the DOM. `--dump-dom` prints
that DOM; `--virtual-time-budget` lets the page finish loading first.
"""

import json
import os
import re
import shutil
import subprocess
import tempfile
import zipfile

import pytest
from conftest import REPO

FMU_DIR = REPO / os.environ.get("FMU_DIR", "target/fmu")
FMUS = ("FourBarLandingGear", "FourBarLandingGearStroke", "DropTestRig", "LandingWheel")

CHROMIUM_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--virtual-time-budget=10000",
)

RECORDER = """<script>
window.__pageErrors = [];
window.addEventListener("error", function (e) {
  var t = e.target;
  window.__pageErrors.push(t && t !== window && (t.src || t.href)
    ? "failed to load " + (t.src || t.href) : "error: " + e.message);
}, true);
(function () {
  var original = console.error;
  console.error = function () {
    window.__pageErrors.push("console.error: " + Array.prototype.join.call(arguments, " "));
    return original.apply(console, arguments);
  };
})();
</script>"""

REPORTER = """<script>
window.addEventListener("load", function () {
  var images = Array.prototype.map.call(document.images, function (img) {
    return {src: img.getAttribute("src"), ok: img.complete && img.naturalWidth > 0};
  });
  var out = document.createElement("pre");
  out.id = "__page_check";
  out.textContent = JSON.stringify({errors: window.__pageErrors, images: images,
                                    svgs: document.querySelectorAll("svg").length});
  document.body.appendChild(out);
});
</script>"""


def chromium():
    path = shutil.which("chromium") or shutil.which("chromium-browser")
    if path is None:
        reason = "chromium not found: scripts/system-deps installs Debian's chromium"
        if os.environ.get("CI", "").strip().lower() == "true":
            pytest.fail(f"CI=true and a test tool is missing: {reason}", pytrace=False)
        pytest.skip(reason)
    return path


def unpack(name, into):
    fmu = FMU_DIR / f"{name}.fmu"
    if not fmu.is_file():
        pytest.fail(f"{fmu} not found: run `cargo run --release` first", pytrace=False)
    with zipfile.ZipFile(fmu) as z:
        z.extractall(into)
    return into / "documentation" / "index.html"


def render(page):
    """The page's check result, from Chromium's DOM after the load."""
    html = page.read_text(encoding="utf-8")
    assert html.count("<head>") == 1 and html.count("</body>") == 1, "the page's head or body"
    checked = page.with_name("__checked.html")
    checked.write_text(
        html.replace("<head>", "<head>\n" + RECORDER, 1).replace("</body>", REPORTER + "\n</body>", 1),
        encoding="utf-8",
    )
    with tempfile.TemporaryDirectory() as profile:
        run = subprocess.run(
            [chromium(), *CHROMIUM_FLAGS, f"--user-data-dir={profile}", "--dump-dom", checked.as_uri()],
            capture_output=True,
            text=True,
            timeout=120,
        )
    assert run.returncode == 0, run.stderr[-2000:]
    found = re.search(r'<pre id="__page_check">(.*?)</pre>', run.stdout, re.S)
    assert found, "the page did not finish loading (no check result in the DOM)"
    text = found.group(1).replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", '"').replace("&amp;", "&")
    return json.loads(text)


@pytest.mark.parametrize("name", FMUS)
def test_the_fmu_page_renders_with_no_errors_and_every_image(name, tmp_path):
    page = unpack(name, tmp_path)
    result = render(page)
    assert result["errors"] == [], result["errors"]
    assert result["svgs"] >= 1, "the page's drawing is gone"
    broken = [img["src"] for img in result["images"] if not img["ok"]]
    assert broken == [], f"images that do not resolve: {broken}"
    # Every link into the FMU (the licence texts, other pages) names a file the FMU holds.
    html = page.read_text(encoding="utf-8")
    for href in re.findall(r'href="([^"#:]+)"', html):
        assert (page.parent / href).is_file(), f"{name}: the link {href} names no file in the FMU"


def test_the_check_sees_a_missing_image_and_a_script_error(tmp_path):
    """The checker itself: a page with a broken image and a throwing script fails it."""
    page = tmp_path / "documentation" / "index.html"
    page.parent.mkdir()
    page.write_text(
        "<!DOCTYPE html><html><head><title>t</title></head><body>"
        '<svg width="10" height="10"></svg><img src="missing.png">'
        "<script>undefinedFunction();</script></body></html>"
    )
    result = render(page)
    assert any("missing.png" in e for e in result["errors"]), result
    assert any("undefinedFunction" in e for e in result["errors"]), result
    assert [img["ok"] for img in result["images"]] == [False]
