"""Panels for the quadrature of response spectra, and the Gauss–Kronrod rule on them.

See :mod:`mstmm.analyses.random.quadrature` for why the knots go where they do.
"""

from __future__ import annotations

import numpy as np

from ...errors import SelectionError

__all__ = ["check_band", "gauss_kronrod_15", "initial_knots"]

# 15-point Kronrod nodes on [-1, 1] (non-negative half, QUADPACK qk15) and weights,
# and the weights of the embedded 7-point Gauss rule (its nodes are xgk[1::2]).
_XGK = np.array([0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                 0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                 0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                 0.207784955007898467600689403773245, 0.0])
_WGK = np.array([0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                 0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                 0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                 0.204432940075298892414161999234649, 0.209482141084727828012999174891714])
_WG = np.array([0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                0.381830050505118944950369775488975, 0.417959183673469387755102040816327])



def gauss_kronrod_15() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Nodes and weights of the 15-point Kronrod rule with its embedded 7-point Gauss rule.

    Returns
    -------
    nodes : ndarray, shape (15,)
        Ascending on [-1, 1].
    kronrod_weights : ndarray, shape (15,)
    gauss_weights : ndarray, shape (15,)
        Zero at the nodes that are not Gauss nodes.

    Examples
    --------
    >>> x, wk, wg = gauss_kronrod_15()
    >>> float(wk @ x**22), 2 / 23       # exact to degree 3·7 + 1 = 22
    (0.08695652173913..., 0.08695652173913...)
    """
    nodes = np.concatenate([-_XGK[:-1], _XGK[::-1]])
    wk = np.concatenate([_WGK[:-1], _WGK[::-1]])
    wg_half = np.zeros(8)
    wg_half[1::2] = _WG
    wg = np.concatenate([wg_half[:-1], wg_half[::-1]])
    return nodes, wk, wg


def initial_knots(band_hz: tuple[float, float], poles_hz=(), half_power_bandwidth_hz=(),
                  breakpoints_hz=(), levels: int | None = 1) -> np.ndarray:
    """Panel edges before refinement: band edges, breakpoints, pole gradings, octaves.

    Parameters
    ----------
    band_hz : (float, float)
        Integration range, 0 < f_lo < f_hi.
    poles_hz, half_power_bandwidth_hz : array_like, shape (npoles,)
        Damped natural frequencies and their half-power bandwidths 2 ζ f (≥ 0;
        an undamped mode gets a knot only, and its integral converges only if
        the integrand does not see it).  Poles outside the band grade the panels next to it.
    breakpoints_hz : array_like
        Where the integrand has kinks (PSD breakpoints); those outside the band are ignored.
    levels : int or None
        Graded knots per side of each pole, at f_k ± Δf_k/2·(2^(j+1) − 1),
        j < levels, besides the knot at f_k (1: a panel one bandwidth wide on
        the peak).  ``None`` grades until the panels
        are as wide as an octave panel there (about f_k/2).

    Returns
    -------
    ndarray
        Ascending, unique, from f_lo to f_hi.

    Examples
    --------
    >>> initial_knots((10, 100), [50.0], [1.0], levels=2).tolist()
    [10.0, 20.0, 40.0, 48.5, 49.5, 50.0, 50.5, 51.5, 80.0, 100.0]
    """
    lo, hi = check_band(band_hz)
    poles = np.asarray(poles_hz, dtype=float).ravel()
    width = np.asarray(half_power_bandwidth_hz, dtype=float).ravel()
    if poles.shape != width.shape:
        raise SelectionError(f"poles_hz and half_power_bandwidth_hz must have the same length, "
                             f"got {poles.size} and {width.size}")
    if not (np.all(np.isfinite(poles)) and np.all(width >= 0) and np.all(np.isfinite(width))):
        raise SelectionError("half_power_bandwidth_hz must be finite and >= 0 for every pole, "
                             f"got {width[~(np.isfinite(width) & (width >= 0))][:3].tolist()}")
    octaves = lo * 2.0 ** np.arange(1, np.ceil(np.log2(hi / lo)))
    fixed = np.concatenate([[lo, hi], octaves, np.asarray(breakpoints_hz, dtype=float).ravel()])
    knots, spacing = fixed, np.zeros(fixed.size)
    if poles.size:
        half = 0.5 * width
        # Grade until a panel is as wide as an octave panel at the pole (about f/2).
        ratio = 0.5 * np.abs(poles) / np.maximum(half, 1e-300)
        need = np.ceil(np.log2(np.clip(ratio, 2.0, 1e15) + 1)).astype(int)
        top = int(need.max()) if levels is None else int(levels)
        j = np.arange(top)
        offsets = half[:, None] * (2.0 ** (j + 1) - 1)[None, :]
        keep = j[None, :] < (need[:, None] if levels is None else np.full((poles.size, 1), top))
        scale = np.broadcast_to(half[:, None] * 2.0 ** j[None, :], offsets.shape)[keep]
        knots = np.concatenate([fixed, poles, (poles[:, None] - offsets)[keep],
                                (poles[:, None] + offsets)[keep]])
        spacing = np.concatenate([np.zeros(fixed.size), half, scale, scale])
    inside = (knots >= lo) & (knots <= hi)
    knots, spacing = knots[inside], spacing[inside]
    order = np.lexsort((spacing, knots))
    knots, spacing = knots[order], spacing[order]
    # A pole's knot within a quarter of its panel width of a knot that matters more (a
    # fixed one, or one of a narrower pole's) is dropped: clustered poles share panels.
    gap = np.diff(knots)
    left = np.r_[False, (gap < 0.25 * spacing[1:]) & (spacing[:-1] <= spacing[1:])]
    right = np.r_[(gap < 0.25 * spacing[:-1]) & (spacing[1:] < spacing[:-1]), False]
    knots = knots[~((left | right) & (spacing > 0))]
    knots = np.unique(knots)
    # Drop knots that would make panels narrower than roundoff can resolve.
    close = np.diff(knots) <= 1e-12 * knots[1:]
    return knots[np.concatenate([[True], ~close[:-1], [True]])] if close.any() else knots


def check_band(band_hz) -> tuple[float, float]:
    """(f_lo, f_hi) as floats, or a SelectionError naming ``band_hz``."""
    try:
        lo, hi = (float(v) for v in band_hz)
    except (TypeError, ValueError):
        raise SelectionError(f"band_hz must be two frequencies (f_lo, f_hi) in Hz, got "
                             f"{band_hz!r}") from None
    if not (0 < lo < hi < np.inf):
        raise SelectionError(f"band_hz must satisfy 0 < f_lo < f_hi < inf, got ({lo!r}, {hi!r})")
    return lo, hi
