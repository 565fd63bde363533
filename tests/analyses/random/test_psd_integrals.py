"""RMS with error bounds on the bundled LGSIMU and small models.

References: the composite Gauss–Legendre rule of ``psd_reference`` (independent
of the code under test), the old fixed grid, and exact poles.
"""

import inspect

import numpy as np
import pytest
from numpy.testing import assert_allclose

import mstmm
from mstmm.analyses.random import rms as psd_integrals
from mstmm.analyses.attitude.rates import attitude_rates
from mstmm.analyses.random.rms import (DEFAULT_RTOL, modal_poles, random_integrand,
                                          random_rms)
from mstmm.errors import MstmmError
from psd_reference import PSD, lgsimu, reference


@pytest.fixture(scope="module")
def nominal():
    return lgsimu()


@pytest.fixture(scope="module")
def light():
    return lgsimu(damping=1 / 50)


def test_lgsimu_rms_needs_fewer_evaluations_than_the_old_grid(nominal):
    responses = ["platform.y", "gyro_x.z", "platform.accelerometer_x.x"]
    result = random_rms(nominal, {"base.y": PSD}, responses)
    evaluate, _ = random_integrand(nominal, {"base.y": PSD}, responses)
    exact = reference(evaluate, nominal.spec)
    assert result.evaluations < 4000
    assert np.all(np.abs(result.mean_square - exact) <= result.mean_square_error_estimate)
    assert np.all(result.mean_square_error_estimate <= DEFAULT_RTOL * exact)
    assert result.rms[0] == pytest.approx(1.55, rel=0.01)
    old = mstmm.random_response(nominal, {"base.y": PSD}, responses)
    assert_allclose(result.rms, old.rms, rtol=1e-6)


def test_lgsimu_with_fifty_times_less_damping_meets_1e6_where_the_old_grid_does_not(light):
    result = random_rms(light, {"base.y": PSD}, "platform.y")
    evaluate, _ = random_integrand(light, {"base.y": PSD}, ["platform.y"])
    exact = reference(evaluate, light.spec)
    assert abs(result.mean_square[0] - exact[0]) <= result.mean_square_error_estimate[0]
    assert abs(result.rms[0] / np.sqrt(exact[0]) - 1) <= 1e-6
    grid = random_rms(light, {"base.y": PSD}, "platform.y", points=4000)
    assert abs(grid.rms[0] / np.sqrt(exact[0]) - 1) > 1e-4  # issue 13: 2.4e-4 off


def test_points_reproduces_the_fixed_grid_of_random_response(nominal):
    grid = random_rms(nominal, {"base.y": PSD}, ["platform.y", "gyro_y.rx"], points=1000)
    old = mstmm.random_response(nominal, {"base.y": PSD}, ["platform.y", "gyro_y.rx"],
                                points=1000)
    assert_allclose(grid.rms, old.rms, rtol=1e-13)
    assert_allclose(grid.output_psd, old.output_psd, rtol=1e-13)
    assert grid.evaluations == len(old.frequency.hz) and grid.rtol is None
    assert np.all(np.isnan(grid.rms_error_estimate))
    assert grid.to_dict()["responses"]["platform.y"]["rms_error_estimate"] is None
    assert grid.units == old.units == ("g", "rad/s^2")


def test_correlated_inputs_and_other_quantities_match_random_response(nominal):
    inputs = {"base.x": PSD, "base.y": PSD.scaled_to(3.0)}
    cross = {("base.x", "base.y"): lambda f: 0.5 * np.sqrt(PSD(f) * PSD.scaled_to(3.0)(f))}
    for quantity in ("acceleration", "displacement"):
        result = random_rms(nominal, inputs, ["platform.accelerometer_y.y", "gyro_z.rz"],
                            quantity=quantity, cross_psd=cross)
        evaluate, _ = random_integrand(nominal, inputs,
                                       ["platform.accelerometer_y.y", "gyro_z.rz"],
                                       quantity=quantity, cross_psd=cross)
        exact = reference(evaluate, nominal.spec)
        assert np.all(np.abs(result.mean_square - exact) <= result.mean_square_error_estimate)
        old = mstmm.random_response(nominal, inputs, ["platform.accelerometer_y.y",
                                                      "gyro_z.rz"], quantity=quantity,
                                    cross_psd=cross)
        # The old grid's own error on this well-damped model is below 1e-8.
        assert_allclose(result.output_psd, evaluate(result.frequency_hz), rtol=1e-14)
        assert_allclose(result.rms, old.rms, rtol=1e-6)
        assert result.units == old.units


def test_modal_poles_of_a_tabulated_joint_freeze_the_stiffness():
    """A stiffness table constant in frequency: the frozen-stiffness poles agree with the
    exact ones of the same constant model to O(ζ²)."""
    def model(table):
        joint = {"connects": ["base", "m"], "at": [0, 0, 0], "damping": [40.0] * 6}
        joint["stiffness"] = ({"frequency_hz": [1.0, 1e4], "values": [[8e5] * 6] * 2}
                              if table else [8e5] * 6)
        return mstmm.Model.from_dict({"bodies": {"m": {"mass": 2.0, "centroid": [0, 0, 0],
                                                       "inertia": [1.0, 1.2, 1.4]}},
                                      "joints": {"s": joint}})
    constant, tabulated = model(False), model(True)
    f0, w0 = modal_poles(constant.spec, 1e4)
    with pytest.raises(MstmmError, match="natural_frequencies_hz"):
        modal_poles(tabulated.spec, 1e4)
    f1, w1 = modal_poles(tabulated.spec, 1e4, tabulated.natural_frequencies(1e4))
    zeta = w0 / (2 * f0)
    assert np.all(np.abs(f1 - f0) <= 2 * zeta**2 * f0)
    assert np.all(np.abs(w1 - w0) <= 2 * zeta**2 * w0)
    result = random_rms(tabulated, {"base.y": PSD}, "m.y")
    exact = random_rms(constant, {"base.y": PSD}, "m.y", rtol=1e-10)
    assert abs(result.mean_square[0] - exact.mean_square[0]) <= (
        result.mean_square_error_estimate[0] + exact.mean_square_error_estimate[0])


def test_one_default_tolerance_serves_every_caller():
    for func in (random_rms, attitude_rates):
        assert inspect.signature(func).parameters["rtol"].default is DEFAULT_RTOL
    assert DEFAULT_RTOL == psd_integrals.DEFAULT_RTOL == 1e-6


@pytest.mark.parametrize("call, match", [
    (lambda m: random_rms(m, {}, "platform.y"), "input spectrum"),
    (lambda m: random_rms(m, {"base.y": PSD}, []), "at least one response"),
    (lambda m: random_rms(m, {"base.y": PSD}, "platform.y", quantity="jerk"), "quantity"),
    (lambda m: random_rms(m, {"base.q": PSD}, "platform.y"), "excitation"),
    (lambda m: random_rms(m, {"base.y": PSD}, "platform.y", rtol=0), "rtol"),
    (lambda m: attitude_rates(m, {"base.y": PSD}, "platform", 0.0), "interval"),
    (lambda m: attitude_rates(m, {"base.y": PSD}, "platform", 1e-3, "magic"), "algorithm"),
    (lambda m: attitude_rates(m, {}, "platform", 1e-3), "input spectrum"),
    (lambda m: attitude_rates(m, {"base.y": PSD}, "nobody", 1e-3), "unknown body"),
])
def test_bad_requests_raise_named_errors(nominal, call, match):
    with pytest.raises(MstmmError, match=match):
        call(nominal)


def test_an_undamped_mode_the_response_sees_is_named():
    model = mstmm.Model.from_dict({
        "bodies": {"m": {"mass": 2.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
        "joints": {"s": {"connects": ["base", "m"], "at": [0, 0, 0], "stiffness": [8e5] * 6}}})
    with pytest.raises(MstmmError, match="undamped mode at 100.658 Hz"):
        random_rms(model, {"base.y": PSD}, "m.y")


def test_a_stiffness_table_with_kinks_in_the_band_against_scipy_quad():
    """One mass on a rubber mount whose stiffness is tabulated log-log at 30, 90 and 300 Hz
    (kinks inside the band): the closed-form |H|² G by scipy's adaptive quad, split at
    every kink and at the resonance."""
    import scipy.integrate
    table_hz, table_k = np.array([30.0, 90.0, 300.0]), np.array([6e5, 8e5, 1.4e6])
    mass, c = 2.0, 15.0
    model = mstmm.Model.from_dict({
        "bodies": {"m": {"mass": mass, "centroid": [0, 0, 0], "inertia": [1.0, 1.2, 1.4]}},
        "joints": {"s": {"connects": ["base", "m"], "at": [0, 0, 0], "damping": [c] * 6,
                         "stiffness": {"frequency_hz": table_hz.tolist(),
                                       "values": [[k] * 6 for k in table_k]}}}})

    def integrand(f):
        k = np.exp(np.interp(np.log(f), np.log(table_hz), np.log(table_k)))
        w = 2 * np.pi * f
        h = (k + 1j * w * c) / (k - mass * w**2 + 1j * w * c)
        return abs(h) ** 2 * PSD(np.array([f]))[0]

    fn = model.natural_frequencies(2000.0)
    points = np.unique(np.r_[PSD.frequency_hz[1:-1], table_hz, fn[:3]])
    exact, error = scipy.integrate.quad(integrand, 20.0, 2000.0, points=points, limit=500,
                                        epsabs=0, epsrel=1e-12)
    assert error < 1e-11 * exact
    result = random_rms(model, {"base.y": PSD}, "m.y")
    bound = result.mean_square_error_estimate[0]
    assert abs(result.mean_square[0] - exact) <= bound + 1e-12 * exact
    assert result.mean_square_error_estimate[0] <= 1e-6 * exact
