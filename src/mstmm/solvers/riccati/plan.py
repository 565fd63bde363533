"""Frequency-independent data of one oriented tree, batched over bodies, in levels.

Everything that does not depend on frequency (mass, congruences of each
hinge's stiffness and damping, base forcing) is built once per root, for
all bodies at once.  Bodies of equal height form a level, processed in one
batched call; the per-body arrays are stored in level order, so each
level's constants are views (contiguous slices) of them, and a chain of
20,000 bodies builds its plan without a Python step per body beyond the
tree's own order.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from ...model.spec import ModelSpec
from ...topology import Tree
from .beams import BaseBeam, HingeBeam

__all__ = ["Level", "Plan", "point_maps"]


def point_maps(offsets: np.ndarray) -> np.ndarray:
    """Stacked :func:`~mstmm.elements.point_map`: (n, 3) offsets to (n, 6, 6) maps.

    ``L = [[I, -skew(offset)], [0, I]]`` for every row.

    Examples
    --------
    >>> from mstmm.elements import point_map
    >>> o = np.array([[0.1, -0.2, 0.3], [1.0, 2.0, -3.0]])
    >>> bool(np.array_equal(point_maps(o)[1], point_map(o[1])))
    True
    """
    offsets = np.asarray(offsets, dtype=float)
    out = np.zeros((len(offsets), 6, 6))
    out[:, range(6), range(6)] = 1.0
    x, y, z = offsets[:, 0], offsets[:, 1], offsets[:, 2]
    # -skew(o) = [[0, z, -y], [-z, 0, x], [y, -x, 0]]
    out[:, 0, 4], out[:, 0, 5] = z, -y
    out[:, 1, 3], out[:, 1, 5] = -z, x
    out[:, 2, 3], out[:, 2, 4] = y, -x
    return out


def _congruence(left: np.ndarray, middle: np.ndarray, right: np.ndarray) -> np.ndarray:
    """``leftᵀ @ middle @ right`` for stacks of 6x6 matrices."""
    return np.swapaxes(left, -1, -2) @ middle @ right


#: Frequency-independent arrays of a level; (nl, 6, 6) each, or (ndesign, nl, 6, 6) stacked.
_CONSTANTS = ("mass", "base_a", "base_c", "force_a", "force_c", "pivot_a", "pivot_c",
              "coupling_a", "coupling_c", "transfer_t")


@dataclass(frozen=True)
class Level:
    """Bodies of equal height in one oriented tree, with their stacked constants.

    Per body (all 6x6, at its centroid): ``mass``; ``base_a``, ``base_c`` =
    Σ Lᵀ K̂ L and Σ Lᵀ C L of its joints to the base; ``force_a``, ``force_c``
    = Σ Lᵀ K̂ L_base and Σ Lᵀ C L_base, its wrench per unit base motion; and,
    off the root, with L_c = point_map(P − C_c), L_p = point_map(P − C_p) at the
    hinge P to its parent: ``pivot_a`` = L_cᵀ K̂ L_c, ``coupling_a`` = L_cᵀ K̂ L_p
    (``_c``: the same with C), and ``transfer_t`` = (L_c⁻¹ L_p)ᵀ.
    Frequency-dependent hinges are listed in ``tabulated`` and
    ``tabulated_base`` and evaluated per frequency by the sweep.
    """

    positions: np.ndarray
    index: np.ndarray
    mass: np.ndarray
    base_a: np.ndarray
    base_c: np.ndarray
    force_a: np.ndarray
    force_c: np.ndarray
    tabulated_base: tuple          # (slot, hinge, lever, lever_base)
    is_root: bool
    pivot_a: np.ndarray | None = None
    pivot_c: np.ndarray | None = None
    coupling_a: np.ndarray | None = None
    coupling_c: np.ndarray | None = None
    transfer_t: np.ndarray | None = None
    tabulated: tuple = ()          # (slot, hinge, to_point, parent_to_point)
    order: np.ndarray | None = None    # children sorted by parent, for one reduceat
    starts: np.ndarray | None = None
    parents: np.ndarray | None = None
    #: Where each parent's summed contributions go: (level, rows of the sums, slots).
    destinations: tuple = ()
    #: Beams to the base, (slot, `BaseBeam`), and to the parent, (slot, `HingeBeam`):
    #: evaluated per frequency by the sweep (`mstmm.solvers.riccati.beams`).
    beam_base: tuple = ()
    beams: tuple = ()

    @classmethod
    def stack(cls, levels: Sequence["Level"]) -> "Level":
        """One level of several design variants: their constants on a new leading axis."""
        first = levels[0]
        stacked: dict[str, Any] = {
            name: np.stack([getattr(level, name) for level in levels])
            for name in _CONSTANTS if getattr(first, name) is not None}
        return dataclasses.replace(first, **stacked)


class _Bodies:
    """Every body's constants of one oriented tree, in tree order (root last)."""

    def __init__(self, tree: Tree, spec: ModelSpec, order: list[str], parent: np.ndarray
                 ) -> None:
        n = len(order)
        bodies = [spec.bodies[name] for name in order]
        centroid = np.array([b.centroid for b in bodies], dtype=float).reshape(n, 3)
        self.mass = np.zeros((n, 6, 6))
        self.mass[:, range(3), range(3)] = np.array([b.mass for b in bodies])[:, None]
        self.mass[:, 3:, 3:] = np.array([b.inertia for b in bodies]).reshape(n, 3, 3)
        self.base_a, self.force_a = np.zeros((n, 6, 6), complex), np.zeros((n, 6, 6), complex)
        self.base_c, self.force_c = np.zeros((n, 6, 6)), np.zeros((n, 6, 6))
        self.tabulated_base: dict[int, list] = {}
        self.beam_base: dict[int, list] = {}
        self.beams: dict[int, list] = {}
        owner_list, hinges = [], []
        for i, name in enumerate(order):
            for hinge in tree.base_hinges[name]:
                owner_list.append(i)
                hinges.append(hinge)
        if hinges:
            owners = np.array(owner_list)
            reference = np.array([h.reference for h in hinges])
            lever = point_maps(reference - centroid[owners])
            lever_base = point_maps(reference)
            tabulated = np.array([h.frequency_dependent for h in hinges])
            for k, hinge in enumerate(hinges):
                for beam in getattr(hinge, "beams", ()):
                    end = 0 if beam.spec.connects[0] == order[owners[k]] else 1
                    self.beam_base.setdefault(int(owners[k]), []).append(
                        BaseBeam(beam, end, centroid[owners[k]]))
            for k in np.flatnonzero(tabulated).tolist():
                self.tabulated_base.setdefault(int(owners[k]), []).append(
                    (hinges[k], lever[k], lever_base[k]))
            fixed = np.flatnonzero(~tabulated)
            if fixed.size:
                k_hat = np.array([hinges[k].complex_stiffness for k in fixed])
                damping = np.array([hinges[k].damping for k in fixed])
                rows = owners[fixed]
                # In model order per body, as the sums of a loop over its base hinges.
                np.add.at(self.base_a, rows, _congruence(lever[fixed], k_hat, lever[fixed]))
                np.add.at(self.base_c, rows, _congruence(lever[fixed], damping, lever[fixed]))
                np.add.at(self.force_a, rows,
                          _congruence(lever[fixed], k_hat, lever_base[fixed]))
                np.add.at(self.force_c, rows,
                          _congruence(lever[fixed], damping, lever_base[fixed]))
        # Hinges to the parents: every body but the root (the last).
        self.pivot_a = np.zeros((n, 6, 6), complex)
        self.coupling_a = np.zeros((n, 6, 6), complex)
        self.pivot_c, self.coupling_c = np.zeros((n, 6, 6)), np.zeros((n, 6, 6))
        self.transfer_t = np.zeros((n, 6, 6))
        self.tabulated: dict[int, tuple] = {}
        child = np.flatnonzero(parent >= 0)
        if child.size:
            hinges = [tree.hinge[order[i]] for i in child]
            reference = np.array([h.reference for h in hinges])
            to_point = point_maps(reference - centroid[child])
            parent_to_point = point_maps(reference - centroid[parent[child]])
            k_hat = np.array([h.complex_stiffness for h in hinges])
            damping = np.array([h.damping for h in hinges])
            self.pivot_a[child] = _congruence(to_point, k_hat, to_point)
            self.pivot_c[child] = _congruence(to_point, damping, to_point)
            self.coupling_a[child] = _congruence(to_point, k_hat, parent_to_point)
            self.coupling_c[child] = _congruence(to_point, damping, parent_to_point)
            inverse = point_maps(centroid[child] - reference)  # L_c⁻¹
            self.transfer_t[child] = np.swapaxes(inverse @ parent_to_point, -1, -2)
            for k, hinge in enumerate(hinges):
                if hinge.frequency_dependent:
                    self.tabulated[int(child[k])] = (hinge, to_point[k], parent_to_point[k])
                for beam in getattr(hinge, "beams", ()):
                    c = int(child[k])
                    end = 0 if beam.spec.connects[0] == order[c] else 1
                    self.beams.setdefault(c, []).append(
                        HingeBeam(beam, end, centroid[c], centroid[parent[c]]))


@dataclass(frozen=True)
class Plan:
    """One tree oriented from a given root: its steps, levels and scaling.

    ``stacked`` plans (design variants with one topology) carry a leading
    design axis on every level constant; a sweep then picks each frequency's
    variant with ``members``.
    """

    tree: Tree
    names: list[str]               # tree order: children first, root last
    parent: np.ndarray             # parent position, -1 at the root
    levels: tuple[Level, ...]
    scale2: np.ndarray             # (6, 6) scaling of the transmissibility measure
    max_width: int
    stacked: bool = False
    #: Which level kernels sweep this plan: ``"compiled"`` (numba) or ``"numpy"``
    #: (`mstmm.solvers.riccati.kernels`).
    kernels: str = "compiled"
    #: The level constants of all bodies in level order (each level's are views of
    #: these), with ``positions``: what a chain run reads (`._chain_run`).
    ordered: dict | None = field(default=None, compare=False, repr=False)
    #: Filled on first use by `._chain_run.chain_runs`.
    runs: dict = field(default_factory=dict, compare=False, repr=False)

    @classmethod
    def build(cls, tree: Tree, spec: ModelSpec, body_index: dict[str, int],
              length_scale: float, kernels: str = "compiled") -> "Plan":
        order = list(tree.order)
        n = len(order)
        position = {name: i for i, name in enumerate(order)}
        parent_list = [position[tree.parent[name]] if name in tree.parent else -1
                       for name in order]
        heights = [0] * n
        for i, p in enumerate(parent_list):  # children come first
            if p >= 0 and heights[p] < heights[i] + 1:
                heights[p] = heights[i] + 1
        parent, height = np.array(parent_list, dtype=int), np.array(heights, dtype=int)
        data = _Bodies(tree, spec, order, parent)
        index = np.array([body_index[name] for name in order])
        # Level order: by height, then by position (as the sweep expects within a level).
        by_level = np.argsort(height, kind="stable")
        bounds = np.searchsorted(height[by_level], np.arange(height.max() + 2))
        slot = np.empty(n, dtype=int)  # position within its level (a body's level: its height)
        slot[by_level] = np.arange(n) - bounds[height[by_level]]
        sorted_ = {name: getattr(data, name)[by_level] for name in _CONSTANTS}
        sorted_index, sorted_parent = index[by_level], parent[by_level]
        levels = []
        for h in range(len(bounds) - 1):
            lo, hi = int(bounds[h]), int(bounds[h + 1])
            positions = by_level[lo:hi]
            fields = dict(
                positions=positions, index=sorted_index[lo:hi],
                **{name: sorted_[name][lo:hi] for name in ("mass", "base_a", "base_c",
                                                           "force_a", "force_c")},
                tabulated_base=tuple((int(slot[p]), *entry) for p in positions
                                     if int(p) in data.tabulated_base
                                     for entry in data.tabulated_base[int(p)])
                if data.tabulated_base else (),
                beam_base=tuple((int(slot[p]), term) for p in positions
                                for term in data.beam_base.get(int(p), ())),
                is_root=h == len(bounds) - 2)
            if fields["is_root"]:
                levels.append(Level(**fields))
                continue
            parents = sorted_parent[lo:hi]
            if hi - lo == 1:
                order_, starts = np.zeros(1, dtype=int), np.zeros(1, dtype=int)
                unique_parents = parents
            else:
                order_ = np.argsort(parents, kind="stable")
                sorted_parents = parents[order_]
                starts = np.flatnonzero(np.r_[True, sorted_parents[1:] != sorted_parents[:-1]])
                unique_parents = sorted_parents[starts]
            dest = height[unique_parents]
            destinations: tuple[tuple[int, np.ndarray, np.ndarray], ...]
            if len(unique_parents) == 1:
                destinations = ((int(dest[0]), np.zeros(1, dtype=int), slot[unique_parents]),)
            else:
                destinations = tuple((int(d), np.flatnonzero(dest == d),
                                      slot[unique_parents[dest == d]]) for d in np.unique(dest))
            levels.append(Level(
                **{name: sorted_[name][lo:hi] for name in ("pivot_a", "pivot_c", "coupling_a",
                                                           "coupling_c", "transfer_t")},
                tabulated=tuple((int(slot[p]), *data.tabulated[int(p)]) for p in positions
                                if int(p) in data.tabulated) if data.tabulated else (),
                beams=tuple((int(slot[p]), term) for p in positions
                            for term in data.beams.get(int(p), ())),
                order=order_, starts=starts, parents=unique_parents,
                destinations=destinations, **fields))
        scale = np.r_[np.ones(3), np.full(3, length_scale)]
        return cls(tree, order, parent, tuple(levels), (scale[:, None] / scale[None, :]) ** 2,
                   int(np.max(np.diff(bounds))), kernels=kernels,
                   ordered={**sorted_, "positions": by_level})

    @classmethod
    def stack(cls, plans: Sequence["Plan"]) -> "Plan":
        """Plans of design variants with one topology, swept together."""
        return dataclasses.replace(
            plans[0], stacked=True, ordered=None, runs={},
            levels=tuple(Level.stack(group) for group in zip(*(p.levels for p in plans))))

    @property
    def has_tabulated(self) -> bool:
        return any(level.tabulated or level.tabulated_base for level in self.levels)

    @property
    def has_beams(self) -> bool:
        return any(level.beams or level.beam_base for level in self.levels)

    @property
    def root_position(self) -> int:
        return len(self.names) - 1

    def kept_positions(self, wanted: np.ndarray) -> np.ndarray:
        """Positions on the paths from the root to ``wanted`` (root excluded)."""
        keep = set()
        for p in wanted:
            while self.parent[p] >= 0 and p not in keep:
                keep.add(int(p))
                p = self.parent[p]
        return np.array(sorted(keep), dtype=int)

    def subtree(self, position: int) -> list[str]:
        """Names of the body at ``position`` and everything tip-side of it."""
        out, stack = [], [self.names[position]]
        while stack:
            b = stack.pop()
            out.append(b)
            stack.extend(self.tree.children[b])
        return out
