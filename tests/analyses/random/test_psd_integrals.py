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
from mstmm.solvers import NewtonEulerModel
from psd_reference import PSD, lgsimu, reference


G = 9.80665  # standard gravity: translational PSDs in g^2/Hz, accelerations in g


def newton_euler_transfer(spec, f, excite, responses, quantity):
    """Per unit base acceleration (SI), from the Newton–Euler matrices alone: the absolute
    centroid motion per unit base displacement is x = (D − Ω²M)⁻¹ D R (D = K(1 + iη) + iΩC,
    R the rigid-body motion), a point's motion is [[I, −[p − c]×], [0, I]] x, and per unit
    base acceleration displacement is x / (−Ω²), acceleration x."""
    from mstmm.model import DOFS
    ne = NewtonEulerModel(spec)
    omega = 2 * np.pi * np.asarray(f, float)
    column = DOFS.index(excite.split(".")[-1])
    b = ne.incidence.toarray()  # D = Bᵀ diag(k(1 + iη) + iΩc) B, mount by mount
    dynamic = (b.T[None] * ne.mount_coefficients(omega)[:, None, :]) @ b
    x = np.linalg.solve(dynamic - omega[:, None, None] ** 2 * ne.mass,
                        dynamic @ ne.rigid_motion[:, column, None])[..., 0]
    bodies = list(spec.bodies)
    out = []
    for name in responses:
        parts = name.split(".")
        body, dof = spec.bodies[parts[0]], DOFS.index(parts[-1])
        lever = np.eye(6)
        if len(parts) == 3:
            r = body.points[parts[1]] - body.centroid
            lever[:3, 3:] = -np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
        i = 6 * bodies.index(parts[0])
        motion = x[:, i:i + 6] @ lever[dof]
        out.append(motion if quantity == "acceleration" else motion / -omega**2)
    return np.stack(out, axis=1)


def newton_euler_mean_square(model, inputs, responses, quantity, cross=None):
    """∫ G_y df of each response, independently of the code under test: the integrand is
    built here from `newton_euler_transfer`, G_y = Σ_ab T_a G_ab T_b* (G_aa the input
    PSDs, G_ab the cross-spectra, in SI), and integrated by the composite Gauss–Legendre
    rule of ``psd_reference`` (its own convergence checked to 1e-12)."""
    excites = list(inputs)
    scale = np.array([1.0 if e.split(".")[-1].startswith("r") else G for e in excites])
    out = np.array([G if quantity == "acceleration" and not r.split(".")[-1].startswith("r")
                    else 1.0 for r in responses])

    def evaluate(f):
        t = np.stack([newton_euler_transfer(model.spec, f, e, responses, quantity)
                      for e in excites], axis=-1)
        g = np.zeros((f.size, len(excites), len(excites)), complex)
        for k, e in enumerate(excites):
            g[:, k, k] = inputs[e](f)
        for (a, b), func in (cross or {}).items():
            i, j = excites.index(a), excites.index(b)
            g[:, i, j], g[:, j, i] = func(f), np.conj(func(f))
        g *= scale[:, None] * scale[None, :]
        return np.einsum("fri,fij,frj->fr", t, g, t.conj()).real / out**2

    return reference(evaluate, model.spec)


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
    # Against the dense Newton–Euler integrand (not random_response, which calls random_rms):
    # the RMS within rtol/2 = 5e-7, plus the two solvers' 1e-9 difference.
    independent = newton_euler_mean_square(nominal, {"base.y": PSD}, responses, "acceleration")
    assert_allclose(result.rms, np.sqrt(independent), rtol=DEFAULT_RTOL / 2 + 1e-9)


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


@pytest.mark.thorough   # 19 s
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
        # Against the dense Newton–Euler integrand, with the cross-spectrum, built in the
        # test (not random_response, which calls random_rms).
        independent = newton_euler_mean_square(
            nominal, inputs, ["platform.accelerometer_y.y", "gyro_z.rz"], quantity, cross)
        assert_allclose(result.output_psd, evaluate(result.frequency_hz), rtol=1e-14)
        assert_allclose(result.rms, np.sqrt(independent), rtol=DEFAULT_RTOL / 2 + 1e-9)
        assert result.units == (("g", "rad/s^2") if quantity == "acceleration"
                                else ("m", "rad"))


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
