"""Exact response of a base-excited damped oscillator to the classical pulses (closed forms).

    z̈ + 2ζω ż + ω² z = −ü(t),    absolute acceleration ÿ = −(2ζω ż + ω² z)

Each pulse shape is written here, independently of ``mstmm.environments.pulses``, as
pieces on which the base acceleration is ``c0 + c1 τ + k sin(w τ + φ)`` (τ from the piece
start).  On a piece the response is the particular solution of each term plus the free
solution that continues the state (z, ż) from the previous piece:

* polynomial: z_p = p0 + p1 τ with p1 = −c1/ω², p0 = −(c0 + 2ζω p1)/ω²;
* sine: z_s = Im(Z e^{i(wτ+φ)}) with Z = −k/(ω² − w² + 2iζω w);
* free: e^{−ζωτ}(C1 cos ω_d τ + C2 sin ω_d τ), C1 = h0, C2 = (h1 + ζω h0)/ω_d, where h0, h1
  are the state left over after the particular solutions at τ = 0.

After the last piece the input is zero and only the free solution remains.
"""

from __future__ import annotations

import numpy as np


def half_sine(a, t):
    return [(0.0, t, 0.0, 0.0, a, np.pi / t, 0.0)]


def haversine(a, t):   # a sin²(πs/T) = a/2 − (a/2) cos(2πs/T) = a/2 + (a/2) sin(2πs/T − π/2)
    return [(0.0, t, a / 2, 0.0, a / 2, 2 * np.pi / t, -np.pi / 2)]


def terminal_peak_sawtooth(a, t):
    return [(0.0, t, 0.0, a / t, 0.0, 0.0, 0.0)]


def initial_peak_sawtooth(a, t):
    return [(0.0, t, a, -a / t, 0.0, 0.0, 0.0)]


def trapezoid(a, t, rise=0.1, fall=0.1):
    r, f = rise * t, fall * t
    return [(0.0, r, 0.0, a / r, 0.0, 0.0, 0.0), (r, t - f, a, 0.0, 0.0, 0.0, 0.0),
            (t - f, t, a, -a / f, 0.0, 0.0, 0.0)]


def square(a, t):
    return [(0.0, t, a, 0.0, 0.0, 0.0, 0.0)]


SHAPES = {"half-sine": half_sine, "haversine": haversine,
          "terminal-peak-sawtooth": terminal_peak_sawtooth,
          "initial-peak-sawtooth": initial_peak_sawtooth, "trapezoid": trapezoid,
          "square": square}


def base_acceleration(pieces, t):
    """The pieces' acceleration at times t (zero outside; the later piece wins at a joint)."""
    t = np.asarray(t, float)
    out = np.zeros_like(t)
    for start, end, c0, c1, k, w, phi in pieces:
        tau = t - start
        out = np.where((t >= start) & (t <= end), c0 + c1 * tau + k * np.sin(w * tau + phi), out)
    return out


def _piece_response(piece, frequency_hz, q, state, tau):
    """(z, ż, z̈) on one piece at offsets tau from its start, from state (z0, ż0)."""
    _, _, c0, c1, k, w, phi = piece
    om = 2 * np.pi * frequency_hz
    zeta = 1 / (2 * q)
    sigma, wd = zeta * om, om * np.sqrt(1 - zeta**2)
    p1 = -c1 / om**2
    p0 = -(c0 + 2 * zeta * om * p1) / om**2
    amp = -k / (om**2 - w**2 + 2j * zeta * om * w) if k else 0j
    rot = np.exp(1j * (w * tau + phi))
    zs, vs = np.imag(amp * rot), np.imag(1j * w * amp * rot)
    h0 = state[0] - p0 - np.imag(amp * np.exp(1j * phi))
    h1 = state[1] - p1 - np.imag(1j * w * amp * np.exp(1j * phi))
    c1h, c2h = h0, (h1 + sigma * h0) / wd
    decay = np.exp(-sigma * tau)
    cos, sin = np.cos(wd * tau), np.sin(wd * tau)
    z = decay * (c1h * cos + c2h * sin) + p0 + p1 * tau + zs
    v = decay * ((-sigma * c1h + wd * c2h) * cos + (-sigma * c2h - wd * c1h) * sin) + p1 + vs
    # z̈ from the equation of motion
    u = c0 + c1 * tau + k * np.sin(w * tau + phi)
    acc = -u - 2 * zeta * om * v - om**2 * z
    return z, v, acc


def sdof_response(pieces, frequency_hz, q, t):
    """Relative displacement z, relative velocity ż and absolute acceleration ÿ at times t ≥ 0,
    from rest at t = 0, for a base acceleration made of consecutive ``pieces``."""
    t = np.asarray(t, float)
    om, zeta = 2 * np.pi * frequency_hz, 1 / (2 * q)
    z, v = np.zeros_like(t), np.zeros_like(t)
    state = np.zeros(2)
    edges = [p[0] for p in pieces] + [pieces[-1][1]]
    zero = (edges[-1], np.inf, 0.0, 0.0, 0.0, 0.0, 0.0)
    for piece in list(pieces) + [zero]:
        start, end = piece[0], piece[1]
        inside = (t >= start) & (t <= end)
        zi, vi, _ = _piece_response(piece, frequency_hz, q, state, t[inside] - start)
        z[inside], v[inside] = zi, vi
        if np.isfinite(end):
            ze, ve, _ = _piece_response(piece, frequency_hz, q, state, np.array([end - start]))
            state = np.array([ze[0], ve[0]])
    return z, v, -(2 * zeta * om * v + om**2 * z)
