"""Compiled kernel of the shock response spectrum (numba), imported on first use so that
importing the environments (and the CLI's help) does not load numba."""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["srs_kernel"]


@numba.njit(cache=True, nogil=True)
def srs_kernel(x, step, frequency, zeta, ppc, residual_periods, positive, negative):
    """Run the filter per (frequency, signal); write max and −min of the response."""
    n, nsig = x.shape
    for i in range(frequency.shape[0]):
        m = 1
        if ppc > 0:
            m = max(1, int(np.ceil(ppc * frequency[i] * step)))
        h = step / m
        wn = 2 * np.pi * frequency[i]
        e = np.exp(-zeta * wn * h)
        kk = wn * np.sqrt(1 - zeta * zeta) * h
        c = e * np.cos(kk)
        sp = e * np.sin(kk) / kk
        b0, b1, b2 = 1 - sp, 2 * (sp - c), e * e - sp
        a1, a2 = -2 * c, e * e
        nres = int(np.ceil(residual_periods / (frequency[i] * np.sqrt(1 - zeta * zeta) * h)))
        for j in range(nsig):
            y1 = 0.0
            y2 = 0.0
            u1 = 0.0
            u2 = 0.0
            hi = -np.inf
            lo = np.inf
            for k in range(n + 1 + (nres + m - 1) // m):
                prev = x[k - 1, j] if 0 < k <= n else 0.0
                cur = x[k, j] if k < n else 0.0
                for s in range(m):
                    u = prev + (cur - prev) * ((s + 1) / m)
                    y = b0 * u + b1 * u1 + b2 * u2 - a1 * y1 - a2 * y2
                    u2 = u1
                    u1 = u
                    y2 = y1
                    y1 = y
                    if y > hi:
                        hi = y
                    if y < lo:
                        lo = y
            positive[i, j] = hi
            negative[i, j] = -lo
