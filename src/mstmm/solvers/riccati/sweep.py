"""The tip-to-root Riccati sweep of one plan, in three forms with one return shape each.

* `response_sweep`: motions of wanted bodies under base motion or loads,
  with the worst subtree transmissibility (for re-rooting);
* `count_sweep`: the undamped pivots' Sylvester count, sign and log|det|;
* `static_pivots`: every real pivot at Ω = 0 (static restraint check).

All three run `_eliminate`, which assembles each level's impedances, calls
the compiled `condense` kernel and passes the condensed impedance and
forcing on to the parents; it returns what the root level holds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kernels import kernel_module
from .plan import Level, Plan

__all__ = ["CountSweep", "ResponseSweep", "count_sweep", "response_sweep", "static_pivots"]

#: Relative size of a non-root pivot eigenvalue below which a mode count is re-taken
#: at a slightly shifted frequency (the count is unreliable at a clamped subtree frequency).
COUNT_PIVOT_TOL = 1e-11


@dataclass(frozen=True)
class ResponseSweep:
    """Result of `response_sweep` for one chunk of frequencies."""

    motion: np.ndarray          # (nf, nwanted, 6, nrhs)
    worst: np.ndarray           # (nf,) largest scaled subtree transmissibility |Y_Q|
    worst_position: np.ndarray  # (nf,) where it occurs (-1: nowhere)
    singular_root: np.ndarray   # (nf,) bool: the root pivot was exactly singular


@dataclass(frozen=True)
class CountSweep:
    """Result of `count_sweep` for one chunk of frequencies."""

    sign: np.ndarray            # (nf,) sign of det D(Ω)
    logdet: np.ndarray          # (nf,) log|det D(Ω)|
    counts: np.ndarray          # (nf,) natural frequencies below Ω
    doubtful: np.ndarray        # (nf,) a non-root pivot was nearly singular


def _affine(constant: np.ndarray, factor: np.ndarray, slope: np.ndarray, out: np.ndarray
            ) -> None:
    """``out[...] = constant + factor * slope`` without a full-size temporary.

    ``out`` may be a strided view (the real or imaginary part of a complex
    array); writing into it in place is about three times faster than
    assigning a broadcast expression to it.
    """
    np.multiply(factor, slope, out=out)
    out += constant


def _solve(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Batched solve that survives exactly singular members.

    Returns the solutions and a mask (over all but the last two axes) of the
    members that were singular; their solutions are NaN.
    """
    try:
        return np.linalg.solve(a, b), np.zeros(a.shape[:-2], dtype=bool)
    except np.linalg.LinAlgError:
        pass
    flat_a = a.reshape(-1, *a.shape[-2:])
    flat_b = b.reshape(-1, *b.shape[-2:])
    x = np.full(flat_b.shape, np.nan, dtype=np.result_type(a, b))
    singular = np.zeros(len(flat_a), dtype=bool)
    for k in range(len(flat_a)):  # rare path: only when a member is exactly singular
        try:
            x[k] = np.linalg.solve(flat_a[k], flat_b[k])
        except np.linalg.LinAlgError:
            singular[k] = True
    return x.reshape(b.shape), singular.reshape(a.shape[:-2])


def _as_slice(columns) -> slice | list:
    """``columns`` as an equivalent slice where they are consecutive, else unchanged."""
    columns = [int(c) for c in columns]
    if columns and columns == list(range(columns[0], columns[0] + len(columns))):
        return slice(columns[0], columns[0] + len(columns))
    return columns


def _hinge_constants(level: Level, omega, real, dtype, members) -> tuple:
    """The hinge arguments of `condense` for one level, with their row index."""
    def contiguous(m, kind=float):
        return np.ascontiguousarray(m if members is not None else m[None], kind)
    out = [contiguous(real(level.pivot_a), dtype), contiguous(level.pivot_c),
           contiguous(real(level.coupling_a), dtype), contiguous(level.coupling_c),
           contiguous(level.transfer_t)]
    rows = (np.zeros(len(omega), np.int64) if members is None
            else np.asarray(members, np.int64))
    if level.tabulated or level.beams:  # one row per frequency (never in design batches)
        out = [np.repeat(m, len(omega), axis=0) for m in out]
        for slot, hinge, to_point, parent_to_point in level.tabulated:
            z = real(hinge.impedance(omega))
            out[0][:, slot] = to_point.T @ z @ to_point
            out[2][:, slot] = to_point.T @ z @ parent_to_point
            out[1][:, slot] = out[3][:, slot] = 0.0
        rows = np.arange(len(omega), dtype=np.int64)
    return (*out, rows)


def _add_beams(level: Level, omega, hinges, damped) -> list:
    """Add the beams to the parent (`.beams`) to the pivots and couplings of ``hinges``
    (already one row per frequency); their rigid-motion forces for `HingeBeam.correction`."""
    corrections = []
    for slot, term in level.beams:
        pivot, coupling, r_child, r_parent = term.parts(omega, damped)
        hinges[0][:, slot] += pivot
        hinges[2][:, slot] += coupling
        corrections.append((slot, term, r_child, r_parent))
    return corrections


def _eliminate(plan: Plan, omega, columns, loads, damped, members, keep, want_pivots,
               on_level, run_outputs=None):
    """Tip-to-root elimination; ``on_level(level, y, pivot, measure)`` sees each non-root
    level after its condensation.  Returns the root level's (impedance, forcing).

    With ``run_outputs`` = (gains, worst, worst_position) of `response_sweep`, a damped
    base-motion sweep of a compiled plan of one model processes its chain runs in one
    compiled call each (`._chain_run`), with the level path's arithmetic."""
    nf = len(omega)
    w = (omega if damped else np.zeros_like(omega))[:, None, None, None]
    w2 = (omega**2)[:, None, None, None]
    nrhs = 0 if columns is None and loads is None else (
        len(columns) if loads is None else loads.shape[-1])
    real = (lambda m: m) if damped else np.real  # undamped: drop loss factors too
    pick = (lambda m: m) if members is None else (lambda m: m[members])
    # Undamped sweeps (mode counts, static checks) are real: half the memory traffic.
    dtype = complex if damped or np.iscomplexobj(loads) else float
    iw = 1j * omega if damped else np.zeros(nf, dtype)
    pending_a: dict[int, np.ndarray] = {}
    pending_g: dict[int, np.ndarray] = {}
    kernels = kernel_module(plan.kernels)
    # A slice instead of a column list where it can be: basic indexing, no copy per level.
    cols = _as_slice(columns) if columns is not None else None
    runs: dict = {}
    if (run_outputs is not None and damped and loads is None and members is None
            and not want_pivots and plan.kernels == "compiled"):
        from ._chain_run import chain_runs  # numba: compiled plans only
        runs = chain_runs(plan)
    k = -1
    while k + 1 < len(plan.levels):
        k += 1
        level = plan.levels[k]
        if k in runs:
            k, level, added_a, added_g = _run(plan, runs[k], omega, cols, nrhs, keep,
                                              pending_a.pop(k, None), pending_g.pop(k, None),
                                              run_outputs)
            sums_a, sums_g, nl = added_a[:, None], added_g[:, None], 1
            _hand_on(plan, level, sums_a, sums_g, pending_a, pending_g, nf, nrhs, dtype)
            continue
        nl = len(level.positions)
        # Assemble real and imaginary parts separately: fewer complex temporaries.
        a = np.empty((nf, nl, 6, 6), dtype)
        _affine(pick(level.base_a.real), -w2, pick(level.mass), a.real)
        if damped:
            _affine(pick(level.base_a.imag), w, pick(level.base_c), a.imag)
        elif dtype is complex:
            a.imag = 0.0
        if k in pending_a:
            a += pending_a.pop(k)
        if nrhs and loads is None:
            g = np.empty((nf, nl, 6, nrhs), dtype)
            if damped:  # g = F_a + iΩ F_c
                g.real = pick(level.force_a[..., cols].real)
                _affine(pick(level.force_a[..., cols].imag), w,
                        pick(level.force_c[..., cols]), g.imag)
            else:
                g[...] = real(pick(level.force_a[..., cols]))
        elif nrhs:
            g = np.array(loads[:, level.index], dtype=dtype)
        else:
            g = np.zeros((nf, nl, 6, 0), dtype)
        if k in pending_g:
            g += pending_g.pop(k)
        for slot, hinge, lever, lever_base in level.tabulated_base:
            z = real(hinge.impedance(omega))
            a[:, slot] += lever.T @ z @ lever
            if nrhs and loads is None:
                g[:, slot] += (lever.T @ z @ lever_base)[..., cols]
        for slot, term in level.beam_base:  # beams welded to the base
            beam_a, beam_g = term.terms(omega, damped)
            a[:, slot] += beam_a
            if nrhs and loads is None:
                g[:, slot] += beam_g[..., cols]
        if level.is_root:
            return a, g
        hinges = _hinge_constants(level, omega, real, dtype, members)
        beam_corrections = _add_beams(level, omega, hinges, damped) if level.beams else []
        # O(level width), not O(len(keep)) per level: keep is a set of positions.
        kept_here = bool(keep) and any(int(p) in keep for p in level.positions)
        # The forcing columns' solution is only needed on the paths to the responses.
        y, added_a, added_g, measure, pivot = kernels.condense(
            a, g, iw, *hinges, plan.scale2, kept_here, want_pivots)
        for slot, term, r_child, r_parent in beam_corrections:
            added_a[:, slot] += term.correction(r_child, r_parent, y[:, slot, :, :6])
        on_level(level, y, pivot, measure)
        assert level.starts is not None  # set on every level but the root's
        if len(level.starts) == 1:  # one parent (a chain, or a star like the LGSIMU)
            sums_a = added_a.sum(axis=1, keepdims=True) if nl > 1 else added_a
            sums_g = added_g.sum(axis=1, keepdims=True) if nl > 1 else added_g
        else:
            sums_a = np.add.reduceat(added_a[:, level.order], level.starts, axis=1)
            sums_g = np.add.reduceat(added_g[:, level.order], level.starts, axis=1)
        _hand_on(plan, level, sums_a, sums_g, pending_a, pending_g, nf, nrhs, dtype)
    raise AssertionError("a plan always ends with its root level")


def _hand_on(plan, level, sums_a, sums_g, pending_a, pending_g, nf, nrhs, dtype) -> None:
    """Add a level's per-parent sums to what its parents' levels will receive."""
    for dest, rows, slots in level.destinations:
        width = len(plan.levels[dest].positions)
        if width == 1 and dest not in pending_a:  # a chain: hand the sums on as they are
            pending_a[dest], pending_g[dest] = sums_a[:, rows], sums_g[:, rows]
            continue
        if dest not in pending_a:
            pending_a[dest] = np.zeros((nf, width, 6, 6), dtype)
            pending_g[dest] = np.zeros((nf, width, 6, nrhs), dtype)
        pending_a[dest][:, slots] += sums_a[:, rows]
        pending_g[dest][:, slots] += sums_g[:, rows]


def _run(plan, run, omega, cols, nrhs, keep, received_a, received_g, run_outputs):
    """One chain run (`._chain_run.chain_run`); returns its last level and what it hands on."""
    from ._chain_run import chain_run
    end, r0, r1 = run
    gains, worst, worst_position = run_outputs
    data = plan.ordered
    assert data is not None  # chain_runs finds runs only in plans that have it
    nf = len(omega)
    positions = data["positions"][r0:r1]
    kept_positions = [int(p) for p in positions if int(p) in keep]
    slot = {p: i for i, p in enumerate(kept_positions)}
    kept = np.array([slot.get(int(p), -1) for p in positions], np.int64)
    y = np.empty((nf, len(kept_positions), 6, 6 + nrhs), complex)

    def rows(name, columns=False):
        m = data[name][r0:r1]
        return np.ascontiguousarray(m[..., cols] if columns else m)
    a0 = (np.zeros((nf, 6, 6), complex) if received_a is None
          else np.ascontiguousarray(received_a[:, 0], complex))
    g0 = (np.zeros((nf, 6, nrhs), complex) if received_g is None
          else np.ascontiguousarray(received_g[:, 0], complex))
    added_a, added_g = chain_run(
        a0, g0, np.ascontiguousarray(omega, float), np.ascontiguousarray(omega**2, float),
        1j * omega, rows("mass"), rows("base_a"), rows("base_c"), rows("force_a", True),
        rows("force_c", True), np.asarray(rows("pivot_a"), complex), rows("pivot_c"),
        np.asarray(rows("coupling_a"), complex), rows("coupling_c"), rows("transfer_t"), kept,
        plan.scale2, y, worst, worst_position, np.ascontiguousarray(positions, np.int64))
    for p, i in slot.items():
        gains[p] = y[:, i]
    return end - 1, plan.levels[end - 1], added_a, added_g


def response_sweep(plan: Plan, omega: np.ndarray, columns, loads, damped: bool,
                   wanted: np.ndarray, members: np.ndarray | None = None) -> ResponseSweep:
    """Motion of the ``wanted`` positions per unit base motion (``columns``) or under
    centroid ``loads`` (nf, nbodies, 6, nrhs), base fixed."""
    nf = len(omega)
    keep = set(plan.kept_positions(wanted).tolist())
    gains: dict[int, np.ndarray] = {}
    worst = np.zeros(nf)
    worst_position = np.full(nf, -1)

    def on_level(level, y, pivot, measure):
        best = np.argmax(measure, axis=1)
        measure = measure[np.arange(nf), best]
        larger = measure > worst
        worst[larger] = measure[larger]
        worst_position[larger] = level.positions[best[larger]]
        for slot, p in enumerate(level.positions):
            if int(p) in keep:
                gains[int(p)] = y[:, slot]

    a, g = _eliminate(plan, omega, list(columns) if loads is None else None, loads, damped,
                      members, keep, False, on_level, (gains, worst, worst_position))
    root_motion, singular = _solve(a[:, 0], g[:, 0])
    motion = {plan.root_position: root_motion}
    for position in sorted(keep, reverse=True):  # parents come after children in order
        y = gains[position]
        motion[position] = y[..., 6:] + y[..., :6] @ motion[plan.parent[position]]
    out = np.stack([motion[p] for p in wanted], axis=1)
    return ResponseSweep(out, worst, worst_position, singular)


def count_sweep(plan: Plan, omega: np.ndarray, members: np.ndarray | None = None
                ) -> CountSweep:
    """Sylvester count of the undamped pivots below each Ω, with sign and log|det D(Ω)|.

    det D is the product of the pivot determinants (a polynomial in Ω²); the
    root's singularity is a mode, a non-root pivot's makes the count doubtful.
    """
    nf = len(omega)
    out = CountSweep(np.ones(nf), np.zeros(nf), np.zeros(nf, dtype=int),
                     np.zeros(nf, dtype=bool))

    count_pivots = kernel_module(plan.kernels).count_pivots

    def count(pivot, root):
        count_pivots(np.ascontiguousarray(pivot.real), not root, COUNT_PIVOT_TOL, out.counts,
                     out.doubtful, out.sign, out.logdet)

    a, _ = _eliminate(plan, omega, None, None, False, members, set(), True,
                      lambda level, y, pivot, measure: count(pivot, False))
    count(a, True)
    return out


def static_pivots(plan: Plan) -> list[tuple[int, np.ndarray]]:
    """(position, real 6x6 pivot at Ω = 0) of every body, root last."""
    collected: list[tuple[int, np.ndarray]] = []

    def collect(level, y, pivot, measure):
        collected.extend((int(p), pivot[0, slot].real) for slot, p in
                         enumerate(level.positions))

    a, _ = _eliminate(plan, np.zeros(1), None, None, False, None, set(), True, collect)
    return collected + [(plan.root_position, a[0, 0].real)]
