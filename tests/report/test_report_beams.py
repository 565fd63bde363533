"""The report on models with flexible beams: every section, no Newton–Euler (and it says so),
the Wittrick–Williams count in its place, and each number equal to the API's own call.

Newton–Euler takes no beams, so the references here are the API calls the report stands
for (natural frequencies, FRF, random RMS, shock, overload, the damping study's model
analysed directly); the count check is shown to fail on a wrong root.
"""

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from typer.testing import CliRunner

import mstmm
from beam_models import ISOLATED_BRACKET, WITH_UNDAMPED_WHIP
from mstmm.cli import app
from mstmm.environments import HalfSine, spectrum_from
from mstmm.frequency import Frequency
from mstmm.report import ReportSettings, compute_report, render_html, write_report
from mstmm.report.beam_checks import count_check
from mstmm.report.compute import default_isolator_joint
from mstmm.units import DEG_PER_H

SETTINGS = ReportSettings(body="imu", damping_scales=(0.5, 1.0, 2.0))
NE_FREE = "Newton–Euler takes no flexible beams (bracket)"
SECTIONS = ["fig07-08-frf", "fig09-attitude-sine", "fig10-input-psd", "fig11-output-psd",
            "fig12-error-vs-damping", "shock-history", "shock-srs", "shock-mounts",
            "overload-mounts"]


def _load(tmp_path_factory, text, name):
    path = tmp_path_factory.mktemp("beams") / f"{name}.toml"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def model_file(tmp_path_factory):
    return _load(tmp_path_factory, ISOLATED_BRACKET, "bracket")


@pytest.fixture(scope="module")
def spectrum():
    return spectrum_from(str(mstmm.example_path("lgsimu-psd.csv")))


@pytest.fixture(scope="module")
def report(model_file, spectrum):
    model = mstmm.load(model_file)
    return model, compute_report(model, spectrum, SETTINGS)


def _section(data, name):
    return next(s for s in data.sections if s.csv_name == name)


def test_every_section_is_there_and_says_why_newton_euler_is_not(report):
    model, data = report
    assert [s.csv_name for s in data.sections] == SECTIONS
    assert not any(s.missing for s in data.sections)
    assert data.joint == "isolators"       # the bracket (a beam) is passed over
    assert data.modes_note.startswith(NE_FREE) and "Wittrick–Williams count" in data.modes_note
    assert "(PASS)" in data.modes_note
    frf = _section(data, "fig07-08-frf")
    assert frf.caption.startswith(NE_FREE)
    assert not any("newton" in h for h in frf.header)
    page = render_html(data, [""] * (len(data.sections) + 1), static=True)
    assert NE_FREE in page and "Newton–Euler [Hz]" not in page
    assert "2 bodies, 1 joint, 1 flexible beam (exact dynamic stiffness)" in page


def test_the_natural_frequencies_are_the_api_s_and_the_count_agrees(report):
    model, data = report
    found = model.natural_frequencies(SETTINGS.modes_max_hz)
    assert_array_equal(data.modes_columns[1], found)
    assert np.all(np.isnan(data.modes_columns[2]))          # no Newton–Euler column values
    assert list(data.modes_header) == ["mode", "frequency_hz", "newton_euler_hz"]
    check = data.count_check
    assert check.passed and check.counted == check.found == len(found) > 6
    # the check can fail: a root moved past its neighbour, or one left out
    moved = found.copy()
    moved[3] = 0.5 * (found[4] + found[5])
    assert not count_check(model, np.sort(moved), SETTINGS.modes_max_hz).passed
    assert not count_check(model, found[1:], SETTINGS.modes_max_hz).passed
    assert "FAIL" in count_check(model, found[1:], SETTINGS.modes_max_hz).sentence()
    # a beam mode is named as the beam's: the dominant motions come from the modal tables
    assert all("% of kinetic energy" in row[3] for row in data.modes_table)


def test_frf_random_and_attitude_are_the_api_s(report, spectrum):
    model, data = report
    freq = Frequency.from_range(*SETTINGS.frf_range_hz, log=True)
    frf = model.frequency_response(freq, "base.y", "imu.y").values[:, 0]
    section = _section(data, "fig07-08-frf")
    assert_allclose(section.columns[1], np.abs(frf), rtol=1e-12)
    assert_allclose(section.columns[2], np.degrees(np.angle(frf)), rtol=1e-12, atol=1e-12)
    out = _section(data, "fig11-output-psd")
    direct = model.random_response({"base.y": spectrum}, "imu.y")
    assert_allclose(out.columns[2], direct.output_psd[:, 0], rtol=1e-12)
    # the RMS by adaptive quadrature (its own error bound 1e-6) against the report's figure
    rms = model.random_rms({"base.y": spectrum}, "imu.y")
    assert f"{direct.rms[0]:.3f} g rms" in out.title
    assert_allclose(direct.rms[0], np.asarray(rms.rms)[0], rtol=1e-4)
    assert f"RMS {direct.rms[0]:.4g} g" in data.verdict_text


def test_shock_overload_and_damping_study_are_the_api_s(report, spectrum):
    model, data = report
    shock = model.transient(None, {"base.y": HalfSine.from_g(30, 0.011)}, ["imu.y"])
    assert shock.method == "fft"
    history = _section(data, "shock-history")
    assert_allclose(history.columns[2], shock.history[:, 0], rtol=1e-12)
    assert f"{shock.peak[0]:.4g} g" in history.caption and "FFT route" in history.caption
    assert_allclose(_section(data, "shock-mounts").columns[1],
                    shock.mounts.peak_deflection * 1e3, rtol=1e-12)
    static = model.overload(15, "y")
    assert_allclose(_section(data, "overload-mounts").columns[1],
                    static.mounts.peak_deflection * 1e3, rtol=1e-12)
    # the study's point at scale 1 is the model itself
    study = _section(data, "fig12-error-vs-damping")
    direct = model.attitude_error_random({"base.y": spectrum}, "imu", SETTINGS.interval_s)
    assert_allclose(study.columns[2][1], np.linalg.norm(direct.mean_error_rate) * DEG_PER_H,
                    rtol=1e-9)


@pytest.mark.thorough   # 11 s: a whole report
def test_an_undamped_beam_leaves_the_shock_out_in_one_line(tmp_path_factory, spectrum,
                                                           tmp_path):
    model = mstmm.load(_load(tmp_path_factory, WITH_UNDAMPED_WHIP, "whip"))
    data = compute_report(model, spectrum, SETTINGS)
    names = [s.csv_name for s in data.sections]
    assert names == SECTIONS[:5] + ["shock-history", "overload-mounts"]
    missing = _section(data, "shock-history")
    assert missing.missing and "\n" not in missing.caption
    assert missing.caption.startswith("Not computed")
    assert "give the beam whip a loss_factor" in missing.caption
    assert "not judged" in missing.caption
    assert "Newton–Euler takes no flexible beams (bracket, whip)" in data.modes_note
    # the overload still runs, and names the whip's free end for what it is
    static = model.overload(15, "y")
    assert_allclose(_section(data, "overload-mounts").columns[1],
                    static.mounts.peak_deflection * 1e3, rtol=1e-12)
    assert "whip:to (the free end of beam whip)" in _section(data, "overload-mounts").caption
    written = write_report(model, spectrum, tmp_path / "r.html", SETTINGS, static=True)
    assert not (tmp_path / "r-shock-history.csv").exists()
    assert len(written) == 1 + 1 + 6             # the page, the modes, six sections' CSVs
    page = written[0].read_text()
    assert "class='missing'>Not computed" in page and "2 bodies, 1 joint, 2 flexible" in page


@pytest.mark.thorough   # 20 s: a whole report
def test_a_body_on_beams_alone_has_no_isolators_to_study(tmp_path_factory, spectrum):
    # The IMU on a damped bracket from the base: no joint between the gyros and the base,
    # so the damping study says why it is missing (the rest runs).
    text = '''
[bodies.imu]
mass = "150 g"
centroid = ["100 mm", 0, 0]
inertia = ["1 kg*cm^2", "1 kg*cm^2", "1 kg*cm^2"]

[beams.bracket]
connects = ["base", "imu"]
from = [0, 0, 0]
to = ["100 mm", 0, 0]
E = "70 GPa"
nu = 0.33
density = "2700 kg/m^3"
loss_factor = 0.01
section = {shape = "rectangle", width = "12 mm", height = "4 mm"}
'''
    model = mstmm.load(_load(tmp_path_factory, text, "cantilever"))
    assert default_isolator_joint(model, "imu") == ""
    settings = dataclasses.replace(SETTINGS, frf_range_hz=(1.0, 2000.0, 200),
                                   sine_range_hz=(10.0, 2000.0, 100))
    data = compute_report(model, spectrum, settings)
    study = _section(data, "fig12-error-vs-damping")
    assert study.missing and "no joint lies between imu and the base" in study.caption
    assert not _section(data, "shock-history").missing
    assert "no mounts" in _section(data, "shock-mounts").caption
    assert "0 joints" in render_html(data, [""] * (len(data.sections) + 1), static=True)
    # the interactive page too: 3D model, mode animation, the missing study as one line
    from mstmm.report.interactive import model_divs, report_figures
    assert len(report_figures(data)) == len(data.sections) - 1
    page = render_html(data, ["m.csv"] * (len(data.sections) + 1), views=model_divs(data))
    assert "class='missing'>Not computed: no joint lies between imu and the base" in page
    assert "thick lines the flexible beams" in page


@pytest.mark.thorough   # 14 s: a whole report by the CLI
def test_cli_report_on_the_bracket(model_file, tmp_path):
    output = tmp_path / "bracket.html"
    result = CliRunner().invoke(app, ["report", str(model_file), "--body", "imu", "-o",
                                      str(output), "--static"])
    assert result.exit_code == 0, result.output
    assert "wrote" in result.output and "10 CSV files" in result.output
    page = output.read_text()
    assert NE_FREE in page and "Wittrick–Williams count below 2000 Hz" in page
    assert sorted(p.name for p in tmp_path.glob("bracket-*.csv")) == sorted(
        f"bracket-{n}.csv" for n in ["modes", *SECTIONS])
