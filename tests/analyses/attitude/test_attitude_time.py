"""The attitude error simulated in time, against Savage's frequency-domain formulas
(mstmm.analyses.attitude.frequency_domain), the independent DOP853 strapdown simulation, and the random
response of the bundled model."""

import json

import matplotlib.pyplot as plt
import numpy as np
import pytest
from numpy.testing import assert_allclose

import mstmm
from mstmm.analyses.attitude.time_domain import (attitude_error_random_time, attitude_error_sine_time,
                                          body_rate, gyro_increments, simulate_attitude_error)
from mstmm.analyses.attitude.rotation_history import (PeriodicRotation, SampledRotation,
                                             SinusoidalRotation)
from mstmm.errors import SelectionError
from mstmm.time_axis import Time
from strapdown_simulation import Motion, measured_error_rates


def elliptic(a=1e-4):
    return np.array([a, 0.7 * a * np.exp(1.1j), 0.3 * a * np.exp(-0.4j)])


def quaternion_exp(phi):
    """exp(φ/2), written to accept complex φ (for complex-step derivatives)."""
    norm = np.sqrt(np.sum(phi * phi, axis=-1, keepdims=True))
    return np.concatenate([np.cos(norm / 2), np.sin(norm / 2) / norm * phi], axis=-1)


def quaternion_mul(a, b):
    w1, v1, w2, v2 = a[..., :1], a[..., 1:], b[..., :1], b[..., 1:]
    return np.concatenate([w1 * w2 - np.sum(v1 * v2, -1, keepdims=True),
                           w1 * v2 + w2 * v1 + np.cross(v1, v2)], axis=-1)


@pytest.mark.parametrize("size", [1e-6, 0.05, 0.09, 0.11, 1.0, 2.5])
def test_body_rate_is_twice_q_inverse_q_dot(size):
    """ω = 2 vec(q⁻¹ q̇) with q̇ by a complex-step derivative (exact to rounding)."""
    rng = np.random.default_rng(3)
    a, b, c = rng.standard_normal((3, 4, 3))
    a *= size / np.linalg.norm(a, axis=1, keepdims=True)

    def phi(t):
        return a + b * t + c * t**2
    t, step = 0.0, 1e-30
    q = quaternion_exp(phi(t))
    q_dot = np.imag(quaternion_exp(phi(t + 1j * step).astype(complex))) / step
    expected = 2 * quaternion_mul(q * [1, -1, -1, -1], q_dot)[:, 1:]
    assert_allclose(body_rate(phi(t), b), expected, rtol=0, atol=1e-14 * np.abs(expected).max())


def test_increments_are_the_integral_of_the_body_rate():
    """Δφ plus the quadrature of the remainder against 60-point Gauss of the whole rate."""
    motion = SinusoidalRotation([80.0, 230.0], [elliptic(0.2), elliptic(0.1)[::-1]])
    h = 0.003
    first, second, angle = gyro_increments(motion, h, 5)
    x, w = np.polynomial.legendre.leggauss(60)
    for k in range(5):
        for lo, value in ((k * h, first[k]), (k * h + h / 2, second[k])):
            nodes = lo + h / 4 * (1 + x)
            phi, rate = motion.sample_grid(0.0, 1.0, 1, nodes)
            assert_allclose(value, h / 4 * w @ body_rate(phi[0], rate[0]), rtol=0,
                            atol=4e-15 * np.abs(value).max())   # rounding of Δφ
    assert_allclose(angle, motion.sample_grid(0.0, h, 6, np.array([0.0]))[0][:, 0], rtol=1e-15)


@pytest.mark.parametrize("algorithm", ["uncompensated", "two-sample"])
@pytest.mark.parametrize("f_hz, h", [(50.0, 0.0025), (50.0, 0.004), (137.0, 0.001),
                                     (300.0, 0.0025), (20.0, 1 / 64)])
def test_sine_reproduces_the_savage_formulas(f_hz, h, algorithm):
    """1e-6 relative; with |Φ̂| = 1e-4 the neglected fourth-order terms are ~1e-8."""
    result = attitude_error_sine_time(elliptic(), f_hz, h, algorithms=[algorithm])
    formula = result.formula_error_rate[0]
    assert_allclose(result.mean_error_rate[0], formula, rtol=0,
                    atol=1e-6 * np.abs(formula).max())
    steps = len(result.time) - 1
    assert (steps * h * f_hz) % 1 == pytest.approx(0, abs=1e-9)   # whole periods


def test_sine_from_the_model_frf():
    model = mstmm.load(mstmm.example_path())
    f_hz = 300.0
    theta = model.frf([f_hz], "base.y", ["platform.rx", "platform.ry", "platform.rz"])[0]
    theta = theta * (1e-4 / np.abs(theta).max())      # base amplitude for |Φ̂| = 1e-4 rad
    result = attitude_error_sine_time(theta, f_hz, 0.002)
    for measured, formula in zip(result.mean_error_rate, result.formula_error_rate):
        assert_allclose(measured, formula, rtol=0, atol=1e-6 * np.abs(formula).max())
    assert np.abs(result.formula_error_rate).max() > 0


def test_planar_motion_has_no_error():
    result = attitude_error_sine_time(np.array([1e-4, -0.6e-4, 0.3e-4]), 50.0, 0.004)
    coning = attitude_error_sine_time(elliptic(), 50.0, 0.004)
    # rounding only (about 1e-16 |φ| per update), against errors of ~1e-8 rad with coning
    assert np.abs(result.error).max() < 1e-17 < 1e-9 * np.abs(coning.error[:, -1]).max()


def test_agrees_with_the_independent_strapdown_simulation():
    """tests/strapdown_simulation integrates q̇ = ½ q ⊗ θ̇ with DOP853 (a different truth, body
    axes): the rates agree to the O(|Φ̂|) by which the two definitions differ."""
    theta, f_hz, h = elliptic(), 50.0, 0.0075
    ours = attitude_error_sine_time(theta, f_hz, h, min_updates=40)
    duration = (len(ours.time) - 1) * h
    for i, algorithm in enumerate(ours.algorithms):
        theirs, _ = measured_error_rates(Motion([2 * np.pi * f_hz], [theta]), h, duration,
                                         algorithm)
        assert_allclose(ours.mean_error_rate[i], theirs, rtol=0,
                        atol=1e-3 * np.abs(theirs).max())


def test_periodic_and_sampled_histories():
    rng = np.random.default_rng(5)
    lines = (rng.standard_normal((9, 3)) + 1j * rng.standard_normal((9, 3))) * 1e-4
    record = PeriodicRotation(0.5, lines)
    offsets = np.array([0.0, 0.0123, 0.04])
    angle, rate = record.sample_grid(0.1, 0.05, 12, offsets)
    t = 0.1 + 0.05 * np.arange(12)[:, None] + offsets
    phase = np.exp(2j * np.pi * t[..., None] * np.arange(9) / 0.5)
    assert_allclose(angle, np.real(phase @ lines), rtol=0, atol=1e-15)
    assert_allclose(rate, np.real(phase @ (2j * np.pi * np.arange(9)[:, None] / 0.5 * lines)),
                    rtol=0, atol=1e-13)
    assert record.max_frequency_hz == 16.0
    # A sinusoid sampled at 1e-4 s and splined gives the exact-sinusoid result to 1e-7.
    exact = SinusoidalRotation([50.0], [elliptic()])
    time = Time(1e-4, 4001)
    sampled = SampledRotation(time, exact.sample_grid(0.0, 1e-4, 4001, np.array([0.0]))[0][:, 0])
    a = simulate_attitude_error(exact, 0.0025, 160)
    b = simulate_attitude_error(sampled, 0.0025, 160, nodes=8)
    assert_allclose(b.mean_error_rate, a.mean_error_rate, rtol=0,
                    atol=1e-7 * np.abs(a.mean_error_rate).max())


def test_bad_input():
    motion = SinusoidalRotation([50.0], [elliptic()])
    with pytest.raises(SelectionError, match="update interval must be > 0"):
        simulate_attitude_error(motion, 0.0, 10)
    with pytest.raises(SelectionError, match="unknown algorithm 'three-sample'"):
        simulate_attitude_error(motion, 0.001, 10, algorithms=["three-sample"])
    with pytest.raises(SelectionError, match="at least one update"):
        simulate_attitude_error(motion, 0.001, 0)
    with pytest.raises(SelectionError, match="must divide the record period"):
        PeriodicRotation(1.0, np.zeros((3, 3))).sample_grid(0, 0.3, 2, np.array([0.0]))
    sampled = SampledRotation(Time(1e-3, 20), np.zeros((20, 3)))
    with pytest.raises(SelectionError, match="the samples span 0 to 0.019 s"):
        simulate_attitude_error(sampled, 0.01, 5)
    model = mstmm.load(mstmm.example_path())
    spectrum = mstmm.RandomSpectrum([20, 200], [0.01, 0.01])
    with pytest.raises(SelectionError, match="must divide the duration"):
        attitude_error_random_time(model, {"base.y": spectrum}, "platform", 0.3, 1.0)
    with pytest.raises(SelectionError, match="at least 2 realisations"):
        attitude_error_random_time(model, {"base.y": spectrum}, "platform", 0.01, 1.0,
                                   realisations=1)


@pytest.fixture(scope="module")
def model():
    return mstmm.load(mstmm.example_path())


def test_random_phases_match_the_psd_formulas(model):
    """Fixed amplitudes, random phases: each record's mean square is the Riemann sum of the
    PSD area on lines 1/T = 0.5 Hz apart, so what is left is that discretisation (measured
    2.2e-3 on the RMS about x of the example with inclined isolators, whose 17.6 Hz rocking
    resonance is a few lines wide; < 1e-2 on the rates) against the formulas' log-grid
    integrals."""
    spectrum = mstmm.PRESETS["navmat-p9492"].spectrum
    result = attitude_error_random_time(model, {"base.y": spectrum}, "platform", 1 / 500, 2.0,
                                        realisations=2, seed=11, amplitudes="fixed")
    assert_allclose(result.rotation_rms, result.formula_rotation_rms, rtol=3e-3)
    for measured, formula in zip(result.mean_error_rate, result.formula_error_rate):
        assert_allclose(measured, formula, rtol=0, atol=1.5e-2 * np.abs(formula).max())


def test_gaussian_records_match_the_psd_formulas_within_their_standard_error(model):
    """Rayleigh amplitudes and random phases (exactly Gaussian, stationary): over 16
    realisations the RMS and the mean error rates of both algorithms lie within 3 standard
    errors of the frequency-domain values (seed fixed, so the test is repeatable)."""
    spectrum = mstmm.PRESETS["navmat-p9492"].spectrum
    result = attitude_error_random_time(model, {"base.y": spectrum}, "platform", 1 / 500, 2.0,
                                        realisations=16, seed=2026)
    assert np.all(np.abs(result.rotation_rms - result.formula_rotation_rms)
                  < 3 * result.rotation_rms_standard_error)
    assert np.all(np.abs(result.mean_error_rate - result.formula_error_rate)
                  < 3 * result.standard_error)
    # The test has teeth: the standard errors are a few % of the values.
    assert np.all(result.standard_error < 0.06 * np.abs(result.formula_error_rate))
    assert np.all(result.rotation_rms_standard_error < 0.03 * result.formula_rotation_rms)


def test_result_outputs(tmp_path):
    result = attitude_error_sine_time(elliptic(), 50.0, 0.004, body="platform")
    data = json.loads(result.to_json())
    entry = data["algorithms"]["two-sample"]
    assert_allclose(entry["mean_error_rate_deg_per_h"],
                    result.mean_error_rate[1] * mstmm.units.DEG_PER_H, rtol=1e-15)
    assert len(entry["error_deg"]) == len(result.time) and data["body"] == "platform"
    result.to_csv(tmp_path / "att.csv")
    header, *rows = (tmp_path / "att.csv").read_text().splitlines()
    assert header.split(",")[:4] == ["time_s", "uncompensated.error_x_deg",
                                     "uncompensated.error_y_deg", "uncompensated.error_z_deg"]
    assert len(rows) == len(result.time)
    assert float(rows[-1].split(",")[6]) == np.degrees(result.error[1, -1, 2])
    fig = result.plot()
    assert len(fig.axes[0].lines) == 4
    plt.close(fig)
