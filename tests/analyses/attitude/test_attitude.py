"""Savage's coning and sculling formulas against a time-domain strapdown simulation.

The motion is synthesised in the time domain, a quaternion (and a velocity)
is integrated by the algorithm under test at interval h, the truth by
DOP853, and the measured drift is compared with the formula.  Durations
span whole periods and whole intervals, so the periodic parts of the error
cancel and the measured rate is the secular one.  Amplitudes of 1e-4 rad
keep third-order terms, which the formulas neglect, near 1e-4 relative.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import mstmm
from mstmm.analyses.attitude.frequency_domain import (coning_error_factor, coning_vector, sculling_error_factor,
                                     sculling_vector)
from strapdown_simulation import Motion, measured_error_rates

F_HZ = 50.0
OMEGA = 2 * np.pi * F_HZ


def elliptic(a=1e-4):
    theta = np.array([a, 0.7 * a * np.exp(1.1j), 0.3 * a * np.exp(-0.4j)])
    force = np.array([2.0, 10.0 * np.exp(0.5j), 4.0 * np.exp(-1.0j)])
    return theta, force


def simulate(theta, force, fh, periods, algorithm):
    interval = fh / F_HZ
    q = round(1 / (fh - np.floor(fh))) if fh % 1 else 1
    duration = periods * q * interval if fh < 1 else periods / F_HZ
    return measured_error_rates(Motion([OMEGA], [theta], [force]), interval, duration, algorithm)


def test_planar_motion_has_no_coning():
    theta = np.array([1e-4, -0.6e-4, 0.3e-4])  # all axes in phase: the motion stays in a plane
    assert_allclose(coning_vector(theta), 0, atol=1e-24)
    attitude, _ = simulate(theta, np.array([1.0, 0, 0]), 0.375, 10, "uncompensated")
    true_scale = 0.5 * OMEGA * 1e-4 * 0.6e-4
    assert np.abs(attitude).max() < 1e-6 * true_scale


@pytest.mark.parametrize("algorithm", ["uncompensated", "two-sample"])
@pytest.mark.parametrize("fh", [0.2, 0.375, 2 / 3, 1.25])
def test_elliptic_motion_error_rates(fh, algorithm):
    theta, force = elliptic()
    attitude, velocity = simulate(theta, force, fh, 10, algorithm)
    h = fh / F_HZ
    expected_attitude = coning_error_factor(np.array([OMEGA]), h, algorithm)[0] * coning_vector(
        theta)
    expected_velocity = sculling_error_factor(np.array([OMEGA]), h, algorithm)[0] * (
        sculling_vector(theta, force))
    assert_allclose(attitude, expected_attitude, rtol=0,
                    atol=2e-3 * np.abs(expected_attitude).max())
    assert_allclose(velocity, expected_velocity, rtol=0,
                    atol=2e-3 * np.abs(expected_velocity).max())


def test_true_coning_rate_magnitude():
    a, b, phase = 2e-4, 1e-4, 0.7
    theta = np.array([a, b * np.exp(1j * phase), 0])
    cone = -0.5 * OMEGA * coning_vector(theta)
    assert_allclose(np.linalg.norm(cone), 0.5 * OMEGA * a * b * np.sin(phase), rtol=1e-14)
    # A very long interval leaves the whole coning to the error: error → −true coning.
    assert_allclose(coning_error_factor(np.array([OMEGA]), 1e6, "uncompensated")[0]
                    * coning_vector(theta), -cone, rtol=1e-6)


def test_two_sample_fourth_power_law():
    """The two-sample algorithm leaves Ω A B sin φ (Ωh)⁴/960 for small Ωh (coning) and
    −R (Ωh)⁴/960 (sculling)."""
    theta, force = elliptic(1e-3)  # larger motion: these residues are tiny
    s, r = coning_vector(theta), sculling_vector(theta, force)
    measured = {}
    for fh in (1 / 32, 1 / 64):
        x = 2 * np.pi * fh
        attitude, velocity = simulate(theta, force, fh, 4, "two-sample")
        measured[fh] = attitude
        assert_allclose(attitude, OMEGA * s * x**4 / 960, rtol=0,
                        atol=0.03 * np.abs(OMEGA * s * x**4 / 960).max())
        assert_allclose(velocity, -r * x**4 / 960, rtol=0, atol=0.03 * np.abs(r * x**4 / 960).max())
    ratio = np.linalg.norm(measured[1 / 32]) / np.linalg.norm(measured[1 / 64])
    assert ratio == pytest.approx(16, rel=0.03)


@pytest.mark.thorough   # 32 s of synthesised records
def test_random_vibration_by_random_phase_synthesis():
    """Mean error rate under a flat 20-200 Hz base PSD on the bundled model: the
    formula's integral against the drift of a random-phase time history."""
    model = mstmm.load(mstmm.example_path())
    level, band = 0.02, (20.0, 200.0)
    spectrum = mstmm.RandomSpectrum(band, (level, level), "flat")
    h = 0.02
    result = mstmm.attitude_error_random(model, {"base.y": spectrum}, "platform", h,
                                         accelerometer="platform.accelerometer_x")
    df = 1.0
    f = np.arange(band[0], band[1] + df / 2, df)
    omega = 2 * np.pi * f
    rng = np.random.default_rng(7)
    rot = model.frf(f, "base.y", ["platform.rx", "platform.ry", "platform.rz"])
    acc = model.frf(f, "base.y", [f"platform.accelerometer_x.{d}" for d in "xyz"],
                    quantity="acceleration", per="displacement")
    weights = np.full(len(f), df)
    weights[[0, -1]] = df / 2  # trapezoid ends, as the band edges cut the PSD
    measured_att, measured_vel = [], []
    for _ in range(2):
        # base displacement amplitude per line: mean square 2 G df, acceleration -> displacement
        amplitude = np.sqrt(2 * level * weights) * 9.80665 / omega**2
        phases = np.exp(2j * np.pi * rng.random(len(f)))
        base = amplitude * phases
        motion = Motion(omega, rot * base[:, None], acc * base[:, None])
        attitude, velocity = measured_error_rates(motion, h, 1 / df, "uncompensated")
        measured_att.append(attitude)
        measured_vel.append(velocity)
    assert_allclose(np.mean(measured_att, axis=0), result.mean_error_rate, rtol=0,
                    atol=0.03 * np.abs(result.mean_error_rate).max())
    assert_allclose(np.mean(measured_vel, axis=0), result.mean_velocity_error_rate, rtol=0,
                    atol=0.03 * np.abs(result.mean_velocity_error_rate).max())
