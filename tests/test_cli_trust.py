"""Issue 10 from the user's side: inputs taken as written, units by meaning, true peaks,
verdicts only where the limit's dimension matches (each test names its item)."""

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.optimize import minimize_scalar
from typer.testing import CliRunner

import mstmm
from mstmm.cli import app

EXAMPLE = str(mstmm.example_path())
PSD = str(mstmm.example_path("lgsimu-psd.csv"))
runner = CliRunner()


def run(args):
    return runner.invoke(app, args, catch_exceptions=False)


def run_json(args):
    result = run([*args, "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def fails(args, *fragments):
    result = run(args)
    assert result.exit_code == 1, result.output
    assert "Traceback" not in result.output
    for fragment in fragments:
        assert fragment in result.output, result.output
    return result.output


def test_item2_a_number_without_a_unit_is_refused():
    fails(["sine", EXAMPLE, "--response", "platform.y", "--freq", "10", "--amplitude", "2"],
          "has no unit", "'5 g'", "'0.2 mm'")


def test_item18_amplitudes_must_be_positive_and_of_the_dof_kind():
    base = ["sine", EXAMPLE, "--response", "platform.y", "--freq", "10"]
    fails([*base, "--amplitude", "-1 g"], "finite and > 0")
    fails([*base, "--amplitude", "nan g"], "--amplitude")
    fails([*base, "--excite", "base.rx", "--amplitude", "5 g"], "rotational base DOF")
    fails([*base, "--excite", "base.rx", "--amplitude", "0.2 mm"], "rotational base DOF")
    out = run_json([*base, "--excite", "base.rx", "--amplitude", "0.5 deg", "--quantity",
                    "displacement"])
    assert out["input_amplitude"] == pytest.approx(np.radians(0.5), rel=1e-12)


def test_item3_repeated_excitations_are_refused_not_dropped():
    fails(["sine", EXAMPLE, "--response", "platform.y", "--freq", "10", "--amplitude", "1 g",
           "--excite", "base.z", "--excite", "base.x"], "one --excite", "base.z, base.x")
    fails(["attitude", EXAMPLE, "--sine", "10:100:5", "--excite", "base.z", "--excite",
           "base.x"], "one --excite")
    fails(["random", EXAMPLE, "--response", "platform.y", "--psd", PSD, "--psd", PSD,
           "--excite", "base.y", "--excite", "base.y"], "base.y is given twice")


def test_item15_several_random_inputs_are_summed_as_uncorrelated():
    one = run_json(["random", EXAMPLE, "--response", "platform.y", "--psd", PSD])
    other = run_json(["random", EXAMPLE, "--response", "platform.y", "--psd", PSD,
                      "--excite", "base.z"])
    both = run_json(["random", EXAMPLE, "--response", "platform.y", "--psd", PSD, "--psd", PSD,
                     "--excite", "base.y", "--excite", "base.z"])
    rms = [r["responses"]["platform.y"]["rms"] for r in (one, other, both)]
    assert rms[2] == pytest.approx(np.hypot(rms[0], rms[1]), rel=1e-6)


def test_item4_a_limit_in_g_is_not_reused_for_displacement():
    out = run(["random", EXAMPLE, "--response", "platform.y", "--psd", PSD, "--quantity",
               "displacement"])
    assert out.exit_code == 0 and "PASS" not in out.output and "no index verdict" in out.output
    fails(["random", EXAMPLE, "--response", "platform.y", "--psd", PSD, "--quantity",
           "displacement", "--limit", "2 g"], "not a displacement limit")
    data = run_json(["random", EXAMPLE, "--response", "platform.y", "--psd", PSD, "--quantity",
                     "displacement", "--limit", "1 mm"])
    verdict = data["index"]["platform.y"]
    assert verdict["units"] == "m" and verdict["rms_limit"] == pytest.approx(1e-3)
    assert verdict["passed"] == (data["responses"]["platform.y"]["rms"] < 1e-3)


def test_item15_the_verdict_covers_every_response():
    data = run_json(["random", EXAMPLE, "--response", "platform.y", "--response", "gyro_x.y",
                     "--psd", PSD, "--limit", "1 g"])
    assert set(data["index"]) >= {"platform.y", "gyro_x.y"}
    assert data["passed"] == all(data["index"][n]["passed"] for n in ("platform.y", "gyro_x.y"))
    assert "rms_error_estimate" in data["responses"]["platform.y"]


def test_item9_peaks_are_true_peaks_not_grid_points():
    model = mstmm.load(EXAMPLE)
    out = run_json(["frf", EXAMPLE, "--response", "platform.y", "--freq", "0:2000:100",
                    "--linear"])
    top = out["peaks"]["platform.y"][0]
    grid_max = np.max(np.hypot(out["re"], out["im"]))
    f0 = top["frequency_hz"]
    # Independent: scipy's bounded search on the Newton–Euler FRF around the reported peak.
    best = minimize_scalar(lambda f: -abs(model.frf([f], "base.y", "platform.y",
                                                    method="newton-euler")[0]),
                           bounds=(f0 * 0.98, f0 * 1.02), method="bounded",
                           options={"xatol": 1e-10})
    assert top["magnitude"] > grid_max
    assert f0 == pytest.approx(best.x, rel=1e-6)
    assert top["magnitude"] == pytest.approx(-best.fun, rel=1e-9)
    text = run(["frf", EXAMPLE, "--response", "platform.y", "--freq", "0:2000:100", "--linear"])
    assert "wider than that resonance's half-power bandwidth" in text.output


def test_item9_sine_peak_is_refined_on_the_bundled_example():
    out = run_json(["sine", EXAMPLE, "--response", "platform.y", "--freq", "5:2000:100",
                    "--amplitude", "1 g"])
    grid = np.array(out["frequency_hz"])
    top = out["peaks"]["platform.y"][0]
    assert not np.any(np.isclose(grid, top["frequency_hz"], rtol=1e-9))  # not a grid point
    assert top["amplitude"] >= max(out["responses"]["platform.y"]["amplitude"])


def test_item9_ranges_over_a_decade_are_log_spaced_by_default():
    out = run_json(["frf", EXAMPLE, "--response", "platform.y", "--freq", "1:1000:4"])
    assert_allclose(out["frequency_hz"], [1, 10, 100, 1000], rtol=1e-12)


def test_item12_transmissibility_in_g_per_g_and_db():
    out = run_json(["frf", EXAMPLE, "--response", "platform.y", "--freq", "0.01",
                    "--quantity", "acceleration"])
    assert out["units"] == "1" and out["per"] == "acceleration"
    assert abs(complex(out["re"][0], out["im"][0])) == pytest.approx(1.0, abs=1e-6)
    text = run(["frf", EXAMPLE, "--response", "platform.y", "--freq", "10:100:50",
                "--quantity", "acceleration", "--db"])
    assert "peak |H| = 13.17 dB at" in text.output  # g/g: no unit to refer to


def test_item16_user_text_is_printed_literally(tmp_path):
    model = tmp_path / "m.toml"
    model.write_text('title = "IMU [/x] test [bold]"\n[bodies.a]\nmass = 1.0\n'
                     'centroid = [0, 0, 0]\ninertia = [1e-3, 1e-3, 1e-3]\n[joints.j]\n'
                     'connects = ["base", "a"]\nat = [0, 0, 0]\nstiffness = [1e5, 1e5, 1e5, 10, 10, 10]\n')
    result = run(["check", str(model)])
    assert result.exit_code == 0 and "IMU [/x] test [bold]" in result.output


def test_item16_outputs_are_checked_before_the_work(tmp_path):
    fails(["frf", EXAMPLE, "--response", "platform.y", "--plot", str(tmp_path / "f.xyz")],
          "unknown figure format")
    fails(["frf", EXAMPLE, "--response", "platform.y", "--plot", str(tmp_path / "same.png"),
           "--csv", str(tmp_path / "same.png")], "both write")
    fails(["report", "-o", str(tmp_path / "r.html"), "--isolators", "nope"], "nope")
    assert not list(tmp_path.glob("*.csv")) and not (tmp_path / "r.html").exists()


def test_item18_limits_and_counts_are_validated():
    for bad in ("inf", "nan", "-5"):
        fails(["modes", EXAMPLE, "--max-hz", bad], "--max-hz")
    fails(["frf", EXAMPLE, "--response", "platform.y", "--freq", "1e300:1e301:3"], "above")
    fails(["frf", EXAMPLE, "--response", "platform.y", "--freq", "1:10:-5"], "whole number")
    fails(["random", EXAMPLE, "--response", "platform.y", "--psd", PSD, "--points", "2"],
          "at least 100")


def test_item18_json_is_strict():
    result = run(["frf", EXAMPLE, "--response", "platform.y", "--freq", "0:10:3", "--json"])
    assert result.exit_code == 0
    assert "NaN" not in result.stdout and "Infinity" not in result.stdout
    json.loads(result.stdout)


SDOF = """
[bodies.m]
mass = 1.0
centroid = [0, 0, 0]
inertia = [1e-3, 1e-3, 1e-3]
[joints.k]
connects = ["base", "m"]
mounts = [{at = [0, 0, 0], stiffness = [4e5, 4e5, 4e5, 100, 100, 100], damping = [20, 20, 20, 0.01, 0.01, 0.01]}]
"""
K, C = 4e5, 20.0


def _transmissibility(f_hz):
    """|T| of the block on its spring (m = 1 kg), absolute over base acceleration."""
    w = 2 * np.pi * np.asarray(f_hz)
    return np.abs((K + 1j * w * C) / (K - w**2 + 1j * w * C))


@pytest.fixture
def sdof(tmp_path):
    path = tmp_path / "sdof.toml"
    path.write_text(SDOF)
    return str(path)


@pytest.mark.parametrize("freq, end", [("10:80:100", 80.0), ("110:300:300", 110.0)])
def test_a_maximum_on_the_end_of_the_range_is_not_called_a_peak(sdof, freq, end):
    """The resonance (100.7 Hz) is outside: the largest value is the range's end, so said."""
    args = ["frf", sdof, "--response", "m.y", "--freq", freq, "--quantity", "acceleration"]
    text = run(args).output
    assert text.startswith(f"m.y: no peak inside the range: |H| is largest at its end, "
                           f"{_transmissibility(end):.6g} at {end:g} Hz"), text
    assert "peak |H| =" not in text
    (peak,) = run_json(args)["peaks"]["m.y"]
    assert peak["at_range_end"] is True
    assert peak["frequency_hz"] == pytest.approx(end, rel=1e-5)


def test_an_interior_peak_says_when_the_range_end_is_higher(sdof):
    # 60..1000 Hz: the resonance peak inside, and |T| at 60 Hz below it; 101..1000: none
    text = run(["frf", sdof, "--response", "m.y", "--freq", "60:1000:400",
                "--quantity", "acceleration"]).output
    f0 = np.sqrt(K) / (2 * np.pi)
    fine = np.linspace(0.99 * f0, 1.01 * f0, 200001)
    exact = _transmissibility(fine).max()
    assert text.startswith(f"m.y: peak |H| = {exact:.6g} at "), text
    assert "larger at the end" not in text


def test_one_frequency_prints_its_value(sdof):
    text = run(["frf", sdof, "--response", "m.y", "--freq", "50",
                "--quantity", "acceleration"]).output
    assert text.startswith(f"m.y: |H| = {_transmissibility(50.0):.6g} at 50 Hz (one "
                           "frequency: no peak is sought)"), text
    text = run(["sine", sdof, "--response", "m.y", "--freq", "50", "--amplitude",
                "1 g"]).output
    assert text.startswith(f"m.y: acceleration amplitude = {_transmissibility(50.0):.6g} g "
                           "at 50 Hz"), text
