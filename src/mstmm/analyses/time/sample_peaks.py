"""Peak refinement between samples and Richardson extrapolation of peaks.

A sampled maximum is not the peak: with ω h = 0.3 the largest sample of a
sine can be (ωh)²/8 ≈ 1 % low.  The peak of a smooth segment is found on the
interpolating polynomial (degree ≤ 5) through the samples around the largest
one that lie in the same smooth segment of the input (between breakpoints),
so a kink of the input is never interpolated across.  The interpolation
error of the quintic at the peak of a sine sampled at ω h is about
3.5 (ωh)⁶/720: 5e-9 at ω h = 0.1, 4e-6 at 0.3.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["refine_peak", "refine_peaks", "richardson"]


@numba.njit(cache=True)
def _poly_eval(c, t):
    """Value and first two derivatives of the polynomial sum c[k] t^k."""
    p, d1, d2 = 0.0, 0.0, 0.0
    for k in range(c.shape[0] - 1, -1, -1):
        d2 = d2 * t + 2.0 * d1
        d1 = d1 * t + p
        p = p * t + c[k]
    return p, d1, d2


@numba.njit(cache=True)
def _refine_one(window, index, knots):
    """Compiled core of :func:`refine_peak`; ``knots`` sorted (steps)."""
    best_value = window[3]
    best_at = float(index)
    lo_k = np.searchsorted(knots, index - 4.0)
    hi_k = np.searchsorted(knots, index + 4.0, side="right")
    near = knots[lo_k:hi_k] - index            # window coordinates (sample at 0)
    for side in (-0.5, 0.5):
        lo, hi = -np.inf, np.inf               # smooth segment containing the interval
        for q in near:
            if q <= side and q > lo:
                lo = q
            if q > side and q < hi:
                hi = q
        tau = np.empty(7)
        val = np.empty(7)
        dist = np.empty(7)
        m = 0
        ahead = False
        for k in range(7):
            t = k - 3.0
            if not np.isnan(window[k]) and t >= lo and t <= hi:
                tau[m] = t
                val[m] = window[k]
                dist[m] = abs(t - side)
                if t * side > 0:
                    ahead = True
                m += 1
        if m < 2 or not ahead:
            continue
        order = np.argsort(dist[:m], kind="mergesort")[:6]
        npts = order.shape[0]
        vander = np.empty((npts, npts))
        rhs = np.empty(npts)
        for r in range(npts):
            for c in range(npts):
                vander[r, c] = tau[order[r]] ** c
            rhs[r] = val[order[r]]
        coef = np.linalg.solve(vander, rhs)
        a, b = min(2.0 * side, 0.0), max(2.0 * side, 0.0)   # [-1, 0] or [0, 1]
        # Coarse search, then Newton on p' from the best point (stays in [a, b]).
        t_best, p_best = a, -np.inf
        for k in range(65):
            t = a + (b - a) * k / 64.0
            p, _, _ = _poly_eval(coef, t)
            if p > p_best:
                t_best, p_best = t, p
        t = t_best
        for _ in range(30):
            p, d1, d2 = _poly_eval(coef, t)
            if d2 >= 0.0:
                break
            step = d1 / d2
            t_new = min(max(t - step, a), b)
            if abs(t_new - t) < 1e-15:
                t = t_new
                break
            t = t_new
        p, _, _ = _poly_eval(coef, t)
        if p > best_value:
            best_value, best_at = p, index + t
    return best_value, best_at


@numba.njit(cache=True)
def refine_peaks(windows, indices, knots):
    """:func:`refine_peak` for many signals: (nsignals,) values and positions."""
    n = indices.shape[0]
    values = np.empty(n)
    positions = np.empty(n)
    for s in range(n):
        values[s], positions[s] = _refine_one(windows[s], indices[s], knots)
    return values, positions


def refine_peak(window: np.ndarray, index: int, knots: np.ndarray) -> tuple[float, float]:
    """Local maximum and its position (in steps) near sample ``index`` (the largest).

    Parameters
    ----------
    window : ndarray, shape (7,)
        Samples at steps index-3 .. index+3 (NaN where missing).
    index : int
        Step of the largest sample.
    knots : ndarray
        Breakpoints of the input, in steps (the samples there are boundaries).

    Returns
    -------
    (value, position) with position a fractional step.  On each side of the
    sample the interpolating polynomial through the (up to 6) nearest samples
    of the same smooth segment is maximised over that step.

    Examples
    --------
    >>> import numpy as np
    >>> h = 0.1                                 # samples of cos, peak between two
    >>> window = np.cos(h * (np.arange(7) - 3) - 0.5 * h)
    >>> value, at = refine_peak(window, 10, np.array([]))
    >>> round(value, 8), round(at, 6)
    (1.0, 10.5)
    """
    value, at = _refine_one(np.asarray(window, dtype=float), int(index),
                            np.sort(np.asarray(knots, dtype=float)))
    return float(value), float(at)


def richardson(values: np.ndarray, orders: int | None = None
               ) -> tuple[np.ndarray, np.ndarray]:
    """Romberg extrapolation of results at steps h, h/2, h/4, ... (axis 0).

    For an error expansion c₂h² + c₄h⁴ + ..., row k of the Romberg table
    removes the h^(2k) term: R_{j,k} = R_{j,k-1} + (R_{j,k-1} − R_{j-1,k-1})/(4^k − 1).

    Returns the most extrapolated value and an estimate of its error: the
    difference to the best value one order lower.  ``orders`` caps the columns
    (1: remove the h² term only, for an expansion c₂h² + c₃h³ + ..., as events
    located inside steps leave; the estimate is then the difference of the two
    finest h²-free values, about the error of the coarser one).

    Examples
    --------
    >>> import numpy as np
    >>> h = 0.1 / 2.0 ** np.arange(3)
    >>> best, error = richardson(1 + 3 * h**2 + 5 * h**4)
    >>> round(float(best), 12), bool(error < 1e-3)
    (1.0, True)
    """
    columns = [[np.asarray(v, dtype=float) for v in values]]
    if orders is not None and len(values) > orders + 1:
        first = richardson(values[:orders + 1], orders)[0]
        rest = richardson(values[1:], orders)[0]
        return rest, np.abs(rest - first)
    for k in range(1, len(values)):
        last = columns[-1]
        columns.append([last[j] + (last[j] - last[j - 1]) / (4.0**k - 1)
                        for j in range(1, len(last))])
    best = columns[-1][0]
    if len(values) == 1:
        return best, np.full(np.shape(best), np.inf)
    return best, np.abs(best - columns[-2][-1])
