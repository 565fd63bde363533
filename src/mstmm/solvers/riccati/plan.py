"""Frequency-independent data of one oriented tree: typed per-body steps and levels.

Everything that does not depend on frequency (mass, congruences of each
hinge's stiffness and damping, base forcing) is built once per root.  Bodies
of equal height form a level, processed in one batched call.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ...elements import IsolatorGroup, inverse_point_map, point_map
from ...model.spec import ModelSpec
from ...topology import Tree

__all__ = ["BodyStep", "Level", "Plan"]

@dataclass(frozen=True)
class BodyStep:
    """What one body contributes to the sweep (all 6x6, at its centroid)."""

    index: int                     # position of the body in the model file
    mass: np.ndarray
    base_a: np.ndarray             # Σ Lᵀ K̂ L of its joints to the base (complex)
    base_c: np.ndarray             # Σ Lᵀ C L of the same
    force_a: np.ndarray            # Σ Lᵀ K̂ L_base: wrench per unit base motion (complex)
    force_c: np.ndarray
    tabulated_base: tuple          # (hinge, lever, lever_base) of frequency-dependent ones
    parent: int | None             # position of the parent in the plan, None at the root
    hinge: IsolatorGroup | None = None
    to_point: np.ndarray | None = None   # L_c = point_map(P − C_c)
    parent_to_point: np.ndarray | None = None  # L_p = point_map(P − C_p)
    pivot_a: np.ndarray | None = None    # L_cᵀ K̂ L_c
    pivot_c: np.ndarray | None = None
    coupling_a: np.ndarray | None = None  # L_cᵀ K̂ L_p
    coupling_c: np.ndarray | None = None
    transfer: np.ndarray | None = None   # T_c = L_c⁻¹ L_p

    @classmethod
    def build(cls, name: str, tree: Tree, spec: ModelSpec, body_index: dict[str, int],
              position: dict[str, int]) -> "BodyStep":
        body = spec.bodies[name]
        base_a, base_c = np.zeros((6, 6), complex), np.zeros((6, 6))
        force_a, force_c = np.zeros((6, 6), complex), np.zeros((6, 6))
        tabulated = []
        for hinge in tree.base_hinges[name]:
            lever = point_map(hinge.reference - body.centroid)
            lever_base = point_map(hinge.reference)
            if hinge.frequency_dependent:
                tabulated.append((hinge, lever, lever_base))
                continue
            base_a += lever.T @ hinge.complex_stiffness @ lever
            base_c += lever.T @ hinge.damping @ lever
            force_a += lever.T @ hinge.complex_stiffness @ lever_base
            force_c += lever.T @ hinge.damping @ lever_base
        common = dict(index=body_index[name], mass=body.mass_matrix, base_a=base_a,
                      base_c=base_c, force_a=force_a, force_c=force_c,
                      tabulated_base=tuple(tabulated))
        parent = tree.parent.get(name)
        if parent is None:
            return cls(parent=None, **common)
        hinge = tree.hinge[name]
        to_point = point_map(hinge.reference - body.centroid)
        parent_to_point = point_map(hinge.reference - spec.bodies[parent].centroid)
        return cls(
            parent=position[parent], hinge=hinge, to_point=to_point,
            parent_to_point=parent_to_point,
            pivot_a=to_point.T @ hinge.complex_stiffness @ to_point,
            pivot_c=to_point.T @ hinge.damping @ to_point,
            coupling_a=to_point.T @ hinge.complex_stiffness @ parent_to_point,
            coupling_c=to_point.T @ hinge.damping @ parent_to_point,
            transfer=inverse_point_map(hinge.reference - body.centroid) @ parent_to_point,
            **common)


#: Frequency-independent arrays of a level; (nl, 6, 6) each, or (ndesign, nl, 6, 6) stacked.
_CONSTANTS = ("mass", "base_a", "base_c", "force_a", "force_c", "pivot_a", "pivot_c",
              "coupling_a", "coupling_c", "transfer_t")


@dataclass(frozen=True)
class Level:
    """Bodies of equal height in one oriented tree, with their stacked constants."""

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

    @classmethod
    def build(cls, positions: np.ndarray, steps: Sequence[BodyStep]) -> "Level":
        mine = [steps[p] for p in positions]
        fields = dict(
            positions=np.asarray(positions), index=np.array([s.index for s in mine]),
            mass=np.array([s.mass for s in mine]), base_a=np.array([s.base_a for s in mine]),
            base_c=np.array([s.base_c for s in mine]),
            force_a=np.array([s.force_a for s in mine]),
            force_c=np.array([s.force_c for s in mine]),
            tabulated_base=tuple((k, h, lb, l0) for k, s in enumerate(mine)
                                 for h, lb, l0 in s.tabulated_base),
            is_root=mine[0].parent is None)
        if fields["is_root"]:
            return cls(**fields)
        parents = np.array([s.parent for s in mine])
        order = np.argsort(parents, kind="stable")
        sorted_parents = parents[order]
        starts = np.flatnonzero(np.r_[True, sorted_parents[1:] != sorted_parents[:-1]])
        return cls(
            pivot_a=np.array([s.pivot_a for s in mine]),
            pivot_c=np.array([s.pivot_c for s in mine]),
            coupling_a=np.array([s.coupling_a for s in mine]),
            coupling_c=np.array([s.coupling_c for s in mine]),
            transfer_t=np.array([s.transfer.T for s in mine]),
            tabulated=tuple((k, s.hinge, s.to_point, s.parent_to_point)
                            for k, s in enumerate(mine) if s.hinge.frequency_dependent),
            order=order, starts=starts, parents=sorted_parents[starts], **fields)

    @classmethod
    def stack(cls, levels: Sequence["Level"]) -> "Level":
        """One level of several design variants: their constants on a new leading axis."""
        first = levels[0]
        return dataclasses.replace(first, **{
            name: np.stack([getattr(level, name) for level in levels])
            for name in _CONSTANTS if getattr(first, name) is not None})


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

    @classmethod
    def build(cls, tree: Tree, spec: ModelSpec, body_index: dict[str, int],
              length_scale: float) -> "Plan":
        order = list(tree.order)
        position = {name: i for i, name in enumerate(order)}
        parent = np.array([position.get(tree.parent.get(n), -1) for n in order])
        height = np.zeros(len(order), dtype=int)
        for i in range(len(order)):  # children come first
            if parent[i] >= 0:
                height[parent[i]] = max(height[parent[i]], height[i] + 1)
        steps = [BodyStep.build(name, tree, spec, body_index, position) for name in order]
        levels = [Level.build(np.flatnonzero(height == h), steps)
                  for h in range(height.max() + 1)]
        slot = np.zeros(len(order), dtype=int)
        level_of = np.zeros(len(order), dtype=int)
        for k, level in enumerate(levels):
            level_of[level.positions] = k
            slot[level.positions] = np.arange(len(level.positions))
        for k, level in enumerate(levels[:-1]):
            dest = level_of[level.parents]
            levels[k] = dataclasses.replace(level, destinations=tuple(
                (int(d), np.flatnonzero(dest == d), slot[level.parents[dest == d]])
                for d in np.unique(dest)))
        scale = np.r_[np.ones(3), np.full(3, length_scale)]
        return cls(tree, order, parent, tuple(levels), (scale[:, None] / scale[None, :]) ** 2,
                   max(len(level.positions) for level in levels))

    @classmethod
    def stack(cls, plans: Sequence["Plan"]) -> "Plan":
        """Plans of design variants with one topology, swept together."""
        return dataclasses.replace(
            plans[0], stacked=True,
            levels=tuple(Level.stack(group) for group in zip(*(p.levels for p in plans))))

    @property
    def has_tabulated(self) -> bool:
        return any(level.tabulated or level.tabulated_base for level in self.levels)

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
