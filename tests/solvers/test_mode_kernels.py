"""The compiled Sturm sweep against LAPACK: Bunch–Kaufman inertia, determinant and solve
against eigvalsh, slogdet and solve; the whole sweep's count against eigh(K, M) and its
determinant against a dense LU of K − Ω²M of the Newton–Euler model."""

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

import mstmm
from mstmm.solvers._mode_kernels import _bk_factor, _bk_solve, sturm_sweep
from random_models import random_tree


def factor(a):
    m = a.copy()
    perm, kind = np.zeros(6, np.int64), np.zeros(6, np.int64)
    return (m, perm, kind), _bk_factor(m, perm, kind)


def symmetric(rng, kind):
    a = rng.standard_normal((6, 6))
    a = a + a.T
    if kind == "zero diagonal":  # forces 2x2 pivots
        np.fill_diagonal(a, 0.0)
    elif kind == "small diagonal":
        np.fill_diagonal(a, 1e-6 * rng.standard_normal(6))
    elif kind == "badly scaled":  # SI units: N/m next to N·m/rad
        scale = 10 ** rng.uniform(-4, 4, 6)
        a = scale[:, None] * a * scale[None, :]
    return a


@pytest.mark.parametrize("kind", ["random", "zero diagonal", "small diagonal", "badly scaled"])
def test_bunch_kaufman_inertia_determinant_and_solve(kind):
    rng = np.random.default_rng(len(kind))
    two_by_two = 0
    for _ in range(300):
        a = symmetric(rng, kind)
        (m, perm, blocks), (negative, sign, logabs, singular) = factor(a)
        two_by_two += int((blocks == 2).sum())
        eigenvalues = np.linalg.eigvalsh(a)
        # eigvalsh's own sign is unreliable for |λ| < eps·‖a‖: skip those (rare) draws.
        if np.abs(eigenvalues).min() < 1e-12 * np.abs(eigenvalues).max():
            continue
        assert negative == (eigenvalues < 0).sum()
        ref_sign, ref_log = np.linalg.slogdet(a)
        assert sign == ref_sign and not singular
        assert abs(logabs - ref_log) < 1e-11 * max(1.0, abs(ref_log))
        rhs = rng.standard_normal((6, 6))
        x = rhs.copy()
        _bk_solve(m, perm, blocks, x, np.zeros_like(x))
        residual = np.abs(a @ x - rhs).max() / (np.abs(a).max() * np.abs(x).max())
        assert residual < 1e-14  # backward stable, like LAPACK's dsytrs
    if kind == "zero diagonal":
        assert two_by_two > 100  # the 2x2 branch really ran


def test_an_exactly_singular_matrix_is_reported():
    a = symmetric(np.random.default_rng(0), "random")
    a[:, 2] = a[2, :] = 0.0
    _, (negative, sign, logabs, singular) = factor(a)
    assert singular and sign == 0.0 and logabs == -np.inf
    assert negative == (np.linalg.eigvalsh(a) < -1e-12).sum()


@pytest.mark.parametrize("seed", range(8))
def test_sweep_counts_and_determinant_match_newton_euler(seed):
    model = mstmm.Model.from_dict(random_tree(seed))
    ne = model.newton_euler
    squares = scipy.linalg.eigh(ne.stiffness, ne.mass, eigvals_only=True)
    omega = 2 * np.pi * np.geomspace(1, 8000, 300)
    count, sign, logdet = sturm_sweep(model.riccati, omega)
    assert np.array_equal(count, np.searchsorted(np.sqrt(squares), omega))
    assert np.array_equal(count, model.riccati.mode_count(omega))
    # det D(Ω) of the dense dynamic stiffness, away from its roots (where log|det| is
    # ill-conditioned): agreement to rounding relative to the pivots' sizes.
    distance = np.min(np.abs(omega[:, None] ** 2 / squares[None, :] - 1), axis=1)
    away = distance > 1e-3
    for w, s, ld in zip(omega[away], sign[away], logdet[away]):
        ref_sign, ref_log = np.linalg.slogdet(ne.stiffness - w**2 * ne.mass)
        assert s == ref_sign
        assert abs(ld - ref_log) < 1e-9 * abs(ref_log)


def test_a_forest_sums_its_trees():
    """Two independent trees on the base: counts add, determinants multiply."""
    one, two = random_tree(1), random_tree(2)
    data = {"bodies": {}, "joints": {}}
    for prefix, part in (("p_", one), ("q_", two)):
        data["bodies"].update({prefix + k: v for k, v in part["bodies"].items()})
        for k, v in part["joints"].items():
            v = dict(v, connects=[c if c == "base" else prefix + c for c in v["connects"]])
            data["joints"][prefix + k] = v
    omega = 2 * np.pi * np.geomspace(5, 5000, 50)
    both = sturm_sweep(mstmm.Model.from_dict(data).riccati, omega)
    a = sturm_sweep(mstmm.Model.from_dict(one).riccati, omega)
    b = sturm_sweep(mstmm.Model.from_dict(two).riccati, omega)
    assert np.array_equal(both[0], a[0] + b[0])
    assert np.array_equal(both[1], a[1] * b[1])
    assert_allclose(both[2], a[2] + b[2], rtol=1e-12)


def clamped_subtree(data, first):
    bodies = {k: v for k, v in data["bodies"].items() if int(k[1:]) >= first}
    joints = {k: dict(v) for k, v in data["joints"].items()
              if k.startswith("j") and int(k[1:]) >= first}
    joints[f"j{first}"]["connects"] = [f"b{first}", "base"]
    return {"bodies": bodies, "joints": joints}


@pytest.mark.parametrize("first", [2, 4])
def test_count_at_a_clamped_subtree_frequency(first):
    """Exactly at a clamped subtree frequency a non-root pivot is singular: the count is
    re-taken at a shifted frequency and still equals eigh's."""
    data = random_tree(11, nbodies=6, chain=True, undamped=True, base_connections=1)
    model = mstmm.Model(mstmm.Model.from_dict(data).spec, root="b0")
    clamped = mstmm.Model.from_dict(clamped_subtree(data, first))
    omega_c = 2 * np.pi * clamped.natural_frequencies(5000, method="newton-euler")
    assert model.riccati.worst_transmissibility(omega_c[:1])[0] > 1e6  # really met
    ne = model.newton_euler
    roots = np.sqrt(scipy.linalg.eigh(ne.stiffness, ne.mass, eigvals_only=True))
    count, sign, logdet = sturm_sweep(model.riccati, omega_c)
    assert np.array_equal(count, np.searchsorted(roots, omega_c))
    assert np.isfinite(logdet).all()
