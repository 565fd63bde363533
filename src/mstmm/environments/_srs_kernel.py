"""Compiled kernel of the shock response spectrum (numba), imported on first use so that
importing the environments (and the CLI's help) does not load numba.

The oscillator's absolute acceleration y is followed exactly for an input
linear between samples (see :mod:`.srs`): over a step from τ = 0 with input
u0 + s τ::

    y(τ) = u0 + s τ + e^{−στ} (P cos ω_d τ + Q sin ω_d τ),
    P = y(0) − u0,   Q = (ẏ(0) − s + σ P) / ω_d

and its extremes inside the step are the roots of ẏ, found by safeguarded
Newton steps.  Steps are cut into sub-steps of ω_d h ≤ π/2, so that ẏ has at
most one extremum in each and at most two roots; both are found.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["srs_kernel"]

#: Largest ω_d h of a sub-step (ẏ − s = R e^{−στ} cos(ω_d τ − φ) has one extremum per π/ω_d).
_MAX_PHASE = 0.5 * np.pi


@numba.njit(cache=True, nogil=True)
def _slope(tau, s, d1, d2, sigma, wd):
    """ẏ(τ) and ÿ(τ) of the intra-step solution (ẏ = s + e^{−στ}(d1 cos + d2 sin))."""
    e = np.exp(-sigma * tau)
    c = np.cos(wd * tau)
    sn = np.sin(wd * tau)
    return (s + e * (d1 * c + d2 * sn),
            e * ((-sigma * d1 + wd * d2) * c + (-sigma * d2 - wd * d1) * sn))


@numba.njit(cache=True, nogil=True)
def _value(tau, u0, s, p, q, sigma, wd):
    return u0 + s * tau + np.exp(-sigma * tau) * (p * np.cos(wd * tau) + q * np.sin(wd * tau))


@numba.njit(cache=True, nogil=True)
def _root(a, b, fa, s, d1, d2, sigma, wd):
    """The root of ẏ in [a, b] (ẏ(a) = fa and ẏ(b) of opposite signs): Newton, kept inside
    the bracket by bisection."""
    x = 0.5 * (a + b)
    for _ in range(60):
        f, df = _slope(x, s, d1, d2, sigma, wd)
        if f == 0.0:
            return x
        if (f > 0.0) == (fa > 0.0):
            a, fa = x, f
        else:
            b = x
        step = x - f / df if df != 0.0 else a - 1.0
        x = step if a < step < b else 0.5 * (a + b)
        if b - a <= 1e-15 * (abs(a) + abs(b)) + 1e-300:
            break
    return x


@numba.njit(cache=True, nogil=True)
def _interior(a, b, fa, fb, u0, s, p, q, d1, d2, sigma, wd, extremes, need_max, need_min):
    """The extreme of y in (a, b) where ẏ changes sign, into ``extremes`` (max, min)."""
    if fa == 0.0 or fb == 0.0 or (fa > 0.0) == (fb > 0.0):
        return
    if not (need_max if fa > 0.0 else need_min):     # + to −: a maximum; − to +: a minimum
        return
    tau = _root(a, b, fa, s, d1, d2, sigma, wd)
    y = _value(tau, u0, s, p, q, sigma, wd)
    if y > extremes[0]:
        extremes[0] = y
    if y < extremes[1]:
        extremes[1] = y


@numba.njit(cache=True, nogil=True)
def _advance(y0, v0, u0, s, h, sigma, wd, e, c, sn, extremes):
    """One sub-step of length h from (y0, ẏ0) with input u0 + s τ: the end state; the
    extremes at its end and inside go into ``extremes`` (max, min)."""
    p = y0 - u0
    q = (v0 - s + sigma * p) / wd
    d1 = wd * q - sigma * p                   # = v0 − s
    d2 = -(sigma * q + wd * p)
    y1 = u0 + s * h + e * (p * c + q * sn)
    v1 = s + e * (d1 * c + d2 * sn)
    if y1 > extremes[0]:
        extremes[0] = y1
    if y1 < extremes[1]:
        extremes[1] = y1
    # y'' = y_h'' and |y_h''| ≤ ω_n² √(P² + Q²), so y lies within ω_n² √(P² + Q²) h²/8 of
    # its chord: skip the search where no new extreme can lie (most steps), and where ẏ,
    # of the same sign at both ends, cannot reach zero (|ẏ''| ≤ ω_n² R likewise).
    wn2 = sigma * sigma + wd * wd
    bend = wn2 * np.sqrt(p * p + q * q) * h * h / 8.0
    need_max = max(y0, y1) + bend > extremes[0]
    need_min = min(y0, y1) - bend < extremes[1]
    if not (need_max or need_min):
        return y1, v1
    # ẏ = s + R e^{−στ} cos(ω_d τ − φ) can leave its sign and return inside the sub-step only
    # if R ≥ |s|; then split at the extremum of ẏ (one at most when ω_d h ≤ π/2).
    radius = np.sqrt(d1 * d1 + d2 * d2)
    if (v0 > 0.0) == (v1 > 0.0) and radius >= abs(s) and \
            min(abs(v0), abs(v1)) <= wn2 * radius * h * h / 8.0:
        theta = np.arctan2(-sigma * d1 + wd * d2, sigma * d2 + wd * d1)
        if theta < 0.0:
            theta += np.pi
        cut = theta / wd
        if 0.0 < cut < h:
            fc = _slope(cut, s, d1, d2, sigma, wd)[0]
            _interior(0.0, cut, v0, fc, u0, s, p, q, d1, d2, sigma, wd, extremes, need_max,
                      need_min)
            _interior(cut, h, fc, v1, u0, s, p, q, d1, d2, sigma, wd, extremes, need_max,
                      need_min)
            return y1, v1
    _interior(0.0, h, v0, v1, u0, s, p, q, d1, d2, sigma, wd, extremes, need_max, need_min)
    return y1, v1


@numba.njit(cache=True, nogil=True)
def srs_kernel(t, step, right, left, frequency, zeta, ppc, residual_periods, positive,
               negative):
    """Exact extremes of the absolute acceleration per (frequency, signal).

    ``t`` (n,) sample times (uniform with ``step`` when step > 0), ``right`` and
    ``left`` (n, nsig) the input's right and left limits at them; zero before
    the first sample and after the last.  Writes max and −min of y.
    """
    n, nsig = right.shape
    extremes = np.empty(2)
    for i in range(frequency.shape[0]):
        wn = 2 * np.pi * frequency[i]
        sigma = zeta * wn
        wd = wn * np.sqrt(1 - zeta * zeta)
        jump_gain = 2 * zeta * wn                 # ẏ jumps by 2ζω Δu where u jumps by Δu
        last_h = -1.0
        e = c = sn = 0.0
        for j in range(nsig):
            extremes[0] = 0.0                      # at rest before the first sample
            extremes[1] = 0.0
            y = 0.0
            v = jump_gain * right[0, j]
            for k in range(1, n):
                h = step if step > 0.0 else t[k] - t[k - 1]
                m = max(1, int(np.ceil(wd * h / _MAX_PHASE)))
                if ppc > 0:
                    m = max(m, int(np.ceil(ppc * frequency[i] * h)))
                hs = h / m
                if hs != last_h:
                    e = np.exp(-sigma * hs)
                    c = np.cos(wd * hs)
                    sn = np.sin(wd * hs)
                    last_h = hs
                u0 = right[k - 1, j]
                s = (left[k, j] - u0) / h
                for sub in range(m):
                    y, v = _advance(y, v, u0 + s * hs * sub, s, hs, sigma, wd, e, c, sn,
                                    extremes)
                if k < n - 1:
                    v += jump_gain * (right[k, j] - left[k, j])
            v -= jump_gain * left[n - 1, j]          # the input stops after its last sample
            # Free response: one damped sinusoid, its extremes in its first damped period.
            hs = _MAX_PHASE / wd
            e = np.exp(-sigma * hs)
            c = np.cos(wd * hs)
            sn = np.sin(wd * hs)
            last_h = hs
            for _ in range(int(np.ceil(residual_periods * 4.0))):
                y, v = _advance(y, v, 0.0, 0.0, hs, sigma, wd, e, c, sn, extremes)
            positive[i, j] = extremes[0]
            negative[i, j] = -extremes[1]
