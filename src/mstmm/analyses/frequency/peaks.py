"""True peaks of frequency responses, not grid points.

A response's peak lies between grid points; on a coarse grid the largest
sample can miss a lightly damped resonance altogether.  `refine_frf_peaks`
seeds one bracket at every local maximum of the sampled magnitude and at
every natural frequency in range, then runs a golden-section search on
log f in all brackets at once (one vectorised evaluation of the response
per iteration), to a relative width of ``rtol``.  It also measures each
peak's half-power bandwidth, so the caller can warn when the grid is
coarser than a resonance.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Callable, Sequence

import numpy as np

from ...results.peaks import Peak

__all__ = ["FLAT_RTOL", "Peak", "attach_peak_finder", "flat_to_rounding", "frf_peaks",
           "natural_frequencies_for_peaks", "refine_frf_peaks"]

_GOLDEN = (np.sqrt(5.0) - 1) / 2
#: A "peak" that rises above the grid samples around it by at most this fraction of its
#: height is rounding noise, not a resonance (|H| of a solve is good to about 1e-13).
FLAT_RTOL = 1e-9


def flat_to_rounding(sampled: np.ndarray, rtol: float = FLAT_RTOL) -> bool:
    """Whether the samples of |H| vary by at most ``rtol`` of their largest (and are not all 0).

    >>> flat_to_rounding(np.array([1.0, 1 + 1e-15, 1 - 1e-15])), flat_to_rounding(np.zeros(2))
    (True, False)
    """
    values = np.asarray(sampled, float)
    top = float(values.max()) if values.size else 0.0
    return top > 0 and float(values.max() - values.min()) <= rtol * top


def _golden_max(f: Callable[[np.ndarray], np.ndarray], lo: np.ndarray, hi: np.ndarray,
                rtol: float) -> tuple[np.ndarray, np.ndarray]:
    """Maximise f (vectorised over brackets) on log-frequency brackets [lo, hi]."""
    a, b = np.log(lo), np.log(hi)
    c = b - _GOLDEN * (b - a)
    d = a + _GOLDEN * (b - a)
    fc, fd = np.split(f(np.exp(np.r_[c, d])), 2)
    while np.any(b - a > rtol):
        right = fc < fd  # the maximum is in [c, b]
        a = np.where(right, c, a)
        b = np.where(right, b, d)
        c_new = np.where(right, d, b - _GOLDEN * (b - a))
        d_new = np.where(right, a + _GOLDEN * (b - a), c)
        trial = np.where(right, d_new, c_new)
        ft = f(np.exp(trial))
        fc, fd = np.where(right, fd, ft), np.where(right, ft, fc)
        c, d = c_new, d_new
    x = np.where(fc > fd, c, d)
    return np.exp(x), np.maximum(fc, fd)


def _crossing(f, inside, outside, level, iterations=32):
    """Bisection for f = level between ``inside`` (f > level) and ``outside`` (f < level).

    32 halvings of a log bracket of width ln 1.5 locate the half-power point to 1e-10
    relative: more than a grid-resolution warning needs."""
    lo, hi = np.log(inside), np.log(outside)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        above = f(np.exp(mid)) > level
        lo, hi = np.where(above, mid, lo), np.where(above, hi, mid)
    return np.exp(0.5 * (lo + hi))


def refine_frf_peaks(magnitude: Callable[[np.ndarray], np.ndarray], grid_hz: np.ndarray,
                     sampled: np.ndarray, natural_hz: Sequence[float] | np.ndarray = (),
                     rtol: float = 1e-6, min_rise: float = 0.0) -> list[Peak]:
    """Every local maximum of one response magnitude, refined, highest first.

    Parameters
    ----------
    magnitude : callable
        ``magnitude(f_hz) -> |H|`` of shape (n,), vectorised.
    grid_hz, sampled : ndarray
        The user's grid and |H| on it.
    natural_hz : ndarray
        Natural frequencies: each seeds a bracket of ±5 % (or the grid step).
    rtol : float
        Relative width in frequency to which each peak is located.
    min_rise : float
        Drop a peak that rises above the lower of the grid samples two steps either
        side of it by at most this fraction of its height (rounding noise on a
        flat curve, e.g. ``FLAT_RTOL``); 0 keeps every local maximum.

    Examples
    --------
    >>> f0, zeta = 51.0, 0.01
    >>> h = lambda f: 1 / np.abs(1 - (f / f0) ** 2 + 2j * zeta * f / f0)
    >>> grid = np.linspace(0, 2000, 100)
    >>> peak = refine_frf_peaks(h, grid, h(grid), np.array([f0]))[0]
    >>> exact = f0 * np.sqrt(1 - 2 * zeta**2), 1 / (2 * zeta * np.sqrt(1 - zeta**2))
    >>> bool(abs(peak.frequency_hz / exact[0] - 1) < 1e-6), peak.grid_too_coarse
    (True, True)
    >>> bool(abs(peak.magnitude / exact[1] - 1) < 1e-8)   # 2nd order in the 1e-6 location
    True
    """
    grid = np.asarray(grid_hz, float)
    values = np.asarray(sampled, float)
    lows: list[float] = []
    highs: list[float] = []
    positive = grid > 0
    for k in np.flatnonzero(positive).tolist():
        left = values[k - 1] if k > 0 else -np.inf
        right = values[k + 1] if k + 1 < len(grid) else -np.inf
        if values[k] >= left and values[k] >= right:
            # Never below the grid: the peak asked for lies in the user's range.
            lows.append(grid[k - 1] if k > 0 and grid[k - 1] > 0 else grid[k])
            highs.append(grid[k + 1] if k + 1 < len(grid) else grid[k])
    top = grid.max() if grid.size else 0.0
    bottom = grid[positive].min() if positive.any() else 0.0
    for fn in np.asarray(natural_hz, float):
        if bottom < fn < top:
            k = int(np.searchsorted(grid, fn))
            step = max(grid[min(k, len(grid) - 1)] - grid[max(k - 1, 0)], 0.05 * fn)
            lows.append(max(fn - step, bottom))
            highs.append(min(fn + step, top))
    if not lows:
        return []
    lo, hi = np.array(lows), np.array(highs)
    keep = hi > lo
    if not keep.any():  # one grid point: its value is all there is
        k = int(np.argmax(values))
        return [Peak(float(grid[k]), float(values[k]), np.nan, np.nan, True)]
    lo, hi = lo[keep], hi[keep]
    f_peak, h_peak = _golden_max(magnitude, lo, hi, rtol)
    # A maximum on an end of its bracket inside the grid is no peak: the bracket of a
    # natural frequency that this response does not show (monotonic there) ends on
    # its edge, fn - step, which is not a resonance.
    near = 4 * rtol
    interior_end = (((np.abs(np.log(f_peak / lo)) < near) & (lo > bottom * (1 + near)))
                    | ((np.abs(np.log(hi / f_peak)) < near) & (hi < top * (1 - near))))
    # (The global maximum of the samples has a bracket whose maximum is interior or on
    # the grid's own end, so at least one peak stays.)
    f_peak, h_peak = f_peak[~interior_end], h_peak[~interior_end]
    # Brackets that found the same peak (to rtol) count once.
    order = np.argsort(f_peak)
    unique = [order[0]]
    for i in order[1:]:
        if abs(f_peak[i] - f_peak[unique[-1]]) > 10 * rtol * f_peak[i]:
            unique.append(i)
        elif h_peak[i] > h_peak[unique[-1]]:
            unique[-1] = i
    f_peak, h_peak = f_peak[unique], h_peak[unique]
    if min_rise > 0:
        k = np.searchsorted(grid, f_peak)
        around = np.minimum(values[np.clip(k - 2, 0, len(grid) - 1)],
                            values[np.clip(k + 1, 0, len(grid) - 1)])
        rises = h_peak - around > min_rise * h_peak
        if not rises.any():
            return []
        f_peak, h_peak = f_peak[rises], h_peak[rises]
    level = h_peak / np.sqrt(2)
    below = magnitude(f_peak / 1.5)
    above = magnitude(np.minimum(f_peak * 1.5, top if top > 0 else f_peak * 1.5))
    bandwidth = np.full(len(f_peak), np.nan)
    ok = (below < level) & (above < level)
    if ok.any():
        f1 = _crossing(magnitude, f_peak[ok], f_peak[ok] / 1.5, level[ok])
        f2 = _crossing(magnitude, f_peak[ok], f_peak[ok] * 1.5, level[ok])
        bandwidth[ok] = f2 - f1
    k = np.clip(np.searchsorted(grid, f_peak), 1, len(grid) - 1)
    spacing = grid[k] - grid[k - 1]
    # On the range's own ends the maximum is where the range stops, not a resonance: the
    # value there is the end's own, not that of the search's last point (within rtol).
    low_end, high_end = np.abs(np.log(f_peak / bottom)) < near, np.abs(np.log(top / f_peak)) < near
    at_end = low_end | high_end
    if at_end.any():
        f_peak = np.where(low_end, bottom, np.where(high_end, top, f_peak))
        h_peak = np.where(at_end, magnitude(f_peak), h_peak)
    peaks = [Peak(float(f), float(h), float(w), float(s), bool(e))
             for f, h, w, s, e in zip(f_peak, h_peak, bandwidth, spacing, at_end)]
    return sorted(peaks, key=lambda p: -p.magnitude)


def frf_peaks(magnitude_of: Callable[[np.ndarray, int], np.ndarray], grid_hz: np.ndarray,
              sampled: np.ndarray, natural_hz: np.ndarray, rtol: float = 1e-6,
              keys: list | None = None) -> list[list[Peak]]:
    """`refine_frf_peaks` for each column of ``sampled`` (nf, nresp), rounding noise dropped.

    ``magnitude_of(f_hz, i)`` returns |H| of response ``i`` only, shape (n,): each
    refinement then costs one response, so the work is linear in the responses.
    Columns with equal ``keys`` (the same response named twice) are refined once.
    A column flat to rounding (`flat_to_rounding`) has no peak, and peaks that rise
    above their neighbours by no more than ``FLAT_RTOL`` are dropped.
    """
    out: list[list[Peak]] = []
    done: dict = {}
    for i in range(sampled.shape[1]):
        key = keys[i] if keys is not None else i
        if key not in done:
            column = sampled[:, i]
            done[key] = [] if flat_to_rounding(column) else refine_frf_peaks(
                _one(magnitude_of, i), grid_hz, column, natural_hz, rtol, min_rise=FLAT_RTOL)
        out.append(done[key])
    return out


def _one(magnitude_of: Callable[[np.ndarray, int], np.ndarray],
         i: int) -> Callable[[np.ndarray], np.ndarray]:
    """|H| of response ``i`` alone, as `refine_frf_peaks` takes it."""
    return lambda f: magnitude_of(f, i)


def natural_frequencies_for_peaks(model, top_hz: float, limit: int = 400) -> np.ndarray:
    """Natural frequencies below ``top_hz`` to seed peak searches, if there are at most
    ``limit`` of them (a long chain has thousands; its grid maxima seed the search then)."""
    if top_hz <= 0 or model.mode_count([top_hz])[0] > limit:
        return np.array([])
    return model.natural_frequencies(top_hz)


def attach_peak_finder(result, model, magnitude: Callable[[np.ndarray, int], np.ndarray],
                       sampled: np.ndarray, rtol: float = 1e-6):
    """``result`` (a frozen result with a ``peak_finder`` field, a ``frequency`` axis and
    ``responses``) with its ``peaks()`` bound to ``model`` (its natural frequencies seed the
    search) and ``magnitude(f_hz, i) -> (n,)``, |H| of response ``i`` alone (so the work is
    linear in the responses), the magnitudes on the grid being ``sampled``."""
    def find() -> list[list[Peak]]:
        grid = result.frequency.hz
        natural = natural_frequencies_for_peaks(model, float(grid.max()))
        return frf_peaks(magnitude, grid, np.abs(sampled), natural, rtol,
                         keys=list(getattr(result, "responses", ())) or None)
    return replace(result, peak_finder=find)
