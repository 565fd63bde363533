"""RMS and attitude-rate integrals with error bounds, on the bundled LGSIMU.

The reference is a composite 24-point Gauss–Legendre rule (numpy's leggauss) on
a mesh built here, independently of the code under test: 16 panels per octave,
the PSD breakpoints, and around every pole (from the state-space eigenvalues of
the Newton–Euler M, C, K) knots at f ± γ·{1/4, 1/2, 1, 2, 4, ...}.  Its own
convergence is checked by bisecting every panel.
"""

import inspect

import numpy as np
import pytest
from numpy.testing import assert_allclose

import mstmm
from mstmm.analyses import psd_integrals
from mstmm.analyses.psd_integrals import (DEFAULT_RTOL, attitude_rates, modal_poles,
                                          random_integrand, random_rms)
from mstmm.environments import RandomSpectrum
from mstmm.errors import MstmmError
from mstmm.model import scale_joint
from mstmm.solvers import NewtonEulerModel

PSD = RandomSpectrum.read(mstmm.example_path("lgsimu-psd.csv"))


def lgsimu(damping=1.0):
    spec = mstmm.load(mstmm.example_path()).spec
    for joint in spec.joints:
        spec = scale_joint(spec, joint.name, damping=damping)
    return mstmm.Model(spec)


def state_space_poles(spec):
    ne = NewtonEulerModel(spec)
    n = ne.mass.shape[0]
    inv = np.linalg.inv(ne.mass)
    s = np.linalg.eigvals(np.block([[np.zeros((n, n)), np.eye(n)],
                                    [-inv @ ne.stiffness, -inv @ ne.damping]]))
    s = s[s.imag > 0]
    return s.imag / (2 * np.pi), -s.real / (2 * np.pi)


def reference_mesh(spec, lo, hi, breakpoints):
    f, gamma = state_space_poles(spec)
    knots = [lo * 2.0 ** (np.arange(0, 16 * np.log2(hi / lo)) / 16), breakpoints, [hi], f]
    for fk, gk in zip(f, gamma):
        d = gk * 2.0 ** np.arange(-2, np.log2(fk / gk))
        knots += [fk - d, fk + d]
    knots = np.concatenate(knots)
    return np.unique(knots[(knots >= lo) & (knots <= hi)])


def composite_gauss(evaluate, knots):
    x, w = np.polynomial.legendre.leggauss(24)
    centre, half = 0.5 * (knots[1:] + knots[:-1]), 0.5 * (knots[1:] - knots[:-1])
    f = (centre[:, None] + half[:, None] * x).ravel()
    g = evaluate(f)
    weights = (half[:, None] * w).ravel()
    return np.tensordot(weights, g, axes=(0, 0))


def reference(evaluate, spec, checked=slice(None)):
    """The integral on the mesh with every panel bisected, checked (on the channels
    ``checked``) against the mesh itself to 1e-12 of the largest."""
    knots = reference_mesh(spec, 20.0, 2000.0, PSD.frequency_hz)
    value = composite_gauss(evaluate, knots)
    finer = composite_gauss(evaluate, np.unique(np.r_[knots, 0.5 * (knots[1:] + knots[:-1])]))
    scale = np.max(np.abs(finer[checked]))
    assert np.all(np.abs(finer[checked] - value[checked]) <= 1e-12 * scale)
    return finer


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
        from mstmm.analyses.attitude import (coning_error_factor, coning_vector,
                                             sculling_error_factor, sculling_vector)
        omega = 2 * np.pi * f
        s = np.zeros((f.size, 3))
        r = np.zeros((f.size, 3))
        for excite, spectrum in inputs.items():
            u = spectrum(f) * (9.80665**2) / omega**4
            theta = light.frf(f, excite, ["platform.rx", "platform.ry", "platform.rz"])
            acc = light.frf(f, excite, [f"platform.accelerometer_x.{a}" for a in "xyz"],
                            quantity="acceleration")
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
