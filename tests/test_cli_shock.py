"""``mstmm shock``, ``srs``, ``overload`` and ``attitude --time-domain`` from the user's side."""

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose
from typer.testing import CliRunner

import mstmm
from mstmm.cli import app
from mstmm.environments import HalfSine, read_record
from mstmm.results import ShockSpectrum
import reference_sdof

G = 9.80665
MASS, K, C = 2.0, 2e5, 40.0
runner = CliRunner()

MODEL = """
title = "one box on one mount"
[bodies.box]
mass = "2 kg"
centroid = [0, 0, 0]
inertia = [0.01, 0.01, 0.01]
[joints.mount]
connects = ["base", "box"]
mounts = [{ at = [0, 0, 0], stiffness = [2e5, 2e5, 2e5, 100, 100, 100], damping = [40, 40, 40, 0.5, 0.5, 0.5], travel = "3 mm" }]
"""


@pytest.fixture
def model(tmp_path):
    path = tmp_path / "box.toml"
    path.write_text(MODEL)
    return str(path)


def run(args, code=0):
    result = runner.invoke(app, args, catch_exceptions=False)
    assert result.exit_code == code, result.output
    return result


def run_json(args):
    return json.loads(run([*args, "--json"]).stdout)


def exact(frequency_hz, q, t, pieces):
    return reference_sdof.sdof_response(pieces, frequency_hz, q, t)


def exact_peak(frequency_hz, q, pieces, end):
    """Signed extreme of the closed-form absolute acceleration: dense samples, then the vertex
    of the parabola through the best three of a 1000x finer grid around the best."""
    t = np.linspace(0, end, 600_001)
    y = exact(frequency_hz, q, t, pieces)[2]
    k = int(np.argmax(np.abs(y)))
    fine = np.linspace(t[max(k - 1, 0)], t[min(k + 1, len(t) - 1)], 2001)
    z = np.sign(y[k]) * exact(frequency_hz, q, fine, pieces)[2]
    j = int(np.clip(np.argmax(z), 1, len(z) - 2))
    a, b, c = z[j - 1:j + 2]
    shift = 0.5 * (a - c) / (a - 2 * b + c) if a - 2 * b + c < 0 else 0.0
    return np.sign(y[k]) * (b - 0.25 * (a - c) * shift)


FN, Q = np.sqrt(K / MASS) / (2 * np.pi), np.sqrt(K * MASS) / C
SHOCK = ["--pulse", "half-sine", "--peak", "30", "--duration-ms", "11"]


def test_shock_json_contract_and_numbers(model, tmp_path):
    out = run_json(["shock", model, *SHOCK, "--response", "box.y", "--end", "0.3", "--srs",
                    "--q", "10"])
    assert {"time_s", "responses", "mounts", "srs"} <= set(out)
    entry = out["responses"]["box.y"]
    assert {"units", "peak", "peak_time_s", "history"} <= set(entry) and entry["units"] == "g"
    t = np.array(out["time_s"])
    assert_allclose(np.diff(t), 0.011 / 100, rtol=1e-9)
    pieces = reference_sdof.half_sine(30 * G, 0.011)
    dense = np.linspace(0, 0.3, 600_001)
    accel = exact(FN, Q, dense, pieces)[2]
    k = int(np.argmax(np.abs(accel)))
    assert_allclose(entry["peak"] * G, accel[k], rtol=2e-4)          # default tolerance 1e-4
    assert_allclose(entry["history"], exact(FN, Q, t, pieces)[2] / G, rtol=0,
                    atol=2e-4 * abs(accel[k]) / G)
    mount = out["mounts"]["joints.mount.mounts[0]"]
    assert {"peak_deflection_m", "travel_m", "margin", "passed"} <= set(mount)
    z = np.abs(exact(FN, Q, dense, pieces)[0]).max()
    assert_allclose(mount["peak_deflection_m"][1], z, rtol=2e-4)
    assert_allclose(mount["travel_m"], [3e-3] * 3)
    assert_allclose(mount["margin"][1], 3e-3 - mount["peak_deflection_m"][1], rtol=1e-12)
    assert mount["passed"] is False                                   # 4.6 mm > 3 mm
    srs = out["srs"]
    assert {"frequency_hz", "q", "input", "box.y"} <= set(srs) and srs["q"] == 10.0
    assert len(srs["input"]) == len(srs["frequency_hz"]) == len(srs["box.y"])
    # The same numbers as the API.
    api = mstmm.load(model).transient(mstmm.time_axis.Time(0.011 / 100, 101),
                                      {"base.y": HalfSine.from_g(30, 0.011)}, ["box.y"],
                                      end_s=0.3)
    assert_allclose(entry["peak"], api.peak[0], rtol=1e-12)
    assert_allclose(srs["box.y"], api.srs(srs["frequency_hz"]).maximax[:, 1], rtol=1e-12)


def test_shock_text_and_files(model, tmp_path):
    files = {name: tmp_path / name for name in ("h.csv", "h.png", "s.csv", "s.png")}
    result = run(["shock", model, *SHOCK, "--response", "box.y", "--end", "0.2", "--srs",
                  "--csv", str(files["h.csv"]), "--plot", str(files["h.png"]),
                  "--srs-csv", str(files["s.csv"]), "--srs-plot", str(files["s.png"])])
    text = result.stdout
    assert "box.y: peak acceleration" in text and " g at " in text and "error estimate" in text
    assert "margin" in text and "FAIL" in text and "first to bottom out: joints.mount" in text
    for name in ("h.png", "s.png"):
        assert files[name].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert files["h.csv"].read_text().splitlines()[0] == "time_s,box.y_acceleration_g"
    assert files["s.csv"].read_text().startswith("frequency_hz,input.positive_g")


def test_shock_of_a_record_and_a_required_srs(model, tmp_path):
    step = 1e-4
    t = np.arange(0, 0.0201, step)
    g = np.where(t <= 0.01, 20 * np.sin(np.pi * t / 0.01), 0.0)
    record = tmp_path / "rec.csv"
    record.write_text("time_s,base.y\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(t, g)))
    required = tmp_path / "req.csv"
    required.write_text("frequency_hz,g\n10,5\n1000,30\n")
    out = run_json(["shock", model, "--history", str(record), "--response", "box.y",
                    "--end", "0.2", "--srs", "--required-srs", str(required)])
    rec = read_record(record)
    api = mstmm.load(model).transient(rec.time, {"base.y": rec["base.y"]}, ["box.y"],
                                      end_s=0.2)
    assert_allclose(out["responses"]["box.y"]["peak"], api.peak[0], rtol=1e-12)
    check = out["srs"]["requirement"]["check"]
    assert set(check) >= {"passed", "worst_margin_db"}
    text = run(["shock", model, "--history", str(record), "--response", "box.y", "--end", "0.2",
                "--srs", "--required-srs", str(required)]).output
    verdict = "PASS" if check["passed"] else "FAIL"
    assert (f"input against the required SRS (tolerance band -3/+3 dB): {verdict}, "
            f"worst margin to the band's nearer edge {check['worst_margin_db']:.2f} dB") in text


def test_srs_command_against_exact_oscillators(tmp_path):
    step = 0.011 / 2000
    t = np.arange(2001) * step
    g = 30 * np.sin(np.pi * t / 0.011)
    g[-1] = 0.0
    record = tmp_path / "pulse.csv"
    record.write_text("time_s,base.y\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(t, g)))
    png = tmp_path / "srs.png"
    out = run_json(["srs", str(record), "--q", "10", "--octave", "3", "--max-hz", "1000",
                    "--plot", str(png)])
    f = np.array(out["frequency_hz"])
    assert_allclose(f, 10 * 2.0 ** (np.arange(len(f)) / 3))
    # Exact: oscillators driven by the continuous half-sine; the record is it sampled at
    # T/2000, linear between samples (relative error ~ (π/2000)²/12 ~ 2e-7), hence 1e-5.
    for i in (0, 5, len(f) - 1):
        accel = exact(f[i], 10.0, np.linspace(0, 0.011 + 3 / f[i], 400_001),
                      reference_sdof.half_sine(30 * G, 0.011))[2]
        assert_allclose(out["base.y"]["maximax"][i], np.abs(accel).max() / G, rtol=1e-5)
    same = ShockSpectrum.from_record(read_record(record), f, q=10)
    assert_allclose(out["base.y"]["maximax"], same.maximax[:, 0], rtol=1e-12)
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert "largest maximax SRS" in run(["srs", str(record)]).stdout


def test_overload_json_is_m_a_over_k(model):
    out = run_json(["overload", model, "--accel", "15", "--axis", "y"])
    sag = MASS * 15 * G / K
    assert_allclose(out["bodies"]["box"]["displacement"], [0, -sag, 0, 0, 0, 0], rtol=1e-12,
                    atol=1e-15)
    mount = out["mounts"]["joints.mount.mounts[0]"]
    assert_allclose(mount["peak_deflection_m"], [0, sag, 0], rtol=1e-12, atol=1e-15)
    assert mount["passed"] is True
    text = run(["overload", model, "--accel", "15", "--axis", "y"]).stdout
    assert "PASS" in text and "static deflection" in text
    # The body's row in mm and mrad, rounding noise as 0.
    row = next(line.split() for line in text.splitlines() if line.startswith("box "))
    assert_allclose([float(v) for v in row[1:]], [0, -sag * 1e3, 0, 0, 0, 0], rtol=1e-4)
    assert row[1] == "0" and row[3:] == ["0"] * 4


def test_attitude_time_domain_sine_matches_the_formula():
    out = run_json(["attitude", str(mstmm.example_path()), "--sine", "30:90:2",
                    "--amplitude", "1 g", "--time-domain"])
    points = out["time_domain"]["points"]
    assert [p["grid_frequency_hz"] for p in points] == [30.0, 90.0]
    for p in points:
        assert p["relative_difference"] < 1e-5
    # The formula at the grid point (f h = 0.6, 1.8: already whole) is the frequency result.
    assert_allclose(points[0]["formula_error_rate_deg_per_h"], out["error_rate_deg_per_h"][0],
                    rtol=1e-9)


def test_attitude_time_domain_random_reports_standard_errors():
    out = run_json(["attitude", str(mstmm.example_path()), "--psd", "navmat-p9492",
                    "--time-domain", "--realisations", "3", "--duration", "0.2"])
    sim = out["time_domain"]
    assert sim["realisations"] == 3 and sim["duration_s"] == pytest.approx(0.2)
    assert_allclose(sim["formula_mean_error_rate_deg_per_h"], out["mean_error_rate_deg_per_h"],
                    rtol=1e-9)
    assert np.all(np.array(sim["standard_error_deg_per_h"]) > 0)


@pytest.mark.parametrize("args, message", [
    (["--pulse", "half-sine", "--peak", "30", "--duration-ms", "0"], "--duration-ms"),
    (["--pulse", "half-sine", "--peak", "30", "--duration-ms", "-2"], "--duration-ms"),
    (["--pulse", "half-sine", "--peak", "nan", "--duration-ms", "11"], "--peak"),
    (["--pulse", "half-sine", "--peak", "0", "--duration-ms", "11"], "--peak"),
    (["--pulse", "sine", "--peak", "30", "--duration-ms", "11"], "half-sine, haversine"),
    (["--pulse", "half-sine", "--peak", "30", "--duration-ms", "11", "--dt", "0.011"],
     "too coarse"),
    (["--pulse", "half-sine", "--peak", "30", "--duration-ms", "11", "--dt", "0.004"],
     "not on the time axis"),
    (["--pulse", "half-sine", "--peak", "30", "--duration-ms", "11", "--end", "1e5"], "MiB"),
    (["--pulse", "half-sine", "--peak", "30"], "--duration-ms"),
    (["--peak", "30"], "exactly one of --pulse"),
])
def test_shock_bad_input_is_one_line_and_writes_nothing(model, tmp_path, args, message):
    target = tmp_path / "out.csv"
    result = run(["shock", model, *args, "--response", "box.y", "--csv", str(target)], code=1)
    assert message in result.stderr and result.stderr.count("\n") == 1
    assert "Traceback" not in result.output and not target.exists()


def test_bad_records_and_a_mechanism(model, tmp_path):
    bad = tmp_path / "nan.csv"
    bad.write_text("time_s,base.y\n0,0\n0.001,nan\n0.002,0\n")
    result = run(["shock", model, "--history", str(bad), "--response", "box.y"], code=1)
    assert "not finite" in result.stderr
    assert "not finite" in run(["srs", str(bad)], code=1).stderr
    uneven = tmp_path / "uneven.csv"
    uneven.write_text("time_s,base.y\n0,0\n0.001,1\n0.003,0\n0.004,0\n")
    assert "resampled" in run(["srs", str(uneven)]).stdout        # said, not silent
    loose = tmp_path / "loose.toml"
    loose.write_text(MODEL.replace("100, 100, 100]", "0, 0, 0]"))
    result = run(["overload", str(loose), "--accel", "15"], code=1)
    assert result.stderr.startswith("error:") and result.stderr.count("\n") == 1
    assert "--accel" in run(["overload", model, "--accel", "0"], code=1).stderr


def test_a_compensated_sawtooth_is_aligned_on_its_jump_and_says_so(model):
    """Its pre-pulse lasts an irrational multiple of T: no step from t = 0 fits.  The axis
    starts just before 0 so that the jump is a sample; the kinks at the pre-pulse's start and
    the post-pulse's end fall between samples.  (It was sampled at T/2000, 1.5e-4 of the peak
    off, beyond its estimate; now within 1e-4 of the tolerance and within its estimate.)"""
    from mstmm.environments import pulse_from_name
    args = ["shock", model, "--pulse", "terminal-peak-sawtooth", "--peak", "20",
            "--duration-ms", "6", "--compensation", "0.3", "--response", "box.y",
            "--end", "0.06"]
    assert "note: no output step from t = 0 fits" in run(args).stdout
    out = run_json(args)
    assert out["note"].startswith("no output step from t = 0 fits")
    assert -0.006 / 100 < out["time_s"][0] < 0
    pulse = pulse_from_name("terminal-peak-sawtooth", 20, 0.006, compensation=0.3)
    pieces = reference_sdof.terminal_peak_sawtooth(20 * G, 0.006)
    t1 = pulse.main_start
    t2 = pulse.end - t1 - 0.006                    # the half-sine pre/post-pulses, -0.3 A
    pieces = ([(0.0, t1, 0.0, 0.0, -6 * G, np.pi / t1, 0.0)]
              + [(a + t1, b + t1, *rest) for a, b, *rest in pieces]
              + [(t1 + 0.006, pulse.end, 0.0, 0.0, -6 * G, np.pi / t2, 0.0)])
    peak = exact_peak(FN, Q, pieces, 0.06)
    entry = out["responses"]["box.y"]
    assert abs(entry["peak"] * G - peak) <= 1e-4 * abs(peak)
    assert entry["error_estimate"] * G >= abs(entry["peak"] * G - peak)


def test_a_pulse_on_a_rotation_is_refused(model):
    result = run(["shock", model, *SHOCK, "--excite", "base.rx", "--response", "box.rx"], code=1)
    assert "translational" in result.stderr


@pytest.mark.parametrize("end, message", [("nan", "--end: must be a finite time > 0 s"),
                                          ("0", "--end: must be a finite time > 0 s"),
                                          ("-1", "--end: must be a finite time > 0 s"),
                                          ("inf", "--end: must be a finite time > 0 s"),
                                          ("soon", "--end 'soon'")])
def test_shock_refuses_an_end_that_is_not_a_time_after_the_start(model, end, message):
    """`--end nan` ended in a traceback, `--end 0` and `-1` were cut at the pulse's end
    (1.84 g instead of 4.05 g)."""
    result = run(["shock", model, *SHOCK, "--response", "box.y", "--end", end], code=1)
    assert message in result.stderr and result.stderr.count("\n") == 1
    assert "Traceback" not in result.output


def test_shock_step_option_takes_units_and_is_the_api_s_step_s(model):
    out = run_json(["shock", model, *SHOCK, "--response", "box.y", "--end", "60 ms",
                    "--step", "20us"])
    api = mstmm.load(model).transient(None, {"base.y": HalfSine.from_g(30, 0.011)}, "box.y",
                                      step_s=2e-5, end_s=0.06)
    assert out["step_s"] == api.step_s and out["step_s"] <= 2e-5
    assert out["time_s"][-1] == pytest.approx(0.06, abs=0.011 / 100)
    assert_allclose(out["responses"]["box.y"]["peak"], api.peak[0], rtol=1e-12)
    for bad in ("0us", "-3", "nan", "1 kg"):
        result = run(["shock", model, *SHOCK, "--response", "box.y", "--step", bad], code=1)
        assert "--step" in result.stderr and result.stderr.count("\n") == 1


@pytest.mark.parametrize("command", ["shock", "srs"])
def test_octave_is_bounded(model, tmp_path, command):
    record = tmp_path / "rec.csv"
    record.write_text("time_s,base.y\n0,0\n0.001,1\n0.002,0\n")
    args = (["shock", model, *SHOCK, "--response", "box.y", "--srs"] if command == "shock"
            else ["srs", str(record)])
    for octave in ("100000", "10000000"):
        result = run([*args, "--octave", octave], code=1)
        assert "--octave: at most 100 frequencies per octave" in result.stderr
        assert result.stderr.count("\n") == 1


def test_least_margin_when_nothing_bottoms_out(model, tmp_path):
    roomy = tmp_path / "roomy.toml"
    roomy.write_text(MODEL.replace('travel = "3 mm"', 'travel = "30 mm"'))
    text = run(["shock", str(roomy), *SHOCK, "--response", "box.y", "--end", "0.1"]).stdout
    assert "least margin: joints.mount.mounts[0]; travel PASS (1/1 mounts pass)" in text
    assert "bottom out" not in text
    tight = run(["shock", model, *SHOCK, "--response", "box.y", "--end", "0.1"]).stdout
    assert "first to bottom out: joints.mount.mounts[0]; travel FAIL (0/1" in tight


def test_a_record_with_a_gap_is_refused_not_resampled_to_a_billion_samples(model, tmp_path):
    t = np.r_[np.arange(50) * 1e-6, 1000.0 + np.arange(50) * 1e-6]
    record = tmp_path / "gap.csv"
    record.write_text("time_s,base.y\n" + "".join(f"{float(v)!r},0.5\n" for v in t))
    for args in (["srs", str(record)],
                 ["shock", model, "--history", str(record), "--response", "box.y"]):
        result = run(args, code=1)
        assert "would take 1e+09 samples for the 100 rows" in result.stderr
        assert "a gap of 1000 s" in result.stderr and "split the record" in result.stderr
        assert result.stderr.count("\n") == 1


def test_srs_of_a_record_warns_above_a_tenth_of_its_sample_rate(tmp_path):
    t = np.arange(201) * 1e-4                                 # 10 kHz: information to 1 kHz
    record = tmp_path / "rec.csv"
    record.write_text("time_s,base.y\n" + "".join(
        f"{float(v)!r},{float(np.sin(np.pi * v / 0.02))!r}\n" for v in t))
    out = run_json(["srs", str(record)])                         # default: up to 1 kHz, silent
    assert out["frequency_hz"][-1] <= 1000.0
    with pytest.warns(mstmm.errors.MstmmWarning, match="above a tenth of the sample rate"):
        run(["srs", str(record), "--max-hz", "4000"])


def test_shock_runs_on_a_1200_dof_chain(tmp_path):
    """Above 600 DOF the CLI could not run a shock (the automatic step solved the modes
    densely and there was no --step); a 200-body chain now chooses its step in O(N) and
    reports a finite estimate.  (Its automatic end would be refused with the way out: one
    of its modes barely decays, exp(-8.4e-9 t); hence --end.)"""
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).parent.parent / "benchmarks"))
    from models import chain
    import tomlkit
    path = tmp_path / "chain.toml"
    path.write_text(tomlkit.dumps(chain(200)))
    out = run_json(["shock", str(path), "--pulse", "half-sine", "--peak", "30",
                    "--duration-ms", "11", "--response", "b0.y", "--response", "b20.y",
                    "--end", "0.03"])
    for name in ("b0.y", "b20.y"):
        entry = out["responses"][name]
        assert np.isfinite(entry["error_estimate"])
        assert entry["error_estimate"] <= 1e-4 * abs(entry["peak"])


SNUBBED = MODEL.replace('travel = "3 mm" }', 'travel = {positive = "1 mm", negative = "0.5 mm"}, '
                        'snubber = {stiffness = "2e6 N/m", damping = "40 N*s/m"} }')


@pytest.fixture
def snubbed(tmp_path):
    path = tmp_path / "snubbed.toml"
    path.write_text(SNUBBED)
    return str(path)


def test_shock_with_a_snubber_reports_each_engagement_and_the_sway_answer(snubbed):
    args = ["shock", snubbed, "--pulse", "half-sine", "--peak", "30 g", "--duration-ms", "11",
            "--excite", "base.y", "--response", "box.y"]
    text = run(args).output
    assert "snubber closed on the" in text and "sway:" in text and "bottoms out at" in text
    data = run_json(args)
    assert data["contacts"]["snubbers"] == 3 and data["contacts"]["events"]
    first = data["contacts"]["events"][0]
    assert first["axis"] == "joints.mount.mounts[0].y" and first["travel_m"] in (1e-3, 5e-4)
    assert first["time_in_s"] < first["time_out_s"]
    assert "bottoms out" in data["sway_summary"]
    for key in ("time_s", "responses", "mounts"):
        assert key in data
    mount = data["mounts"]["joints.mount.mounts[0]"]
    assert mount["travel_negative_m"] == [5e-4] * 3 and len(mount["peak_negative_m"]) == 3


def test_overload_with_a_snubber_is_the_piecewise_static_solution(snubbed):
    # 30 g on 2 kg along +y: the box lags by m a / k = 2.94 mm linearly; the mount (base
    # relative to the box, as connects = ["base", "box"]) deflects +y past its 1 mm positive
    # travel: k y + k_s (y - 1 mm) = m a
    data = run_json(["overload", snubbed, "--accel", "30"])
    y = (MASS * 30 * G + 2e6 * 1e-3) / (K + 2e6)
    assert data["bodies"]["box"]["displacement"][1] == pytest.approx(-y, rel=1e-12)
    event, = data["contacts"]["events"]
    assert event["side"] == "positive"
    assert event["force_n"] == pytest.approx(2e6 * (y - 1e-3), rel=1e-10)
    assert "snubber closed" in run(["overload", snubbed, "--accel", "30"]).output


def test_frequency_domain_commands_say_the_snubbers_stay_open(snubbed):
    result = runner.invoke(app, ["frf", snubbed, "--excite", "base.y", "--response", "box.y"])
    assert result.exit_code == 0
    assert "snubbers of 1 mount(s) stay open" in result.output


def test_check_shows_each_joints_travel_and_snubbers(model, snubbed):
    """`check` says how much sway space each joint has and which mounts a stop catches."""
    line = next(r for r in run(["check", model]).output.splitlines() if "base - box" in r)
    assert "│ 3, 3, 3 " in line and line.rstrip("│ ").endswith("-"), line
    line = next(r for r in run(["check", snubbed]).output.splitlines() if "base - box" in r)
    assert "│ +1/-0.5, +1/-0.5, +1/-0.5 " in line and line.rstrip("│ ").endswith("1"), line
    joint = run_json(["check", snubbed])["joints"]["mount"]
    assert joint["mounts"] == 1 and joint["snubbers"] == 1
    assert_allclose(joint["travel_m"], [[1e-3] * 3], rtol=1e-15)
    assert_allclose(joint["travel_negative_m"], [[0.5e-3] * 3], rtol=1e-15)


@pytest.mark.parametrize("args, status", [
    # 2 kg on 2e5 N/m: 1 g sags 0.098 mm, 40 g 3.9 mm, past the 3 mm travel
    (["overload", "--accel", "1"], 0),
    (["overload", "--accel", "40"], 3),
    (["overload", "--accel", "40", "--json"], 3),
    (["shock", "--pulse", "half-sine", "--peak", "1", "--duration-ms", "11",
      "--response", "box.y"], 0),
    (["shock", "--pulse", "half-sine", "--peak", "100", "--duration-ms", "11",
      "--response", "box.y", "--json"], 3),
])
def test_strict_exits_3_on_a_failed_travel_verdict(model, args, status):
    result = run([args[0], model, *args[1:], "--strict"], code=status)
    verdict = "FAIL" if status else "PASS"
    assert verdict in result.output or result.output.lstrip().startswith("{")
    run([args[0], model, *args[1:]], code=0)       # without --strict the status stays 0


def test_strict_says_when_nothing_was_judged(tmp_path):
    path = tmp_path / "free.toml"
    path.write_text(MODEL.replace(', travel = "3 mm"', ""))
    result = run(["overload", str(path), "--accel", "40", "--strict"])
    assert "note: --strict: nothing was judged (no mount declares travel)" in result.output
