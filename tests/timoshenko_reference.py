"""Independent references for one Timoshenko bending plane (tests only).

The plane's state y = (w, ψ, M, Q) obeys y′ = A(z) y (docs/theory/beams.md); here the
transfer matrix exp(A L) is taken in mpmath at 60+ digits, where its growth e^{√p L}
costs nothing, and everything else follows from it without the bounded solutions, the
series or the segment counts of `mstmm.elements.timoshenko`.  A second reference is a
finite-element model: two-node elements, linear w and ψ, one-point (reduced) shear
integration, consistent mass (Hughes, *The Finite Element Method*, §5.5), extrapolated.
"""

from __future__ import annotations

import mpmath as mp
import numpy as np
import scipy.sparse
import scipy.sparse.linalg


def _transfer(EI, kGA, rhoA, rhoI, L, z):
    A = mp.matrix([[0, 1, 0, 1 / mp.mpmathify(kGA)], [0, 0, 1 / mp.mpmathify(EI), 0],
                   [0, -rhoI * z, 0, -1], [-rhoA * z, 0, 0, 0]])
    return mp.expm(A * L)


def _condensed(phi):
    """D from the transfer matrix, d = (w, ψ), f = (M, Q); loads (force, moment) per end."""
    dd, df, fd, ff = phi[0:2, 0:2], phi[0:2, 2:4], phi[2:4, 0:2], phi[2:4, 2:4]
    inv = df ** -1
    swap = mp.matrix([[0, 1], [1, 0]])
    d = mp.matrix(4, 4)
    for block, r, c in ((swap * inv * dd, 0, 0), (-swap * inv, 0, 2),
                        (swap * (fd - ff * inv * dd), 2, 0), (swap * ff * inv, 2, 2)):
        for i in range(2):
            for j in range(2):
                d[r + i, c + j] = block[i, j]
    return d


def dynamic_stiffness(EI, kGA, rhoA, rhoI, L, z, dps=60, minus_static=False):
    """D (4x4, DOFs w₁, ψ₁, w₂, ψ₂; loads applied to the beam) at z = Ω² (real or complex;
    complex moduli: pass complex EI and kGA)."""
    with mp.workdps(dps):
        d = _condensed(_transfer(EI, kGA, rhoA, rhoI, L, mp.mpmathify(z)))
        if minus_static:
            d = d - dynamic_stiffness_static(EI, kGA, L)
        return np.array(d.tolist(), dtype=complex)


def dynamic_stiffness_static(EI, kGA, L):
    """K(0) from the transfer matrix at z = 0 (a polynomial)."""
    return _condensed(_transfer(EI, kGA, 0, 0, L, 0))


def clamped_determinant(EI, kGA, rhoA, rhoI, L, z, dps=60):
    """Δ(z) = det Φ_df(L): zero at the clamped–clamped eigenvalues."""
    with mp.workdps(dps):
        return mp.det(_transfer(EI, kGA, rhoA, rhoI, L, mp.mpf(z))[0:2, 2:4])


def cantilever_determinant(EI, kGA, rhoA, rhoI, L, z, tip_mass=0.0, dps=60):
    """Clamped at 0 (w = ψ = 0), at L free or carrying a point mass m: M(L) = 0,
    Q(L) = m z w(L).  Zero at the cantilever's eigenvalues z = Ω²."""
    with mp.workdps(dps):
        z = mp.mpf(z)
        phi = _transfer(EI, kGA, rhoA, rhoI, L, z)
        # unknowns f(0) = (M₀, Q₀): columns 2, 3 of Φ
        rows = [[phi[2, c] for c in (2, 3)],
                [phi[3, c] - tip_mass * z * phi[0, c] for c in (2, 3)]]
        return mp.det(mp.matrix(rows))


def cantilever_roots(EI, kGA, rhoA, rhoI, L, z_max, tip_mass=0.0, grid=4000):
    """The cantilever's eigenvalues z below z_max, each to 40 digits."""
    zs = np.linspace(np.sqrt(z_max) / grid / 10, np.sqrt(z_max), grid) ** 2   # even in Ω
    values = [cantilever_determinant(EI, kGA, rhoA, rhoI, L, z, tip_mass) for z in zs]
    roots = []
    for a, b, fa, fb in zip(zs[:-1], zs[1:], values[:-1], values[1:]):
        if mp.sign(fa) != mp.sign(fb):
            with mp.workdps(60):
                root = mp.findroot(lambda t: cantilever_determinant(
                    EI, kGA, rhoA, rhoI, L, t, tip_mass), (mp.mpf(a), mp.mpf(b)),
                    solver="anderson")
            roots.append(float(root))
    return np.array(roots)


def fe_matrices(EI, kGA, rhoA, rhoI, L, n):
    """(K, M) of n linear elements, DOFs (w, ψ) per node, node 0 at x = 0."""
    h = L / n
    k = np.zeros((2 * n + 2, 2 * n + 2))
    m = np.zeros_like(k)
    b_shear = np.array([-1 / h, -0.5, 1 / h, -0.5])     # w′ − ψ at the midpoint
    b_bend = np.array([0, -1 / h, 0, 1 / h])            # ψ′
    ke = kGA * h * np.outer(b_shear, b_shear) + EI * h * np.outer(b_bend, b_bend)
    me = np.zeros((4, 4))
    me[np.ix_([0, 2], [0, 2])] = rhoA * h / 6 * np.array([[2, 1], [1, 2]])
    me[np.ix_([1, 3], [1, 3])] = rhoI * h / 6 * np.array([[2, 1], [1, 2]])
    for e in range(n):
        idx = slice(2 * e, 2 * e + 4)
        k[idx, idx] += ke
        m[idx, idx] += me
    return k, m


def fe_cantilever_eigenvalues(EI, kGA, rhoA, rhoI, L, modes, tip_mass=0.0,
                              meshes=(256, 512, 1024, 2048)):
    """The first ``modes`` eigenvalues z, Richardson-extrapolated over the meshes in h², h⁴
    and h⁶ (linear elements converge as h²), and the last two estimates' difference."""
    results = []
    for n in meshes:
        k, m = fe_matrices(EI, kGA, rhoA, rhoI, L, n)
        m[-2, -2] += tip_mass
        free = slice(2, None)                            # clamp w, ψ at x = 0
        z = scipy.sparse.linalg.eigsh(scipy.sparse.csc_matrix(k[free, free]), k=modes,
                                      M=scipy.sparse.csc_matrix(m[free, free]), sigma=0,
                                      which="LM", tol=1e-15, return_eigenvectors=False)
        results.append(np.sort(z))
    table = [np.array(results)]
    for order in (2, 4, 6)[:len(meshes) - 1]:
        prev = table[-1]
        table.append((2**order * prev[1:] - prev[:-1]) / (2**order - 1))
    return table[-1][-1], np.abs(table[-1][-1] - table[-2][-1])
