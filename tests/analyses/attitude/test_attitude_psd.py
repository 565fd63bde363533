"""Attitude and sculling rates by the adaptive quadrature against an independent reference
(see test_psd_integrals for the composite Gauss–Legendre reference)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import mstmm
from mstmm.analyses.attitude.frequency_domain import (coning_error_factor, coning_vector,
                                     sculling_error_factor, sculling_vector)
from mstmm.analyses.attitude.rates import attitude_rates
from mstmm.analyses.random.rms import DEFAULT_RTOL
from psd_reference import PSD, lgsimu, reference


@pytest.mark.parametrize("damping, algorithm", [(1.0, "uncompensated"),
                                                (1 / 50, "two-sample")])
def test_attitude_rates_against_the_reference_and_the_old_grid(damping, algorithm):
    light = lgsimu(damping)
    inputs = {"base.y": PSD, "base.x": PSD.scaled_to(2.0)}
    result = attitude_rates(light, inputs, "platform", 2.5e-3, algorithm,
                            accelerometer="platform.accelerometer_x")
    old = mstmm.attitude_error_random(light, inputs, "platform", 2.5e-3, algorithm,
                                      accelerometer="platform.accelerometer_x", points=40000)

    def density(f):  # the old function's densities, independent of the new integrand
        omega = 2 * np.pi * f
        s = np.zeros((f.size, 3))
        r = np.zeros((f.size, 3))
        for excite, spectrum in inputs.items():
            u = spectrum(f) * (9.80665**2) / omega**4
            theta = light.frf(f, excite, ["platform.rx", "platform.ry", "platform.rz"])
            acc = light.frf(f, excite, [f"platform.accelerometer_x.{a}" for a in "xyz"],
                            quantity="acceleration", per="displacement")
            s += coning_vector(theta) * u[:, None]
            r += sculling_vector(theta, acc) * u[:, None]
        return np.stack([-omega[:, None] * s,
                         2 * coning_error_factor(omega, 2.5e-3, algorithm)[:, None] * s, r,
                         2 * sculling_error_factor(omega, 2.5e-3, algorithm)[:, None] * r], 1)

    # rtol applies to each vector's largest ∫|density| df (the integrands change sign;
    # |density| has kinks there, so only the signed integrals are checked for convergence)
    both = reference(lambda f: np.stack([d := density(f), np.abs(d)]).swapaxes(0, 1),
                     light.spec, checked=0)
    exact, scale = both[0], both[1].max(axis=1)
    names = ["mean_coning_rate", "mean_error_rate", "mean_sculling_rate",
             "mean_velocity_error_rate"]
    for k, name in enumerate(names):
        value = getattr(result, name)
        bound = result.error_estimates[name]
        assert np.all(np.abs(value - exact[k]) <= bound + 1e-13 * scale[k])
        assert np.all(bound <= DEFAULT_RTOL * scale[k])
        # the fixed grid at 40,000 points agrees to its own accuracy (about 1e-8 here)
        assert_allclose(getattr(old, name), value, rtol=0, atol=1e-7 * np.abs(value).max())
    assert result.evaluations < 40000
