"""The compiled level kernel against the same algebra done with numpy/LAPACK."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from mstmm.solvers._kernels import condense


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
def test_condense_matches_numpy(complex_, nrow):
    d = level(np.random.default_rng(nrow), nrow=nrow, complex_=complex_)
    y, added_a, added_g, measure, pivots = condense(*d.values(), True, True)
    ref = by_numpy(d)
    for ours, theirs in zip((y, added_a, added_g, measure, pivots), ref):
        assert ours.dtype == theirs.dtype
        assert_allclose(ours, theirs, rtol=1e-12, atol=1e-12 * np.abs(theirs).max())
    y_q, _, _, _, none = condense(*d.values(), False, False)
    assert y_q.shape == y[..., :6].shape and none.shape[0] == 0
    assert_allclose(y_q, y[..., :6], rtol=1e-12, atol=1e-12 * np.abs(y).max())


def test_condense_pivots_like_lapack_on_a_zero_leading_entry():
    d = level(np.random.default_rng(9), complex_=False)
    d["pivot_a"][..., 0, 0] = 0.0
    d["a"][..., 0, 0] = 0.0  # Π[0, 0] = 0: elimination without row exchanges would divide by 0
    y, *_ = condense(*d.values(), True, False)
    assert_allclose(y, by_numpy(d)[0], rtol=1e-11, atol=1e-11 * np.abs(y).max())


def test_an_exactly_singular_pivot_is_flagged_not_raised():
    d = level(np.random.default_rng(3), nf=4, nl=2, complex_=False)
    d["a"][2, 1] = -d["pivot_a"][0, 1]  # Π = 0 at frequency 2, body 1 (iΩ = 0: real sweep)
    y, added_a, added_g, measure, _ = condense(*d.values(), True, False)
    assert np.isinf(measure[2, 1]) and np.isnan(y[2, 1]).all() and np.isnan(added_a[2, 1]).all()
    assert np.isnan(added_g[2, 1]).all()
    assert np.isfinite(measure[np.arange(4) != 2]).all() and np.isfinite(measure[2, 0])
