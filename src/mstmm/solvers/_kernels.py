"""Compiled 6x6 kernels of the Riccati sweep (numba).

numpy's batched ``solve`` and ``matmul`` call LAPACK/BLAS once per 6x6
matrix; for these sizes the per-call overhead costs more than the
arithmetic (1.3 µs for a complex 6x6 solve with 7 right-hand sides, of which
about 0.2 µs is flops).  One compiled loop over (frequency, body) does the
pivot solve, the transmissibility measure and both condensation products with
everything in registers: 0.9 µs for all of it (measured, LGSIMU level shapes).

The solve is Gaussian elimination with partial pivoting on |Re| + |Im|, the
pivot order of LAPACK's zgetrf.  No fast-math: results are IEEE-exact and the
same on every machine.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["condense"]


@numba.njit(cache=True, nogil=True)
def _lu_solve(lu, x):
    """Solve ``lu · X = x`` in place (both overwritten); False if exactly singular."""
    n, m = x.shape
    for k in range(n):
        best = k
        big = abs(lu[k, k].real) + abs(lu[k, k].imag)
        for i in range(k + 1, n):
            v = abs(lu[i, k].real) + abs(lu[i, k].imag)
            if v > big:
                big = v
                best = i
        if big == 0.0:
            return False
        if best != k:
            for j in range(n):
                t = lu[k, j]
                lu[k, j] = lu[best, j]
                lu[best, j] = t
            for j in range(m):
                t = x[k, j]
                x[k, j] = x[best, j]
                x[best, j] = t
        inv = 1.0 / lu[k, k]
        for i in range(k + 1, n):
            factor = lu[i, k] * inv
            for j in range(k + 1, n):
                lu[i, j] -= factor * lu[k, j]
            for j in range(m):
                x[i, j] -= factor * x[k, j]
    for k in range(n - 1, -1, -1):
        inv = 1.0 / lu[k, k]
        for j in range(m):
            s = x[k, j]
            for i in range(k + 1, n):
                s -= lu[k, i] * x[i, j]
            x[k, j] = s * inv
    return True


@numba.njit(cache=True, nogil=True)
def condense(a, g, iw, pivot_a, pivot_c, coupling_a, coupling_c, transfer_t, rows, scale2,
             solve_forcing, keep_pivots):
    """Build one level's pivots, solve them and condense them onto their parents.

    Parameters
    ----------
    a : ndarray, shape (nf, nl, 6, 6)
        A_c per frequency and body.
    g : ndarray, shape (nf, nl, 6, ng)
        g_c.
    iw : ndarray, shape (nf,)
        iΩ (zeros for an undamped sweep).
    pivot_a, coupling_a : ndarray, shape (nrow, nl, 6, 6), dtype of ``a``
    pivot_c, coupling_c, transfer_t : ndarray, shape (nrow, nl, 6, 6), real
        Π_c = A_c + pivot_a + iΩ pivot_c,  Q_c = coupling_a + iΩ coupling_c,
        and T_cᵀ; ``rows[f]`` picks the row of frequency f (a design variant,
        or the frequency itself for tabulated hinges).
    scale2 : ndarray, shape (6, 6)
        Squared unit scale of the transmissibility measure.
    solve_forcing : bool
        Also solve Y_g (only needed on the paths to the responses).
    keep_pivots : bool
        Return Π_c (for mode counts and static checks).

    Returns
    -------
    y : (nf, nl, 6, 6 + ng if solve_forcing else 6) [Y_Q | Y_g]; NaN where Π_c is
        exactly singular.
    added_a : (nf, nl, 6, 6) T_cᵀ A_c Y_Q.
    added_g : (nf, nl, 6, ng) Y_Qᵀ g_c.
    measure : (nf, nl) max |Y_Q| in consistent units; inf where singular.
    pivots : (nf, nl, 6, 6) Π_c, or empty unless ``keep_pivots``.
    """
    nf, nl = a.shape[0], a.shape[1]
    ng = g.shape[3]
    nsolve = 6 + ng if solve_forcing else 6
    dtype = a.dtype
    y = np.empty((nf, nl, 6, nsolve), dtype)
    added_a = np.empty((nf, nl, 6, 6), dtype)
    added_g = np.empty((nf, nl, 6, ng), dtype)
    measure = np.empty((nf, nl))
    pivots = np.empty((nf if keep_pivots else 0, nl, 6, 6), dtype)
    lu = np.empty((6, 6), dtype)
    x = np.empty((6, nsolve), dtype)
    ay = np.empty((6, 6), dtype)
    for f in range(nf):
        r = rows[f]
        s_iw = iw[f]
        for b in range(nl):
            for i in range(6):
                for j in range(6):
                    lu[i, j] = a[f, b, i, j] + pivot_a[r, b, i, j] + s_iw * pivot_c[r, b, i, j]
                    x[i, j] = coupling_a[r, b, i, j] + s_iw * coupling_c[r, b, i, j]
                for j in range(6, nsolve):
                    x[i, j] = g[f, b, i, j - 6]
            if keep_pivots:
                pivots[f, b] = lu
            if not _lu_solve(lu, x):
                y[f, b] = np.nan
                added_a[f, b] = np.nan
                added_g[f, b] = np.nan
                measure[f, b] = np.inf
                continue
            y[f, b] = x
            big = 0.0
            for i in range(6):
                for j in range(6):
                    v = (x[i, j].real ** 2 + x[i, j].imag ** 2) * scale2[i, j]
                    if v > big:
                        big = v
            measure[f, b] = np.sqrt(big)
            for i in range(6):
                for j in range(6):
                    s = a[f, b, i, 0] * x[0, j]
                    for k in range(1, 6):
                        s += a[f, b, i, k] * x[k, j]
                    ay[i, j] = s
            for i in range(6):
                for j in range(6):
                    s = transfer_t[r, b, i, 0] * ay[0, j]
                    for k in range(1, 6):
                        s += transfer_t[r, b, i, k] * ay[k, j]
                    added_a[f, b, i, j] = s
                for j in range(ng):
                    s = x[0, i] * g[f, b, 0, j]
                    for k in range(1, 6):
                        s += x[k, i] * g[f, b, k, j]
                    added_g[f, b, i, j] = s
    return y, added_a, added_g, measure, pivots
