"""Viscous damping from damping ratios: ``damping_ratio = 0.03`` on a mount or spring.

Rule (the "supported mass share")
---------------------------------
A joint between bodies A and B carries the bodies on its far side from the
base: remove every joint between A and B (parallel joints act together) and
take the side that no longer reaches the base.  Let M be the carried mass and
I_p its inertia tensor about p, the mean position of all the mounts between A
and B.  Mount i takes the share k_id / Σ_j k_jd of that load in DOF d, so its
effective mass is

    m_id = M k_id / Σ_j k_jd          (d = x, y, z)
    m_id = I_p,dd k_id / Σ_j k_jd     (d = rx, ry, rz; I_p,dd the moment about axis d)

and its damping is c_id = 2 ζ_id √(k_id m_id) = 2 ζ_id k_id √(M_d / Σ_j k_jd).

Notes
-----
With one ratio ζ on every mount, Σ_i c_id = 2 ζ √(M_d Σ_j k_jd): the joint as a
whole is ζ of critical for its carried load along (or about) d, and c ∝ k within
the group.  So a body carried by one 6-value spring at its centroid, principal
axes along x, y, z, has modal damping exactly ζ in all six modes, and a body on
an isolator group has exactly ζ in each translation mode that is uncoupled.
Rocking modes of a group of 3-value mounts are damped by the same translational
dampers: with isotropic mounts C = 2ζ√(M/Σk) K, so a mode at ω has ζ ω/ω_t
(ω_t = √(Σk/M)).  Coupled modes and modes of deeper trees get damping near,
not equal to, ζ.  An oriented mount (``axes``/``axis``) applies the rule along its
own axes: along its local axis a the load is the carried mass (or aᵀ I_p a) and
the group's stiffness aᵀ (Σ_j A_jᵀ diag(k_j) A_j) a, which for mounts along the
global axes is the rule above; so a body on one oriented 6-value spring at its
centroid still has exactly ζ in the modes along the spring's axes.
The stiffness used is ``Mount.stiffness`` (the first row
of a stiffness table).  A carried set that reaches the base by another path as
well (two joints to the base from different bodies of one tree) has no single
load share: such a joint must give ``damping`` in N*s/m instead.

The rule is split into its structure (:class:`RatioPlan`: which mounts share a
load, which bodies each group carries), found once per topology, and its
arithmetic (:meth:`RatioPlan.damping`), vectorised over a leading axis of
design points, so that a study re-derives the damping of every point in one
batch when it varies a stiffness, a mass, an inertia, a position or a ratio.
"""

from __future__ import annotations

import dataclasses
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..errors import ModelError
from .spec import BASE, Body, Joint

__all__ = ["RatioPlan", "beam_masses", "damping_from_ratio", "load_tensor"]


@dataclass(frozen=True)
class RatioPlan:
    """The structure of the conversion: groups of parallel mounts and the loads they carry.

    Attributes
    ----------
    bodies : tuple of str
        Body order of the ``mass``, ``centroid`` and ``inertia`` arrays.
    mounts : tuple of (int, int)
        (joint index, mount index) of every mount of every group, group by group.
    starts : ndarray of int
        First position in ``mounts`` of each group (a group is every mount between
        one pair of bodies, in every joint between them).
    ratio : ndarray of bool
        Whether each mount of ``mounts`` gives a damping ratio.
    parent : ndarray of int
        When every joint pair forms one tree through the base: each body's parent
        (-1 for the base), and ``order`` lists bodies from the base outwards.
    order : ndarray of int
    roots : ndarray of int
        With ``parent``: the body whose subtree each group carries.
    sets : tuple of ndarray
        Otherwise (``parent`` empty): the bodies each group carries.
    """

    bodies: tuple[str, ...]
    mounts: tuple[tuple[int, int], ...]
    starts: np.ndarray
    ratio: np.ndarray
    parent: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    order: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    roots: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    sets: tuple[np.ndarray, ...] = ()

    @classmethod
    def of(cls, bodies: Mapping[str, Body], joints: tuple[Joint, ...],
           every: bool = False, links: tuple[frozenset, ...] = ()) -> "RatioPlan | None":
        """The plan of a model, or None when no mount gives a damping ratio.

        With ``every`` the plan holds every pair of joined bodies (for the loads the
        joints carry, `carried_moments`), damping ratios or not.  ``links`` are pairs
        joined without mounts (a beam's mass to its ends, `beam_masses`): they carry load
        through, but are no group of their own.

        Raises
        ------
        ModelError
            If a joint with a damping ratio has no unique carried side.
        """
        pairs: dict[frozenset[str], list[int]] = defaultdict(list)
        for i, joint in enumerate(joints):
            pairs[frozenset(joint.connects)].append(i)
        for link in links:
            pairs.setdefault(link, [])
        wanted = [pair for pair, idx in pairs.items() if idx and (every or any(
            m.damping_ratio is not None for i in idx for m in joints[i].mounts))]
        if not wanted:
            return None
        names = tuple(bodies)
        index = {name: k for k, name in enumerate(names)}
        mounts = [(i, k) for pair in wanted for i in pairs[pair]
                  for k in range(len(joints[i].mounts))]
        sizes = [sum(len(joints[i].mounts) for i in pairs[pair]) for pair in wanted]
        starts = np.r_[0, np.cumsum(sizes)[:-1]].astype(int)
        ratio = np.array([joints[i].mounts[k].damping_ratio is not None for i, k in mounts])
        carried = _carried(pairs, wanted, index, joints)
        if isinstance(carried, tuple):
            parent, order, roots = carried
            return cls(names, tuple(mounts), starts, ratio, parent, order, roots)
        return cls(names, tuple(mounts), starts, ratio, sets=tuple(carried))

    def groups_carrying(self, body: int) -> list[int]:
        """Groups whose carried load includes body ``body`` (an index into ``bodies``)."""
        if self.sets:
            return [g for g, s in enumerate(self.sets) if body in s]
        chain = set()
        while body >= 0:
            chain.add(body)
            body = int(self.parent[body])
        return [g for g, root in enumerate(self.roots) if int(root) in chain]

    def group_of(self) -> np.ndarray:
        """The group of each mount of ``mounts``."""
        return np.repeat(np.arange(len(self.starts)), np.diff(np.r_[self.starts,
                                                                     len(self.mounts)]))

    def damping(self, mass: np.ndarray, centroid: np.ndarray, inertia: np.ndarray,
                at: np.ndarray, stiffness: np.ndarray, ratio: np.ndarray,
                axes: np.ndarray | None = None) -> np.ndarray:
        """Viscous damping of every mount of ``mounts`` at every design point (module rule).

        Parameters
        ----------
        mass : ndarray, shape (npoints, nbodies)
        centroid : ndarray, shape (npoints, nbodies, 3)
        inertia : ndarray, shape (npoints, nbodies, 3, 3)
            About the centroids.
        at, stiffness, ratio : ndarray, shape (npoints, nmounts, 3 | 6 | 6)
            Of the mounts in ``mounts`` order (``ratio`` is read where ``self.ratio``).
        axes : ndarray, shape (npoints, nmounts, 3, 3), optional
            Each mount's local axes (rows; the identity for a mount along global axes),
            when any mount is oriented: the rule is then applied along each mount's own
            axes (module notes).

        Returns
        -------
        ndarray, shape (npoints, nmounts, 6)
            2 ζ k √(load / Σ k) per mount; zero where a mount gives no ratio.
        """
        carried = self.carried_moments(mass, centroid, inertia)
        counts = np.diff(np.r_[self.starts, at.shape[1]])
        p = np.add.reduceat(at, self.starts, axis=1) / counts[None, :, None]
        total = np.add.reduceat(stiffness, self.starts, axis=1)
        group = self.group_of()
        if axes is None:
            load = _load(carried, p)
            scale = np.sqrt(np.divide(load, total, out=np.zeros_like(total), where=total > 0))
            scale = scale[:, group]
        else:
            scale = _oriented_scale(carried, p, stiffness, axes, self.starts, group)
        out = 2.0 * ratio * stiffness * scale
        return np.where(self.ratio[None, :, None], out, 0.0)

    def carried_moments(self, mass: np.ndarray, centroid: np.ndarray, inertia: np.ndarray
                        ) -> np.ndarray:
        """Σ m, Σ m c, Σ m c cᵀ and Σ J (inertia about the centroids) of each group's
        carried bodies, shape (npoints, ngroups, 22); arrays as in `damping`."""
        npoints = mass.shape[0]
        # Per body: m, m c, m c c^T, J, so that subsets add.
        moments = np.concatenate([
            mass[..., None], mass[..., None] * centroid,
            (mass[..., None, None] * centroid[..., :, None] * centroid[..., None, :]
             ).reshape(npoints, -1, 9), inertia.reshape(npoints, -1, 9)], axis=2)
        if not self.sets:  # subtree sums, from the tips inwards: O(N)
            sums = moments.copy()
            for node in self.order[::-1]:
                if self.parent[node] >= 0:
                    sums[:, self.parent[node]] += sums[:, node]
            carried = sums[:, self.roots]
        else:
            carried = np.stack([moments[:, s].sum(axis=1) for s in self.sets], axis=1)
        return carried


def beam_masses(beams: tuple) -> tuple[dict[str, Body], tuple[frozenset, ...]]:
    """Each beam as a rigid rod for the loads the joints carry: a body ``beams.NAME`` (mass
    ρAL at the midpoint; inertia ρ(Iy + Iz)L about the axis, ρAL³/12 + ρI L across it)
    linked to both of its ends.  A joint that carries a beam carries its whole mass."""
    bodies, links = {}, []
    for beam in beams:
        name = f"beams.{beam.name}"
        axes = np.asarray(beam.axes, dtype=float)
        rho, length, area = beam.density, beam.length, beam.area
        local = np.diag([rho * (beam.Iy + beam.Iz) * length,
                         rho * area * length**3 / 12 + rho * beam.Iy * length,
                         rho * area * length**3 / 12 + rho * beam.Iz * length])
        bodies[name] = Body(name, beam.mass, (np.asarray(beam.start) + beam.end) / 2,
                            axes.T @ local @ axes)
        links += [frozenset((name, end)) for end in beam.connects]
    return bodies, tuple(links)


def damping_from_ratio(bodies: Mapping[str, Body], joints: tuple[Joint, ...],
                       beams: tuple = ()) -> tuple[Joint, ...]:
    """Joints with every ``damping_ratio`` converted to viscous ``damping`` (module rule).

    Parameters
    ----------
    bodies : mapping of str to Body
    joints : tuple of Joint
        Mounts with ``damping_ratio`` set have zero ``damping`` on entry.

    Returns
    -------
    tuple of Joint
        The same joints; converted mounts carry the damping, and keep their ratios.

    Raises
    ------
    ModelError
        If a joint with a damping ratio has no unique carried side.

    Examples
    --------
    >>> from mstmm.model import parse_model
    >>> spec = parse_model({
    ...     "bodies": {"m": {"mass": 4.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
    ...     "joints": {"s": {"connects": ["base", "m"], "at": [0, 0, 0],
    ...                      "stiffness": [1e4] * 6, "damping_ratio": 0.05}}})
    >>> float(spec.joints[0].mounts[0].damping[0])  # 2 * 0.05 * sqrt(1e4 * 4)
    20.0
    """
    rods, links = beam_masses(beams)
    bodies = {**bodies, **rods}
    plan = RatioPlan.of(bodies, joints, links=links)
    if plan is None:
        return joints
    mounts = [joints[i].mounts[k] for i, k in plan.mounts]
    values = [bodies[n] for n in plan.bodies]
    damping = plan.damping(
        np.array([[b.mass for b in values]]), np.array([[b.centroid for b in values]]),
        np.array([[b.inertia for b in values]]), np.array([[m.at for m in mounts]]),
        np.array([[m.stiffness for m in mounts]]),
        np.array([[np.zeros(6) if m.damping_ratio is None else m.damping_ratio
                   for m in mounts]]),
        np.array([[m.local_map[:3, :3] for m in mounts]]) if any(
            m.oriented for m in mounts) else None)[0]
    out = [list(j.mounts) for j in joints]
    for f, (i, k) in enumerate(plan.mounts):
        if plan.ratio[f]:
            out[i][k] = dataclasses.replace(out[i][k], damping=damping[f])
    return tuple(dataclasses.replace(j, mounts=tuple(m)) if any(
        a is not b for a, b in zip(m, j.mounts)) else j for j, m in zip(joints, out))


def _oriented_scale(carried: np.ndarray, p: np.ndarray, stiffness: np.ndarray,
                    axes: np.ndarray, starts: np.ndarray, group: np.ndarray) -> np.ndarray:
    """√(load / Σ k) along each oriented mount's own axes, shape (npoints, nmounts, 6).

    Along the unit local axis a of a mount, the group's stiffness is aᵀ (Σ_j A_jᵀ
    diag(k_j) A_j) a (translations, and rotations apart) and its load is the carried
    mass, or aᵀ I_p a.  For a = e_d both reduce to the module rule."""
    scale = np.zeros(stiffness.shape)
    mass, inertia = load_tensor(carried, p)
    for part in (slice(0, 3), slice(3, 6)):
        k = stiffness[..., part]
        tensor = np.einsum("pmki,pmk,pmkj->pmij", axes, k, axes)
        total = np.add.reduceat(tensor, starts, axis=1)[:, group]
        along = np.einsum("pmik,pmkl,pmil->pmi", axes, total, axes)
        if part.start == 0:
            load = np.repeat(mass[:, group, None], 3, axis=-1)
        else:
            load = np.einsum("pmik,pmkl,pmil->pmi", axes, inertia[:, group], axes)
        scale[..., part] = np.sqrt(np.divide(load, along, out=np.zeros_like(along),
                                             where=along > 0))
    return scale


def load_tensor(moments: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Carried mass (...) and inertia tensor about p (..., 3, 3) from ``moments``."""
    m, s1 = moments[..., 0], moments[..., 1:4]
    s2 = moments[..., 4:13].reshape(*moments.shape[:-1], 3, 3)
    inertia = moments[..., 13:22].reshape(*moments.shape[:-1], 3, 3)
    sp = s1[..., :, None] * p[..., None, :]
    spread = s2 - sp - np.swapaxes(sp, -1, -2) + m[..., None, None] * (
        p[..., :, None] * p[..., None, :])  # Σ m r rᵀ
    trace = np.trace(spread, axis1=-2, axis2=-1)[..., None, None]
    return m, inertia + trace * np.eye(3) - spread


def _load(moments: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Carried mass (3 times) and moments of inertia about axes through p.

    ``moments`` (..., 22) and ``p`` (..., 3) give (..., 6)."""
    m, s1 = moments[..., 0], moments[..., 1:4]
    s2 = moments[..., 4:13].reshape(*moments.shape[:-1], 3, 3)
    inertia = moments[..., 13:22].reshape(*moments.shape[:-1], 3, 3)
    sp = s1[..., :, None] * p[..., None, :]
    spread = s2 - sp - np.swapaxes(sp, -1, -2) + m[..., None, None] * (
        p[..., :, None] * p[..., None, :])  # Σ m r r^T
    diagonal = np.diagonal(spread, axis1=-2, axis2=-1)
    about_p = np.diagonal(inertia, axis1=-2, axis2=-1) + diagonal.sum(-1)[..., None] - diagonal
    return np.concatenate([np.repeat(m[..., None], 3, axis=-1), about_p], axis=-1)


def _carried(pairs, wanted, index, joints):
    """(parent, order, roots) when the pairs form one tree through the base, else the
    carried body set of each wanted pair."""
    nodes = [BASE, *index]
    neighbours: dict[str, list[str]] = {n: [] for n in nodes}
    for pair in pairs:
        a, b = sorted(pair)
        neighbours[a].append(b)
        neighbours[b].append(a)
    # A tree through the base (one path from every body to it): subtree sums, O(N).
    parent: dict[str, str | None] = {BASE: None}
    order = [BASE]
    for node in order:
        for other in neighbours[node]:
            if other not in parent:
                parent[other] = node
                order.append(other)
    if len(pairs) == len(index) and len(order) == len(nodes):
        parents = np.array([-1 if parent[n] == BASE else index[parent[n]] for n in index])
        roots = np.array([index[next(n for n in pair if n != BASE and parent[n] in pair)]
                          for pair in wanted])
        return parents, np.array([index[n] for n in order[1:]]), roots
    return [_carried_by_search(pair, neighbours, index, joints) for pair in wanted]


def _carried_by_search(pair, neighbours, index, joints) -> np.ndarray:
    """The side of ``pair`` that loses the base when its joints are removed (O(N))."""
    sides = []
    for start in sorted(pair - {BASE}):
        seen, stack = {start}, [start]
        while stack:
            node = stack.pop()
            for other in neighbours[node]:
                if frozenset((node, other)) == pair or other in seen:
                    continue
                seen.add(other)
                stack.append(other)
        sides.append(seen)
    free = [s for s in sides if BASE not in s]
    names = sorted(j.name for j in joints if frozenset(j.connects) == pair)
    if len(free) != 1:
        what = ("also reach the base through other joints or beams" if not free else
                "do not reach the base at all")
        raise ModelError(f"damping_ratio needs the load this joint carries, but the bodies on "
                         f"both of its sides {what}, so no single mass share exists; give "
                         "damping in N*s/m (N*m*s/rad) instead", f"joints.{names[0]}")
    return np.array(sorted(index[n] for n in free[0]))
