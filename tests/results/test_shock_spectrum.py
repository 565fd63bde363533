"""ShockSpectrum: units, serialisation (JSON, CSV read back bit for bit), the requirement, plots.
(Named apart from tests/environments/test_srs.py: the test folders are not packages.)"""

import json

import matplotlib.pyplot as plt
import numpy as np
import pytest
from numpy.testing import assert_allclose

from mstmm.errors import InputError
from mstmm.environments.pulses import HalfSine
from mstmm.environments.srs import RequiredSRS, octave_frequencies, shock_response_spectrum
from mstmm.results.srs import ShockSpectrum

STEP = 2e-5
PULSE = HalfSine.from_g(30, 0.011)
T = np.arange(0, 0.011 + STEP / 2, STEP)
F = octave_frequencies(10, 2000, 3)


def make(requirement=None):
    return ShockSpectrum.compute({"input": PULSE(T), "spin.rx": 0.5 * PULSE(T)}, STEP, F,
                                 q=12.0, units=["g", "rad/s^2"], requirement=requirement)


def test_compute_converts_units():
    srs = make()
    pos, neg, mm = shock_response_spectrum(PULSE(T), STEP, F, q=12.0)
    # Scaling before the recursion rather than after: rounding differs by ~1e-12.
    assert_allclose(srs.positive[:, 0], pos / 9.80665, rtol=1e-11)
    assert_allclose(srs.negative[:, 1], 0.5 * neg, rtol=1e-11)
    assert_allclose(srs.maximax[:, 0], mm / 9.80665, rtol=1e-11)
    assert srs.units == ("g", "rad/s^2") and srs.q == 12.0 and srs.names == ("input", "spin.rx")
    with pytest.raises(InputError, match="units: unknown SRS unit 'G'"):
        ShockSpectrum.compute({"a": PULSE(T)}, STEP, F, units="G")


def test_from_record(tmp_path):
    from mstmm.environments.records import read_record
    rows = "".join(f"{t!r},{float(PULSE(np.array(t))) / 9.80665!r},"
                   f"{0.5 * float(PULSE(np.array(t)))!r}\n"
                   for t in T.tolist())
    (tmp_path / "rec.csv").write_text("time_s,base.y,base.rx\n" + rows)
    srs = ShockSpectrum.from_record(read_record(tmp_path / "rec.csv"), F, q=12.0)
    assert srs.names == ("base.y", "base.rx") and srs.units == ("g", "rad/s^2")
    assert_allclose(srs.maximax, make().maximax, rtol=1e-11)


def test_serialisation(tmp_path):
    srs = make(RequiredSRS([20, 100, 2000], [5, 40, 40], tolerance_db=6, name="516"))
    data = json.loads(srs.to_json())
    assert data["q"] == 12.0 and data["frequency_hz"] == F.tolist()
    assert data["input"]["maximax"] == srs.maximax[:, 0].tolist()
    assert data["spin.rx"]["units"] == "rad/s^2"
    assert data["requirement"]["lower"][0] is None   # 10 Hz lies below the requirement
    assert data["requirement"]["check"]["passed"] == srs.check(0).all_passed
    srs.to_csv(tmp_path / "srs.csv")
    header, *rows = (tmp_path / "srs.csv").read_text().splitlines()
    assert header.split(",")[:4] == ["frequency_hz", "input.positive_g", "input.negative_g",
                                     "input.maximax_g"]
    table = np.array([[float(v) for v in r.split(",")] for r in rows])
    assert np.array_equal(table[:, 3], srs.maximax[:, 0])
    assert np.array_equal(table[:, 6], srs.maximax[:, 1])


def test_check_and_plot():
    required = RequiredSRS(F[[2, -1]], srs_level := make().maximax[[2, -1], 0], tolerance_db=1)
    srs = make(required)
    verdict = srs.check("input")
    assert verdict.margin_db[0] == pytest.approx(1.0, abs=1e-9)
    fig = srs.plot(which=("maximax", "positive", "negative"))
    ax = fig.axes[0]
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    assert len(ax.lines) == 7 and len(ax.collections) == 1   # 2 x 3 curves + required; band
    assert "margin" in ax.get_title()
    plt.close(fig)
    with pytest.raises(InputError, match="requirement: no required SRS"):
        make().check()
    assert srs_level.shape == (2,)
