"""Compiled Newmark step with cut joints (closed loops), `mstmm.solvers.loops_transient`.

A copy of :func:`mstmm.solvers._transient_kernels.step_chunk` with the cut
joints' terms added (their explicit wrenches in the right-hand side and the
Schur-complement correction of the tree solve), kept apart so that the tree
kernel stays as it is; a change to the step there must be made here too
(tests/solvers/test_loops.py steps a loop model against the exact state space).
"""

from __future__ import annotations

import numba
import numpy as np

from ._transient_kernels import _jump_peak, _solve_tree, observe

__all__ = ["step_chunk_cuts"]


@numba.njit(cache=True)
def step_chunk_cuts(n0, h, parent, pinv, gain, force_map, rigid_map, c_diag, c_coupling,
                    k_diag, k_coupling, cut_a, cut_b, lever_a, lever_b, cut_k, cut_c,
                    correction, accel, jumps, state, base,
                    sig_body, sig_sel, sig_qty, sig_base, record, every, out0, hist,
                    best, best_index, window, ring, pending, jump_best, jump_value, jump_index):
    """`step_chunk` of `mstmm.solvers._transient_kernels` with cut joints.

    The cut joints (cut k between processing-order bodies ``cut_a[k]`` and
    ``cut_b[k]``, lever maps ``lever_a``/``lever_b``, stiffness ``cut_k`` and
    damping ``cut_c`` at the cut's point) add their wrenches
    −Gᵀ (C_c G u + K_c G z) to the step's right-hand side, and the tree solve
    y = E_t⁻¹ r is corrected to E⁻¹ r = y − P (G y) with
    ``correction`` P = E_t⁻¹ Gᵀ (I + Z_e F)⁻¹ Z_e, Z_e = K_c + s1 C_c,
    F = G E_t⁻¹ Gᵀ (the Schur complement, formed once per step size).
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
    ncut = cut_a.shape[0]
    du = np.empty(6)
    dz = np.empty(6)
    force = np.empty(6)
    gy = np.empty(6 * ncut)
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
        for k in range(ncut):
            a_, b_ = cut_a[k], cut_b[k]
            for i2 in range(6):
                tu = 0.0
                tz = 0.0
                for j in range(6):
                    tu += lever_b[k, i2, j] * u[b_, j] - lever_a[k, i2, j] * u[a_, j]
                    tz += lever_b[k, i2, j] * z[b_, j] - lever_a[k, i2, j] * z[a_, j]
                du[i2] = tu
                dz[i2] = tz
            for i2 in range(6):
                t = 0.0
                for j in range(6):
                    t += cut_c[k, i2, j] * du[j] + cut_k[k, i2, j] * dz[j]
                force[i2] = t
            for i2 in range(6):
                tb = 0.0
                ta = 0.0
                for j in range(6):
                    tb += lever_b[k, j, i2] * force[j]
                    ta += lever_a[k, j, i2] * force[j]
                load[b_, i2] -= tb
                load[a_, i2] += ta
        _solve_tree(parent, pinv, gain, load, an)
        for k in range(ncut):
            a_, b_ = cut_a[k], cut_b[k]
            for i2 in range(6):
                t = 0.0
                for j in range(6):
                    t += lever_b[k, i2, j] * an[b_, j] - lever_a[k, i2, j] * an[a_, j]
                gy[6 * k + i2] = t
        for b in range(nb):
            for k2 in range(6):
                t = 0.0
                for j in range(6 * ncut):
                    t += correction[b, k2, j] * gy[j]
                an[b, k2] -= t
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
