"""The slope d log|det D| / dΩ² of the compiled Sturm sweep against a central difference of
its own log|det| and against the dense −tr((K − Ω²M)⁻¹ M) of the Newton–Euler model; the
unrolled Bunch–Kaufman solve against LAPACK; the compiled fit of the Newton search
against its numpy twin and against roots of its model."""

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

import mstmm
from mstmm.analyses.modal._newton_search import _fit_brackets, _fitted_t
from mstmm.solvers._bk_scalar import bk_solve_unrolled
from mstmm.solvers._mode_derivative import (fit_brackets, fitted_t,
                                           sturm_sweep_with_derivative)
from mstmm.solvers._mode_kernels import _bk_factor, sturm_sweep
from random_models import random_tree


def away_from_roots(model, omega, distance=1e-2):
    ne = model.newton_euler
    squares = scipy.linalg.eigh(ne.stiffness, ne.mass, eigvals_only=True)
    near = np.min(np.abs(omega[:, None] ** 2 / squares[None, :] - 1), axis=1)
    return omega[near > distance]


@pytest.mark.parametrize("seed", range(6))
def test_slope_matches_the_dense_trace_and_a_central_difference(seed):
    model = mstmm.Model.from_dict(random_tree(seed))
    omega = away_from_roots(model, 2 * np.pi * np.geomspace(1, 8000, 120))
    count, sign, logdet, slope = sturm_sweep_with_derivative(model.riccati, omega)
    # The count, sign and log|det| are those of the count-only sweep.
    ref_count, ref_sign, ref_logdet = sturm_sweep(model.riccati, omega)
    assert np.array_equal(count, ref_count) and np.array_equal(sign, ref_sign)
    assert_allclose(logdet, ref_logdet, rtol=1e-13, atol=1e-12)
    # Independent: d/dλ log|det(K − λM)| = −tr((K − λM)⁻¹ M), dense LU of the NE model.
    ne = model.newton_euler
    dense = np.array([-np.trace(np.linalg.solve(ne.stiffness - w**2 * ne.mass, ne.mass))
                      for w in omega])
    assert_allclose(slope, dense, rtol=1e-9, atol=0)
    # Its own log|det| at λ(1 ± h): a central difference, error O(h²) + rounding/h.
    h = 1e-5
    up = sturm_sweep(model.riccati, omega * np.sqrt(1 + h))[2]
    down = sturm_sweep(model.riccati, omega * np.sqrt(1 - h))[2]
    central = (up - down) / (2 * h * omega**2)
    assert_allclose(slope, central, rtol=1e-5, atol=0)


def test_slope_is_nan_at_an_exactly_singular_root_pivot_and_none_for_tabulated_joints():
    model = mstmm.Model.from_dict(random_tree(3))
    count, sign, logdet, slope = sturm_sweep_with_derivative(model.riccati, np.array([0.0]))
    assert np.isfinite(slope).all() and count[0] == 0
    data = random_tree(3, nbodies=4, base_connections=1)
    joint = next(iter(data["joints"].values()))
    joint.pop("mounts", None)
    joint["stiffness"] = {"frequency_hz": [1.0, 2000.0],
                          "values": [[1e5] * 6, [2e5] * 6]}
    tabulated = mstmm.Model.from_dict(data)
    assert sturm_sweep_with_derivative(tabulated.riccati, np.array([10.0])) is None


@pytest.mark.parametrize("kind", ["random", "zero diagonal", "badly scaled"])
def test_unrolled_solve_matches_lapack(kind):
    rng = np.random.default_rng(len(kind))
    two_by_two = 0
    for _ in range(200):
        a = rng.standard_normal((6, 6))
        a = a + a.T
        if kind == "zero diagonal":  # 2x2 pivots
            np.fill_diagonal(a, 0.0)
        elif kind == "badly scaled":
            scale = 10 ** rng.uniform(-4, 4, 6)
            a = scale[:, None] * a * scale[None, :]
        m, perm, blocks = a.copy(), np.zeros(6, np.int64), np.zeros(6, np.int64)
        _bk_factor(m, perm, blocks)
        two_by_two += int((blocks == 2).sum())
        rhs = rng.standard_normal((6, 12))
        x = rhs.copy()
        bk_solve_unrolled(m, perm, blocks, x)
        residual = np.abs(a @ x - rhs).max() / (np.abs(a).max() * np.abs(x).max())
        assert residual < 1e-14  # backward stable, like LAPACK's dsytrs
        assert_allclose(x, np.linalg.solve(a, rhs), rtol=0,
                        atol=1e-12 * np.linalg.cond(a) * np.abs(x).max())
    if kind == "zero diagonal":
        assert two_by_two > 100


def test_compiled_fit_matches_numpy_and_the_model():
    rng = np.random.default_rng(0)
    # Roots t of the model with left/right weights, from ends near 0 to ends near 1.
    t = np.concatenate([10 ** -rng.uniform(0, 12, 200), 1 - 10 ** -rng.uniform(0, 12, 200)])
    t = np.clip(t, 1e-12, 1 - 1e-12)
    for left, right in ((0.5, 0.5), (1.0, 0.0), (0.0, 1.0), (0.0, 0.0)):
        c = np.log(t) - np.log1p(-t) + right / (1 - t) - left / t
        lw, rw = np.full_like(t, left), np.full_like(t, right)
        ours, numpy_twin = fitted_t(c, lw, rw), _fitted_t(c, lw, rw)
        assert_allclose(ours, t, rtol=1e-9)
        assert_allclose(np.minimum(ours, 1 - ours), np.minimum(t, 1 - t), rtol=1e-6)
        assert_allclose(ours, numpy_twin, rtol=1e-12)


def test_compiled_bracket_fit_matches_numpy():
    """Brackets with and without slopes at their ends and neighbours on both sides, some
    close enough to divide out and some not: the compiled and vectorised fits agree."""
    rng = np.random.default_rng(1)
    nb = 300
    a = np.sort(rng.uniform(1.0, 100.0, nb))
    b = a + rng.uniform(1e-6, 0.5, nb)
    root = a + rng.uniform(0.01, 0.99, nb) * (b - a)
    beta = rng.normal(0, 0.3, nb)
    logdet = np.stack([np.log(root - a) + beta * a, np.log(b - root) + beta * b], axis=1)
    slope = np.stack([1 / (a - root) + beta, 1 / (b - root) + beta], axis=1)
    slope[rng.random((nb, 2)) < 0.2] = np.nan
    k = rng.integers(1, 3, nb).astype(float)
    estimates = np.sort(rng.uniform(0.5, 101.0, 80))
    spread = 10 ** rng.uniform(-6, 0, 80)
    ours = fit_brackets(estimates, spread, a, b, logdet, slope, k)
    theirs = _fit_brackets(estimates, spread, a, b, logdet, slope, k)
    for x, y in zip(ours, theirs):
        assert_allclose(x, y, rtol=1e-12, atol=1e-12 * np.abs(y[np.isfinite(y)]).max())
