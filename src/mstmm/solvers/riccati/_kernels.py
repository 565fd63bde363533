"""Compiled 6x6 kernels of the Riccati sweep (numba).

numpy's batched ``solve``, ``matmul`` and ``eigvalsh`` call LAPACK/BLAS once
per 6x6 matrix; at this size the per-call overhead costs more than the
arithmetic (1.3 µs for a complex 6x6 solve with 7 right-hand sides, of which
about 0.2 µs is flops), and a chain's one-body levels pay numpy's Python-side
overhead on every call.  `condense` builds, solves and condenses a level's
pivots in one compiled loop over (frequency, body), about 1.3 µs per complex
pivot in all against 2.8 µs for the numpy steps it replaced (measured, LGSIMU
level shapes); `count_pivots` does the Sylvester count and det D of an
undamped level.

The solve is Gaussian elimination with partial pivoting on |Re| + |Im|, the
pivot order of LAPACK's zgetrf; eigenvalues come from cyclic Jacobi, backward
stable like LAPACK's syevd.  No fast-math: strict IEEE arithmetic.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["condense", "count_pivots"]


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


@numba.njit(cache=True, nogil=True)
def _eigenvalues_lower(m, a, out):
    """Eigenvalues of the symmetric matrix whose lower triangle is ``m`` (cyclic Jacobi).

    ``a`` is scratch of m's shape.  Jacobi is backward stable like LAPACK's
    syevd (absolute error ~eps·‖m‖) and needs no workspace calls.
    """
    n = m.shape[0]
    total = 0.0
    for i in range(n):
        for j in range(i + 1):
            a[i, j] = m[i, j]
            a[j, i] = m[i, j]
            total += m[i, j] ** 2 * (1.0 if i == j else 2.0)
    for _ in range(60):
        off = 0.0
        for i in range(n):
            for j in range(i + 1, n):
                off += a[i, j] ** 2
        if off <= 1e-32 * total:  # off-diagonal at rounding level: (1e-16·‖m‖_F)²
            break
        for p in range(n - 1):
            for q in range(p + 1, n):
                apq = a[p, q]
                if apq == 0.0:
                    continue
                # One rotation zeroing a[p, q] (Numerical Recipes' stable updates).
                theta = (a[q, q] - a[p, p]) / (2.0 * apq)
                if abs(theta) > 1e150:
                    t = 0.5 / theta
                else:
                    t = 1.0 / (abs(theta) + np.sqrt(theta * theta + 1.0))
                    if theta < 0.0:
                        t = -t
                c = 1.0 / np.sqrt(t * t + 1.0)
                s = t * c
                tau = s / (1.0 + c)
                a[p, p] -= t * apq
                a[q, q] += t * apq
                a[p, q] = 0.0
                a[q, p] = 0.0
                for k in range(n):
                    if k == p or k == q:
                        continue
                    g = a[k, p]
                    h = a[k, q]
                    a[k, p] = g - s * (h + g * tau)
                    a[k, q] = h + s * (g - h * tau)
                    a[p, k] = a[k, p]
                    a[q, k] = a[k, q]
    for i in range(n):
        out[i] = a[i, i]


@numba.njit(cache=True, nogil=True)
def count_pivots(pivots, check_small, tol, counts, doubtful, sign, logdet):
    """Add one level's pivots to the mode count and det D (Sylvester, Wittrick–Williams).

    Parameters
    ----------
    pivots : ndarray, shape (nf, nl, 6, 6), real
        Π_c of an undamped sweep (lower triangles used).
    check_small : bool
        Flag frequencies where a pivot eigenvalue is within ``tol`` of the
        pivot's largest (the count is unreliable at a clamped subtree
        frequency); not for the root, whose singularity *is* a mode.
    counts, doubtful, sign, logdet : ndarray, shape (nf,)
        Updated in place: negative eigenvalues, unreliable counts (also any
        non-finite pivot), sign and log|det| of the product of the pivots.
    """
    nf, nl = pivots.shape[0], pivots.shape[1]
    scratch = np.empty((6, 6))
    eig = np.empty(6)
    for f in range(nf):
        for b in range(nl):
            finite = True
            for i in range(6):
                for j in range(6):
                    if not np.isfinite(pivots[f, b, i, j]):
                        finite = False
            if not finite:  # downstream of an exactly singular pivot
                doubtful[f] = True
                sign[f] = 0.0
                logdet[f] = -np.inf
                continue
            _eigenvalues_lower(pivots[f, b], scratch, eig)
            smallest = np.inf
            largest = 0.0
            for i in range(6):
                if eig[i] < 0.0:
                    counts[f] += 1
                    sign[f] = -sign[f]
                elif eig[i] == 0.0:
                    sign[f] = 0.0
                magnitude = abs(eig[i])
                logdet[f] += np.log(magnitude) if magnitude > 0.0 else -np.inf
                smallest = min(smallest, magnitude)
                largest = max(largest, magnitude)
            if check_small and smallest <= tol * largest:
                doubtful[f] = True
