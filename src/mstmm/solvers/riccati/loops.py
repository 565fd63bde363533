"""Closed loops by cutting: the cut joints' wrenches on top of the tree sweeps (theory §10).

`mstmm.topology` cuts every loop-closing body-body joint (a `~mstmm.topology.Cut`);
the tree left is eliminated by the ordinary sweeps, and this module adds the
cut joints back, per frequency, through a small dense system.

Notes
-----
For cut c between bodies a and b with element impedance Z_c (6x6 at its
reference point P) the relative motion across the cut is
u_c = L_b x_b − L_a x_a, L = point_map(P − centroid); stacked over the cuts,
u = G x.  The cut joints add Gᵀ Z G to the tree's dynamic stiffness D_t:

    (D_t + Gᵀ Z G) x = f.

With μ = Z u the cut wrenches, D_t x = f − Gᵀ μ, so by linearity
x = x⁰ − X μ with x⁰ = D_t⁻¹ f and X = D_t⁻¹ Gᵀ (unit wrench pairs at the two
ends of every cut: one sweep with 6 load columns per cut), and u = u⁰ − F μ
with F = G X.  The joint law closes it::

    (I + Z F) μ = Z u⁰,        x = x⁰ − X μ.

No Z⁻¹ is needed, so a joint with zero rotational stiffness (a 3-value
spring) is cut like any other.  A cut with ``scale = −1`` is the negative
spring that takes back a restraint `mstmm.topology_cuts.restrain_loop_paths`
added to a singular hinge on a loop's path.

Mode count (undamped, real symmetric): with Z = V diag(d) Vᵀ and only the
r eigenvalues d ≠ 0 kept (Δ = diag(d_k), H = V_kᵀ G), D = D_t + Hᵀ Δ H is the
Schur complement of −Δ⁻¹ in the augmented matrix [[D_t, Hᵀ], [H, −Δ⁻¹]], and
−S = −(Δ⁻¹ + V_kᵀ F V_k) that of D_t.  Haynsworth's inertia additivity gives

    n₋(D) = n₋(D_t) + n₊(S) − n₊(Δ),

the Sturm count of the cut tree plus a correction from an r x r matrix; and
det D = det D_t · det(I + Z F) (Sylvester's determinant identity), smooth
for the mode search.
"""

from __future__ import annotations

import warnings

import numpy as np

from ...elements import point_map
from ...model.spec import ModelSpec
from .kernels import kernel_module
from .planset import _COUNT_SHIFTS, PlanSet, _chunk_size, _hz_list
from .sweep import COUNT_PIVOT_TOL, _eliminate, _solve

__all__ = ["LoopPlanSet"]

#: Eigenvalues of a cut's stiffness below this fraction of the largest are exact zeros
#: (a 3-value spring's rotations): they are left out of the augmented count.
_ZERO_STIFFNESS = 1e-12
#: Working-memory budget of one frequency chunk of the cut correction, bytes.
_CHUNK_BYTES = 32 * 2**20


class _Cuts:
    """The cuts of a set of trees: ends, lever maps, unit loads and impedances.

    A cut joint is 6 wide (u = L_b x_b − L_a x_a, Z its 6x6 impedance); a cut beam is 12
    wide (u = its two end motions, L_from x_from and L_to x_to, Z its exact 12x12 D(Ω)).
    ``gmap`` holds G, (size, ends, 6): u = Σ_e G[:, e] x_e.
    """

    def __init__(self, cuts, spec: ModelSpec, body_names: list[str], beam_cuts=()) -> None:
        self.cuts, self.beam_cuts = tuple(cuts), tuple(beam_cuts)
        index = {name: i for i, name in enumerate(body_names)}
        self.ends = list(dict.fromkeys(b for cut in (*self.cuts, *self.beam_cuts)
                                       for b in cut.bodies))
        end = {name: e for e, name in enumerate(self.ends)}
        self.size = 6 * len(self.cuts) + 12 * len(self.beam_cuts)
        #: (offset, width) of every cut's block: the joints', then the beams'.
        self.blocks = ([(6 * k, 6) for k in range(len(self.cuts))]
                       + [(6 * len(self.cuts) + 12 * k, 12) for k in range(len(self.beam_cuts))])
        self.gmap = np.zeros((self.size, len(self.ends), 6))
        for k, cut in enumerate(self.cuts):
            a, b = cut.bodies
            rows = slice(6 * k, 6 * k + 6)
            self.gmap[rows, end[b]] += point_map(cut.element.reference - spec.bodies[b].centroid)
            self.gmap[rows, end[a]] -= point_map(cut.element.reference - spec.bodies[a].centroid)
        for (offset, _), cut in zip(self.blocks[len(self.cuts):], self.beam_cuts):
            for side, (body, point) in enumerate(zip(cut.bodies, cut.beam.end_points())):
                rows = slice(offset + 6 * side, offset + 6 * side + 6)
                self.gmap[rows, end[body]] += point_map(point - spec.bodies[body].centroid)
        # Gᵀ: unit cut wrench k pushes each end body by its lever's transpose (centroid
        # wrenches): a joint's b by L_bᵀ e_k and a by −L_aᵀ e_k.
        self.unit_loads = np.zeros((len(body_names), 6, self.size))
        for name, e in end.items():
            self.unit_loads[index[name]] += self.gmap[:, e].T
        self._flat_g = self.gmap.reshape(self.size, 6 * len(self.ends))

    def relative(self, motion: np.ndarray, rows: list[int]) -> np.ndarray:
        """G x: (nf, size, nrhs) from centroid motions (nf, nw, 6, nrhs), where
        ``rows[i]`` is the row of ``self.ends[i]`` in ``motion``."""
        ends = motion[:, rows].reshape(len(motion), 6 * len(rows), motion.shape[-1])
        return self._flat_g @ ends

    def impedance(self, omega: np.ndarray, damped: bool) -> np.ndarray:
        """Block-diagonal Z(Ω), (nf, size, size); undamped: the real stiffness only (a beam
        without its loss factor)."""
        z = np.zeros((len(omega), self.size, self.size), complex if damped else float)
        for k, cut in enumerate(self.cuts):
            block = cut.scale * cut.element.impedance(omega)   # −1: a restraint taken back
            z[:, 6 * k:6 * k + 6, 6 * k:6 * k + 6] = block if damped else block.real
        for (offset, width), cut in zip(self.blocks[len(self.cuts):], self.beam_cuts):
            z[:, offset:offset + width, offset:offset + width] = (
                cut.beam.dynamic_stiffness(omega, damped))
        return z


class LoopPlanSet:
    """The sweeps of a `PlanSet` whose trees have cuts, with the cut joints added back.

    Answers `solve`, `determinant` and `mode_count` like a `PlanSet` (without
    design members: `DesignBatch` refuses loops and its callers solve one by one).
    """

    def __init__(self, inner: PlanSet, spec: ModelSpec) -> None:
        self.inner = inner
        self.spec = spec
        self.body_names = inner.body_names
        self.forest = inner.forest
        self._all = _Cuts([c for p in self.forest for c in p.tree.cuts], spec, self.body_names,
                          [c for p in self.forest for c in p.tree.beam_cuts])
        self._per_tree = [(p, _Cuts(p.tree.cuts, spec, self.body_names, p.tree.beam_cuts))
                          for p in self.forest if p.tree.cuts or p.tree.beam_cuts]
        self._trees = PlanSet(self.body_names,
                              [p for p in self.forest if not (p.tree.cuts or p.tree.beam_cuts)],
                              inner.rooted_at)

    def rooted_at(self, body: str):
        return self.inner.rooted_at(body)

    # -- responses -------------------------------------------------------------------

    def solve(self, omega, bodies, columns, loads, damped, reroot, members=None):
        if members is not None:
            raise ValueError("design members are not supported for models with loops")
        cuts = self._all
        names = self.body_names if bodies is None else list(bodies)
        extra = [b for b in cuts.ends if b not in names]
        asked = None if bodies is None else names + extra
        rows_of = {n: i for i, n in enumerate(self.body_names if asked is None else asked)}
        end_rows = [rows_of[b] for b in cuts.ends]
        nrhs = len(columns) if loads is None else loads.shape[-1]
        width = len(rows_of)
        chunk = max(1, _CHUNK_BYTES // (16 * width * 6 * (nrhs + 2 * cuts.size) * 3))
        out = np.zeros((len(omega), len(names), 6, nrhs), complex)
        for start in range(0, len(omega), chunk):
            s = slice(start, start + chunk)
            w = omega[s]
            unit = np.broadcast_to(cuts.unit_loads, (len(w), *cuts.unit_loads.shape))
            if loads is None:
                x0 = self.inner.solve(w, asked, columns, None, damped, reroot)
                xg = self.inner.solve(w, asked, [], unit, damped, reroot)
            else:
                both = self.inner.solve(w, asked, [], np.concatenate([loads[s], unit], -1),
                                        damped, reroot)
                x0, xg = both[..., :nrhs], both[..., nrhs:]
            flex = cuts.relative(xg, end_rows)                   # F = G X
            z = cuts.impedance(w, damped)
            system = np.eye(cuts.size) + z @ flex
            mu, _ = _solve(system, z @ cuts.relative(x0, end_rows))
            keep = slice(0, len(names))
            out[s] = x0[:, keep] - np.einsum("fwic,fcr->fwir", xg[:, keep], mu)
        return out

    # -- counting --------------------------------------------------------------------

    def count_and_determinant(self, omega, warn_doubtful: bool = False):
        """Mode count, sign and log|det D| below each Ω, undamped, base fixed.

        Per tree with cuts one elimination gives both the tree's Sturm count and F (its
        pivots and the unit cut loads in one pass); a count whose tree pivots are doubtful
        is re-taken at a shifted frequency, all three outputs from the same trial (as
        `mstmm.solvers._mode_kernels.sturm_sweep` does).
        """
        omega = np.asarray(omega, dtype=float)
        count = self._trees.mode_count(omega, None, warn_doubtful)
        sign, logdet = self._trees.determinant(omega)
        for plan, cuts in self._per_tree:
            pending = np.arange(len(omega))
            for attempt, shift in enumerate(_COUNT_SHIFTS):
                trial = omega[pending] * (1 + shift)
                c, sg, ld, doubtful = self._tree_with_cuts(plan, cuts, trial)
                last = attempt == len(_COUNT_SHIFTS) - 1
                if last and doubtful.any() and warn_doubtful:
                    warnings.warn(
                        "MSTMM: the mode count at "
                        f"{_hz_list(omega[pending[doubtful]])} Hz stays doubtful after "
                        f"{len(_COUNT_SHIFTS) - 1} shifted retries (a clamped subtree or "
                        "cut-tree frequency coincides with it); it is taken as computed.",
                        RuntimeWarning, stacklevel=2)
                if last:
                    doubtful[:] = False
                done = pending[~doubtful]
                count[done] += c[~doubtful]
                sign[done] *= sg[~doubtful]
                logdet[done] += ld[~doubtful]
                pending = pending[doubtful]
                if pending.size == 0:
                    break
        return count, sign, logdet

    def mode_count(self, omega, members=None, warn_doubtful=True):
        return self.count_and_determinant(omega, warn_doubtful)[0]

    def determinant(self, omega, members=None):
        """det D = det D_t · det(I + Z F) per tree with cuts."""
        return self.count_and_determinant(omega)[1:]

    def _tree_with_cuts(self, plan, cuts: _Cuts, omega):
        """Count, sign and log|det D| of one tree with its cuts, and a doubtful flag."""
        nf = len(omega)
        tree = (np.zeros(nf, dtype=int), np.zeros(nf, dtype=bool), np.ones(nf), np.zeros(nf))
        flex = np.zeros((nf, cuts.size, cuts.size))
        chunk = _chunk_size(plan, len(cuts.ends), cuts.size)
        for start in range(0, nf, chunk):
            s = slice(start, start + chunk)
            part = _count_and_flex(plan, omega[s], cuts)
            for whole, piece in zip(tree, part[:4]):
                whole[s] = piece
            flex[s] = part[4]
        sign, logdet, correction, bad, _ = _correction(cuts, omega, flex)
        return (tree[0] + correction, tree[2] * sign, tree[3] + logdet, tree[1] | bad)

    def statically_singular(self, tol: float = 1e-10) -> bool:
        """Whether the static stiffness with the cut joints is singular (a mechanism that
        only the whole model has: the cut trees' own pivots are checked by the solver).

        K = K_t + Hᵀ Δ H is singular exactly where S is (inertia additivity at Ω = 0);
        S is equilibrated by its diagonal, as `static_stiffness_is_singular` does a pivot.
        """
        for plan, cuts in self._per_tree:
            flex = _count_and_flex(plan, np.zeros(1), cuts)[4]
            s_matrix = _correction(cuts, np.zeros(1), flex)[4][0]
            diagonal = np.abs(np.diagonal(s_matrix))
            scale = 1 / np.sqrt(np.where(diagonal > 0, diagonal, 1.0))
            values = np.linalg.eigvalsh(s_matrix * scale[:, None] * scale[None, :])
            if not np.isfinite(values).all() or np.abs(values).min() < tol:
                return True
        return False


def _count_and_flex(plan, omega, cuts: _Cuts):
    """One undamped elimination of ``plan``: the Sturm count, doubtful flags, sign and
    log|det D_t| (as `count_sweep`) and F = G D_t⁻¹ Gᵀ (as `response_sweep` under the unit
    cut loads), from the same pivots, never re-rooted: next to a frequency of the cut tree
    n₋(D_t) and F jump together."""
    nf = len(omega)
    counts, doubtful = np.zeros(nf, dtype=int), np.zeros(nf, dtype=bool)
    sign, logdet = np.ones(nf), np.zeros(nf)
    count_pivots = kernel_module(plan.kernels).count_pivots
    position = {name: i for i, name in enumerate(plan.names)}
    wanted = [position[name] for name in cuts.ends]
    keep = set(plan.kept_positions(np.array(wanted)).tolist())
    gains: dict[int, np.ndarray] = {}

    def on_level(level, y, pivot, measure):
        count_pivots(np.ascontiguousarray(pivot.real), True, COUNT_PIVOT_TOL, counts,
                     doubtful, sign, logdet)
        for slot, p in enumerate(level.positions):
            if int(p) in keep:
                gains[int(p)] = y[:, slot]

    loads = np.broadcast_to(cuts.unit_loads, (nf, *cuts.unit_loads.shape))
    a, g = _eliminate(plan, omega, None, loads, False, None, keep, True, on_level)
    count_pivots(np.ascontiguousarray(a.real), False, COUNT_PIVOT_TOL, counts, doubtful, sign,
                 logdet)
    root_motion, _ = _solve(a[:, 0], g[:, 0])
    motion = {plan.root_position: root_motion}
    for p in sorted(keep, reverse=True):  # parents come after their children
        y = gains[p]
        motion[p] = y[..., 6:] + y[..., :6] @ motion[plan.parent[p]]
    ends = np.stack([motion[p] for p in wanted], axis=1).real
    return counts, doubtful, sign, logdet, cuts.relative(ends, list(range(len(wanted))))


def _correction(cuts: _Cuts, omega, flex):
    """(sign, log|det|) of I + Z F, the count correction n₊(S) − n₊(Δ), a doubtful flag
    (F not finite: the cut tree exactly singular) and S, undamped.

    Z is diagonalised block by block (V block-diagonal), so that a cut's exact zeros (a
    3-value spring's rotations, a beam's rigid motions at Ω = 0) are told by its own
    largest eigenvalue, not another cut's.
    """
    z = cuts.impedance(omega, False)
    z = 0.5 * (z + np.swapaxes(z, 1, 2))
    finite: np.ndarray = np.asarray(np.isfinite(flex).all(axis=(1, 2))
                                    & np.isfinite(z).all(axis=(1, 2)))
    flex = np.where(finite[:, None, None], 0.5 * (flex + np.swapaxes(flex, 1, 2)), 0.0)
    z = np.where(finite[:, None, None], z, 0.0)
    sign, logdet = np.linalg.slogdet(np.eye(cuts.size) + z @ flex)
    d = np.zeros((len(omega), cuts.size))
    v = np.zeros((len(omega), cuts.size, cuts.size))
    kept = np.zeros((len(omega), cuts.size), dtype=bool)
    for offset, width in cuts.blocks:
        block = slice(offset, offset + width)
        d[:, block], v[:, block, block] = np.linalg.eigh(z[:, block, block])
        scale = np.abs(d[:, block]).max(axis=1, keepdims=True)
        kept[:, block] = np.abs(d[:, block]) > _ZERO_STIFFNESS * np.where(scale > 0, scale, 1.0)
    # S = Δ⁻¹ + V_kᵀ F V_k on the kept directions; a dropped one becomes a decoupled −1,
    # which adds nothing to n₊(S).
    s_matrix = np.swapaxes(v, 1, 2) @ flex @ v
    s_matrix = np.where(kept[:, :, None] & kept[:, None, :], s_matrix, 0.0)
    idx = np.arange(cuts.size)
    s_matrix[:, idx, idx] = np.where(kept, s_matrix[:, idx, idx]
                                     + 1.0 / np.where(kept, d, 1.0), -1.0)
    positive = (np.linalg.eigvalsh(s_matrix) > 0).sum(axis=1)
    correction = positive - ((d > 0) & kept).sum(axis=1)
    return sign, logdet, correction, ~finite, s_matrix
