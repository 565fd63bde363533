"""Compiled Sturm sweep for natural-frequency searches (numba).

`RiccatiSolver.mode_count` and `RiccatiSolver.determinant` run the general
sweep: one Python step per tree level, complex-capable kernels, and cyclic
Jacobi eigenvalues of every pivot.  A mode search evaluates the same two
quantities at thousands of trial frequencies on real, undamped pivots, so
this module does the whole tree in one compiled call instead:

* bodies in tree order (children first), every frequency in one loop;
* each symmetric 6x6 pivot Π_c factored once, P Π Pᵀ = L D Lᵀ with
  Bunch–Kaufman 1x1/2x2 pivots (LAPACK ``dsytf2``, α = (1 + √17)/8).  The
  factorisation gives the inertia (Sylvester: the negative eigenvalues of D,
  a 2x2 block with det < 0 holding one), log|det Π_c| and the solve
  Y_Q = Π_c⁻¹ Q_c, all at once;
* the parent receives the symmetric part of T_cᵀ A_c Y_Q, the stable series
  form of the Riccati module (never Ẑ − Ẑ(Z_B + Ẑ)⁻¹Ẑ).  It is symmetric in
  exact arithmetic.  Passing on its rounding asymmetry is harmless to a
  general LU solve of the whole Π_c, but a symmetric factorisation reads one
  triangle only, and the mismatch with the other triangle used in A_c Y_Q
  then grows along a chain (measured: 1e-3 relative asymmetry and wrong
  counts after 100 stiff bodies; symmetrised, the counts equal eigh's).

Bunch–Kaufman is backward stable, ‖δΠ‖ ≲ c·eps‖Π‖ (Higham, *Accuracy and
Stability*, §11.1), like Jacobi, so the counts have the same reliability.
A count is flagged *doubtful* where a non-root pivot is nearly singular: the
scaled transmissibility max|Y_Q| exceeds `DOUBTFUL_TRANSMISSIBILITY` (it grows
like κ(Π_c) next to a clamped subtree frequency), or a pivot is exactly
singular or not finite.  `sturm_sweep` re-evaluates those at the shifted
frequencies `RiccatiSolver.mode_count` uses.

It is a little longer than 400 lines because the Bunch–Kaufman factorisation, its solve and the whole-tree sweep are compiled together (numba inlines them into one call); splitting them apart would not change that they are one kernel.
"""

from __future__ import annotations

import weakref

import numba
import numpy as np

from ..elements import inverse_point_map, point_map
from ._bk_scalar import bk_solve_unrolled
from ..errors import SolverError

__all__ = ["DOUBTFUL_TRANSMISSIBILITY", "SHIFTS", "sturm_forest", "sturm_kernel", "sturm_sweep"]

#: Scaled subtree transmissibility above which a count is re-taken at a shifted frequency.
DOUBTFUL_TRANSMISSIBILITY = 1e10
#: Relative shifts of a doubtful trial frequency (those of `RiccatiSolver.mode_count`).
SHIFTS = (3e-14, -5e-14, 8e-14)
_ALPHA = (1.0 + np.sqrt(17.0)) / 8.0


@numba.njit(cache=True, nogil=True)
def _bk_factor(m, perm, kind):
    """Bunch–Kaufman P m Pᵀ = L D Lᵀ of a symmetric 6x6 matrix, in place (full storage).

    On return ``m`` holds L below the diagonal (unit diagonal implied) and D
    on the diagonal / in the (k+1, k) entry of each 2x2 block; ``perm`` the
    row order; ``kind[k]`` is 1 (1x1 block), 2 (first of a 2x2) or 0 (second).

    Returns (negative eigenvalues, sign of det, log|det|, exactly singular).
    """
    n = 6  # a literal, for unrolling
    for i in range(n):
        perm[i] = i
    negative = 0
    sign = 1.0
    logabs = 0.0
    product = 1.0  # |det| as a product: one logarithm instead of six (5 % of the sweep)
    singular = False
    k = 0
    while k < n:
        absakk = abs(m[k, k])
        imax = k
        colmax = 0.0
        for i in range(k + 1, n):
            if abs(m[i, k]) > colmax:
                colmax = abs(m[i, k])
                imax = i
        if max(absakk, colmax) == 0.0:  # a zero column: D has a zero, go on
            kind[k] = 1
            singular = True
            sign = 0.0
            logabs = -np.inf
            k += 1
            continue
        kstep = 1
        kp = k
        if absakk < _ALPHA * colmax:
            rowmax = 0.0
            for j in range(k, n):
                if j != imax and abs(m[imax, j]) > rowmax:
                    rowmax = abs(m[imax, j])
            if absakk * rowmax >= _ALPHA * colmax * colmax:
                kp = k
            elif abs(m[imax, imax]) >= _ALPHA * rowmax:
                kp = imax
            else:
                kp = imax
                kstep = 2
        kk = k + kstep - 1
        if kp != kk:  # symmetric interchange of kk and kp (rows of L included)
            for j in range(n):
                t = m[kk, j]
                m[kk, j] = m[kp, j]
                m[kp, j] = t
            for i in range(n):
                t = m[i, kk]
                m[i, kk] = m[i, kp]
                m[i, kp] = t
            t2 = perm[kk]
            perm[kk] = perm[kp]
            perm[kp] = t2
        if kstep == 1:
            kind[k] = 1
            d = m[k, k]
            if d < 0.0:
                negative += 1
                sign = -sign
            product *= abs(d)
            for i in range(k + 1, n):
                li = m[i, k] / d
                for j in range(k + 1, n):
                    m[i, j] -= li * m[k, j]
                m[i, k] = li
        else:
            kind[k] = 2
            kind[k + 1] = 0
            a = m[k, k]
            b = m[k + 1, k]
            c = m[k + 1, k + 1]
            # det = b² (a c / b² − 1), formed without overflow (LAPACK dsytf2).
            t = (a / b) * (c / b) - 1.0
            det = t * b * b
            if det < 0.0:
                negative += 1
                sign = -sign
            elif a + c < 0.0:  # det > 0 (never chosen by the pivoting, kept for safety)
                negative += 2
            logabs += 2.0 * np.log(abs(b))  # b² may overflow; t is O(1) or less
            product *= abs(t)
            for i in range(k + 2, n):
                l0 = (c * m[i, k] - b * m[i, k + 1]) / det
                l1 = (a * m[i, k + 1] - b * m[i, k]) / det
                for j in range(k + 2, n):  # rows k, k+1 still hold the unscaled column
                    m[i, j] -= l0 * m[k, j] + l1 * m[k + 1, j]
                m[i, k] = l0
                m[i, k + 1] = l1
        k += kstep
    if product > 1e-300 and product < 1e300:
        logabs += np.log(product)
    else:  # out of range (or 0 or NaN): the sum of logarithms, block by block
        logabs = 0.0 if not singular else -np.inf
        k = 0
        while k < n and not singular:
            if kind[k] == 1:
                logabs += np.log(abs(m[k, k]))
                k += 1
            else:
                b = m[k + 1, k]
                logabs += np.log(abs((m[k, k] / b) * (m[k + 1, k + 1] / b) - 1.0))
                logabs += 2.0 * np.log(abs(b))
                k += 2
    return negative, sign, logabs, singular


@numba.njit(cache=True, nogil=True)
def _bk_solve(m, perm, kind, x, work):
    """Overwrite ``x`` (6, 6) with m⁻¹ x, m factored by `_bk_factor`.

    ``x`` and ``work`` must be 6x6: the sizes are not checked (no bounds checks).
    The sizes are literals: numba then unrolls the inner loops (measured 2x).
    """
    n = 6
    nrhs = 6
    for i in range(n):
        for j in range(nrhs):
            work[i, j] = x[perm[i], j]
    k = 0
    while k < n:  # L z = P x
        if kind[k] == 1:
            for i in range(k + 1, n):
                for j in range(nrhs):
                    work[i, j] -= m[i, k] * work[k, j]
            k += 1
        else:
            for i in range(k + 2, n):
                for j in range(nrhs):
                    work[i, j] -= m[i, k] * work[k, j] + m[i, k + 1] * work[k + 1, j]
            k += 2
    k = 0
    while k < n:  # D w = z
        if kind[k] == 1:
            inv = 1.0 / m[k, k]
            for j in range(nrhs):
                work[k, j] *= inv
            k += 1
        else:
            b = m[k + 1, k]
            ak = m[k, k] / b
            akp1 = m[k + 1, k + 1] / b
            denom = ak * akp1 - 1.0
            for j in range(nrhs):
                bk = work[k, j] / b
                bkp1 = work[k + 1, j] / b
                work[k, j] = (akp1 * bk - bkp1) / denom
                work[k + 1, j] = (ak * bkp1 - bk) / denom
            k += 2
    k = n - 1
    while k >= 0:  # Lᵀ v = w, from the last block up
        first = k - 1 if (k > 0 and kind[k] == 0) else k
        for r in range(first, k + 1):
            for j in range(nrhs):
                s = work[r, j]
                for i in range(k + 1, n):
                    s -= m[i, r] * work[i, j]
                work[r, j] = s
        k = first - 1
    for i in range(n):
        for j in range(nrhs):
            x[perm[i], j] = work[i, j]


@numba.njit(cache=True, nogil=True)
def sturm_kernel(w2, parent, constant, mass, pivot, coupling, offset, scale2, limit,
                 counts, sign, logdet, doubtful):
    """Mode count, sign and log|det D(Ω)| of an undamped forest at every Ω² in ``w2``.

    Parameters
    ----------
    w2 : ndarray, shape (nf,)
        Trial Ω², rad²/s².
    parent : ndarray of int, shape (nb,)
        Position of each body's parent, -1 for a root; children come first.
    constant, mass, pivot, coupling : ndarray, shape (nb, 6, 6)
        Base-joint stiffness and mass at the centroid, L_cᵀ K L_c and
        L_cᵀ K L_p of the hinge to the parent (zeros for roots).
    offset : ndarray, shape (nb, 3, 3)
        The block B of the point map T_c = L_c⁻¹ L_p = [[I, B], [0, I]], so
        that T_cᵀ X costs 54 multiply-adds instead of 216.
    scale2 : ndarray, shape (6, 6)
        Squared unit scale of the transmissibility measure.
    limit : float
        Doubtful above this scaled max|Y_Q| of a non-root pivot.
    counts, sign, logdet, doubtful : ndarray, shape (nf,)
        Outputs: negative pivot eigenvalues, sign and log|det D|, doubtful mask.
    """
    nf = w2.shape[0]
    nb = parent.shape[0]
    acc = np.zeros((nb, 6, 6))
    a = np.empty((6, 6))
    p = np.empty((6, 6))
    y = np.empty((6, 6))
    ay = np.empty((6, 6))
    perm = np.empty(6, np.int64)
    kind = np.empty(6, np.int64)
    limit2 = limit * limit
    for f in range(nf):
        acc[:] = 0.0
        s = w2[f]
        n_neg = 0
        sg = 1.0
        ld = 0.0
        bad = False
        for b in range(nb):
            for i in range(6):
                for j in range(6):
                    v = constant[b, i, j] - s * mass[b, i, j] + acc[b, i, j]
                    a[i, j] = v
                    p[i, j] = v + pivot[b, i, j]
            neg, sgn, logabs, singular = _bk_factor(p, perm, kind)
            if not logabs < np.inf:  # NaN or overflow upstream: every entry reaches D
                bad = True
                sg = 0.0
                ld = -np.inf
                break
            n_neg += neg
            sg *= sgn
            ld += logabs
            if parent[b] < 0:
                continue  # a singular root pivot is a mode, not a doubt
            if singular:
                bad = True
                break
            for i in range(6):
                for j in range(6):
                    y[i, j] = coupling[b, i, j]
            bk_solve_unrolled(p, perm, kind, y)
            big = 0.0
            for i in range(6):
                for j in range(6):
                    v = y[i, j] * y[i, j] * scale2[i, j]
                    if v > big:
                        big = v
            if not big <= limit2:
                bad = True
            for i in range(6):
                for j in range(6):
                    t = a[i, 0] * y[0, j]
                    for k in range(1, 6):
                        t += a[i, k] * y[k, j]
                    ay[i, j] = t
            for j in range(6):  # y is free again: it now takes T_cᵀ A_c Y_Q
                for i in range(3):
                    y[i, j] = ay[i, j]
                    y[i + 3, j] = (ay[i + 3, j] + offset[b, 0, i] * ay[0, j]
                                   + offset[b, 1, i] * ay[1, j] + offset[b, 2, i] * ay[2, j])
            # Only its symmetric part is passed on (see the module notes).
            q = parent[b]
            for i in range(6):
                for j in range(6):
                    acc[q, i, j] += 0.5 * (y[i, j] + y[j, i])
        counts[f] = n_neg
        sign[f] = sg
        logdet[f] = ld
        doubtful[f] = bad


class _Forest:
    """Frequency-independent arrays of every tree of a solver, concatenated."""

    def __init__(self, solver) -> None:
        spec = solver.spec
        names = [name for plan in solver.forest for name in plan.tree.order]
        position = {name: i for i, name in enumerate(names)}
        nb = len(names)
        self.parent = np.full(nb, -1, np.int64)
        self.constant, self.mass, self.pivot, self.coupling = (
            np.zeros((nb, 6, 6)) for _ in range(4))
        self.offset = np.zeros((nb, 3, 3))
        self.frequency_dependent = False
        for plan in solver.forest:
            tree = plan.tree
            for name in tree.order:
                i, body = position[name], spec.bodies[name]
                self.mass[i] = body.mass_matrix
                for hinge in tree.base_hinges[name]:
                    lever = point_map(hinge.reference - body.centroid)
                    self.constant[i] += lever.T @ hinge.complex_stiffness.real @ lever
                    self.frequency_dependent |= bool(hinge.frequency_dependent)
                up = tree.parent.get(name)
                if up is None:
                    continue
                hinge = tree.hinge[name]
                self.frequency_dependent |= bool(hinge.frequency_dependent)
                self.parent[i] = position[up]
                to_point = point_map(hinge.reference - body.centroid)
                parent_to_point = point_map(hinge.reference - spec.bodies[up].centroid)
                k = hinge.complex_stiffness.real
                self.pivot[i] = to_point.T @ k @ to_point
                self.coupling[i] = to_point.T @ k @ parent_to_point
                transfer = inverse_point_map(hinge.reference - body.centroid) @ parent_to_point
                if not (np.array_equal(transfer[:3, :3], np.eye(3)) and np.array_equal(
                        transfer[3:, 3:], np.eye(3)) and not transfer[3:, :3].any()):
                    raise SolverError(f"body {name}: the hinge transfer is not a point map; "
                                      "this is a bug, please report it")
                self.offset[i] = transfer[:3, 3:]
        for name in ("constant", "mass", "pivot"):
            m = getattr(self, name)
            m[:] = 0.5 * (m + np.swapaxes(m, 1, 2))
        scale = np.r_[np.ones(3), np.full(3, solver.length_scale)]
        self.scale2 = np.ascontiguousarray((scale[:, None] / scale[None, :]) ** 2)

    def evaluate(self, omega: np.ndarray):
        nf = len(omega)
        counts = np.zeros(nf, np.int64)
        sign, logdet = np.ones(nf), np.zeros(nf)
        doubtful = np.zeros(nf, dtype=bool)
        sturm_kernel(np.ascontiguousarray(omega**2), self.parent, self.constant, self.mass,
                     self.pivot, self.coupling, self.offset, self.scale2,
                     DOUBTFUL_TRANSMISSIBILITY, counts, sign, logdet, doubtful)
        return counts, sign, logdet, doubtful


_FORESTS: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def sturm_forest(solver) -> _Forest:
    """The solver's frequency-independent sweep arrays (built once, kept with the solver)."""
    forest = _FORESTS.get(solver)
    if forest is None:
        forest = _FORESTS[solver] = _Forest(solver)
    return forest


def sturm_sweep(solver, omega: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mode count, sign and log|det D(Ω)| of the undamped, base-fixed model.

    One compiled call per attempt for all trial frequencies.  Counts judged
    doubtful (a non-root pivot nearly singular, next to a clamped subtree
    frequency) are re-taken at Ω(1 + shift) for the shifts in `SHIFTS`, the
    last attempt accepted; the three outputs of such a frequency all come from
    the same shifted sweep.  Models with frequency-dependent (tabulated)
    joints use `RiccatiSolver.mode_count` and `RiccatiSolver.determinant`.

    Parameters
    ----------
    solver : RiccatiSolver
    omega : ndarray, shape (nf,)
        Trial frequencies, rad/s.

    Returns
    -------
    count, sign, logdet : ndarray, shape (nf,)
        Natural frequencies below each Ω (Wittrick–Williams), and det D(Ω) as
        ``sign * exp(logdet)``.

    Examples
    --------
    >>> import numpy as np, mstmm
    >>> model = mstmm.load(mstmm.example_path())
    >>> omega = 2 * np.pi * np.array([10.0, 100.0, 1000.0])
    >>> count, sign, logdet = sturm_sweep(model.riccati, omega)
    >>> bool(np.array_equal(count, model.riccati.mode_count(omega)))
    True
    """
    omega = np.asarray(omega, dtype=float)
    forest = sturm_forest(solver)
    if forest.frequency_dependent:
        return (solver.mode_count(omega), *solver.determinant(omega))
    count, sign, logdet, doubtful = forest.evaluate(omega)
    pending = np.flatnonzero(doubtful)
    for attempt, shift in enumerate(SHIFTS):
        if pending.size == 0:
            break
        c, s, ld, d = forest.evaluate(omega[pending] * (1 + shift))
        accept = ~d if attempt < len(SHIFTS) - 1 else np.ones(len(d), dtype=bool)
        count[pending[accept]] = c[accept]
        sign[pending[accept]] = s[accept]
        logdet[pending[accept]] = ld[accept]
        pending = pending[~accept]
    return count, sign, logdet
