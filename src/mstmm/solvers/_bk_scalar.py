"""The Bunch–Kaufman solve of the mode sweeps, unrolled into scalar registers (numba).

`._mode_kernels._bk_solve` walks the factors of `._mode_kernels._bk_factor` with loops
whose bounds and branches depend on the pivot blocks; numba compiles those to about
one flop per nanosecond.  Here the 15 entries of L, the diagonal e and off-diagonal f
of D⁻¹ (zero outside 2x2 blocks) are read once into locals, and every right-hand
side is permuted, solved (L, D⁻¹, Lᵀ) and scattered back in straight-line code:
measured about 0.6x the time of `_bk_solve` for 6 columns, with the same operations
up to the order of the sums (agreement ~1e-15 relative, tested).

The body is written out term by term (6 unknowns); it was generated, and is kept
readable: each line is one row of L z = P x, D y = z or Lᵀ v = y.
"""

from __future__ import annotations

import numba

__all__ = ["bk_solve_unrolled"]


@numba.njit(cache=True, nogil=True)
def bk_solve_unrolled(m, perm, kind, x):
    """Overwrite ``x`` (6, ncol) with m⁻¹ x, m factored by `._mode_kernels._bk_factor`.

    The factors are read once into locals: L (zero inside a 2x2 block of D) and D⁻¹ as
    its diagonal e and off-diagonal f; each column is then solved without branches.
    """
    l10 = 0.0 if kind[0] == 2 else m[1, 0]
    l20 = m[2, 0]
    l21 = 0.0 if kind[1] == 2 else m[2, 1]
    l30 = m[3, 0]
    l31 = m[3, 1]
    l32 = 0.0 if kind[2] == 2 else m[3, 2]
    l40 = m[4, 0]
    l41 = m[4, 1]
    l42 = m[4, 2]
    l43 = 0.0 if kind[3] == 2 else m[4, 3]
    l50 = m[5, 0]
    l51 = m[5, 1]
    l52 = m[5, 2]
    l53 = m[5, 3]
    l54 = 0.0 if kind[4] == 2 else m[5, 4]
    e0 = 0.0
    e1 = 0.0
    e2 = 0.0
    e3 = 0.0
    e4 = 0.0
    e5 = 0.0
    f0 = 0.0
    f1 = 0.0
    f2 = 0.0
    f3 = 0.0
    f4 = 0.0
    k = 0
    while k < 6:
        if kind[k] == 1:
            v = 1.0 / m[k, k]
            if k == 0:
                e0 = v
            if k == 1:
                e1 = v
            if k == 2:
                e2 = v
            if k == 3:
                e3 = v
            if k == 4:
                e4 = v
            if k == 5:
                e5 = v
            k += 1
        else:
            b = m[k + 1, k]
            ak = m[k, k] / b
            akp1 = m[k + 1, k + 1] / b
            scale = 1.0 / (b * (ak * akp1 - 1.0))
            if k == 0:
                e0 = akp1 * scale
                e1 = ak * scale
                f0 = -scale
            if k == 1:
                e1 = akp1 * scale
                e2 = ak * scale
                f1 = -scale
            if k == 2:
                e2 = akp1 * scale
                e3 = ak * scale
                f2 = -scale
            if k == 3:
                e3 = akp1 * scale
                e4 = ak * scale
                f3 = -scale
            if k == 4:
                e4 = akp1 * scale
                e5 = ak * scale
                f4 = -scale
            k += 2
    p0 = perm[0]
    p1 = perm[1]
    p2 = perm[2]
    p3 = perm[3]
    p4 = perm[4]
    p5 = perm[5]
    for j in range(x.shape[1]):
        x0 = x[p0, j]
        x1 = x[p1, j]
        x2 = x[p2, j]
        x3 = x[p3, j]
        x4 = x[p4, j]
        x5 = x[p5, j]
        x1 -= l10 * x0
        x2 -= l20 * x0 + l21 * x1
        x3 -= l30 * x0 + l31 * x1 + l32 * x2
        x4 -= l40 * x0 + l41 * x1 + l42 * x2 + l43 * x3
        x5 -= l50 * x0 + l51 * x1 + l52 * x2 + l53 * x3 + l54 * x4
        y0 = e0 * x0 + f0 * x1
        y1 = f0 * x0 + e1 * x1 + f1 * x2
        y2 = f1 * x1 + e2 * x2 + f2 * x3
        y3 = f2 * x2 + e3 * x3 + f3 * x4
        y4 = f3 * x3 + e4 * x4 + f4 * x5
        y5 = f4 * x4 + e5 * x5
        y4 -= l54 * y5
        y3 -= l43 * y4 + l53 * y5
        y2 -= l32 * y3 + l42 * y4 + l52 * y5
        y1 -= l21 * y2 + l31 * y3 + l41 * y4 + l51 * y5
        y0 -= l10 * y1 + l20 * y2 + l30 * y3 + l40 * y4 + l50 * y5
        x[p0, j] = y0
        x[p1, j] = y1
        x[p2, j] = y2
        x[p3, j] = y3
        x[p4, j] = y4
        x[p5, j] = y5
