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

import numpy as np

__all__ = ["refine_peak", "richardson"]


def _segment_of(tau: float, knots: np.ndarray) -> tuple[float, float]:
    """Smooth segment (in step units) that contains the open interval around ``tau``."""
    left = knots[knots <= tau]
    right = knots[knots > tau]
    return (left.max() if left.size else -np.inf, right.min() if right.size else np.inf)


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
    (value, position) with position a fractional step.

    Examples
    --------
    >>> import numpy as np
    >>> h = 0.1                                 # samples of cos, peak between two
    >>> window = np.cos(h * (np.arange(7) - 3) - 0.5 * h)
    >>> value, at = refine_peak(window, 10, np.array([]))
    >>> round(value, 8), round(at, 6)
    (1.0, 10.5)
    """
    steps = np.arange(-3, 4, dtype=float)
    best_value, best_at = float(window[3]), float(index)
    for side in (-0.5, 0.5):                    # the interval left and right of the sample
        lo, hi = _segment_of(index + side, knots)
        keep = ~np.isnan(window) & (index + steps >= lo) & (index + steps <= hi)
        tau, values = steps[keep], window[keep]
        if len(tau) < 2 or not np.any(tau * side > 0):
            continue
        nearest = np.argsort(np.abs(tau - side), kind="stable")[:6]   # interpolate, 6 points
        tau, values = tau[nearest], values[nearest]
        coeffs = np.polyfit(tau, values, len(tau) - 1)
        span = (min(side * 2, 0.0), max(side * 2, 0.0))   # [-1, 0] or [0, 1]
        roots = np.roots(np.polyder(coeffs)) if len(coeffs) > 1 else np.array([])
        candidates = [r.real for r in roots if abs(r.imag) < 1e-12
                      and span[0] <= r.real <= span[1]]
        for t in candidates:
            value = float(np.polyval(coeffs, t))
            if value > best_value:
                best_value, best_at = value, float(index + t)
    return best_value, best_at


def richardson(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Romberg extrapolation of results at steps h, h/2, h/4, ... (axis 0).

    For an error expansion c₂h² + c₄h⁴ + ..., row k of the Romberg table
    removes the h^(2k) term: R_{j,k} = R_{j,k-1} + (R_{j,k-1} − R_{j-1,k-1})/(4^k − 1).

    Returns the most extrapolated value and an estimate of its error: the
    difference to the best value one order lower.

    Examples
    --------
    >>> import numpy as np
    >>> h = 0.1 / 2.0 ** np.arange(3)
    >>> best, error = richardson(1 + 3 * h**2 + 5 * h**4)
    >>> round(float(best), 12), bool(error < 1e-3)
    (1.0, True)
    """
    columns = [[np.asarray(v, dtype=float) for v in values]]
    for k in range(1, len(values)):
        last = columns[-1]
        columns.append([last[j] + (last[j] - last[j - 1]) / (4.0**k - 1)
                        for j in range(1, len(last))])
    best = columns[-1][0]
    if len(values) == 1:
        return best, np.full(np.shape(best), np.inf)
    return best, np.abs(best - columns[-2][-1])
