"""The level kernels, compiled and their numpy twins, against the same algebra done with
numpy/LAPACK and against constructed eigenvalues."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from mstmm.solvers.riccati import _kernels, _numpy_kernels


@pytest.fixture(params=[_kernels, _numpy_kernels], ids=["compiled", "numpy"])
def kernels(request):
    return request.param


def level(rng, nf=7, nl=3, ng=2, nrow=1, complex_=True):
    def values(*shape):
        out = rng.standard_normal(shape)
        return out + 1j * rng.standard_normal(shape) if complex_ else out
    return dict(
        a=values(nf, nl, 6, 6), g=values(nf, nl, 6, ng),
        iw=1j * rng.uniform(1, 10, nf) if complex_ else np.zeros(nf),
        pivot_a=values(nrow, nl, 6, 6) + 8 * np.eye(6),
        pivot_c=rng.standard_normal((nrow, nl, 6, 6)),
        coupling_a=values(nrow, nl, 6, 6), coupling_c=rng.standard_normal((nrow, nl, 6, 6)),
        transfer_t=rng.standard_normal((nrow, nl, 6, 6)),
        rows=rng.integers(0, nrow, nf).astype(np.int64), scale2=rng.uniform(0.5, 2, (6, 6)))


def by_numpy(d):
    pick = lambda m: m[d["rows"]]  # noqa: E731
    iw = d["iw"][:, None, None, None]
    pivot = d["a"] + pick(d["pivot_a"]) + iw * pick(d["pivot_c"])
    rhs = np.concatenate([pick(d["coupling_a"]) + iw * pick(d["coupling_c"]), d["g"]], axis=-1)
    y = np.linalg.solve(pivot, rhs)
    y_q = y[..., :6]
    return (y, pick(d["transfer_t"]) @ d["a"] @ y_q, np.swapaxes(y_q, -1, -2) @ d["g"],
            np.sqrt((np.abs(y_q) ** 2 * d["scale2"]).max(axis=(2, 3))), pivot)


@pytest.mark.parametrize("complex_, nrow", [(True, 1), (True, 4), (False, 1), (False, 3)])
def test_condense_matches_numpy(complex_, nrow, kernels):
    d = level(np.random.default_rng(nrow), nrow=nrow, complex_=complex_)
    y, added_a, added_g, measure, pivots = kernels.condense(*d.values(), True, True)
    ref = by_numpy(d)
    for ours, theirs in zip((y, added_a, added_g, measure, pivots), ref):
        assert ours.dtype == theirs.dtype
        assert_allclose(ours, theirs, rtol=1e-12, atol=1e-12 * np.abs(theirs).max())
    y_q, _, _, _, none = kernels.condense(*d.values(), False, False)
    assert y_q.shape == y[..., :6].shape and none.shape[0] == 0
    assert_allclose(y_q, y[..., :6], rtol=1e-12, atol=1e-12 * np.abs(y).max())


def test_condense_pivots_like_lapack_on_a_zero_leading_entry(kernels):
    d = level(np.random.default_rng(9), complex_=False)
    d["pivot_a"][..., 0, 0] = 0.0
    d["a"][..., 0, 0] = 0.0  # Π[0, 0] = 0: elimination without row exchanges would divide by 0
    y, *_ = kernels.condense(*d.values(), True, False)
    assert_allclose(y, by_numpy(d)[0], rtol=1e-11, atol=1e-11 * np.abs(y).max())


def test_an_exactly_singular_pivot_is_flagged_not_raised(kernels):
    d = level(np.random.default_rng(3), nf=4, nl=2, complex_=False)
    d["a"][2, 1] = -d["pivot_a"][0, 1]  # Π = 0 at frequency 2, body 1 (iΩ = 0: real sweep)
    y, added_a, added_g, measure, _ = kernels.condense(*d.values(), True, False)
    assert np.isinf(measure[2, 1]) and np.isnan(y[2, 1]).all() and np.isnan(added_a[2, 1]).all()
    assert np.isnan(added_g[2, 1]).all()
    assert np.isfinite(measure[np.arange(4) != 2]).all() and np.isfinite(measure[2, 0])


def by_eigvalsh(pivots, check_small, tol):
    finite = np.isfinite(pivots).all(axis=(2, 3))
    eig = np.linalg.eigvalsh(np.where(finite[..., None, None], pivots, 0.0))
    doubtful = ~finite.all(axis=1)
    if check_small:
        size = np.abs(eig).max(axis=2)
        doubtful |= (np.abs(eig).min(axis=2) <= tol * size).any(axis=1)
    with np.errstate(divide="ignore"):
        return ((eig < 0).sum(axis=(1, 2)), doubtful, np.prod(np.sign(eig), axis=(1, 2)),
                np.log(np.abs(eig)).sum(axis=(1, 2)))


@pytest.mark.parametrize("check_small", [True, False])
def test_count_pivots_matches_eigvalsh(check_small, kernels):
    rng = np.random.default_rng(5)
    nf, nl = 300, 3
    q, _ = np.linalg.qr(rng.standard_normal((nf, nl, 6, 6)))
    lam = rng.standard_normal((nf, nl, 6)) * 10.0 ** rng.uniform(-3, 9, (nf, nl, 6))
    lam[::7, :, 1] = lam[::7, :, 0]                                  # repeated eigenvalues
    lam[::11, 0, 2] = 1e-13 * np.abs(lam[::11, 0]).max(axis=-1)       # nearly singular pivots
    pivots = (q * lam[..., None, :]) @ np.swapaxes(q, -1, -2)
    pivots[5, 1, 2, 3] = np.nan                                      # downstream of a singular one
    pivots[::13, 2] = np.tril(pivots[::13, 2]) + np.triu(rng.standard_normal((6, 6)), 1)
    counts, doubtful = np.zeros(nf, np.int64), np.zeros(nf, bool)
    sign, logdet = np.ones(nf), np.zeros(nf)
    kernels.count_pivots(pivots, check_small, 1e-11, counts, doubtful, sign, logdet)
    ref_counts, ref_doubtful, ref_sign, ref_logdet = by_eigvalsh(pivots, check_small, 1e-11)
    ok = ~ref_doubtful
    assert np.array_equal(doubtful, ref_doubtful) and ref_doubtful.sum() >= (27 if check_small else 1)
    assert np.array_equal(counts[ok], ref_counts[ok]) and np.array_equal(sign[ok], ref_sign[ok])
    # Eigenvalues carry an absolute error ~eps·‖Π‖ in any backward-stable method, so log|λ|
    # is judged against the constructed λ with that bound (eigvalsh meets it too).
    exact = np.log(np.abs(lam)).sum(axis=(1, 2))
    bound = 1e-14 * (np.abs(lam).max(axis=2, keepdims=True) / np.abs(lam)).sum(axis=(1, 2))
    assert (np.abs(logdet - exact)[ok] <= bound[ok]).all()
    assert (np.abs(ref_logdet - exact)[ok] <= bound[ok]).all()
    assert sign[5] == 0 and logdet[5] == -np.inf
