"""The compiled Sturm sweep with d log|det D| / dΩ² as well, for Newton steps (numba).

`._mode_kernels.sturm_kernel` gives the mode count and log|det D(Ω)| of the
undamped tree.  A root finder that also knows the slope of log|det D| takes
Newton (Hermite) steps instead of secant ones.  With λ = Ω² the sweep's own
recursion gives it: for every body::

    d log|det Π_c| / dλ = tr(Π_c⁻¹ dA_c),   dA_c = −M_c + dAcc_c,

and the condensed impedance handed to the parent, T_cᵀ A_c Y_Q with
Y_Q = Π_c⁻¹ Q_c, has the derivative

    d(T_cᵀ A_c Y_Q) = Y_Qᵀ dA_c Y_Q

(Π_c = A_c + L_cᵀ K̂ L_c moves with A_c while Q_c = L_cᵀ K̂ L_p = L_cᵀ K̂ L_c T_c
does not: d(A Y) = (I − A Π⁻¹) dA Y = L_cᵀ K̂ L_c Π⁻¹ dA Y, and T_cᵀ L_cᵀ K̂ L_c Π⁻¹
= Y_Qᵀ).  So the derivative is carried tip to root beside the impedance, one
more solve with the Bunch–Kaufman factors already formed and one congruence
per body: about 1.9x the cost of the count alone (measured), paid only at
the trial points that want it.  Summed over the bodies it is
Σ_i 1/(λ − λ_i) over all roots λ_i of det D, i.e. −tr(D⁻¹ M).

Each body's pivot determinants are multiplied before one logarithm (six
logarithms per body cost 5 % of the sweep); a product outside 1e±300 falls
back to the sum of logarithms, so nothing overflows.
"""

from __future__ import annotations

import numba
import numpy as np

from ._bk_scalar import bk_solve_unrolled
from ._mode_kernels import DOUBTFUL_TRANSMISSIBILITY, SHIFTS, _bk_factor, sturm_forest, sturm_sweep

__all__ = ["fit_brackets", "fitted_t", "sturm_derivative_kernel", "sturm_sweep_with_derivative"]


@numba.njit(cache=True, nogil=True)
def sturm_derivative_kernel(w2, parent, constant, mass, pivot, coupling, offset, scale2, limit,
                            counts, sign, logdet, doubtful, slope):
    """`._mode_kernels.sturm_kernel` plus ``slope`` = d log|det D| / dΩ² (same arguments).

    ``slope[f]`` is NaN where a pivot is exactly singular (a root or a doubtful count).
    Y_Q = Π⁻¹ Q and Π⁻¹ dA come from one solve with 12 right-hand sides.
    """
    nf = w2.shape[0]
    nb = parent.shape[0]
    acc = np.zeros((nb, 6, 6))
    dacc = np.zeros((nb, 6, 6))
    a = np.empty((6, 6))
    da = np.empty((6, 6))
    p = np.empty((6, 6))
    x = np.empty((6, 12))  # [Y_Q | Π⁻¹ dA] after the solve
    z = np.empty((6, 6))
    ay = np.empty((6, 6))
    perm = np.empty(6, np.int64)
    kind = np.empty(6, np.int64)
    limit2 = limit * limit
    for f in range(nf):
        acc[:] = 0.0
        dacc[:] = 0.0
        s = w2[f]
        n_neg = 0
        sg = 1.0
        ld = 0.0
        tr = 0.0
        bad = False
        for b in range(nb):
            for i in range(6):
                for j in range(6):
                    v = constant[b, i, j] - s * mass[b, i, j] + acc[b, i, j]
                    a[i, j] = v
                    p[i, j] = v + pivot[b, i, j]
                    dv = dacc[b, i, j] - mass[b, i, j]
                    da[i, j] = dv
                    x[i, j] = coupling[b, i, j]
                    x[i, j + 6] = dv
            neg, sgn, logabs, singular = _bk_factor(p, perm, kind)
            if not logabs < np.inf:  # NaN or overflow upstream: every entry reaches D
                bad = True
                sg = 0.0
                ld = -np.inf
                break
            n_neg += neg
            sg *= sgn
            ld += logabs
            if singular:
                tr = np.nan
                if parent[b] >= 0:
                    bad = True
                    break
                continue
            bk_solve_unrolled(p, perm, kind, x)
            for i in range(6):
                tr += x[i, i + 6]
            if parent[b] < 0:
                continue
            big = 0.0
            for i in range(6):
                for j in range(6):
                    v = x[i, j] * x[i, j] * scale2[i, j]
                    if v > big:
                        big = v
            if not big <= limit2:
                bad = True
            q = parent[b]
            for i in range(6):  # z = dA_c Y_Q and A_c Y_Q
                for j in range(6):
                    t = da[i, 0] * x[0, j]
                    u = a[i, 0] * x[0, j]
                    for k in range(1, 6):
                        t += da[i, k] * x[k, j]
                        u += a[i, k] * x[k, j]
                    z[i, j] = t
                    ay[i, j] = u
            for i in range(6):  # Y_Qᵀ z: symmetric, one triangle
                for j in range(i + 1):
                    t = x[0, i] * z[0, j]
                    for k in range(1, 6):
                        t += x[k, i] * z[k, j]
                    dacc[q, i, j] += t
                    if j != i:
                        dacc[q, j, i] += t
            for j in range(6):  # T_cᵀ A_c Y_Q, the symmetric part only (see `._mode_kernels`)
                for i in range(3):
                    z[i, j] = ay[i, j]
                    z[i + 3, j] = (ay[i + 3, j] + offset[b, 0, i] * ay[0, j]
                                   + offset[b, 1, i] * ay[1, j] + offset[b, 2, i] * ay[2, j])
            for i in range(6):
                for j in range(6):
                    acc[q, i, j] += 0.5 * (z[i, j] + z[j, i])
        counts[f] = n_neg
        sign[f] = sg
        logdet[f] = ld
        doubtful[f] = bad
        slope[f] = tr


def _evaluate(forest, omega):
    nf = len(omega)
    counts = np.zeros(nf, np.int64)
    sign, logdet, slope = np.ones(nf), np.zeros(nf), np.zeros(nf)
    doubtful = np.zeros(nf, dtype=bool)
    sturm_derivative_kernel(np.ascontiguousarray(omega**2), forest.parent, forest.constant,
                            forest.mass, forest.pivot, forest.coupling, forest.offset,
                            forest.scale2, DOUBTFUL_TRANSMISSIBILITY, counts, sign, logdet,
                            doubtful, slope)
    return counts, sign, logdet, slope, doubtful


def sturm_sweep_with_derivative(solver, omega: np.ndarray, slope: bool = True):
    """Mode count, sign, log|det D(Ω)| and d log|det D| / dΩ², or None.

    As `._mode_kernels.sturm_sweep` (doubtful counts re-taken at the same
    shifted frequencies, all four outputs from the accepted attempt), with
    the slope in 1/(rad/s)²; NaN where a pivot is exactly singular.
    ``slope=False`` runs `sturm_sweep` instead and returns None for the slope.
    None for models with frequency-dependent joints, whose D(Ω) is not K − Ω²M.

    Examples
    --------
    >>> import numpy as np, mstmm
    >>> model = mstmm.load(mstmm.example_path())
    >>> w = 2 * np.pi * np.array([200.0, 200.0 * (1 + 1e-7)])   # far from a mode
    >>> count, sign, logdet, slope = sturm_sweep_with_derivative(model.riccati, w)
    >>> bool(abs((logdet[1] - logdet[0]) / (w[1]**2 - w[0]**2) / slope[0] - 1) < 1e-5)
    True
    """
    omega = np.asarray(omega, dtype=float)
    forest = sturm_forest(solver)
    if forest.frequency_dependent:
        return None
    if not slope:  # the count and determinant alone: the cheaper kernel
        return (*sturm_sweep(solver, omega), None)
    count, sign, logdet, slopes, doubtful = _evaluate(forest, omega)
    pending = np.flatnonzero(doubtful)
    for attempt, shift in enumerate(SHIFTS):
        if pending.size == 0:
            break
        c, s, ld, sl, d = _evaluate(forest, omega[pending] * (1 + shift))
        accept = ~d if attempt < len(SHIFTS) - 1 else np.ones(len(d), dtype=bool)
        index = pending[accept]
        count[index], sign[index], logdet[index], slopes[index] = (
            c[accept], s[accept], ld[accept], sl[accept])
        pending = pending[~accept]
    return count, sign, logdet, slopes


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _fitted_t_one(ci, li, ri):
    """t in (0, 1) with log(t/(1−t)) + ri/(1−t) − li/t = ci (see `fitted_t`)."""
    if not np.isfinite(ci):
        return 1.0 if ci > 0 else 0.0
    t = 1.0 / (1.0 + np.exp(-min(max(ci, -700.0), 700.0)))
    if li > 0 and ci < -1:  # the pole term dominates near an end
        t = max(t, li / -ci)
    if ri > 0 and ci > 1:
        t = min(t, 1 - ri / ci)
    t = min(max(t, 1e-300), 1 - 1e-16)
    lo, hi = 0.0, 1.0
    for _ in range(60):
        value = np.log(t) - np.log1p(-t) + ri / (1 - t) - li / t - ci
        if value < 0:
            lo = t
        elif value > 0:
            hi = t
        else:
            break
        slope = 1 / t + 1 / (1 - t) + ri / (1 - t) ** 2 + li / t**2
        new = t - value / slope
        # Converged: to 1e-15 of the nearer end, or to the spacing of doubles near 1.
        if abs(new - t) <= max(1e-15 * min(t, 1 - t), 2.3e-16 * t):
            t = new
            break
        if lo < new < hi:
            t = new
        elif hi < 0.5:  # geometric bisection near 0 (roots at t ~ 1e-12)
            t = np.sqrt(max(lo, 1e-300) * hi)
        elif lo > 0.5:
            t = 1 - np.sqrt(max(1 - hi, 1.1e-16) * (1 - lo))
        else:
            t = 0.5 * (lo + hi)
    return t


@numba.njit(cache=True, nogil=True, error_model="numpy")
def fitted_t(c, left, right):
    """Compiled twin of `mstmm.analyses.modal._newton_search._fitted_t` (same arguments).

    t in (0, 1) with log(t/(1−t)) + right/(1−t) − left/t = c, by Newton safeguarded
    with bisection, element by element.
    """
    out = np.empty_like(c)
    for i in range(c.shape[0]):
        out[i] = _fitted_t_one(c[i], left[i], right[i])
    return out


@numba.njit(cache=True, nogil=True, error_model="numpy")
def fit_brackets(estimates, spread, a, b, logdet, slope, k):
    """Compiled twin of `mstmm.analyses.modal._newton_search._fit_brackets` (same
    arguments and results): the neighbours divided out, then the fitted root, per bracket,
    in microseconds instead of a few hundred numpy calls per search step."""
    nb = a.shape[0]
    ne = estimates.shape[0]
    root = np.empty(nb)
    distance = np.empty(nb)
    newton_distance = np.empty(nb)
    for i in range(nb):
        ki = k[i]
        g0, g1 = logdet[i, 0] / ki, logdet[i, 1] / ki
        d0, d1 = slope[i, 0] / ki, slope[i, 1] / ki
        ai, bi = a[i], b[i]
        if ne:
            left = np.searchsorted(estimates, ai, side="left")
            right = np.searchsorted(estimates, bi, side="right")
            for index in (left - 1, left - 2, right, right + 1):
                if index < 0 or index >= ne:
                    continue
                mu = estimates[index]
                far = max(ai - mu, mu - bi)
                if not (spread[index] < 0.1 * far and far > 0):
                    continue
                g0 = g0 - np.log(abs(mu - ai)) / ki
                g1 = g1 - np.log(abs(mu - bi)) / ki
                d0 = d0 - 1.0 / (ai - mu) / ki
                d1 = d1 - 1.0 / (bi - mu) / ki
        width = bi - ai
        has_l, has_r = np.isfinite(d0), np.isfinite(d1)
        wl = (0.5 if has_r else 1.0) if has_l else 0.0
        wr = (0.5 if has_l else 1.0) if has_r else 0.0
        c = g0 - g1 + width * (wl * (d0 if has_l else 0.0) + wr * (d1 if has_r else 0.0))
        t = _fitted_t_one(c, wl, wr)
        r = min(max(ai + t * width, ai), bi)
        root[i] = r
        distance[i] = r - ai if t < 0.5 else bi - r
        newton_distance[i] = 1.0 / abs(d0 if t < 0.5 else d1)
    return root, distance, newton_distance
