"""Adaptive pole-aware quadrature against closed forms and 30-digit mpmath integrals.

The integrands are sums of Lorentzians (closed-form arctan areas), the
response PSD of one- and two-DOF mstmm models on a breakpoint PSD with
non-integer log-log slopes (mpmath tanh-sinh quadrature of the closed-form
FRF at 30 digits).
"""

import mpmath
import numpy as np
import pytest
from numpy.testing import assert_allclose

import mstmm
from mstmm.analyses.random.rms import modal_poles, random_rms
from mstmm.analyses.random.quadrature import QuadratureError, integrate_adaptive
from mstmm.environments import RandomSpectrum
from mstmm.errors import MstmmError

ZETAS = [1e-4, 3e-4, 1e-3, 1e-2, 0.05, 0.2]


# -- closed-form integrands ------------------------------------------------------------

def lorentzians(centres, halfwidths, weights):
    def g(f):
        return np.sum(weights * halfwidths / ((f[:, None] - centres) ** 2 + halfwidths**2),
                      axis=1)
    return g


def lorentz_area(centres, halfwidths, weights, lo, hi):
    return float(np.sum(weights * (np.arctan((hi - centres) / halfwidths)
                                   - np.arctan((lo - centres) / halfwidths))))


@pytest.mark.parametrize("zeta", ZETAS)
def test_lorentzian_peaks_meet_the_tolerance_and_the_estimate_bounds_the_error(zeta):
    centres = np.array([12.0, 31.0, 31.4, 160.0, 1500.0])
    halfwidths = zeta * centres
    weights = np.array([1.0, 0.3, 2.0, 0.05, 1e-3])
    lo, hi = 10.0, 2000.0
    exact = lorentz_area(centres, halfwidths, weights, lo, hi)
    calls = []

    def g(f):
        calls.append(f.size)
        return lorentzians(centres, halfwidths, weights)(f) + 1e-4  # plus a flat background

    exact += 1e-4 * (hi - lo)
    r = integrate_adaptive(g, (lo, hi), centres, 2 * halfwidths, rtol=1e-9)
    error = abs(float(r.value) - exact)
    assert error <= float(r.error_estimate) <= 1e-9 * exact
    assert len(calls) == r.rounds and sum(calls) == r.evaluations
    assert_allclose(r.weights @ r.integrand, r.value, rtol=1e-14)
    assert np.all(np.diff(r.frequency_hz) > 0)


def test_every_channel_meets_its_own_relative_tolerance():
    """Channels of very different size (a PSD matrix's diagonal and a small entry): each
    channel's error is below rtol × its own ∫|g|, and grouping judges by the largest."""
    centres, hw = np.array([40.0, 400.0]), np.array([0.04, 0.4])

    def g(f):
        a = lorentzians(centres, hw, np.array([1.0, 0.0]))(f)
        b = lorentzians(centres, hw, np.array([0.0, 1.0]))(f)
        return np.stack([np.stack([a, 1e-7 * b], -1), np.stack([1e-7 * b, b], -1)], -2)

    r = integrate_adaptive(g, (10.0, 1000.0), centres, 2 * hw, rtol=1e-8)
    assert r.value.shape == (2, 2)
    ea = lorentz_area(centres[:1], hw[:1], np.ones(1), 10, 1000)
    eb = lorentz_area(centres[1:], hw[1:], np.ones(1), 10, 1000)
    exact = np.array([[ea, 1e-7 * eb], [1e-7 * eb, eb]])
    err = np.abs(r.value - exact)
    assert np.all(err <= r.error_estimate) and np.all(r.error_estimate <= 1e-8 * exact)
    grouped = integrate_adaptive(g, (10.0, 1000.0), centres, 2 * hw, rtol=1e-8,
                            groups=[0, 1, 1, 1])
    assert_allclose(grouped.scale.ravel()[1:], grouped.scale.ravel()[3], rtol=0)
    assert grouped.evaluations <= r.evaluations


def test_a_missing_pole_is_still_found_when_a_node_sees_it():
    """Poles are hints: without them the refinement still converges (at more cost) on a
    peak wide enough for the octave panels' nodes to see."""
    c, hw = np.array([70.0]), np.array([0.7])
    exact = lorentz_area(c, hw, np.ones(1), 10, 1000)
    blind = integrate_adaptive(lorentzians(c, hw, np.ones(1)), (10.0, 1000.0), rtol=1e-8)
    told = integrate_adaptive(lorentzians(c, hw, np.ones(1)), (10.0, 1000.0), c, 2 * hw, rtol=1e-8)
    for r in (blind, told):
        assert abs(float(r.value) - exact) <= float(r.error_estimate) <= 1e-8 * exact
    assert told.evaluations < blind.evaluations


def test_levels_lay_out_the_grading_in_advance_with_the_same_answer():
    c, hw = np.array([100.0]), np.array([0.01])
    exact = lorentz_area(c, hw, np.ones(1), 10, 1000)
    for levels in (0, 3, None):
        r = integrate_adaptive(lorentzians(c, hw, np.ones(1)), (10.0, 1000.0), c, 2 * hw,
                          rtol=1e-10, levels=levels)
        assert abs(float(r.value) - exact) <= float(r.error_estimate) <= 1e-10 * exact


# -- errors ------------------------------------------------------------------------------

@pytest.mark.parametrize("kwargs, match", [
    (dict(band_hz=(0.0, 10.0)), "band_hz"),
    (dict(band_hz=(10.0, 5.0)), "band_hz"),
    (dict(band_hz=5.0), "band_hz"),
    (dict(rtol=0.0), "rtol"),
    (dict(rtol=1e-15), "rtol"),
    (dict(poles_hz=[5.0], half_power_bandwidth_hz=[-1.0]), "half_power_bandwidth_hz"),
    (dict(poles_hz=[5.0, 6.0], half_power_bandwidth_hz=[0.1]), "same length"),
    (dict(max_evaluations=3), "max_evaluations"),
    (dict(groups=[0, 1]), "groups"),
])
def test_bad_arguments_raise_a_named_error(kwargs, match):
    args = dict(band_hz=(1.0, 10.0))
    args.update(kwargs)
    with pytest.raises(MstmmError, match=match):
        integrate_adaptive(lambda f: np.ones_like(f), **args)


def test_budget_and_bad_integrands_raise():
    c, hw = np.array([100.0]), np.array([1e-4])
    with pytest.raises(QuadratureError, match="max_evaluations=300"):
        integrate_adaptive(lorentzians(c, hw, np.ones(1)), (10.0, 1000.0), c, 2 * hw,
                      max_evaluations=300)
    with pytest.raises(MstmmError, match="axis 0"):
        integrate_adaptive(lambda f: np.ones(3), (1.0, 10.0))
    with pytest.raises(QuadratureError, match="not finite"):
        integrate_adaptive(lambda f: np.where(f == f[7], np.inf, 1.0), (1.0, 10.0))
    with pytest.raises(QuadratureError, match="roundoff"):  # not integrable at π
        integrate_adaptive(lambda f: 1 / np.abs(f - np.pi), (1.0, 10.0))
    rng = np.random.default_rng(1)
    with pytest.raises(QuadratureError, match="max_evaluations"):  # noise above rtol
        integrate_adaptive(lambda f: 1 + 1e-3 * rng.standard_normal(f.size), (1.0, 10.0),
                      max_evaluations=5000)
    assert issubclass(QuadratureError, ArithmeticError)


# -- response PSDs of small models against 30-digit mpmath -------------------------------

PSD = RandomSpectrum.from_slopes(20.0, 0.01, [(80.0, 3.0), (350.0, 0.0), (2000.0, -3.0)])


def chain(masses, stiffness, zeta):
    """Bodies stacked along y with springs at points on the y axis: the y translation
    decouples, so H_y is the tridiagonal chain's.  Damping is stiffness-proportional,
    c = β k, with β giving the first mode the ratio ``zeta``."""
    masses, stiffness = np.asarray(masses, float), np.asarray(stiffness, float)
    k = np.diag(stiffness + np.r_[stiffness[1:], 0]) - np.diag(stiffness[1:], 1) - np.diag(
        stiffness[1:], -1)
    w1 = np.sqrt(np.min(np.linalg.eigvalsh(k / np.sqrt(np.outer(masses, masses)))))
    beta = 2 * zeta / w1
    bodies = {f"b{i}": {"mass": float(m), "centroid": [0, 0.1 * (i + 1), 0],
                        "inertia": [0.01, 0.01, 0.01]} for i, m in enumerate(masses)}
    joints = {}
    for i, kk in enumerate(stiffness):
        lower = "base" if i == 0 else f"b{i - 1}"
        joints[f"j{i}"] = {"connects": [lower, f"b{i}"], "at": [0, 0.1 * i + 0.05, 0],
                           "stiffness": [float(kk)] * 3 + [50.0] * 3,
                           "damping": [float(beta * kk)] * 3 + [0.0] * 3}
    return mstmm.Model.from_dict({"bodies": bodies, "joints": joints}), beta


def mp_reference(masses, stiffness, beta, response):
    """30-digit ∫ |x_r / w|² G(f) df over the PSD's band by tanh-sinh, split at the
    breakpoints and graded around every pole."""
    mpmath.mp.dps = 30
    n = len(masses)
    m = [mpmath.mpf(float(v)) for v in masses]
    k = [mpmath.mpf(float(v)) for v in stiffness]
    bp = [mpmath.mpf(float(v)) for v in PSD.frequency_hz]
    lv = [mpmath.mpf(float(v)) for v in PSD.level]

    def psd(f):
        i = max(j for j in range(len(bp) - 1) if bp[j] <= f) if f < bp[-1] else len(bp) - 2
        slope = mpmath.log(lv[i + 1] / lv[i]) / mpmath.log(bp[i + 1] / bp[i])
        return lv[i] * (f / bp[i]) ** slope

    def h2(f):
        w = 2 * mpmath.pi * f
        kk = [ki * (1 + 1j * w * beta) for ki in k]
        a = mpmath.matrix(n, n)
        for i in range(n):
            a[i, i] = kk[i] + (kk[i + 1] if i + 1 < n else 0) - m[i] * w**2
            if i + 1 < n:
                a[i, i + 1] = a[i + 1, i] = -kk[i + 1]
        rhs = mpmath.matrix(n, 1)
        rhs[0] = kk[0]
        x = mpmath.lu_solve(a, rhs)
        return abs(x[response]) ** 2

    poles = modal_poles_exact(masses, stiffness, beta)
    points = set(bp)
    for f, g in poles:
        for d in (0, 0.3, 1, 3, 10, 30, 100, 300, 1000, 3000, 10000):
            for s in (-1, 1):
                p = mpmath.mpf(f) + s * d * mpmath.mpf(g)
                if bp[0] < p < bp[-1]:
                    points.add(p)
    points = sorted(points)
    value, error = mpmath.quad(lambda f: h2(f) * psd(f), points, error=True, maxdegree=10)
    return float(value), float(error)


def modal_poles_exact(masses, stiffness, beta):
    """(f, γ) of the chain's poles from the quadratic eigenproblem, in numpy."""
    n = len(masses)
    k = np.diag(np.asarray(stiffness) + np.r_[stiffness[1:], 0]) - np.diag(
        stiffness[1:], 1) - np.diag(stiffness[1:], -1)
    mass = np.diag(masses)
    a = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.linalg.solve(mass, k), -beta * np.linalg.solve(mass, k)]])
    s = np.linalg.eigvals(a)
    s = s[s.imag > 0]
    return [(float(v.imag / (2 * np.pi)), float(-v.real / (2 * np.pi))) for v in s]


@pytest.mark.parametrize("zeta", ZETAS)
@pytest.mark.parametrize("masses, stiffness, response", [
    ([2.0], [8e5], 0),
    ([1.5, 0.4], [4e5, 2.5e5], 1),
])
def test_rms_of_small_models_against_mpmath(zeta, masses, stiffness, response):
    """Relative error ≤ 1e-6 on the RMS for ζ from 1e-4 to 0.2, and the reported bound
    holds.  The bound is compared with the true error allowing 1e-12 of the value for
    the solver's own accuracy (MSTMM ≈ 1e-13 relative per FRF value)."""
    model, beta = chain(masses, stiffness, zeta)
    reference, ref_error = mp_reference(masses, stiffness, beta, response)
    assert ref_error < 1e-15 * reference
    result = random_rms(model, {"base.y": PSD}, f"b{response}.y")
    error = abs(result.mean_square[0] - reference)
    assert error <= result.mean_square_error_estimate[0] + 1e-12 * reference
    assert result.mean_square_error_estimate[0] <= 1e-6 * reference
    assert abs(result.rms[0] - np.sqrt(reference)) <= result.rms_error_estimate[0] + 1e-12
    assert abs(result.rms[0] / np.sqrt(reference) - 1) <= 1e-6
    # modal_poles agrees with the exact poles of the chain
    f, width = modal_poles(model.spec, 4000)
    exact = [p for p in modal_poles_exact(masses, stiffness, beta) if p[0] < 4000]
    y_modes = [np.argmin(np.abs(f - fe)) for fe, _ in exact]
    assert_allclose(f[y_modes], [p[0] for p in exact], rtol=1e-9)
    assert_allclose(width[y_modes] / 2, [p[1] for p in exact], rtol=1e-6)


def test_a_batch_refines_each_member_as_if_it_were_alone():
    from mstmm.analyses.random.quadrature import integrate_adaptive_batch
    centres = np.array([[30.0, 300.0], [31.0, 700.0], [500.0, 501.0]])
    zetas = np.array([1e-4, 1e-2, 3e-3])
    calls = []

    def g(f, members):
        calls.append(f.size)
        c, hw = centres[members], (zetas[members] * centres[members].T).T
        return np.sum(hw / ((f[:, None] - c) ** 2 + hw**2), axis=1)[:, None] * [1.0, 2.0]

    batch = integrate_adaptive_batch(g, (10.0, 1000.0), list(centres),
                                list(2 * zetas[:, None] * centres), rtol=1e-8)
    assert len(calls) == max(r.rounds for r in batch)
    assert sum(calls) == sum(r.evaluations for r in batch)
    for k, r in enumerate(batch):
        alone = integrate_adaptive(lambda f, k=k: g(f, np.full(f.size, k)), (10.0, 1000.0),
                                   centres[k], 2 * zetas[k] * centres[k], rtol=1e-8)
        assert r.evaluations == alone.evaluations
        assert_allclose(r.value, alone.value, rtol=1e-14)
        exact = lorentz_area(centres[k], zetas[k] * centres[k], np.ones(2), 10, 1000)
        assert np.all(np.abs(r.value - [exact, 2 * exact]) <= r.error_estimate)
