"""Random response against closed forms and direct products of FRFs and PSDs."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import mstmm
from mstmm.environments import RandomSpectrum
from mstmm.model import scale_joint

G0 = 9.80665


def sdof(m=2.0, k=8e5, zeta=0.04):
    c = 2 * zeta * np.sqrt(k * m)
    return mstmm.Model.from_dict({
        "bodies": {"mass": {"mass": m, "centroid": [0, 0, 0], "inertia": [1e-2] * 3}},
        "joints": {"spring": {"connects": ["mass", "base"], "at": [0, 0, 0],
                              "stiffness": [k] * 3 + [1e4] * 3,
                              "damping": [c] * 3 + [0.0] * 3}}}), np.sqrt(k / m) / (2 * np.pi)


def test_white_noise_on_one_dof_matches_the_exact_integral():
    """∫₀^∞ |T|² df = π f_n (1 + 4ζ²)/(4ζ) for the absolute-acceleration transmissibility
    (Miles' equation with its 4ζ² term); the band is wide enough that the truncated
    tails are below 1e-4 of the total."""
    zeta = 0.04
    model, fn = sdof(zeta=zeta)
    level = 0.01
    band = RandomSpectrum([fn * 1e-3, fn * 1e3], [level, level])
    result = mstmm.random_response(model, {"base.y": band}, "mass.y", points=40000)
    exact = np.sqrt(level * np.pi * fn * (1 + 4 * zeta**2) / (4 * zeta))
    assert result.rms[0] == pytest.approx(exact, rel=2e-4)


def test_output_psd_is_the_squared_transmissibility_times_the_input():
    model = mstmm.load(mstmm.example_path())
    spectrum = mstmm.PRESETS["gevs-qualification"].spectrum
    result = mstmm.random_response(model, {"base.y": spectrum}, ["platform.y", "gyro_x.z"])
    f = result.frequency.hz
    h = model.frf(f, "base.y", ["platform.y", "gyro_x.z"], method="newton-euler")
    assert_allclose(result.output_psd, np.abs(h) ** 2 * spectrum(f)[:, None], rtol=1e-9)
    assert result.input_rms[0] == pytest.approx(spectrum.grms, rel=1e-15)
    assert_allclose(result.three_sigma, 3 * result.rms)


def test_uncorrelated_inputs_add_and_correlated_inputs_interfere():
    model = mstmm.load(mstmm.example_path())
    psd = mstmm.PRESETS["gevs-workmanship"].spectrum
    resp = "platform.accelerometer_y.y"
    x = mstmm.random_response(model, {"base.x": psd}, resp)
    y = mstmm.random_response(model, {"base.y": psd}, resp)
    both = mstmm.random_response(model, {"base.x": psd, "base.y": psd}, resp)
    assert_allclose(both.output_psd, x.output_psd + y.output_psd, rtol=1e-12)
    # Fully correlated in phase: the same as one input along (x + y).
    coherent = mstmm.random_response(model, {"base.x": psd, "base.y": psd}, resp,
                                     cross_psd={("base.x", "base.y"): psd})
    f = coherent.frequency.hz
    h = model.frf(f, "base.x", resp) + model.frf(f, "base.y", resp)
    assert_allclose(coherent.output_psd[:, 0], np.abs(h) ** 2 * psd(f), rtol=1e-9)


def test_bundled_example_random_case():
    """The paper's random case: 6.03 Grms in, 1.55 Grms on the platform, index met."""
    model = mstmm.load(mstmm.example_path())
    psd = RandomSpectrum.read(mstmm.example_path("lgsimu-psd.csv"))
    result = mstmm.random_response(model, {"base.y": psd}, "platform.y")
    assert result.input_rms[0] == pytest.approx(6.03, rel=1e-12)
    assert result.rms[0] == pytest.approx(1.55, rel=0.02)
    verdict = result.check(rms_limit=2.0, band_start_hz=200, min_drop_db_per_octave=6)
    assert verdict.passed and verdict.slope_db_per_octave < -6
    # The PSD falls after 200 Hz: below its 200 Hz value everywhere above.
    f = result.frequency.hz
    level_200 = np.interp(200, f, result.output_psd[:, 0])
    assert np.all(result.output_psd[f > 210, 0] < level_200)
    failing = result.check(rms_limit=1.0)
    assert not failing.passed and "FAIL" in str(failing)


def test_paper_trends_mean_attitude_error_falls_with_isolator_damping():
    model = mstmm.load(mstmm.example_path())
    psd = RandomSpectrum.read(mstmm.example_path("lgsimu-psd.csv"))
    means = []
    for scale in (0.5, 1.0, 2.0, 4.0):
        variant = mstmm.Model(scale_joint(model.spec, "platform_isolators", damping=scale))
        result = mstmm.attitude_error_random(variant, {"base.y": psd}, "platform", 0.02)
        means.append(np.linalg.norm(result.mean_error_rate))
    assert np.all(np.diff(means) < 0)


def test_paper_trends_sine_attitude_error_peaks_at_natural_frequencies():
    model = mstmm.load(mstmm.example_path())
    sine = mstmm.SineInput.parse("10:2000:3000", "0.2 mm", log=True)
    result = mstmm.attitude_error_sine(model, sine, "platform", 0.02)
    magnitude = np.linalg.norm(result.error_rate, axis=1)
    f = sine.frequency.hz
    natural = model.natural_frequencies(2000)
    peaks = np.flatnonzero((magnitude[1:-1] > magnitude[:-2]) & (magnitude[1:-1] > magnitude[2:])) + 1
    # The global maximum sits on a natural frequency (the 46 Hz rocking mode) ... within 3%:
    # the 46 and 49 Hz modes overlap at the isolators' damping, and the peak of their sum
    # sits 2.1% above 46 Hz (measured)
    top = int(np.argmax(magnitude))
    assert np.min(np.abs(natural - f[top])) < 0.03 * f[top]
    assert abs(f[top] - 46) < 0.03 * 46
    # ... the two largest peaks are resonances (damping of ~9% shifts them a little) ...
    for p in peaks[np.argsort(magnitude[peaks])[-2:]]:
        assert np.min(np.abs(natural - f[p]) / f[p]) < 0.1
    # ... and the error near each of the paper's modes is far above the error past them.
    for target in (25, 46, 85):
        assert np.interp(target, f, magnitude) > 100 * np.interp(200, f, magnitude)
