"""Model.transient, TransientResponse.srs and Model.overload against closed forms."""

import numpy as np
import pytest
import scipy.optimize
from numpy.testing import assert_allclose

import mstmm
from mstmm.analyses.time.transient import transient_response
from mstmm.environments import HalfSine, RecordChannel, shock_response_spectrum
from mstmm.errors import ModelError, TransientError
from mstmm.time_axis import Time
import reference_sdof

G = 9.80665
MASS, K, C = 2.0, 2e5, 40.0           # y: f_n = 50.3 Hz, zeta = 0.0316
KR, IR = 100.0, 0.01                  # rotations


def sdof_model(travel="3 mm", rotation_stiffness=KR):
    """One body on one mount at its centroid: six uncoupled oscillators."""
    return mstmm.Model.from_dict({
        "bodies": {"box": {"mass": MASS, "centroid": [0, 0, 0], "inertia": [IR] * 3}},
        "joints": {"mount": {"connects": ["base", "box"], "mounts": [{
            "at": [0, 0, 0], "stiffness": [K, K, K] + [rotation_stiffness] * 3,
            "damping": [C, C, C, 0.5, 0.5, 0.5], "travel": travel}]}}})


def exact_peak(pieces, t_end):
    """Signed extreme absolute acceleration of the y oscillator (m/s²) and its time."""
    fn, q = np.sqrt(K / MASS) / (2 * np.pi), np.sqrt(K * MASS) / C
    t = np.linspace(0, t_end, 400_001)
    accel = reference_sdof.sdof_response(pieces, fn, q, t)[2]
    k = int(np.argmax(np.abs(accel)))
    sign = np.sign(accel[k])
    best = scipy.optimize.minimize_scalar(
        lambda s: -sign * reference_sdof.sdof_response(pieces, fn, q, np.array([s]))[2][0],
        bounds=(t[max(k - 1, 0)], t[k + 1]), method="bounded", options={"xatol": 1e-13})
    return -sign * best.fun, best.x


def test_half_sine_peak_and_history_match_the_closed_form():
    model = sdof_model()
    pulse = HalfSine.from_g(30, 0.011)
    result = model.transient(Time(0.011 / 100, 101), {"base.y": pulse}, ["box.y"],
                             tolerance=1e-7, end_s=0.2)
    peak, when = exact_peak(reference_sdof.half_sine(30 * G, 0.011), 0.2)
    assert result.units == ("g",)
    assert_allclose(result.peak[0] * G, peak, rtol=1e-6)
    assert_allclose(result.peak_time_s[0], when, atol=1e-6)
    assert result.error_estimate[0] * G < 1e-6 * abs(peak)
    fn, q = np.sqrt(K / MASS) / (2 * np.pi), np.sqrt(K * MASS) / C
    expected = reference_sdof.sdof_response(reference_sdof.half_sine(30 * G, 0.011), fn, q,
                                            result.time.seconds)[2]
    assert_allclose(result.history[:, 0] * G, expected, rtol=0, atol=1e-6 * abs(peak))
    # Mount deflection: the relative displacement z of the oscillator (box − base = z).
    z = reference_sdof.sdof_response(reference_sdof.half_sine(30 * G, 0.011), fn, q,
                                     np.linspace(0, 0.2, 400_001))[0]
    assert_allclose(result.mounts.peak_deflection[0, 1], np.abs(z).max(), rtol=1e-5)
    assert result.mounts.passed(0) is bool(np.abs(z).max() <= 3e-3)   # 4.6 mm: False


def test_translations_in_g_rotations_in_si():
    model = sdof_model()
    time = Time(1e-4, 201)
    shape = np.where(time.seconds <= 0.01, np.sin(np.pi * time.seconds / 0.01), 0.0)
    in_g = model.transient(time, {"base.y": 30 * shape}, "box.y", end_s=0.1)
    si = model.transient(time, {"base.y": RecordChannel(time, 30 * G * shape)}, "box.y",
                         end_s=0.1)
    assert_allclose(in_g.history, si.history, rtol=1e-12, atol=1e-12 * np.abs(si.peak).max())
    # A callable in g carries its breakpoints through the conversion.
    pulse = HalfSine.from_g(30, 0.01)

    def pulse_g(t):
        return pulse(t) / G
    pulse_g.breakpoints = pulse.breakpoints
    direct = model.transient(time, {"base.y": pulse}, "box.y", end_s=0.1)
    wrapped = model.transient(time, {"base.y": pulse_g}, "box.y", end_s=0.1)
    assert_allclose(wrapped.peak, direct.peak, rtol=1e-12)
    # rad/s² for a rotation: the same as the analysis called in SI.
    rot = model.transient(time, {"base.rx": 50 * shape}, "box.rx", end_s=0.1)
    ref = transient_response(model.spec, time, {"base.rx": 50 * shape}, ["box.rx"], end_s=0.1)
    assert rot.units == ("rad/s^2",)
    assert_allclose(rot.peak, ref.peak, rtol=1e-12)


def test_srs_of_input_and_response_against_exact_sdof():
    model = sdof_model()
    step = 0.011 / 1000
    pulse = HalfSine.from_g(30, 0.011)
    result = model.transient(Time(step, 1001), {"base.y": pulse}, ["box.y"], end_s=0.3)
    frequency = np.array([20.0, 90.0, 400.0])
    spectrum = result.srs(frequency, q=10)
    assert spectrum.names == ("input", "box.y") and spectrum.units == ("g", "g")
    # The input's SRS: exact oscillators (Q = 10) driven by the exact half-sine.  The
    # SRS filter sees the pulse sampled at T/1000, linear between samples: relative
    # error ~ (π/1000)²/12 ~ 1e-6 on the input, hence rtol 1e-5.
    for i, f in enumerate(frequency):
        t = np.linspace(0, 0.3, 600_001)
        accel = reference_sdof.sdof_response(reference_sdof.half_sine(30 * G, 0.011), f,
                                             10.0, t)[2]
        assert_allclose(spectrum.maximax[i, 0], np.abs(accel).max() / G, rtol=1e-5)
    # The response's SRS is the SRS of its history (same filter, same samples).
    direct = shock_response_spectrum(result.history[:, 0], step, frequency, q=10)[2]
    assert_allclose(spectrum.maximax[:, 1], direct, rtol=1e-12)
    assert spectrum.to_dict()["q"] == 10.0
    # Default frequencies: 1/12 octave from 10 Hz to the Nyquist frequency (10 kHz cap).
    assert_allclose(result.srs().frequency.hz[[0, -1]], [10.0, 10.0 * 2 ** (119 / 12)])


def test_srs_needs_acceleration():
    model = sdof_model()
    result = model.transient(Time(1e-4, 111), {"base.y": HalfSine.from_g(30, 0.011)},
                             ["box.y"], quantity="displacement", end_s=0.05)
    with pytest.raises(TransientError, match="absolute acceleration"):
        result.srs()


def test_overload_is_m_a_over_k_with_travel_margin():
    model = sdof_model(travel="1 mm")
    result = model.overload(15, "y")
    sag = MASS * 15 * G / K
    assert_allclose(result.displacement[0], [0, -sag, 0, 0, 0, 0], rtol=1e-12, atol=1e-15)
    assert_allclose(result.mounts.peak_deflection[0], [0, sag, 0], rtol=1e-12, atol=1e-15)
    assert_allclose(result.mounts.margin(0), [1e-3, 1e-3 - sag, 1e-3], rtol=1e-12)
    assert result.mounts.passed(0) is False            # 1.47 mm sag > 1 mm travel
    # A rotation axis takes rad/s²: θ = −I α / k_θ.
    assert_allclose(model.overload(5, "rx").displacement[0, 3], -IR * 5 / KR, rtol=1e-12)


def test_overload_bad_input():
    with pytest.raises(ModelError, match="mechanism|free|singular|rigid"):
        sdof_model(rotation_stiffness=0.0).overload(15, "y")
    with pytest.raises(TransientError, match="accel"):
        sdof_model().overload(float("nan"), "y")
