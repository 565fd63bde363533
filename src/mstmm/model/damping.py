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
not equal to, ζ.  The stiffness used is ``Mount.stiffness`` (the first row
of a stiffness table).  A carried set that reaches the base by another path as
well (two joints to the base from different bodies of one tree) has no single
load share: such a joint must give ``damping`` in N*s/m instead.
"""

from __future__ import annotations

import dataclasses
from collections import defaultdict
from typing import Mapping

import numpy as np

from ..errors import ModelError
from .spec import BASE, Body, Joint

__all__ = ["damping_from_ratio"]


def damping_from_ratio(bodies: Mapping[str, Body],
                       joints: tuple[Joint, ...]) -> tuple[Joint, ...]:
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
    pairs: dict[frozenset[str], list[int]] = defaultdict(list)
    for i, joint in enumerate(joints):
        pairs[frozenset(joint.connects)].append(i)
    wanted = [pair for pair, idx in pairs.items()
              if any(m.damping_ratio is not None for i in idx for m in joints[i].mounts)]
    if not wanted:
        return joints
    names = list(bodies)
    index = {name: k for k, name in enumerate(names)}
    mass = np.array([bodies[n].mass for n in names])
    centroid = np.array([bodies[n].centroid for n in names]).reshape(-1, 3)
    # Per body: m, m c, m c c^T, J, so that subsets add.
    moments = np.concatenate([mass[:, None], mass[:, None] * centroid,
                              (mass[:, None, None] * centroid[:, :, None]
                               * centroid[:, None, :]).reshape(-1, 9),
                              np.array([bodies[n].inertia for n in names]).reshape(-1, 9)],
                             axis=1)
    carried = _carried_moments(pairs, wanted, index, moments, joints)
    out = list(joints)
    for pair in wanted:
        mounts = [m for i in pairs[pair] for m in joints[i].mounts]
        p = np.mean([m.at for m in mounts], axis=0)
        load = _load(carried[pair], p)
        total = np.sum([m.stiffness for m in mounts], axis=0)
        scale = np.sqrt(np.divide(load, total, out=np.zeros(6), where=total > 0))
        for i in pairs[pair]:
            out[i] = dataclasses.replace(out[i], mounts=tuple(
                m if m.damping_ratio is None else dataclasses.replace(
                    m, damping=2.0 * m.damping_ratio * m.stiffness * scale)
                for m in out[i].mounts))
    return tuple(out)


def _load(moments: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Carried mass (3 times) and moments of inertia about axes through p: shape (6,)."""
    m, s1 = moments[0], moments[1:4]
    s2, inertia = moments[4:13].reshape(3, 3), moments[13:22].reshape(3, 3)
    spread = s2 - np.outer(s1, p) - np.outer(p, s1) + m * np.outer(p, p)  # Σ m r r^T
    about_p = inertia + np.trace(spread) * np.eye(3) - spread
    return np.concatenate([np.full(3, m), np.diag(about_p)])


def _carried_moments(pairs, wanted, index, moments, joints) -> dict:
    """Summed body moments of the carried side of each wanted pair."""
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
        sums = {n: moments[index[n]].copy() for n in index}
        for node in reversed(order[1:]):
            if parent[node] != BASE:
                sums[parent[node]] += sums[node]
        return {pair: sums[next(n for n in pair if n != BASE and parent[n] in pair)]
                for pair in wanted}
    return {pair: _carried_by_search(pair, neighbours, index, moments, joints)
            for pair in wanted}


def _carried_by_search(pair, neighbours, index, moments, joints) -> np.ndarray:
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
        what = ("also reach the base through other joints" if not free else
                "do not reach the base at all")
        raise ModelError(f"damping_ratio needs the load this joint carries, but the bodies on "
                         f"both of its sides {what}, so no single mass share exists; give "
                         "damping in N*s/m (N*m*s/rad) instead", f"joints.{names[0]}")
    return np.sum(moments[[index[n] for n in free[0]]], axis=0)
