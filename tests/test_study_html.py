"""The HTML report in a real browser: headless Chromium (Debian's ``chromium``, which
.ci/run installs) loads report.html, every figure decodes (naturalWidth > 0), and a
screenshot of the page is not blank."""

import json
import re
import shutil
import subprocess

import numpy as np
import pytest

import oxgear.study as st

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")

CHECK = """<script>
window.addEventListener("load", () => {
  const imgs = Array.from(document.images);
  const pre = document.createElement("pre");
  pre.id = "img-check";
  pre.textContent = JSON.stringify(imgs.map(i => ({src: i.getAttribute("src"),
    ok: i.complete && i.naturalWidth > 0, width: i.naturalWidth})));
  document.body.appendChild(pre);
});
</script></body>"""

pytestmark = pytest.mark.skipif(
    CHROMIUM is None,
    reason="chromium is not installed (.ci/run installs it: apt-get install -y chromium)",
)


def _chromium(tmp_path, *args):
    cmd = [
        CHROMIUM,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--hide-scrollbars",
        f"--user-data-dir={tmp_path / 'profile'}",
        "--allow-file-access-from-files",
        "--virtual-time-budget=10000",
        *args,
    ]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("html")
    cfg = st.StudyConfig.default().with_values(
        {
            "stiffness.positions_per_cycle": 24,
            "cracks.cases": ["healthy", "sun", "planet_sun_side"],
            "spur_pair.center_distance_offsets": [0.0],
            "spur_pair.dynamics.bearing_stiffness": [1e6],
            "spur_pair.dynamics.models": ["II"],
            "spur_pair.dynamics.revolutions": 2,
            "spur_pair.diagnostics.average_revolutions": 2,
            "dynamics.transient_revolutions": 1,
            "dynamics.revolutions": 1,
            "sensors.ring_transducer_teeth": [0.0],
        }
    )
    return st.run(cfg, tmp / "out", cache=tmp / "cache").report_html


def test_every_figure_loads_in_chromium(report, tmp_path):
    page = report.with_name("check.html")
    page.write_text(report.read_text().replace("</body>", CHECK))
    out = _chromium(tmp_path, "--dump-dom", page.as_uri())
    page.unlink()
    m = re.search(r'<pre id="img-check">(.*?)</pre>', out.stdout, re.S)
    assert m, out.stderr[-2000:]
    images = json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&"))
    srcs = set(re.findall(r"<img src='([^']+)'", report.read_text()))
    assert {i["src"] for i in images} == srcs and len(srcs) >= 5
    assert all(i["ok"] and i["width"] > 500 for i in images), images


def test_screenshot_is_not_blank(report, tmp_path):
    shot = tmp_path / "report.png"
    out = _chromium(tmp_path, f"--screenshot={shot}", "--window-size=1280,3000", report.as_uri())
    assert shot.is_file(), out.stderr[-2000:]
    import matplotlib.image as mpimg

    img = mpimg.imread(shot)
    assert img.shape[0] == 3000 and img.shape[1] == 1280
    assert np.std(img[..., :3]) > 0.05  # text, tables and figures, not an empty page
