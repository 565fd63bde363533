"""The report's temperature envelope (issue 19 §3, §5): its verdicts at the operating
temperatures, the worst of them, and the temperature that governs.

The model is a block on four mounts placed symmetrically about its centre of mass, in
its plane, so its vertical motion is an exact single-DOF system (Harris, Shock and
Vibration Handbook ch. 3): f = sqrt(4 k_z / m) / 2π, transmissibility
|T| = sqrt((1 + (2ζr)²) / ((1 − r²)² + (2ζr)²)), static deflection m a / (4 k_z).  Its
mounts' stiffness and damping are tabulated against temperature; the expected values at
each temperature are interpolated here by hand.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from typer.testing import CliRunner

import mstmm
from mstmm.cli import app
from mstmm.environments import RandomSpectrum
from mstmm.errors import ModelError
from mstmm.report.compute import ReportSettings, compute_report
from mstmm.analyses.limits import parse_limit
from mstmm.report.envelope import compute_envelope, temperature_labels
from mstmm.units import STANDARD_GRAVITY

MASS = 2.0
T = [-40.0, 20.0, 70.0]
KZ = [4e5, 1e5, 0.5e5]                  # per mount, N/m: rubber softens as it warms
KS = [2e5, 5e4, 2.5e4]                  # shear
C = [[-40.0, 70.0], [60.0, 10.0]]       # damping per mount (N s/m) against temperature
PSD = RandomSpectrum.from_slopes(20.0, 0.004, [(80.0, 3.0), (350.0, 0.0), (2000.0, -6.0)])


def _block(operating=("-40 degC", "0 degC", "70 degC"), travel="4 mm",
           centroid=(0.0, 0.0, 0.0)) -> dict:
    mounts = [{"at": [x, y, 0.0], "travel": travel,
               "stiffness": {"temperature_c": T, "values": [[s, s, z] for s, z in zip(KS, KZ)]},
               "damping": {"temperature_c": C[0], "values": [[c] * 3 for c in C[1]]}}
              for x, y in ((0.05, 0.04), (-0.05, 0.04), (-0.05, -0.04), (0.05, -0.04))]
    data = {"reference_temperature": "20 degC",
            "bodies": {"block": {"mass": MASS, "centroid": list(centroid),
                                 "inertia": [0.004, 0.006, 0.009]}},
            "joints": {"mounts": {"connects": ["base", "block"], "mounts": mounts}}}
    if operating is not None:
        data["operating_temperatures"] = (operating if isinstance(operating, str)
                                          else list(operating))
    return data


def _interp(t, xs, ys):
    i = 0 if t <= xs[1] else 1 if len(xs) > 2 else 0
    w = (t - xs[i]) / (xs[i + 1] - xs[i])
    return (1 - w) * ys[i] + w * ys[i + 1]


SETTINGS = ReportSettings(excite="base.z", body="block", frf_range_hz=(5.0, 500.0, 600),
                          sine_range_hz=(10.0, 500.0, 40), damping_scales=(0.5, 1.0, 2.0),
                          modes_max_hz=500.0)


#: Off-centre, so that the report's attitude figure has a coning to draw (the symmetric
#: block's attitude error is zero).
OFFSET = (0.01, 0.006, 0.02)


@pytest.fixture(scope="module")
def envelope():
    model = mstmm.Model.from_dict(_block())
    limit = parse_limit("2 g", "acceleration", False, "block.z")
    return compute_envelope(model, model.spec.operating_temperatures_c, PSD, SETTINGS,
                            "block.z", limit)


@pytest.fixture(scope="module")
def report():
    return compute_report(mstmm.Model.from_dict(_block(centroid=OFFSET)), PSD, SETTINGS)


def test_each_temperature_is_the_single_dof_block_with_its_interpolated_mounts(envelope):
    envelope, _ = envelope
    assert [q.temperature_c for q in envelope.points] == [-40.0, 0.0, 70.0]
    assert [q.label for q in envelope.points] == ["cold", "room", "hot"]
    freq = np.geomspace(5.0, 500.0, 600)
    for q in envelope.points:
        kz = _interp(q.temperature_c, T, KZ)
        c = _interp(q.temperature_c, *C)
        fz = np.sqrt(4 * kz / MASS) / (2 * np.pi)
        assert np.min(np.abs(q.frequencies_hz - fz)) < 1e-9 * fz
        zeta = 4 * c / (2 * np.sqrt(4 * kz * MASS))
        r = freq / fz
        t = np.sqrt((1 + (2 * zeta * r) ** 2) / ((1 - r ** 2) ** 2 + (2 * zeta * r) ** 2))
        k = int(np.argmax(t))
        assert_allclose(q.peak_transmissibility, t[k], rtol=1e-9)
        assert q.peak_hz == pytest.approx(freq[k], rel=1e-12)
        # static overload: m a / (4 k_z) against the 4 mm travel
        assert_allclose(q.ratios["overload"], MASS * 15 * STANDARD_GRAVITY / (4 * kz) / 4e-3,
                        rtol=1e-9)


def test_each_temperature_equals_the_model_with_the_values_written_in(envelope):
    """The issue's validation: the envelope at 0 degC is the plain model with the
    tables' 0 degC values (interpolated here) typed in."""
    q = envelope[0].points[1]
    kz, ks, c = (_interp(0.0, T, KZ), _interp(0.0, T, KS), _interp(0.0, *C))
    data = _block(operating=None)
    del data["reference_temperature"]
    for mount in data["joints"]["mounts"]["mounts"]:
        mount.update(stiffness=[ks, ks, kz], damping=[c] * 3)
    plain = mstmm.Model.from_dict(data)
    rand = plain.random_response({"base.z": PSD}, "block.z")
    assert_allclose(q.index.rms, rand.rms[0], rtol=1e-12)
    shock = plain.transient(None, {"base.z": mstmm.environments.HalfSine.from_g(30, 0.011)},
                            ["block.z"], "acceleration")
    assert_allclose(q.shock_peak, shock.peak[0], rtol=1e-9)
    assert_allclose(q.ratios["shock"], np.max(shock.mounts.peak_deflection / 4e-3), rtol=1e-9)


def test_the_summary_is_the_worst_temperature_and_names_it(envelope, report):
    envelope, figure = envelope
    # cold is stiffest: the worst index (RMS / limit 2.56); hot is softest: the only shock
    # travel failure.  The largest demand over capacity governs.
    ratios = [(q.ratios[c], i, c) for i, q in enumerate(envelope.points) for c in
              ("index", "shock", "overload")]
    ratio, i, check = max(ratios)
    assert (envelope.governing, envelope.governing_check) == (i, check) == (0, "index")
    cold, hot = envelope.points[0], envelope.points[2]
    assert ratio == pytest.approx(cold.index.rms / cold.index.rms_limit, rel=1e-15)
    assert hot.ratios["shock"] > 1 > max(q.ratios["shock"] for q in envelope.points[:2])
    assert envelope.passed is False
    assert envelope.summary == (
        f"FAIL over 3 operating temperatures (-40 .. 70 degC); governed by -40 degC (cold), "
        f"vibration-reduction index: {cold.index}. Also failing: vibration-reduction index at "
        "0, 70 degC; shock travel at 70 degC")
    # the envelope's CSV and its figure
    header, columns = envelope.table()
    assert header[0] == "temperature_c" and len(columns[0]) == 3
    assert figure.csv_name == "envelope-transmissibility"
    assert figure.header[1:] == ["-40_degC_abs_ratio", "0_degC_abs_ratio", "70_degC_abs_ratio"]
    # in the report: the last figure, numbered; the envelope of the off-centre block
    assert report.envelope is not None and report.envelope.passed is False
    last = report.sections[-1]
    assert last.csv_name == "envelope-transmissibility"
    assert last.title.startswith(f"Fig. {len(report.sections)}: temperature envelope")


def test_a_passing_envelope_names_its_least_margin():
    model = mstmm.Model.from_dict(_block(travel="40 mm"))
    settings = ReportSettings(**{**SETTINGS.__dict__, "min_drop_db_per_octave": 1.0})
    envelope, _ = compute_envelope(model, model.spec.operating_temperatures_c, PSD, settings,
                                   "block.z", 50 * STANDARD_GRAVITY)
    assert envelope.passed is True
    assert envelope.summary.startswith("PASS over 3 operating temperatures")
    assert "least margin at" in envelope.summary and "Also failing" not in envelope.summary


def test_the_option_overrides_the_file_and_a_model_without_tables_has_no_envelope():
    model = mstmm.Model.from_dict(_block(centroid=OFFSET))
    data = compute_report(model, PSD, ReportSettings(
        **{**SETTINGS.__dict__, "operating_temperatures_c": (-10.0, 60.0)}))
    assert [q.temperature_c for q in data.envelope.points] == [-10.0, 60.0]
    assert [q.label for q in data.envelope.points] == ["cold", "hot"]
    undeclared = compute_report(mstmm.Model.from_dict(_block(operating=None, centroid=OFFSET)),
                                PSD, SETTINGS)
    assert undeclared.envelope is None
    assert "no operating temperatures are declared" in undeclared.temperature_note
    assert 'operating_temperatures = ["-40 degC", "20 degC", "70 degC"]' in \
        undeclared.temperature_note


@pytest.mark.parametrize("value, fragment", [
    ([-40, 20, 70], r"operating_temperatures\[0\]: -40 has no unit .*write each temperature "
                    r"with its unit: operating_temperatures = \["),
    (["-40", "20 degC"], r"operating_temperatures\[0\]: '-40' has no unit"),
    ("20 degC", r"operating_temperatures: expected a list of temperatures"),
    (["20 degC", "68 degF"], r"operating_temperatures\[1\]: '68 degF' is given twice"),
    (["-60 degC"], r"operating_temperatures\[0\]: -60 degC is outside the table "
                   r"joints.mounts.mounts\[0\].stiffness \(-40 .. 70 degC\)"),
])
def test_ambiguous_operating_temperatures_are_refused(value, fragment):
    with pytest.raises(ModelError, match=fragment):
        mstmm.Model.from_dict(_block(operating=value))


def test_labels():
    assert temperature_labels([20.0], None) == [""]
    assert temperature_labels([-40.0, 70.0], 20.0) == ["cold", "hot"]


def test_the_cli_report_shows_the_envelope_and_refuses_bare_numbers(tmp_path):
    import tomlkit
    path = tmp_path / "block.toml"
    path.write_text(tomlkit.dumps(_block(centroid=OFFSET)))
    runner = CliRunner()
    bad = runner.invoke(app, ["report", str(path), "-o", str(tmp_path / "r.html"), "--body",
                              "block", "--excite", "base.z", "--temperatures", "-40, 70"])
    assert bad.exit_code == 1 and "Traceback" not in bad.output
    assert ("--temperatures[0]: '-40' has no unit (degC? K? degF?); write each temperature "
            'with its unit: --temperatures "-40 degC, 20 degC, 70 degC"') in bad.output
    assert not (tmp_path / "r.html").exists()
    result = runner.invoke(app, ["report", str(path), "-o", str(tmp_path / "r.html"), "--body",
                                 "block", "--excite", "base.z", "--static", "--temperatures",
                                 "-40 degC, 293.15 K, 70 degC"], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    page = (tmp_path / "r.html").read_text()
    assert "Temperature envelope: the verdicts at the operating temperatures" in page
    assert "verdict (worst over the operating temperatures)</th><td><b>FAIL over 3 " in page
    assert "temperature of the figures</th><td>20 degC (the model's " in page
    csv = (tmp_path / "r-envelope.csv").read_text().splitlines()
    assert csv[0].startswith("temperature_c,mode_1_hz") and len(csv) == 4
    assert csv[2].startswith("20.0,")
