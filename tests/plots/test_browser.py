"""The 3D model view and the mode animation of the bundled example, opened in headless
Chromium: every plot renders (SVG and WebGL elements), no JavaScript error is logged, the
play loop advances frames, and a screenshot a person can look at is saved in tmp_path."""

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import mstmm
from mstmm.plots.model3d import write_model_html
from mstmm.plots.modes3d import write_modes_html

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser") or (
    "/usr/bin/chromium" if Path("/usr/bin/chromium").exists() else None)
pytestmark = pytest.mark.skipif(
    CHROMIUM is None, reason="no chromium binary (install the Debian package 'chromium')")

# Records uncaught errors, rejected promises and console.error calls on <html data-js-errors>,
# so that --dump-dom shows them whatever the log format of the Chromium version.
ERROR_HOOK = """<script>
(function () {
  var seen = [];
  function note(text) {
    seen.push(String(text));
    document.documentElement.setAttribute('data-js-errors', JSON.stringify(seen));
  }
  window.addEventListener('error', function (e) { note(e.message); });
  window.addEventListener('unhandledrejection', function (e) { note('rejection: ' + e.reason); });
  var original = console.error;
  console.error = function () {
    note(Array.prototype.join.call(arguments, ' '));
    original.apply(console, arguments);
  };
})();
</script>"""


# Presses "play", then moves the slider to mode 3, through the events plotly emits on a click.
DRIVER = """<script>
window.addEventListener('load', function () {
  var gd = document.querySelector('.plotly-graph-div');
  setTimeout(function () {
    gd.emit('plotly_buttonclicked', {button: {label: '▶ play'}});
    setTimeout(function () {
      var steps = gd.layout.sliders[0].steps;
      gd.emit('plotly_sliderchange', {slider: {steps: steps}, step: steps[2]});
    }, 1000);
  }, 500);
});
</script>"""


def chromium(tmp_path: Path, page: Path, *extra: str, budget_ms: int = 15000):
    profile = tmp_path / f"profile-{len(list(tmp_path.glob('profile-*')))}"
    command = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu",
               "--disable-background-networking", "--disable-component-update",
               "--disable-sync", "--no-first-run", f"--user-data-dir={profile}",
               # Software WebGL (SwiftShader) for the 3D scenes: --disable-gpu leaves no other.
               "--enable-unsafe-swiftshader", "--enable-logging=stderr", "--v=0",
               f"--virtual-time-budget={budget_ms}", *extra, page.as_uri()]
    done = subprocess.run(command, capture_output=True, text=True, timeout=300)
    return done.stdout, done.stderr


def hooked(path: Path, driver: str = "") -> Path:
    text = path.read_text()
    assert text.count("<head>") == 1 and text.count("</body>") == 1
    copy = path.with_name(f"hooked-{path.name}")
    copy.write_text(text.replace("<head>", "<head>" + ERROR_HOOK, 1)
                    .replace("</body>", driver + "</body>"))
    return copy


def assert_no_javascript_error(dom: str, log: str):
    errors = re.search(r'data-js-errors="([^"]*)"', dom)
    assert errors is None, f"JavaScript errors: {errors.group(1)}"
    bad = [line for line in log.splitlines()
           if "Uncaught" in line or "ERROR:CONSOLE" in line
           or ("CONSOLE" in line and "Error" in line and "GL Driver" not in line)]
    assert not bad, "\n".join(bad)
    assert ">WebGL is not supported" not in dom  # plotly's fallback message, as an element


def assert_plotly_embedded_once(page: Path):
    from plotly.offline import get_plotlyjs
    bundle = get_plotlyjs()
    marker = bundle[:200]
    text = page.read_text()
    assert text.count(marker) == 1
    assert "<script src=" not in text  # nothing fetched: it opens offline


def assert_renders(dom: str):
    assert dom.count('class="main-svg"') >= 2  # plotly's SVG layers
    assert "gl-container" in dom  # the 3D scene
    assert "<canvas" in dom


def assert_screenshot(tmp_path: Path, page: Path, name: str):
    shot = tmp_path / name
    chromium(tmp_path, page, f"--screenshot={shot}", "--window-size=1400,1000")
    from matplotlib.image import imread
    pixels = imread(shot)[..., :3]
    # Not a blank page: a good part of it is drawn (boxes, plate, axes, text).
    drawn = np.mean(np.any(pixels < 0.9, axis=-1))
    assert drawn > 0.05, f"{shot}: only {drawn:.1%} of the pixels are drawn"
    return shot


@pytest.fixture(scope="module")
def example():
    return mstmm.load(mstmm.example_path())


def test_model_view_renders_without_javascript_errors(tmp_path, example):
    page = write_model_html(example.spec, tmp_path / "model.html")
    assert_plotly_embedded_once(page)
    dom, log = chromium(tmp_path, hooked(page), "--dump-dom")
    assert_renders(dom)
    assert_no_javascript_error(dom, log)
    assert "LGSIMU" in dom  # the title
    assert_screenshot(tmp_path, page, "model.png")


@pytest.mark.thorough   # 45 s: Chromium plays the animation; the model view test stays in the default run
def test_mode_animation_renders_and_plays(tmp_path, example):
    modes = example.mode_shapes(200)
    page = write_modes_html(example.spec, modes, tmp_path / "modes.html")
    assert_plotly_embedded_once(page)
    dom, log = chromium(tmp_path, hooked(page), "--dump-dom")
    assert_renders(dom)
    assert_no_javascript_error(dom, log)
    assert "slider-container" in dom and "Mode 1: 17.61 Hz" in dom
    assert_screenshot(tmp_path, page, "modes.png")
    # Autoplay starts the play loop of mode 1: frames after the first are reached.
    playing = write_modes_html(example.spec, modes, tmp_path / "playing.html", autoplay=True)
    dom, log = chromium(tmp_path, hooked(playing), "--dump-dom")
    assert_no_javascript_error(dom, log)
    frame = re.search(r'data-mstmm-frame="m(\d+)p(\d+)"', dom)
    assert frame is not None, "the play loop showed no frame"
    assert frame.group(1) == "0" and int(frame.group(2)) >= 1
    # "play", then the slider: the loop goes on with the chosen mode.
    dom, log = chromium(tmp_path, hooked(page, DRIVER), "--dump-dom", budget_ms=20000)
    assert_no_javascript_error(dom, log)
    frame = re.search(r'data-mstmm-frame="m(\d+)p(\d+)"', dom)
    assert frame is not None and frame.group(1) == "2", frame and frame.group(0)


@pytest.mark.thorough   # 35 s: the whole report in Chromium
def test_interactive_report_of_the_example_renders_every_figure(tmp_path):
    """Issue 14, item 7: the bundled example's report opens offline, every figure renders
    (11 curve figures as SVG: the paper's five, the shock (with the snubbers' contacts) and
    overload sections and the temperature envelope; the 3D
    model and the mode animation as WebGL), no JavaScript error is logged."""
    from typer.testing import CliRunner

    from mstmm.cli import app
    page = tmp_path / "report.html"
    result = CliRunner().invoke(app, ["report", "-o", str(page)], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    assert_plotly_embedded_once(page)
    dom, log = chromium(tmp_path, hooked(page), "--dump-dom", budget_ms=30000)
    assert_no_javascript_error(dom, log)
    figures = dom.count('class="plotly-graph-div')
    assert figures == 13
    # Every figure has drawn: plotly adds its SVG layers to each div, and a GL container to
    # each 3D scene; the curve figures each draw their traces as SVG paths.
    assert dom.count('class="main-svg"') >= 2 * figures
    assert dom.count("gl-container") >= 2 and dom.count("<canvas") >= 2
    assert dom.count('class="scatterlayer') >= 6  # 5 curve figures, the FRF with 2 panels
    assert "Mode 1: 17.61 Hz" in dom and "cf. the paper's Fig. 12" in dom
    shot = tmp_path / "report.png"
    chromium(tmp_path, page, f"--screenshot={shot}", "--window-size=1300,6000",
             budget_ms=30000)
    from matplotlib.image import imread
    pixels = imread(shot)[..., :3]
    assert np.mean(np.any(pixels < 0.9, axis=-1)) > 0.05
