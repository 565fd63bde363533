"""Closed loops in the time stepping and static solves of `mstmm.solvers.transient`.

The cut joints (`mstmm.topology.Cut`) are added back to the tree's solves
with the effective stiffness E = E_t + Gᵀ Z_e G (theory §10): G the relative
motion across the cuts, Z_e = K_c + s1 C_c the cut joints' share of the
Newmark effective stiffness s0 M + s1 C + K (s = 0 for static solves), and

    E⁻¹ r = y − X (I + Z_e F)⁻¹ Z_e G y,   y = E_t⁻¹ r,  X = E_t⁻¹ Gᵀ,  F = G X,

X from one tree solve per cut-load column with the tree's factors, so the
small Schur complement I + Z_e F is formed and factored once per step size.
Each step then adds the cut joints' wrenches to the right-hand side and the
correction to the tree solve (`._loops_kernels.step_chunk_cuts`): O(N · cuts).
"""

from __future__ import annotations

import numpy as np

from ..elements import point_map
from . import _transient_kernels as kernels

__all__ = ["CutArrays", "cut_step_chunk", "static_with_cuts"]

class CutArrays:
    """The cuts of a `TreeData` in processing order: ends, levers, K_c and C_c."""

    def __init__(self, data, spec) -> None:
        position = {name: i for i, name in enumerate(data.names)}
        cuts = data.cuts
        self.size = 6 * len(cuts)
        self.a = np.array([position[c.bodies[0]] for c in cuts], dtype=np.int64)
        self.b = np.array([position[c.bodies[1]] for c in cuts], dtype=np.int64)
        self.lever_a = np.array([point_map(c.element.reference
                                           - spec.bodies[c.bodies[0]].centroid) for c in cuts])
        self.lever_b = np.array([point_map(c.element.reference
                                           - spec.bodies[c.bodies[1]].centroid) for c in cuts])
        # scale −1: the restraint added to a hinge on a loop's path, taken back (topology)
        self.stiffness = np.array([c.scale * c.element.stiffness for c in cuts])
        self.damping = np.array([c.scale * c.element.damping for c in cuts])
        self.nb = len(data.names)

    def relative(self, x: np.ndarray) -> np.ndarray:
        """G x: (6 ncuts, ...) from processing-order motions (nb, 6, ...)."""
        u = (np.einsum("cij,cj...->ci...", self.lever_b, x[self.b])
             - np.einsum("cij,cj...->ci...", self.lever_a, x[self.a]))
        return u.reshape(self.size, *x.shape[2:])

    def block(self, s1: float) -> np.ndarray:
        """Block-diagonal Z_e = K_c + s1 C_c, (6 ncuts, 6 ncuts)."""
        z = np.zeros((self.size, self.size))
        for k in range(len(self.a)):
            z[6 * k:6 * k + 6, 6 * k:6 * k + 6] = self.stiffness[k] + s1 * self.damping[k]
        return z

    def correction(self, parent, pinv, gain, s1: float) -> np.ndarray:
        """P = X (I + Z_e F)⁻¹ Z_e, (nb, 6, 6 ncuts), with the tree's factors."""
        columns = np.zeros((self.size, self.nb, 6))
        for k in range(len(self.a)):
            for j in range(6):
                columns[6 * k + j, self.b[k]] += self.lever_b[k].T[:, j]
                columns[6 * k + j, self.a[k]] -= self.lever_a[k].T[:, j]
        solved = np.stack([kernels.solve(parent, pinv, gain, np.ascontiguousarray(c))
                           for c in columns], axis=-1)              # X, (nb, 6, 6 ncuts)
        z = self.block(s1)
        schur = np.eye(self.size) + z @ self.relative(solved)
        return np.ascontiguousarray(solved @ np.linalg.solve(schur, z))

def static_with_cuts(data, spec, pinv: np.ndarray, gain: np.ndarray,
                     load: np.ndarray, x0: np.ndarray) -> np.ndarray:
    """The static solution with the cut joints of ``data.cuts`` added back.

    ``load`` and ``x0`` (the tree's solution of it) are (nb, 6) in processing order.
    """
    cuts = CutArrays(data, spec)
    return x0 - cuts.correction(data.parent, pinv, gain, 0.0) @ cuts.relative(x0)

def cut_step_chunk(data, spec, pinv: np.ndarray, gain: np.ndarray, s1: float):
    """`step_chunk` with the cut joints of ``data.cuts`` (same signature)."""
    from ._loops_kernels import step_chunk_cuts   # compiled on first use only
    cuts = CutArrays(data, spec)
    p = cuts.correction(data.parent, pinv, gain, s1)

    def step(n0, h, parent, pinv_, gain_, force_map, rigid_map, c_diag, c_coupling, k_diag,
             k_coupling, *rest):
        return step_chunk_cuts(n0, h, parent, pinv_, gain_, force_map, rigid_map, c_diag,
                               c_coupling, k_diag, k_coupling, cuts.a, cuts.b, cuts.lever_a,
                               cuts.lever_b, cuts.stiffness, cuts.damping, p, *rest)
    return step
