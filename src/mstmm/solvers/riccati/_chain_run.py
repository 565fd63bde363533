"""Consecutive one-body levels of a response sweep in one compiled call (numba).

A chain rooted at one end has one body per level, and `.sweep._eliminate`
pays numpy's and its own Python overhead once per level: at 20,000 bodies
about 60 µs a level, which is all a re-rooted sweep of a few frequencies
costs (measured 1.1 s for 6 frequencies) and a quarter of a 200-frequency one.
A *chain run* is a stretch of levels [first, end) whose levels each hold one
body, none with frequency-dependent (tabulated) hinges, every level after the
first receiving only from the level before it.  `chain_run` assembles,
condenses and hands on their impedances and forcing in one loop over
(frequency, level), with the arithmetic of the level path operation for
operation: the assembly of `.sweep._eliminate` and the loop body of
`._kernels.condense` (its `_lu_solve`), so the results are the same to the
last bit (tested against the level path on chains and branched trees).

Only damped base-motion sweeps (the FRF) of compiled plans of one model take this
path (mode counts and static checks keep the level path, which they need for the
pivots' eigenvalues); the numpy twins of
`._numpy_kernels` serve models of at most a dozen bodies (`.kernels`), whose
runs are too short to matter, so no numpy twin is needed.
"""

from __future__ import annotations

import numba
import numpy as np

from ._kernels import _lu_solve

__all__ = ["chain_run", "chain_runs"]

#: Shortest stretch of one-body levels worth a compiled call.
MIN_RUN = 4


def chain_runs(plan) -> dict:
    """``{first level: (end level, first row, end row)}`` of the plan's chain runs.

    Rows index the plan's level-ordered arrays (`Plan.ordered`); a one-body
    level's row is its level's start.  Computed once per plan and kept in
    ``plan.runs``.
    """
    if "runs" in plan.runs:
        return plan.runs["runs"]
    runs: dict = {}
    levels = plan.levels
    if plan.ordered is None or plan.stacked:
        plan.runs["runs"] = runs
        return runs
    children = np.bincount(plan.parent[plan.parent >= 0], minlength=len(plan.parent))

    def simple(level) -> bool:
        # Anything evaluated per frequency or per level besides the constants breaks a run.
        return (not level.is_root and len(level.positions) == 1 and not level.tabulated
                and not level.tabulated_base and not getattr(level, "beams", ())
                and not getattr(level, "beam_base", ()))

    row = 0
    k = 0
    starts = []
    for level in levels:
        starts.append(row)
        row += len(level.positions)
    while k < len(levels):
        if not simple(levels[k]):
            k += 1
            continue
        end = k + 1
        # Level `end` joins when it is simple, its body's only child is level end − 1's
        # body, and level end − 1 hands its sums to it.
        while (end < len(levels) and simple(levels[end])
               and levels[end - 1].destinations[0][0] == end
               and children[int(levels[end].positions[0])] == 1):
            end += 1
        if end - k >= MIN_RUN:
            runs[k] = (end, starts[k], starts[k] + (end - k))
        k = end
    plan.runs["runs"] = runs
    return runs


@numba.njit(cache=True, nogil=True)
def chain_run(a0, g0, w, w2, iw, mass, base_a, base_c, force, force_c, pivot_a,
              pivot_c, coupling_a, coupling_c, transfer_t, kept, scale2, gains, worst,
              worst_position, positions):
    """Sweep a chain run of a damped base-motion sweep: assemble, condense, hand on.

    Parameters
    ----------
    a0, g0 : ndarray, shape (nf, 6, 6) and (nf, 6, ng), complex
        What the run's first level has received (zeros if nothing).
    w, w2 : ndarray, shape (nf,)
        Ω and Ω².
    iw : ndarray, shape (nf,), complex
        iΩ.
    mass, base_c : ndarray, shape (m, 6, 6), real
    base_a : ndarray, shape (m, 6, 6), complex
    force, force_c : ndarray, shape (m, 6, ng)
        The forcing columns per unit base motion, F_a (complex) and F_c (real).
    pivot_a, coupling_a : (m, 6, 6) complex; pivot_c, coupling_c, transfer_t : (m, 6, 6) real
        As for `._kernels.condense` (one row per level).
        As for `._kernels.condense` (one row per level).
    kept : ndarray of int, shape (m,)
        Slot of each level in ``gains`` (−1: its gains are not kept).
    scale2 : ndarray, shape (6, 6)
    gains : ndarray, shape (nf, nkept, 6, 6 + ng)
        Output: [Y_Q | Y_g] of the kept levels.
    worst, worst_position : ndarray, shape (nf,)
        Updated in place as the level path's ``on_level`` does (strictly larger wins).
    positions : ndarray of int, shape (m,)

    Returns
    -------
    added_a, added_g : ndarray, shape (nf, 6, 6) and (nf, 6, ng)
        What the run's last level hands to its parent.
    """
    nf = a0.shape[0]
    m = mass.shape[0]
    ng = g0.shape[2]
    dtype = a0.dtype  # complex: only damped base-motion sweeps take this path
    a = np.empty((6, 6), dtype)
    g = np.empty((6, ng), dtype)
    lu = np.empty((6, 6), dtype)
    x = np.empty((6, 6 + ng), dtype)
    ay = np.empty((6, 6), dtype)
    # What each frequency's current level has received: updated in place, level after
    # level.  Levels outside, frequencies inside: a level's constants are read once for
    # all frequencies (at 20,000 bodies they are 80 MB, the frequencies' state 0.2 MB).
    pa = a0.copy()
    pg = g0.copy()
    for e in range(m):
        slot = kept[e]
        for f in range(nf):
            s_iw = iw[f]
            nw2 = -w2[f]
            # The level path: a.real = (−Ω²)·M + Re base_a, a.imag = Ω·C + Im base_a, then
            # a += received; g likewise from the forcing columns.
            for i in range(6):
                for j in range(6):
                    a[i, j] = complex(
                        (nw2 * mass[e, i, j] + base_a[e, i, j].real) + pa[f, i, j].real,
                        (w[f] * base_c[e, i, j] + base_a[e, i, j].imag) + pa[f, i, j].imag)
                for j in range(ng):
                    g[i, j] = complex(force[e, i, j].real + pg[f, i, j].real,
                                      (w[f] * force_c[e, i, j] + force[e, i, j].imag)
                                      + pg[f, i, j].imag)
            # `._kernels.condense`, one body, row e.
            for i in range(6):
                for j in range(6):
                    lu[i, j] = a[i, j] + pivot_a[e, i, j] + s_iw * pivot_c[e, i, j]
                    x[i, j] = coupling_a[e, i, j] + s_iw * coupling_c[e, i, j]
                for j in range(6, 6 + ng):
                    x[i, j] = g[i, j - 6]
            if not _lu_solve(lu, x):
                if slot >= 0:
                    gains[f, slot] = np.nan
                pa[f] = np.nan
                pg[f] = np.nan
                if np.inf > worst[f]:
                    worst[f] = np.inf
                    worst_position[f] = positions[e]
                continue
            if slot >= 0:
                gains[f, slot] = x
            big = 0.0
            for i in range(6):
                for j in range(6):
                    v = (x[i, j].real ** 2 + x[i, j].imag ** 2) * scale2[i, j]
                    if v > big:
                        big = v
            measure = np.sqrt(big)
            if measure > worst[f]:
                worst[f] = measure
                worst_position[f] = positions[e]
            for i in range(6):
                for j in range(6):
                    t = a[i, 0] * x[0, j]
                    for k in range(1, 6):
                        t += a[i, k] * x[k, j]
                    ay[i, j] = t
            for i in range(6):
                for j in range(6):
                    t = transfer_t[e, i, 0] * ay[0, j]
                    for k in range(1, 6):
                        t += transfer_t[e, i, k] * ay[k, j]
                    pa[f, i, j] = t
                for j in range(ng):
                    t = x[0, i] * g[0, j]
                    for k in range(1, 6):
                        t += x[k, i] * g[k, j]
                    pg[f, i, j] = t
    return pa, pg
