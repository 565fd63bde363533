"""Vectorised pieces of the natural-frequency search (see `mode_search`).

Each function works on whole arrays of brackets at once.
"""

from __future__ import annotations

import numpy as np

_TINY = 1e-300


def _log_linear_root(x1, f1, x2, f2, x3, f3, start, iterations=6):
    """Root r of the model log|f| = log|r − x| + α + βx through three points.

    (x1, f1) and (x2, f2) bracket the root (opposite signs).  Eliminating α and β
    leaves one equation F(r) = 0, solved by Newton from ``start`` (clipped to the
    bracket); NaN where it does not settle inside the bracket.
    """
    lo, hi = np.minimum(x1, x2), np.maximum(x1, x2)
    width = hi - lo
    u1, u2, u3 = (x1 - lo) / width, (x2 - lo) / width, (x3 - lo) / width
    l1, l2, l3 = np.log(np.abs(f1)), np.log(np.abs(f2)), np.log(np.abs(f3))
    u = np.clip((start - lo) / width, 1e-3, 1 - 1e-3)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(iterations):
            d1, d2, d3 = u - u1, u - u2, u - u3
            value = ((l1 - l2 - np.log(np.abs(d1 / d2))) / (u1 - u2)
                     - (l1 - l3 - np.log(np.abs(d1 / d3))) / (u1 - u3))
            slope = (-(1 / d1 - 1 / d2) / (u1 - u2) + (1 / d1 - 1 / d3) / (u1 - u3))
            u = np.clip(u - value / slope, 1e-12, 1 - 1e-12)
        d1, d2, d3 = u - u1, u - u2, u - u3
        value = ((l1 - l2 - np.log(np.abs(d1 / d2))) / (u1 - u2)
                 - (l1 - l3 - np.log(np.abs(d1 / d3))) / (u1 - u3))
    settled = np.isfinite(u) & (np.abs(value) < 1e-8 * (1 + np.abs(l1 - l2)))
    return np.where(settled, lo + u * width, np.nan)


def _pieces(k):
    """Parts a bracket of k roots is cut into: k (bisection for k ≤ 2).

    One cut per expected gap: for two roots anywhere in a bracket, halving takes
    about two counts to part them and thirds about three.
    """
    return np.maximum(k, 2)


def _g(logdet, lref, k, side):
    """σ·|det/det_ref|^(1/k), never exactly zero (an exact zero still gets a tol step)."""
    with np.errstate(invalid="ignore"):
        scaled = np.clip((logdet - lref) / k, -745.0, 700.0)
    magnitude = np.exp(np.where(np.isfinite(scaled), scaled, -745.0))
    return side * np.maximum(magnitude, _TINY)


def _monotone(count, bracket):
    """Running maximum of ``count`` within each bracket (``bracket`` sorted)."""
    offset = bracket.astype(np.int64) * (int(count.max()) + 1 if len(count) else 1)
    return np.maximum.accumulate(count + offset) - offset


def _empty(floats, ints) -> dict:
    out = {name: np.zeros(0) for name in floats}
    out.update({name: np.zeros(0, np.int64) for name in ints})
    return out


def _append(state: dict, **values) -> None:
    for name, value in values.items():
        state[name] = np.concatenate([state[name], value])
