"""The Riccati sweep's two kernels in plain numpy, for small models in short processes.

Same arguments and results as the compiled `._kernels` (see there), built from
numpy's batched LAPACK calls: ``solve`` (zgesv/dgesv) for the pivots and
``eigvalsh`` (syevd, lower triangle) for the Sylvester count.  Per pivot they
cost about twice the compiled loop, but they need no numba: importing numba
and loading its first compiled function costs about 0.95 s, which is most of
a one-command run on a model of a few bodies.  `.kernels` decides which set
a sweep uses; the two agree to rounding (tested).
"""

from __future__ import annotations

import numpy as np

__all__ = ["condense", "count_pivots"]


def _solve(lu: np.ndarray, rhs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Batched solve; exactly singular members give NaN and a True in the mask."""
    try:
        return np.linalg.solve(lu, rhs), np.zeros(lu.shape[:-2], dtype=bool)
    except np.linalg.LinAlgError:
        pass
    flat_lu, flat_rhs = lu.reshape(-1, 6, 6), rhs.reshape(-1, 6, rhs.shape[-1])
    out = np.full(flat_rhs.shape, np.nan, dtype=np.result_type(lu, rhs))
    singular = np.zeros(len(flat_lu), dtype=bool)
    for k in range(len(flat_lu)):  # rare: only when a member is exactly singular
        try:
            out[k] = np.linalg.solve(flat_lu[k], flat_rhs[k])
        except np.linalg.LinAlgError:
            singular[k] = True
    return out.reshape(rhs.shape), singular.reshape(lu.shape[:-2])


def condense(a, g, iw, pivot_a, pivot_c, coupling_a, coupling_c, transfer_t, rows, scale2,
             solve_forcing, keep_pivots):
    """numpy twin of `mstmm.solvers.riccati._kernels.condense` (same shapes and meaning)."""
    iw4 = np.asarray(iw)[:, None, None, None]
    lu = a + pivot_a[rows] + iw4 * pivot_c[rows]
    q = coupling_a[rows] + iw4 * coupling_c[rows]
    rhs = np.concatenate([q, g], axis=-1) if solve_forcing else q
    y, singular = _solve(lu, rhs)
    yq = y[..., :6]
    measure = np.sqrt(np.max((yq.real**2 + yq.imag**2) * scale2, axis=(-2, -1)))
    added_a = transfer_t[rows] @ (a @ yq)
    added_g = np.swapaxes(yq, -1, -2) @ g
    if singular.any():
        added_a[singular] = np.nan
        added_g[singular] = np.nan
        measure[singular] = np.inf
    pivots = lu if keep_pivots else np.empty((0, *a.shape[1:]), a.dtype)
    return y, added_a, added_g, measure, pivots


def count_pivots(pivots, check_small, tol, counts, doubtful, sign, logdet):
    """numpy twin of `mstmm.solvers.riccati._kernels.count_pivots` (updates in place)."""
    finite = np.isfinite(pivots).all(axis=(-2, -1))              # (nf, nl)
    eig = np.linalg.eigvalsh(np.where(finite[..., None, None], pivots, 0.0))
    eig = np.where(finite[..., None], eig, np.nan)
    negative = (eig < 0).sum(axis=(1, 2))
    counts += negative
    sign *= np.where(negative % 2 == 1, -1.0, 1.0)
    sign[(eig == 0).any(axis=(1, 2))] = 0.0
    magnitude = np.abs(eig)
    with np.errstate(divide="ignore"):
        logdet += np.nansum(np.log(magnitude), axis=(1, 2))
    if check_small:
        small = np.nanmin(np.where(finite[..., None], magnitude, np.inf), axis=-1) <= (
            tol * np.nanmax(np.where(finite[..., None], magnitude, 0.0), axis=-1))
        doubtful |= (small & finite).any(axis=1)
    bad = ~finite.all(axis=1)  # downstream of an exactly singular pivot
    doubtful[bad] = True
    sign[bad] = 0.0
    logdet[bad] = -np.inf
