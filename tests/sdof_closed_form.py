"""Closed-form responses of a damped single-DOF oscillator to base half-sine and square pulses.

z'' + 2ζω z' + ω² z = −a(t), a = A sin(Ω t) for 0 ≤ t ≤ T (Ω = π/T), 0 after;
z is the displacement relative to the base, the absolute acceleration is
−(2ζω z' + ω² z).  Forced part: z_p = X sin Ωt + Y cos Ωt; free part from
z(0) = z'(0) = 0, then free vibration from z(T), z'(T).  Evaluated in mpmath.
"""

from __future__ import annotations

import mpmath as mp
import numpy as np

mp.mp.dps = 30


def _free(w, z):
    wd = w * mp.sqrt(1 - z**2)
    s = z * w

    def free(t0, z0, v0, tt):
        """Homogeneous solution from state (z0, v0) at t0."""
        c1 = z0
        c2 = (v0 + s * z0) / wd
        e = mp.exp(-s * (tt - t0))
        u = wd * (tt - t0)
        zz = e * (c1 * mp.cos(u) + c2 * mp.sin(u))
        vv = e * (-s * (c1 * mp.cos(u) + c2 * mp.sin(u)) + wd * (-c1 * mp.sin(u) + c2 * mp.cos(u)))
        return zz, vv
    return free


def square_sdof(t, omega, zeta, amplitude, duration):
    """(z, z', relative acceleration z'') for a base acceleration A on 0 <= t < T."""
    w, z, A, T = (mp.mpf(v) for v in (omega, zeta, amplitude, duration))
    free = _free(w, z)
    static = -A / w**2

    def during(tt):
        zh, vh = free(0, -static, 0, tt)
        return static + zh, vh

    zT, vT = during(T)
    out = np.empty((len(t), 3))
    for i, ti in enumerate(np.asarray(t, dtype=float)):
        tt = mp.mpf(ti)
        inside = tt < T
        zz, vv = during(tt) if inside else free(T, zT, vT, tt)
        acc = -(2 * z * w * vv + w**2 * zz) - (A if inside else 0)
        out[i] = [float(zz), float(vv), float(acc)]
    return out


def half_sine_sdof(t, omega, zeta, amplitude, duration):
    """(z, z', absolute acceleration) at times t (array, s)."""
    w, z, A, T = (mp.mpf(v) for v in (omega, zeta, amplitude, duration))
    W = mp.pi / T
    det = (w**2 - W**2) ** 2 + (2 * z * w * W) ** 2
    X = -A * (w**2 - W**2) / det
    Y = A * 2 * z * w * W / det
    free = _free(w, z)

    def during(tt):
        zp = X * mp.sin(W * tt) + Y * mp.cos(W * tt)
        vp = W * (X * mp.cos(W * tt) - Y * mp.sin(W * tt))
        zh, vh = free(0, -Y, -W * X, tt)
        return zp + zh, vp + vh

    zT, vT = during(T)
    out = np.empty((len(t), 3))
    for i, ti in enumerate(np.asarray(t, dtype=float)):
        tt = mp.mpf(ti)
        zz, vv = during(tt) if tt <= T else free(T, zT, vT, tt)
        out[i] = [float(zz), float(vv), float(-(2 * z * w * vv + w**2 * zz))]
    return out
