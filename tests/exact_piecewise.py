"""Exact piecewise solution of a tree under base acceleration given in analytic pieces.

Independent of mstmm's time stepping: only the Newton–Euler matrices and
scipy's matrix exponential.  The relative state z = [x; ẋ] of
M ẍ + C ẋ + K x = −M R ẅ obeys ż = A z + B ẅ.  On each interval between
breakpoints every input column is c0 + c1 τ + k sin(w τ + φ), which is itself
the output of a linear generator (p' = q, q' = 0, s' = w c, c' = −w s;
ẅ = p + s), so the augmented system [z; p; q; s; c] is linear with constant
coefficients and one matrix exponential per interval is exact.  The state
is carried across every breakpoint (x and ẋ are continuous; the input may
jump there).

The peak of a signal is searched on a dense grid of exact values in each
interval, then on a 1000x finer grid of exact values around the best sample
(the vertex of the parabola through the best three: an error of order
(ω δ)⁴ for a grid step δ, below 1e-15 of the peak here); interval ends are
candidates too (the left and right limits of a quantity that jumps).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from mstmm.solvers import NewtonEulerModel

#: A piece: (start, end, c0, c1, k, w, phase), value c0 + c1 τ + k sin(w τ + phase), τ = t − start.
Piece = tuple


def pulse_pieces(name: str, peak: float, duration: float, rise: float = 0.1,
                 fall: float = 0.1) -> list[Piece]:
    """The classical pulses written out from their textbook definitions (MIL-STD-810H 516)."""
    a, t = peak, duration
    if name == "half-sine":
        return [(0.0, t, 0.0, 0.0, a, np.pi / t, 0.0)]
    if name == "haversine":            # A sin²(π s/T) = A/2 − (A/2) cos(2π s/T)
        return [(0.0, t, a / 2, 0.0, -a / 2, 2 * np.pi / t, np.pi / 2)]
    if name == "terminal-peak-sawtooth":
        return [(0.0, t, 0.0, a / t, 0.0, 1.0, 0.0)]
    if name == "initial-peak-sawtooth":
        return [(0.0, t, a, -a / t, 0.0, 1.0, 0.0)]
    if name == "square":
        return [(0.0, t, a, 0.0, 0.0, 1.0, 0.0)]
    if name == "trapezoid":
        r, f = rise * t, fall * t
        return [(0.0, r, 0.0, a / r, 0.0, 1.0, 0.0), (r, t - f, a, 0.0, 0.0, 1.0, 0.0),
                (t - f, t, a, -a / f, 0.0, 1.0, 0.0)]
    raise KeyError(name)


class PiecewiseExact:
    """Exact response of a model to base acceleration pieces on some base columns.

    Parameters
    ----------
    spec : ModelSpec
    pieces : dict of int to list of Piece
        Base column (0..5) -> its pieces (zero outside them).
    end : float
        Last time of interest, s (the input is zero after its last piece).
    """

    def __init__(self, spec, pieces: dict, end: float) -> None:
        ne = NewtonEulerModel(spec)
        self.ne = ne
        m, k, c = ne.mass, ne.stiffness, ne.damping
        n = self.n = len(m)
        self.columns = sorted(pieces)
        self.pieces = {j: [tuple(map(float, p)) for p in pieces[j]] for j in self.columns}
        minv = np.linalg.inv(m)
        self.minv_k, self.minv_c = minv @ k, minv @ c
        self.rigid = ne.rigid_motion[:, self.columns]
        knots = {0.0, float(end)}
        for j in self.columns:
            for p in self.pieces[j]:
                knots |= {p[0], p[1]}
        self.knots = np.array(sorted(t for t in knots if 0.0 <= t <= end))
        ncol = len(self.columns)
        self.size = 2 * n + 4 * ncol
        self.generators = []
        self.starts = []                        # augmented state at each interval start
        state = np.zeros(self.size)
        for a, b in zip(self.knots[:-1], self.knots[1:]):
            g, inputs = self._interval(a, b)
            state = np.concatenate([state[:2 * n], inputs])
            self.starts.append(state)
            self.generators.append(g)
            state = scipy.linalg.expm(g * (b - a)) @ state

    def _interval(self, a: float, b: float):
        """Generator matrix and input-generator initial states on (a, b)."""
        n, ncol = self.n, len(self.columns)
        g = np.zeros((self.size, self.size))
        g[:n, n:2 * n] = np.eye(n)
        g[n:2 * n, :n] = -self.minv_k
        g[n:2 * n, n:2 * n] = -self.minv_c
        inputs = np.zeros(4 * ncol)
        for i, j in enumerate(self.columns):
            mid = 0.5 * (a + b)
            active = [p for p in self.pieces[j] if p[0] <= mid <= p[1]]
            w = active[0][5] if active else 1.0
            o = 2 * n + 4 * i
            # ẍ gets −R ẅ, ẅ = p + s
            g[n:2 * n, o] = -self.rigid[:, i]
            g[n:2 * n, o + 2] = -self.rigid[:, i]
            g[o, o + 1] = 1.0
            g[o + 2, o + 3] = w
            g[o + 3, o + 2] = -w
            if active:
                start, _, c0, c1, k, _, phase = active[0]
                tau = a - start
                inputs[4 * i:4 * i + 4] = [c0 + c1 * tau, c1, k * np.sin(w * tau + phase),
                                           k * np.cos(w * tau + phase)]
        return g, inputs

    def _interval_of(self, t: float) -> int:
        return int(np.clip(np.searchsorted(self.knots, t, side="right") - 1, 0,
                           len(self.generators) - 1))

    def state(self, t: np.ndarray, side: str = "right") -> np.ndarray:
        """Augmented states at times t (any), shape (nt, size); at a knot the interval on
        ``side`` is used (the state z is the same on both sides, the input is not)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        out = np.empty((len(t), self.size))
        for i, ti in enumerate(t):
            k = self._interval_of(ti)
            if side == "left" and k > 0 and ti == self.knots[k]:
                k -= 1
            out[i] = scipy.linalg.expm(self.generators[k] * (ti - self.knots[k])) @ self.starts[k]
        return out

    def signals(self, states: np.ndarray, quantity: str, rows: np.ndarray) -> np.ndarray:
        """Signals (nt, nrows): ``rows`` (nrows, ndof) applied to the quantity."""
        n = self.n
        x, v = states[:, :n], states[:, n:2 * n]
        u = np.zeros((len(states), len(self.columns)))
        for i in range(len(self.columns)):
            o = 2 * n + 4 * i
            u[:, i] = states[:, o] + states[:, o + 2]
        if quantity == "acceleration":          # absolute: −M⁻¹ (K x + C ẋ)
            q = -(x @ self.minv_k.T) - v @ self.minv_c.T
        elif quantity == "relative_acceleration":
            q = -(x @ self.minv_k.T) - v @ self.minv_c.T - u @ self.rigid.T
        elif quantity == "relative_displacement":
            q = x
        elif quantity == "relative_velocity":
            q = v
        else:
            raise KeyError(quantity)
        return q @ np.asarray(rows, dtype=float).T

    def history(self, t: np.ndarray, quantity: str, rows: np.ndarray) -> np.ndarray:
        """Exact signals at times t (right limits at knots), fast: stepped per interval."""
        t = np.asarray(t, dtype=float)
        out = np.empty((len(t), len(rows)))
        for k, (a, b) in enumerate(zip(self.knots[:-1], self.knots[1:])):
            inside = (t >= a) & ((t < b) | (k == len(self.generators) - 1))
            if not np.any(inside):
                continue
            times = t[inside]
            states = self._march(k, times - a)
            out[inside] = self.signals(states, quantity, rows)
        return out

    def _march(self, k: int, taus: np.ndarray) -> np.ndarray:
        """States at offsets taus (sorted or not) into interval k."""
        order = np.argsort(taus)
        states = np.empty((len(taus), self.size))
        g = self.generators[k]
        state, last = self.starts[k], 0.0
        cache = {}
        for idx in order:
            step = taus[idx] - last
            if step > 0:
                key = round(step, 15)         # uniform samples: one exponential
                if key not in cache:
                    cache[key] = scipy.linalg.expm(g * step)
                state = cache[key] @ state
                last = taus[idx]
            states[idx] = state
        return states

    def peak(self, quantity: str, row: np.ndarray, per_interval: int = 2000) -> tuple[float, float]:
        """Signed extreme of one signal and its time, to the accuracy of the optimiser."""
        values, times = self.peaks(quantity, np.asarray(row, dtype=float)[None], per_interval)
        return float(values[0]), float(times[0])

    def peaks(self, quantity: str, rows: np.ndarray, per_interval: int = 2000
              ) -> tuple[np.ndarray, np.ndarray]:
        """Signed extremes of several signals (rows) and their times."""
        rows = np.atleast_2d(np.asarray(rows, dtype=float))
        best = np.zeros(len(rows))
        when = np.zeros(len(rows))
        for k, (a, b) in enumerate(zip(self.knots[:-1], self.knots[1:])):
            tau = np.linspace(0.0, b - a, per_interval + 1)
            step = scipy.linalg.expm(self.generators[k] * tau[1])
            states = np.empty((len(tau), self.size))
            states[0] = self.starts[k]
            for i in range(1, len(tau)):
                states[i] = step @ states[i - 1]
            y = self.signals(states, quantity, rows)
            for r in range(len(rows)):
                i = int(np.argmax(np.abs(y[:, r])))
                sign = np.sign(y[i, r]) or 1.0
                value, at = y[i, r], a + tau[i]
                if 0 < i < len(tau) - 1:
                    # Zoom: exact states on a 1000x finer grid around the best sample, then
                    # the vertex of the parabola through the best three.
                    n = 2000
                    fine = scipy.linalg.expm(self.generators[k] * (tau[i + 1] - tau[i - 1]) / n)
                    zoom = np.empty((n + 1, self.size))
                    zoom[0] = states[i - 1]
                    for j in range(1, n + 1):
                        zoom[j] = fine @ zoom[j - 1]
                    z = sign * self.signals(zoom, quantity, rows[r:r + 1])[:, 0]
                    j = int(np.clip(np.argmax(z), 1, n - 1))
                    y0, y1, y2 = z[j - 1], z[j], z[j + 1]
                    curve = y0 - 2 * y1 + y2
                    shift = 0.5 * (y0 - y2) / curve if curve < 0 else 0.0
                    top = y1 - 0.25 * (y0 - y2) * shift
                    if top > abs(value):
                        value = sign * top
                        at = a + tau[i - 1] + (j + shift) * (tau[i + 1] - tau[i - 1]) / n
                if abs(value) > abs(best[r]):
                    best[r], when[r] = value, at
        return best, when
