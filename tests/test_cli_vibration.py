"""CLI contract of the vibration commands and the report."""

import json
import re

import numpy as np
import pytest
from numpy.testing import assert_allclose
from typer.testing import CliRunner

import mstmm
from mstmm.cli import app

EXAMPLE = str(mstmm.example_path())
PSD = str(mstmm.example_path("lgsimu-psd.csv"))
runner = CliRunner()


def run_json(args):
    result = runner.invoke(app, [*args, "--json"], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_random_json_contract(tmp_path):
    out = run_json(["random", EXAMPLE, "--psd", PSD, "--excite", "base.y", "--response",
                    "platform.y", "--csv", str(tmp_path / "r.csv"), "--plot",
                    str(tmp_path / "r.png"), "--limit", "2 g"])
    assert out["input_rms_g"] == pytest.approx(6.03, rel=1e-12)
    assert out["output_rms_g"] == pytest.approx(1.55, rel=0.02)
    assert len(out["frequency_hz"]) == len(out["output_psd_g2_per_hz"])
    assert out["index"]["passed"] is True and out["passed"] is True
    assert out["index"]["rms_passed"] is True and out["index"]["slope_passed"] is True
    assert (tmp_path / "r.csv").exists() and (tmp_path / "r.png").exists()


def test_random_gives_no_verdict_unless_a_limit_is_asked_for():
    """Issue 18 §5: the paper's 2 g limit is no longer applied to every model."""
    out = run_json(["random", EXAMPLE, "--psd", PSD, "--response", "platform.y"])
    assert out["index"] == {} and out["passed"] is None
    text = runner.invoke(app, ["random", EXAMPLE, "--psd", PSD, "--response", "platform.y"])
    assert text.exit_code == 0 and "PASS" not in text.output and "FAIL" not in text.output
    assert "no index verdict" in text.output
    # --min-drop alone judges the slope alone.
    out = run_json(["random", EXAMPLE, "--psd", PSD, "--response", "platform.y",
                    "--min-drop", "6"])
    verdict = out["index"]["platform.y"]
    assert verdict["rms_limit"] is None and verdict["rms_passed"] is None
    assert verdict["slope_passed"] is True and out["passed"] is True


def test_random_with_a_preset_and_two_inputs():
    out = run_json(["random", EXAMPLE, "--psd", "gevs-qualification", "--excite", "base.x",
                    "--psd", "navmat-p9492", "--excite", "base.y", "--response", "gyro_x.y"])
    assert out["inputs"] == ["base.x", "base.y"]
    assert out["input_rms_g"] == pytest.approx(14.14, abs=0.01)


def test_attitude_sine_json_contract(tmp_path):
    out = run_json(["attitude", EXAMPLE, "--excite", "base.y", "--body", "platform", "--sine",
                    "10:2000:50", "--amplitude", "0.2mm", "--interval", "20ms", "--algorithm",
                    "uncompensated", "--plot", str(tmp_path / "a.png")])
    assert len(out["frequency_hz"]) == 50
    cone = np.array(out["coning_rate_deg_per_h"])
    error = np.array(out["error_rate_deg_per_h"])
    assert cone.shape == error.shape == (50, 3)
    model = mstmm.load(EXAMPLE)
    api = mstmm.attitude_error_sine(model, mstmm.SineInput.parse("10:2000:50", "0.2 mm"),
                                    "platform", 0.02)
    assert_allclose(error, np.degrees(api.error_rate) * 3600, rtol=1e-12)


def test_attitude_random_json_contract():
    out = run_json(["attitude", EXAMPLE, "--excite", "base.y", "--body", "platform", "--psd",
                    PSD, "--interval", "20ms", "--algorithm", "two-sample",
                    "--accelerometer", "platform.accelerometer_y"])
    assert len(out["mean_coning_rate_deg_per_h"]) == 3
    assert len(out["mean_error_rate_deg_per_h"]) == 3
    assert len(out["mean_velocity_error_rate_m_per_s2"]) == 3


def test_sine_json():
    out = run_json(["sine", EXAMPLE, "--response", "platform.y", "--freq", "46", "--amplitude",
                    "1 g"])
    entry = out["responses"]["platform.y"]
    # A sine input in g gives the translational acceleration in g (issue 10, item 12).
    assert entry["units"] == "g" and entry["amplitude"] == entry["amplitude_g"]
    h = mstmm.load(EXAMPLE).frf([46.0], "base.y", "platform.y")[0]
    assert entry["amplitude_g"][0] == pytest.approx(abs(h), rel=1e-12)  # transmissibility


@pytest.mark.parametrize("args, fragment", [
    (["attitude", EXAMPLE, "--interval", "20ms"], "exactly one of --sine"),
    (["attitude", EXAMPLE, "--sine", "10:100:5", "--interval", "20 kg"], "--interval"),
    (["attitude", EXAMPLE, "--sine", "10:100:5", "--algorithm", "magic"], "unknown algorithm"),
    (["attitude", EXAMPLE, "--sine", "10:100:5", "--body", "plat"], "no such body"),
    (["random", EXAMPLE, "--psd", "nope.csv", "--response", "platform.y"], "neither a PSD"),
    (["sine", EXAMPLE, "--response", "platform.y", "--freq", "10", "--amplitude", "3 kg"],
     "cannot read amplitude"),
])
def test_vibration_errors(args, fragment):
    result = runner.invoke(app, args)
    assert result.exit_code == 1
    assert fragment in result.output and "Traceback" not in result.output


def test_report_writes_a_standalone_page_and_csvs(tmp_path):
    output = tmp_path / "out" / "report.html"
    result = runner.invoke(app, ["report", "-o", str(output)], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    page = output.read_text()
    # Interactive by default: Figs 7-8, 9, 10, 11, 12, the shock (with the snubbers'
    # contacts) and overload sections and the temperature envelope as plotly figures, plus
    # the 3D model and the mode animation; plotly.js embedded once; no PNG.
    assert page.count('class="plotly-graph-div"') == 13
    from plotly.offline import get_plotlyjs
    bundle = get_plotlyjs()
    assert page.count(bundle) == 1
    page = page.replace(bundle, "")
    assert "data:image/png;base64," not in page
    for figure in ("cf. the paper's Figs. 7–8", "cf. the paper's Fig. 9",
                   "cf. the paper's Fig. 10", "cf. the paper's Fig. 11",
                   "cf. the paper's Fig. 12", "Natural frequencies"):
        assert figure in page
    for n in range(1, 12):  # numbered by the report itself
        assert f"Fig. {n}:" in page
    # Issue 19 §3, §5: the bundled example is judged at its operating temperatures, and the
    # summary verdict is the worst of them, naming the temperature that governs
    assert "Temperature envelope: the verdicts at the operating temperatures" in page
    assert ("verdict (worst over the operating temperatures)</th><td><b>FAIL over 3 operating "
            "temperatures (-40 .. 70 degC); governed by 70 degC (hot), shock travel") in page
    assert "Fig. 11: temperature envelope: transmissibility of platform.y" in page
    # Issue 19 §4, §5: the shock answered with the snubbers
    assert "Fig. 9: snubber contacts under a 30 g, 11 ms half-sine along base.y" in page
    assert "bottoms out at 4 mm" in page and "the snubbers catch it" in page
    assert "judged response</th><td>platform.y" in page
    # Issue 19 §2: every isolator group's stiffness about its carried centre of mass
    groups = mstmm.load(mstmm.example_path()).isolator_stiffness()
    assert "Isolator groups: stiffness about the carried centre of mass" in page
    for name in ("platform_isolators", "foundation_isolators"):
        centre = ", ".join(f"{1e3 * x:.1f}" for x in groups[name].elastic_centre_m)
        assert f"<tr><td>{name}</td><td>{groups[name].carried_mass_kg:.4g}</td>" in page
        assert centre in page
    # Issue 18 §5: the report keeps the paper's index, and its settings table says whose it is.
    assert ("index criterion</th><td>RMS below 2 g and output PSD falling by at least 6 dB/oct "
            "above 200 Hz (the paper&#x27;s criterion, applied by default)") in page
    assert "ILLUSTRATIVE" in page and "ASSUMED" in page
    assert "PASS" in page
    assert not re.search(r"""(src|href)=["'](?!data:)""", page)  # nothing to fetch
    csvs = sorted(p.name for p in output.parent.glob("*.csv"))
    assert csvs == ["report-envelope-transmissibility.csv", "report-envelope.csv",
                    "report-fig07-08-frf.csv", "report-fig09-attitude-sine.csv",
                    "report-fig10-input-psd.csv", "report-fig11-output-psd.csv",
                    "report-fig12-error-vs-damping.csv", "report-modes.csv",
                    "report-overload-mounts.csv", "report-shock-contacts.csv",
                    "report-shock-history.csv",
                    "report-shock-mounts.csv", "report-shock-srs.csv"]
    difference = float(re.search(r"Newton–Euler: <b>([0-9.e+-]+)</b>", page).group(1))
    assert difference < 1e-9


@pytest.mark.thorough   # 15 s: a whole report; the interactive one stays in the default run
def test_report_static_keeps_the_matplotlib_pngs(tmp_path):
    output = tmp_path / "static.html"
    result = runner.invoke(app, ["report", "-o", str(output), "--static"],
                           catch_exceptions=False)
    assert result.exit_code == 0, result.output
    page = output.read_text()
    # Figs 7-8, 9, 10, 11, 12, shock (with the snubbers' contacts), overload and the
    # temperature envelope
    assert page.count("data:image/png;base64,") == 11
    assert "Plotly.newPlot" not in page and "plotly.js" not in page
    for n in range(1, 6):
        assert f"Fig. {n}:" in page
    assert not re.search(r"""(src|href)=["'](?!data:)""", page)
    assert len(list(tmp_path.glob("static-*.csv"))) == 13   # with the envelope's two


@pytest.mark.thorough   # 13 s: a whole report
def test_report_judges_the_response_along_the_excitation(tmp_path):
    """Issue 10, item 1: --excite base.z judges platform.z, not platform.y, and says so."""
    output = tmp_path / "z.html"
    result = runner.invoke(app, ["report", "-o", str(output), "--excite", "base.z",
                                 "--limit", "3 g", "--interval", "10 ms", "--amplitude",
                                 "0.1 mm", "--shock-peak", "20", "--shock-duration", "6 ms",
                                 "--overload", "10 g"], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    page = output.read_text()
    assert "judged response</th><td>platform.z" in page
    assert "input (every analysis)</th><td>base.z" in page
    assert "limit 3 g" in page and "10 ms" in page and "0.1 mm" in page
    assert "RMS below 3 g and output PSD falling by at least 6 dB/oct above 200 Hz (as given)" \
        in page
    assert "a 20 g, 6 ms half-sine along base.z" in page and "sustained 10 g along +z" in page
    assert "shock</th><td>20 g, 6 ms half-sine" in page
    assert "overload</th><td>10 g sustained" in page
    model = mstmm.load(EXAMPLE)
    psd = mstmm.RandomSpectrum.read(mstmm.example_path("lgsimu-psd.csv"))
    rms = mstmm.random_response(model, {"base.z": psd}, "platform.z").rms[0]
    assert f"RMS {rms:.4g} g" in page


def test_a_dof_the_input_does_not_drive_is_said_so_not_given_a_peak(tmp_path):
    # A centred one-body mount: base.y cannot move the body along x (|H| is exactly 0).
    model = tmp_path / "one.toml"
    model.write_text('[bodies.a]\nmass = "1 kg"\ncentroid = [0, 0, 0]\n'
                     'inertia = [0.01, 0.01, 0.01]\n[joints.k]\nconnects = ["base", "a"]\n'
                     'at = [0, 0, 0]\nstiffness = ["1e5 N/m", "1e5 N/m", "1e5 N/m", 100, 100, '
                     '100]\ndamping = [10, 10, 10, 0.01, 0.01, 0.01]\n')
    result = runner.invoke(app, ["frf", str(model), "--response", "a.x", "--response", "a.y"],
                           catch_exceptions=False)
    assert result.exit_code == 0, result.output
    assert "a.x: no response to base.y" in result.output
    # a.y: the peak of the SDOF base-motion transmissibility |k + i w c| / |k - w^2 m + i w c|,
    # maximised here independently of mstmm (to 1e-12 in w).
    from scipy.optimize import minimize_scalar
    line = next(x for x in result.output.splitlines() if x.startswith("a.y: peak"))
    k, c, mass = 1e5, 10.0, 1.0
    h = lambda w: abs(k + 1j * w * c) / abs(k - w**2 * mass + 1j * w * c)  # noqa: E731
    best = minimize_scalar(lambda w: -h(w), bounds=(200.0, 400.0), method="bounded",
                           options={"xatol": 1e-12})
    assert abs(float(line.split()[4]) / h(best.x) - 1) < 2e-6  # printed to 6 digits: 1.6e-6
    assert abs(float(line.split()[6]) / (best.x / (2 * np.pi)) - 1) < 1e-5
