"""Compiled Newmark steps with snubber contact forces (numba).

`contact_chunk` is :func:`._transient_kernels.step_chunk` with contact forces
on a few scalar coordinates u = G x (the local deflections of the snubbing mounts'
axes).  The forces enter through the flexibility of those coordinates (a Schur
complement, theory notes §8 and §10): with W = (s0 M + s1 C + K)⁻¹ Gᵀ and
F = G W, a step whose linear prediction is (u_lin, u̇_lin) has

    u₊ = u_lin − F f,    u̇₊ = u̇_lin − (2/h) F f,    a₊ = a_lin − s0 W f,

and f solves f_k = φ_k(u₊, u̇₊) on the engaged axes (Newton on the small dense
system; φ = k_s p + k_h p³ + c_s u̇ with p the penetration).  Only the engaged
axes' columns of W and F are needed; the caller computes them once per step size
and engaged set.  The engaged set is fixed within a step: a step at whose end an
axis would change state is not committed; the caller locates the event and splits
the step there.
"""

from __future__ import annotations

import numba
import numpy as np

from ._transient_kernels import _jump_peak, _solve_tree, observe

__all__ = ["contact_chunk", "coordinates", "flexibility", "refined_peak"]

#: Newton iterations on the contact forces before giving up (quadratic convergence
#: takes 3-6 even with a strong cubic term).
MAX_NEWTON = 60


@numba.njit(cache=True)
def _coordinate(j, cbody, csel, field):
    t = 0.0
    for s in range(2):
        b = cbody[j, s]
        if b >= 0:
            for i in range(6):
                t += csel[j, s, i] * field[b, i]
    return t


@numba.njit(cache=True)
def coordinates(cbody, csel, field):
    """u = G x of every stop axis for a per-body field (nb, 6)."""
    out = np.empty(cbody.shape[0])
    for j in range(cbody.shape[0]):
        out[j] = _coordinate(j, cbody, csel, field)
    return out


@numba.njit(cache=True)
def flexibility(parent, pinv, gain, cbody, csel, active):
    """W = K_eff⁻¹ Gᵀ of the ``active`` axes (na, nb, 6) and F = G W (nc, na)."""
    nb = parent.shape[0]
    nc = cbody.shape[0]
    na = active.shape[0]
    wcols = np.zeros((na, nb, 6))
    fcols = np.zeros((nc, na))
    load = np.zeros((nb, 6))
    for k in range(na):
        j = active[k]
        load[:, :] = 0.0
        for t in range(2):
            b = cbody[j, t]
            if b >= 0:
                for i in range(6):
                    load[b, i] += csel[j, t, i]
        _solve_tree(parent, pinv, gain, load, wcols[k])
        for m in range(nc):
            fcols[m, k] = _coordinate(m, cbody, csel, wcols[k])
    return wcols, fcols


@numba.njit(cache=True)
def _contact_forces(h, active, side, ulin, udlin, fcols, gpos, gneg, ks, kh, cs, f):
    """Newton on f_k = φ_k(u(f), u̇(f)) for the engaged axes; False if it does not converge."""
    na = active.shape[0]
    jac = np.empty((na, na))
    res = np.empty(na)
    for _ in range(MAX_NEWTON):
        size = 0.0
        for k in range(na):
            j = active[k]
            u = ulin[j]
            ud = udlin[j]
            for m in range(na):
                u -= fcols[j, m] * f[m]
                ud -= 2.0 / h * fcols[j, m] * f[m]
            p = u - gpos[j] if side[j] > 0 else u + gneg[j]
            res[k] = f[k] - (ks[j] * p + kh[j] * p * p * p + cs[j] * ud)
            slope = ks[j] + 3.0 * kh[j] * p * p + 2.0 / h * cs[j]
            for m in range(na):
                jac[k, m] = slope * fcols[j, m]
            jac[k, k] += 1.0
            # the force at one travel of penetration sets the scale of a negligible change
            g = min(gpos[j], gneg[j])
            size = max(size, abs(f[k]), ks[j] * g + kh[j] * g * g * g)
        delta = np.linalg.solve(jac, -res)
        change = 0.0
        for k in range(na):
            f[k] += delta[k]
            change = max(change, abs(delta[k]))
        if change <= 1e-14 * size:
            return True
    return False


@numba.njit(cache=True)
def _track(q, j, value, t, peak, peak_t, last, last_t, win, win_t, pending):
    """Keep the largest sample of quantity q (0 penetration, 1 |force|) of axis j with the
    samples before and after it."""
    if value > peak[q, j]:
        peak[q, j] = value
        peak_t[q, j] = t
        win[q, j, 0] = last[q, j]
        win_t[q, j, 0] = last_t[q, j]
        win[q, j, 1] = value
        win_t[q, j, 1] = t
        win[q, j, 2] = np.nan
        pending[q, j] = 1
    elif pending[q, j] == 1:
        win[q, j, 2] = value
        win_t[q, j, 2] = t
        pending[q, j] = 0
    last[q, j] = value
    last_t[q, j] = t


@numba.njit(cache=True)
def contact_chunk(n0, h, parent, pinv, gain, force_map, rigid_map, c_diag, c_coupling,
                  k_diag, k_coupling, accel, jumps, state, base,
                  sig_body, sig_sel, sig_qty, sig_base, record, every, out0, hist,
                  best, best_index, window, ring, pending, jump_best, jump_value, jump_index,
                  cbody, csel, gpos, gneg, ks, kh, cs, side, active, wcols, fcols,
                  observing, accept, t0, peak, peak_t, last, last_t, win, win_t, due,
                  u_ends, f_end):
    """Newmark steps from global step n0 with contact; returns the steps committed.

    Arguments up to ``jump_index`` are those of ``step_chunk``; ``h`` may be a
    fraction of the grid step (``observing`` False: the step's end is not a
    sample).  Contact: ``cbody`` (nc, 2), ``csel`` (nc, 2, 6) map the state to the
    axes' deflections; ``gpos``, ``gneg`` the travel on each side, ``ks``, ``kh``,
    ``cs`` the snubber law; ``side`` (nc,) the engaged side (+1, −1) or 0;
    ``active`` the engaged axes, whose W columns are ``wcols`` (na, nb, 6) and F
    columns ``fcols`` (nc, na).  Unless ``accept``, a step at whose end an axis
    would change state is not committed: the return value is then less than
    ``len(accel)``, and ``u_ends`` (4, nc) holds u, u̇ at that step's start and its
    tentative end.  ``pen_max``/``force_max`` (nc,) keep each axis' largest
    penetration and |force| (and when, ``t0`` + steps × h): rows 0 and 1 of ``peak`` and
    ``peak_t`` (2, nc), with the samples around each (``win``, ``win_t`` (2, nc, 3), the
    last sample ``last``/``last_t``, ``due`` 1 while the sample after the peak is due)
    for a parabola between the steps (:func:`refined_peak`).  ``f_end`` (na,) is the
    last step's force.  Returns -1 if the contact forces did not converge.
    """
    nb = parent.shape[0]
    nc = cbody.shape[0]
    na = active.shape[0]
    x, v, a = state[0], state[1], state[2]
    w, wd, wdd = base[0], base[1], base[2]
    ncol = w.shape[0]
    s0 = 4.0 / (h * h)
    hh = 0.25 * h * h
    u = np.empty((nb, 6))          # v + h/2 a
    z = np.empty((nb, 6))          # x + h v + h²/4 a
    load = np.empty((nb, 6))
    an = np.empty((nb, 6))
    xlin = np.empty((nb, 6))
    vlin = np.empty((nb, 6))
    left = np.empty(ncol)
    ulin = np.empty(nc)
    udlin = np.empty(nc)
    f = np.zeros(na)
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
                an[b, k] *= s0             # the linear prediction of a₊
                xlin[b, k] = z[b, k] + hh * an[b, k]
        for j in range(nc):
            ulin[j] = _coordinate(j, cbody, csel, xlin)
        if na > 0:
            # velocities only of the engaged axes (the others need none unless an event)
            for b in range(nb):
                for k in range(6):
                    vlin[b, k] = u[b, k] + 0.5 * h * an[b, k]
            for k in range(na):
                udlin[active[k]] = _coordinate(active[k], cbody, csel, vlin)
                f[k] = 0.0
            if not _contact_forces(h, active, side, ulin, udlin, fcols, gpos, gneg, ks, kh,
                                   cs, f):
                return -1
            for k in range(na):
                for b in range(nb):
                    for m in range(6):
                        an[b, m] -= s0 * wcols[k, b, m] * f[k]
            for j in range(nc):
                for k in range(na):
                    ulin[j] -= fcols[j, k] * f[k]
        if not accept:
            event = False
            for j in range(nc):
                if side[j] == 0:
                    event = event or ulin[j] > gpos[j] or ulin[j] < -gneg[j]
                elif side[j] > 0:
                    event = event or ulin[j] < gpos[j]
                else:
                    event = event or ulin[j] > -gneg[j]
            if event:
                for b in range(nb):
                    for k in range(6):
                        vlin[b, k] = u[b, k] + 0.5 * h * an[b, k]   # v₊ with the contact
                for j in range(nc):
                    u_ends[0, j] = _coordinate(j, cbody, csel, x)
                    u_ends[1, j] = _coordinate(j, cbody, csel, v)
                    u_ends[2, j] = ulin[j]
                    u_ends[3, j] = _coordinate(j, cbody, csel, vlin)
                return i
        for k in range(na):
            f_end[k] = f[k]
        for b in range(nb):
            for k in range(6):
                anew = an[b, k]
                x[b, k] += h * v[b, k] + hh * (a[b, k] + anew)
                v[b, k] += 0.5 * h * (a[b, k] + anew)
                a[b, k] = anew
        t_now = t0 + (i + 1) * h
        for k in range(na):
            j = active[k]
            p = ulin[j] - gpos[j] if side[j] > 0 else -(ulin[j] + gneg[j])
            _track(0, j, p, t_now, peak, peak_t, last, last_t, win, win_t, due)
            _track(1, j, abs(f[k]), t_now, peak, peak_t, last, last_t, win, win_t, due)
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
        if observing:
            observe(n, state, base, sig_body, sig_sel, sig_qty, sig_base, record, every,
                    out0, hist, best, best_index, window, ring, pending)
    return accel.shape[0]


def refined_peak(values, times) -> tuple[float, float]:
    """The vertex of the parabola through three samples (t₀ < t₁ < t₂, the middle one the
    largest), or the middle sample where the three do not bracket a maximum."""
    (y0, y1, y2), (t0, t1, t2) = values, times
    if not (np.isfinite(y0) and np.isfinite(y2) and t0 < t1 < t2):
        return float(y1), float(t1)
    # divided differences of the interpolating parabola
    d01, d12 = (y1 - y0) / (t1 - t0), (y2 - y1) / (t2 - t1)
    curvature = (d12 - d01) / (t2 - t0)
    if not curvature < 0:
        return float(y1), float(t1)
    vertex = 0.5 * (t0 + t1) - d01 / (2 * curvature)
    if not t0 <= vertex <= t2:
        return float(y1), float(t1)
    value = y1 + d01 * (vertex - t1) + curvature * (vertex - t0) * (vertex - t1)
    return float(max(value, y1)), float(vertex)
