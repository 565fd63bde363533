"""Closed loops in the static solves of `mstmm.solvers.transient` (theory §10 at s = 0).

The cut joints (`mstmm.topology.Cut`) are added back to the tree's static
solve K_t x = f as in `mstmm.solvers.riccati.loops`: with G the relative
motion across the cuts and K_c their stiffness, K = K_t + Gᵀ K_c G, and

    x = x⁰ − X μ,   (I + K_c F) μ = K_c G x⁰,   X = K_t⁻¹ Gᵀ,   F = G X,

X from one tree solve per cut-load column with the factors already made.
Time stepping refuses loops (`refuse_stepping`): its compiled step kernel
has no cut terms yet; the FFT route of `mstmm.analyses.time.transient_fft`
takes them through the frequency-domain solver.
"""

from __future__ import annotations

import numpy as np

from ..elements import point_map
from ..errors import ModelError
from . import _transient_kernels as kernels

__all__ = ["refuse_stepping", "static_with_cuts"]


def refuse_stepping(cuts) -> None:
    """ModelError for time stepping a model with closed loops."""
    if cuts:
        names = ", ".join(name for cut in cuts for name in cut.joints)
        raise ModelError(
            f"the joints {names} close loops among bodies, which time stepping does not take "
            "yet; use method='fft' (the default 'auto' does)", "joints")


def static_with_cuts(data, spec, pinv: np.ndarray, gain: np.ndarray,
                     load: np.ndarray, x0: np.ndarray) -> np.ndarray:
    """The static solution with the cut joints of ``data.cuts`` added back.

    ``load`` and ``x0`` (the tree's solution) are (nb, 6) in processing order.
    """
    position = {name: i for i, name in enumerate(data.names)}
    nc = len(data.cuts)
    ia = [position[c.bodies[0]] for c in data.cuts]
    ib = [position[c.bodies[1]] for c in data.cuts]
    lever_a = np.array([point_map(c.element.reference - spec.bodies[c.bodies[0]].centroid)
                        for c in data.cuts])
    lever_b = np.array([point_map(c.element.reference - spec.bodies[c.bodies[1]].centroid)
                        for c in data.cuts])
    stiffness = np.zeros((6 * nc, 6 * nc))
    for k, cut in enumerate(data.cuts):
        stiffness[6 * k:6 * k + 6, 6 * k:6 * k + 6] = cut.element.stiffness

    def relative(x):  # G x, (6 nc,) or (6 nc, ncol)
        u = (np.einsum("cij,cj...->ci...", lever_b, x[ib])
             - np.einsum("cij,cj...->ci...", lever_a, x[ia]))
        return u.reshape(6 * nc, *x.shape[2:])

    columns = np.zeros((6 * nc, len(data.names), 6))
    for k in range(nc):
        for j in range(6):
            columns[6 * k + j, ib[k]] += lever_b[k].T[:, j]
            columns[6 * k + j, ia[k]] -= lever_a[k].T[:, j]
    solved = np.stack([kernels.solve(data.parent, pinv, gain, np.ascontiguousarray(c))
                       for c in columns], axis=-1)                  # X, (nb, 6, 6 nc)
    flex = relative(solved)
    mu = np.linalg.solve(np.eye(6 * nc) + stiffness @ flex, stiffness @ relative(x0))
    return x0 - np.einsum("bic,c->bi", solved, mu)
