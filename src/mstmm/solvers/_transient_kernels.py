"""Compiled kernels of the time stepping on the tree (numba).

`factor` eliminates the real effective stiffness s0 M + K + s1 C in tree
order (children before parents) and keeps, per body, the inverse pivot and
the gain to its parent.  `step_chunk` then runs Newmark average acceleration
for a block of steps: per step and body only 6-vector work (loads tip to
root, displacements root to tip), so a step costs O(N).

Array conventions (nb bodies in processing order, ``parent[c] < 0`` for a root):
``(nb, 6, 6)`` per-body matrices, ``(nb, 6)`` states.  No fast-math.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["factor", "observe", "step_chunk"]

#: Pivot ratio (Cholesky diagonal² / matrix diagonal) below which a pivot is singular.
SINGULAR_RATIO = 1e-12


@numba.njit(cache=True)
def _spd_inverse(a, out):
    """Inverse of a symmetric positive definite 6x6 by Cholesky; False if not SPD.

    The test is relative: a Cholesky pivot d_k² below ``SINGULAR_RATIO`` times
    the diagonal entry a_kk means the matrix is singular to working precision.
    """
    n = 6
    low = np.zeros((n, n))
    for j in range(n):
        s = a[j, j]
        for k in range(j):
            s -= low[j, k] * low[j, k]
        if not (s > SINGULAR_RATIO * abs(a[j, j])) or a[j, j] <= 0.0:
            return False
        d = np.sqrt(s)
        low[j, j] = d
        for i in range(j + 1, n):
            t = a[i, j]
            for k in range(j):
                t -= low[i, k] * low[j, k]
            low[i, j] = t / d
    # inv(L) by forward substitution, then inv(A) = inv(L)ᵀ inv(L).
    linv = np.zeros((n, n))
    for j in range(n):
        linv[j, j] = 1.0 / low[j, j]
        for i in range(j + 1, n):
            t = 0.0
            for k in range(j, i):
                t -= low[i, k] * linv[k, j]
            linv[i, j] = t / low[i, i]
    for i in range(n):
        for j in range(i, n):
            t = 0.0
            for k in range(j, n):
                t += linv[k, i] * linv[k, j]
            out[i, j] = t
            out[j, i] = t
    return True


@numba.njit(cache=True)
def factor(parent, mass, k_base, c_base, k_pivot, c_pivot, k_coupling, c_coupling, transfer,
           s0, s1):
    """Tree-ordered elimination of s0 M + K + s1 C.

    Returns ``(inverse_pivots, gains, pivots, singular)``: ``singular`` is the
    first body whose pivot is not positive definite, or -1.
    """
    nb = parent.shape[0]
    a = s0 * mass + k_base + s1 * c_base
    pinv = np.zeros((nb, 6, 6))
    gain = np.zeros((nb, 6, 6))
    pivots = np.zeros((nb, 6, 6))
    for c in range(nb):
        p = parent[c]
        if p < 0:
            piv = a[c].copy()
        else:
            piv = a[c] + k_pivot[c] + s1 * c_pivot[c]
        pivots[c] = piv
        if not _spd_inverse(piv, pinv[c]):
            return pinv, gain, pivots, c
        if p >= 0:
            yq = pinv[c] @ (k_coupling[c] + s1 * c_coupling[c])
            gain[c] = yq
            # Stable series form: impedance added to the parent is Tᵀ A_c Y_Q.
            a[p] += transfer[c].T @ (a[c] @ yq)
    return pinv, gain, pivots, -1


@numba.njit(cache=True)
def _solve_tree(parent, pinv, gain, load, out):
    """x = (effective stiffness)⁻¹ load using the factors; ``load`` is overwritten."""
    nb = parent.shape[0]
    y = np.empty((nb, 6))
    for c in range(nb):
        for i in range(6):
            t = 0.0
            for j in range(6):
                t += pinv[c, i, j] * load[c, j]
            y[c, i] = t
        p = parent[c]
        if p >= 0:
            for i in range(6):
                t = 0.0
                for j in range(6):
                    t += gain[c, j, i] * load[c, j]
                load[p, i] += t
    for c in range(nb - 1, -1, -1):
        p = parent[c]
        for i in range(6):
            t = y[c, i]
            if p >= 0:
                for j in range(6):
                    t += gain[c, i, j] * out[p, j]
            out[c, i] = t


@numba.njit(cache=True)
def solve(parent, pinv, gain, load):
    """Solve with the factors for one load (nb, 6)."""
    out = np.zeros(load.shape)
    _solve_tree(parent, pinv, gain, load.copy(), out)
    return out


@numba.njit(cache=True)
def _value(s, sig_body, sig_sel, sig_qty, sig_base, state, base):
    """Signal s from the stacked state (x, v, a) and base motion (w, ẇ, ẅ)."""
    q = sig_qty[s]
    val = 0.0
    for t in range(2):
        b = sig_body[s, t]
        if b >= 0:
            for i in range(6):
                val += sig_sel[s, t, i] * state[q, b, i]
    for j in range(base.shape[1]):
        val += sig_base[s, j] * base[q, j]
    return val


@numba.njit(cache=True)
def observe(n, state, base, sig_body, sig_sel, sig_qty, sig_base, record, every,
            out0, hist, best, best_index, window, ring, pending):
    """Feed the sample of global step ``n`` to the histories and the peak trackers.

    Signal s has two trackers: s for its maximum, s + nsignals for the maximum
    of its negation.  Each keeps its largest value so far with the 3 samples
    before and after it (``window[k]``, NaN where missing); ``ring[k]`` holds
    the last 3 samples, sample m at m % 3.  (Written out in one loop: helper
    calls with many array arguments cost 10x the arithmetic here, measured.)
    """
    ns = sig_body.shape[0]
    slot = n % 3
    for s in range(ns):
        q = sig_qty[s]
        y = 0.0
        for t in range(2):
            b = sig_body[s, t]
            if b >= 0:
                for i in range(6):
                    y += sig_sel[s, t, i] * state[q, b, i]
        for j in range(base.shape[1]):
            y += sig_base[s, j] * base[q, j]
        for k in (s, s + ns):
            value = y if k == s else -y
            p = pending[k]
            if p > 0:
                window[k, 7 - p] = value
                pending[k] = p - 1
            if value > best[k] or best_index[k] < 0:
                best[k] = value
                best_index[k] = n
                for j in range(3):              # the 3 samples before n, oldest first
                    window[k, j] = ring[k, (slot + j) % 3]
                window[k, 3] = value
                window[k, 4] = np.nan
                window[k, 5] = np.nan
                window[k, 6] = np.nan
                pending[k] = 3
            ring[k, slot] = value
    if n % every == 0:
        row = n // every - out0
        if 0 <= row < hist.shape[0]:
            for r in range(record.shape[0]):
                hist[row, r] = _value(record[r], sig_body, sig_sel, sig_qty, sig_base,
                                      state, base)


@numba.njit(cache=True)
def _jump_peak(n, state, base, sig_body, sig_sel, sig_qty, sig_base,
               jump_best, jump_value, jump_index):
    ns = sig_body.shape[0]
    for s in range(ns):
        y = _value(s, sig_body, sig_sel, sig_qty, sig_base, state, base)
        for k, value in ((s, y), (s + ns, -y)):
            if value > jump_best[k] or jump_index[k] < 0:
                jump_best[k] = value
                jump_value[k] = value
                jump_index[k] = n


@numba.njit(cache=True)
def step_chunk(n0, h, parent, pinv, gain, force_map, rigid_map, c_diag, c_coupling,
               k_diag, k_coupling, accel, jumps, state, base,
               sig_body, sig_sel, sig_qty, sig_base, record, every, out0, hist,
               best, best_index, window, ring, pending, jump_best, jump_value, jump_index):
    """Newmark average acceleration from global step n0 to n0 + len(accel).

    ``accel[i]`` is the base acceleration (excited columns) at step n0 + 1 + i
    after any jump there, ``jumps[i]`` the jump (right minus left value).  The
    state ``state`` = (x, v, a) relative, (nb, 6) each, and ``base`` = (w, ẇ, ẅ)
    of the base, (ncol,) each, are updated in place.

    Notes
    -----
    The step is solved for the new acceleration (the acceleration form of
    Newmark, β = ¼, γ = ½)::

        (M + h/2 C + h²/4 K) a₊ = F₊ − C (v + h/2 a) − K (x + h v + h²/4 a)
        v₊ = v + h/2 (a + a₊),   x₊ = x + h v + h²/4 (a + a₊)

    F = −M R ẅ.  The matrix is h²/4 times s0 M + s1 C + K (s0 = 4/h²,
    s1 = 2/h), whose factors are given.  Solving for x₊ instead and
    recovering a₊ = s0 (x₊ − x) − 2 s1 v − a would lose digits as 4ε/(ωh)²
    (1e-9 of the peak at ωh = 5e-4); here a₊ is as accurate as the forces.
    A jump Δẅ of the base acceleration changes a by −R Δẅ (M a = F − C v − K x
    with x, v continuous).  The base motion is integrated exactly for ẅ linear
    over the step.
    """
    nb = parent.shape[0]
    x, v, a = state[0], state[1], state[2]
    w, wd, wdd = base[0], base[1], base[2]
    ncol = w.shape[0]
    s0 = 4.0 / (h * h)
    hh = 0.25 * h * h
    u = np.empty((nb, 6))          # v + h/2 a
    z = np.empty((nb, 6))          # x + h v + h²/4 a
    load = np.empty((nb, 6))
    an = np.empty((nb, 6))
    left = np.empty(ncol)
    for i in range(accel.shape[0]):
        n = n0 + 1 + i
        for j in range(ncol):
            left[j] = accel[i, j] - jumps[i, j]
        for b in range(nb):
            for k in range(6):
                u[b, k] = v[b, k] + 0.5 * h * a[b, k]
                z[b, k] = x[b, k] + h * v[b, k] + hh * a[b, k]
        for b in range(nb):
            for k in range(6):
                t = 0.0
                for j in range(6):
                    t -= c_diag[b, k, j] * u[b, j] + k_diag[b, k, j] * z[b, j]
                for j in range(ncol):
                    t -= force_map[b, k, j] * left[j]
                load[b, k] = t
        for c in range(nb):
            p = parent[c]
            if p < 0:
                continue
            for k in range(6):
                t1 = 0.0
                t2 = 0.0
                for j in range(6):
                    t1 += c_coupling[c, k, j] * u[p, j] + k_coupling[c, k, j] * z[p, j]
                    t2 += c_coupling[c, j, k] * u[c, j] + k_coupling[c, j, k] * z[c, j]
                load[c, k] += t1
                load[p, k] += t2
        _solve_tree(parent, pinv, gain, load, an)
        for b in range(nb):
            for k in range(6):
                anew = s0 * an[b, k]
                x[b, k] += h * v[b, k] + hh * (a[b, k] + anew)
                v[b, k] += 0.5 * h * (a[b, k] + anew)
                a[b, k] = anew
        for j in range(ncol):
            w[j] += h * wd[j] + h * h * (wdd[j] / 3.0 + left[j] / 6.0)
            wd[j] += 0.5 * h * (wdd[j] + left[j])
            wdd[j] = left[j]
        jumped = False
        for j in range(ncol):
            if jumps[i, j] != 0.0:
                jumped = True
        if jumped:
            _jump_peak(n, state, base, sig_body, sig_sel, sig_qty, sig_base,
                       jump_best, jump_value, jump_index)
            for b in range(nb):
                for k in range(6):
                    t = 0.0
                    for j in range(ncol):
                        t += rigid_map[b, k, j] * jumps[i, j]
                    a[b, k] -= t
            for j in range(ncol):
                wdd[j] = accel[i, j]
        observe(n, state, base, sig_body, sig_sel, sig_qty, sig_base, record, every,
                out0, hist, best, best_index, window, ring, pending)
