"""An independent finite-element model of spatial Euler–Bernoulli beams (tests only).

Two-node frame elements with cubic Hermite bending, linear axial and torsion shape
functions, and their consistent mass matrices (Przemieniecki, *Theory of Matrix
Structural Analysis*, ch. 5 and 11), written out here without any mstmm code.  The
condensed end stiffness and the eigenvalues converge as h² (axial, torsion) and h⁴
(bending); `extrapolated` removes both terms, leaving O(h⁶).

Local DOFs per node: u, v, w, θx, θy, θz, with θz = dv/dx and θy = −dw/dx.
"""

from __future__ import annotations

import numpy as np


def element_matrices(L, E, G, rho, A, Iy, Iz, J):
    """(K, M), 12x12 local matrices of one element."""
    k = np.zeros((12, 12))
    m = np.zeros((12, 12))
    # axial and torsion
    for (i, j), (stiff, mass) in (((0, 6), (E * A / L, rho * A * L)),
                                  ((3, 9), (G * J / L, rho * (Iy + Iz) * L))):
        k[np.ix_([i, j], [i, j])] = stiff * np.array([[1, -1], [-1, 1]])
        m[np.ix_([i, j], [i, j])] = mass / 6 * np.array([[2, 1], [1, 2]])
    kb = np.array([[12, 6 * L, -12, 6 * L], [6 * L, 4 * L**2, -6 * L, 2 * L**2],
                   [-12, -6 * L, 12, -6 * L], [6 * L, 2 * L**2, -6 * L, 4 * L**2]]) / L**3
    mb = np.array([[156, 22 * L, 54, -13 * L], [22 * L, 4 * L**2, 13 * L, -3 * L**2],
                   [54, 13 * L, 156, -22 * L], [-13 * L, -3 * L**2, -22 * L, 4 * L**2]]
                  ) * rho * A * L / 420
    for dofs, sign, inertia in (((1, 5, 7, 11), np.array([1, 1, 1, 1]), Iz),
                                ((2, 4, 8, 10), np.array([1, -1, 1, -1]), Iy)):
        s = np.outer(sign, sign)
        k[np.ix_(dofs, dofs)] = E * inertia * kb * s
        m[np.ix_(dofs, dofs)] = mb * s
    return k, m


def beam_model(start, end, axes, n, E, G, rho, A, Iy, Iz, J):
    """Global (K, M) of a beam cut into ``n`` elements: 6(n + 1) DOFs, node 0 at start."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    length = np.linalg.norm(end - start)
    ke, me = element_matrices(length / n, E, G, rho, A, Iy, Iz, J)
    t = np.kron(np.eye(4), np.asarray(axes, float))
    ke, me = t.T @ ke @ t, t.T @ me @ t
    size = 6 * (n + 1)
    K, M = np.zeros((size, size)), np.zeros((size, size))
    for e in range(n):
        sl = slice(6 * e, 6 * e + 12)
        K[sl, sl] += ke
        M[sl, sl] += me
    return K, M


def condensed(K, M, omega, ends=(0, -1)):
    """Dynamic stiffness of the end nodes (12x12) of the FE model at ``omega``."""
    size = K.shape[0]
    nodes = [e % (size // 6) for e in ends]
    outer = np.r_[6 * nodes[0]:6 * nodes[0] + 6, 6 * nodes[1]:6 * nodes[1] + 6]
    inner = np.setdiff1d(np.arange(size), outer)
    d = K - omega**2 * M
    return (d[np.ix_(outer, outer)]
            - d[np.ix_(outer, inner)] @ np.linalg.solve(d[np.ix_(inner, inner)],
                                                         d[np.ix_(inner, outer)]))


def richardson(coarse, fine, order=4):
    """Extrapolate two results at h and h/2 whose error is ∝ h^order."""
    return fine + (fine - coarse) / (2**order - 1)


def extrapolated(results):
    """Results at h, h/2, h/4 with errors c₂h² + c₄h⁴ + O(h⁶) (linear axial/torsion
    elements converge as h², cubic bending as h⁴): both terms removed."""
    h1, h2, h4 = results
    return richardson(richardson(h1, h2, 2), richardson(h2, h4, 2), 4)


def skew(r):
    return np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])


def rigid_map(offset):
    """Motion [r; θ] of a point at ``offset`` from a reference point moving rigidly."""
    out = np.eye(6)
    out[:3, 3:] = -skew(offset)
    return out


def welded_beam(start, end, axes, n, props, first, last):
    """(K, M) of a beam whose end nodes are welded to rigid bodies.

    ``first`` and ``last`` are the centroids of the bodies at ``start`` and ``end``
    (None: that end node keeps its own 6 DOFs).  DOF order: the first body's 6 (or the
    start node's), the interior nodes', the last body's 6 (or the end node's).
    """
    K, M = beam_model(start, end, axes, n, *props)
    size = 6 * (n + 1)
    t = np.eye(size)
    if first is not None:
        t[:6, :6] = rigid_map(np.asarray(start) - first)
    if last is not None:
        t[-6:, -6:] = rigid_map(np.asarray(end) - last)
    return t.T @ K @ t, t.T @ M @ t
