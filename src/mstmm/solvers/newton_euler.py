"""Newton–Euler reference model: global M, C, K with 6 DOF per body at its centroid.

This is the paper's independent check.  It is assembled from the individual
mounts (never from the MSTMM hinge elements), so it shares no formula with
the transfer-matrix solvers beyond the model data.

Notes
-----
Body b has DOFs x_b = [r_C; Θ].  A zero-length mount at p between bodies a
and b has relative motion δ = L_b(p) x_b − L_a(p) x_a with
L(p) = [[I, −skew(p − c)], [0, I]]; it adds Lᵀ K L to K and Lᵀ C L to C.
An oriented mount's incidence rows carry its axes, R L(p) with
R = blockdiag(A, A), so that its K and C stay diagonal in its own axes.
The base is a rigid body whose motion w is prescribed at the global origin;
its columns go to the right-hand side::

    (K − Ω² M + iΩ C) x = (K_b + iΩ C_b) w
"""

from __future__ import annotations

from functools import cached_property

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg

from ..elements.kinematics import skew
from ..errors import SolverError
from ..model.beams import refuse_beams
from ..model.spec import BASE, ModelSpec

__all__ = ["NewtonEulerModel"]


def _lever(point: np.ndarray, centre: np.ndarray) -> np.ndarray:
    lever = np.zeros((6, 6))
    lever[:3, :3] = lever[3:, 3:] = np.eye(3)
    lever[:3, 3:] = -skew(point - centre)
    return lever


class NewtonEulerModel:
    """Global matrices of a model, base fixed, plus the base-motion coupling.

    Assembled sparse (so 5000-body chains fit); the dense attributes are made
    on first use for models small enough to solve densely.

    Attributes
    ----------
    mass, stiffness, damping : ndarray, shape (6n, 6n)
        Dense M, K (static, real) and C.
    base_stiffness, base_damping : ndarray, shape (6n, 6)
        Forcing per unit base motion (DOF order x, y, z, rx, ry, rz at the origin).
    sparse_mass, sparse_stiffness, sparse_damping : scipy.sparse.csc_matrix
    incidence, mount_stiffness : scipy.sparse.csr_matrix, ndarray
        B and k of K = Bᵀ diag(k) B: mount relative motions and their stiffnesses.

    Examples
    --------
    >>> import mstmm
    >>> model = mstmm.Model.from_dict({
    ...     "bodies": {"mass": {"mass": 2.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
    ...     "joints": {"spring": {"connects": ["base", "mass"], "at": [0, 0, 0],
    ...                           "stiffness": [8e4] * 6}}})
    >>> ne = NewtonEulerModel(model.spec)
    >>> ne.stiffness.shape
    (6, 6)
    """

    def __init__(self, spec: ModelSpec) -> None:
        refuse_beams(spec, "method 'newton-euler'")
        self.spec = spec
        index = {name: i for i, name in enumerate(spec.bodies)}
        n = 6 * len(index)
        self.mounts = [m for joint in spec.joints for m in joint.mounts]
        # Incidence: the relative motion of mount j is δ_j = B_j x − B_base,j w.
        rows, cols, values = [], [], []
        base = np.zeros((6 * len(self.mounts), 6))
        row = 0
        for joint in spec.joints:
            for mount in joint.mounts:
                local = mount.local_map
                for sign, name in zip((-1.0, 1.0), joint.connects):
                    if name == BASE:
                        base[row:row + 6] = -sign * local @ _lever(mount.at, np.zeros(3))
                        continue
                    block = sign * local @ _lever(mount.at, spec.bodies[name].centroid)
                    r, c = np.nonzero(block)
                    rows.append(row + r)
                    cols.append(6 * index[name] + c)
                    values.append(block[r, c])
                row += 6
        self.incidence = scipy.sparse.csr_matrix(
            (np.concatenate(values), (np.concatenate(rows), np.concatenate(cols))),
            shape=(row, n))
        self.base_incidence = base
        self.mount_stiffness = k = np.concatenate([m.stiffness for m in self.mounts])
        c = np.concatenate([m.damping for m in self.mounts])
        bt = self.incidence.T
        self.sparse_stiffness = (bt @ scipy.sparse.diags(k) @ self.incidence).tocsc()
        self.sparse_damping = (bt @ scipy.sparse.diags(c) @ self.incidence).tocsc()
        self.sparse_mass = scipy.sparse.block_diag(
            [b.mass_matrix for b in spec.bodies.values()], format="csc")
        self.base_stiffness = np.asarray(bt @ (k[:, None] * base))
        self.base_damping = np.asarray(bt @ (c[:, None] * base))
        self.frequency_dependent = any(m.frequency_dependent or np.any(m.loss_factor)
                                       for m in self.mounts)

    @cached_property
    def mass(self) -> np.ndarray:
        return self.sparse_mass.toarray()

    @cached_property
    def stiffness(self) -> np.ndarray:
        return self.sparse_stiffness.toarray()

    @cached_property
    def damping(self) -> np.ndarray:
        return self.sparse_damping.toarray()

    def mount_coefficients(self, omega: np.ndarray, damped: bool = True) -> np.ndarray:
        """(nf, 6 * nmounts) complex mount coefficients k(Ω)(1 + iη(Ω)) + iΩc, in the rows
        of `incidence` (the elastic forces are Bᵀ diag(coefficients) B x)."""
        out = np.concatenate([m.dynamic_stiffness(omega) for m in self.mounts], axis=1)
        return out if damped else out.real

    _coefficients = mount_coefficients

    def base_response(self, omega: np.ndarray, damped: bool = True,
                      refine: int = 2) -> np.ndarray:
        """Centroid motion per unit base motion, shape (nf, nbodies, 6, 6).

        One batched dense solve.  Below the modes the motion is split as
        x = x_rigid + y, where x_rigid follows the base rigidly and strains no
        mount, so (K + iΩC) x_rigid = (K_b + iΩC_b) w exactly and
        (K − Ω²M + iΩC) y = Ω² M x_rigid: solving for y keeps full relative
        precision at low frequency, where x − x_rigid is tiny.  Above them
        (Ω²‖M‖ > ‖K‖) x itself is solved for, since there x → 0 and
        x_rigid + y would cancel.

        ``refine`` steps of iterative refinement with residuals in extended
        precision make small components accurate to their own size, not only
        to the norm of the whole solution, so the model can serve as a
        reference for element-wise tolerances.
        """
        omega = np.asarray(omega, dtype=float)
        w2 = omega[:, None, None] ** 2
        w = omega[:, None, None] if damped else 0.0
        if self.frequency_dependent:
            dynamic = self.dynamic_stiffness(omega, damped) - w2 * self.mass
        else:
            dynamic = self.stiffness - w2 * self.mass + 1j * w * self.damping
        relative = self._relative(omega)[:, None, None]
        rigid = self.rigid_motion
        # Rigid motion strains no mount: (K_b + iΩC_b) w = (D + Ω²M) x_rigid.
        inertia = w2 * (self.mass @ rigid)
        rhs = np.where(relative, inertia, dynamic @ rigid + inertia)
        y = np.linalg.solve(dynamic, rhs)
        if refine:
            wide = dynamic.astype(np.clongdouble)
            rhs_wide = rhs.astype(np.clongdouble)
            for _ in range(refine):
                residual = rhs_wide - wide @ y.astype(np.clongdouble)
                y = (y.astype(np.clongdouble)
                     + np.linalg.solve(dynamic, residual.astype(complex))).astype(complex)
        x = np.where(relative, rigid + y, y)
        return x.reshape(len(omega), -1, 6, 6)

    def _relative(self, omega: np.ndarray) -> np.ndarray:
        """Where to solve for the motion relative to the rigid base motion (below the modes)."""
        ratio = scipy.sparse.linalg.norm(self.sparse_mass) / scipy.sparse.linalg.norm(
            self.sparse_stiffness)
        return omega**2 * ratio < 1.0

    def dynamic_stiffness(self, omega: np.ndarray, damped: bool = True) -> np.ndarray:
        """K(Ω)(1 + iη(Ω)) + iΩC assembled mount by mount, shape (nf, 6n, 6n)."""
        b = self.incidence.toarray()
        return np.einsum("ai,fa,aj->fij", b, self._coefficients(omega, damped), b)

    def sparse_base_response(self, omega: np.ndarray, column: int,
                             dofs: np.ndarray | None = None) -> np.ndarray:
        """Centroid DOFs per unit motion of base DOF ``column``: one sparse LU per frequency.

        Returns (nf, ndofs) for the global DOF indices ``dofs`` (default: all).
        Same relative-motion split as :meth:`base_response`.
        """
        omega = np.asarray(omega, dtype=float)
        rigid = self.rigid_motion[:, column]
        dofs = np.arange(len(rigid)) if dofs is None else np.asarray(dofs)
        out = np.empty((len(omega), len(dofs)), complex)
        relative = self._relative(omega)
        for i, w in enumerate(omega):
            if self.frequency_dependent:
                coefficients = self._coefficients(np.array([w]), True)[0]
                dynamic = self.incidence.T @ scipy.sparse.diags(coefficients) @ self.incidence
            else:
                dynamic = self.sparse_stiffness + 1j * w * self.sparse_damping
            dynamic = (dynamic - w**2 * self.sparse_mass).tocsc()
            inertia = w**2 * (self.sparse_mass @ rigid)
            rhs = inertia if relative[i] else dynamic @ rigid + inertia
            y = scipy.sparse.linalg.splu(dynamic).solve(rhs + 0j)
            out[i] = (rigid[dofs] + y[dofs]) if relative[i] else y[dofs]
        return out

    @cached_property
    def rigid_motion(self) -> np.ndarray:
        """(6n, 6) centroid motion of every body when all follow the base rigidly."""
        return np.vstack([_lever(b.centroid, np.zeros(3)) for b in self.spec.bodies.values()])

    def natural_frequencies(self) -> tuple[np.ndarray, np.ndarray]:
        """Undamped natural frequencies (Hz, ascending) and M-normalised mode shapes.

        K = Bᵀ diag(k) B is never formed: with M = Rᵀ R (Cholesky, body by
        body), the eigenvalues of (K, M) are the squared singular values of the
        factor F = diag(√k) B R⁻¹ and the shapes are R⁻¹ V.  An SVD resolves
        each σ to eps·σ_max, so λ = σ² is good to about eps·√cond(K, M)
        relative, where ``eigh(K, M)`` gives eps·cond: on a stiff 200-body
        chain (cond 1e9) the lowest modes differ by 6e-9 from eigh/eigsh, and
        this form agrees with MSTMM to 2e-12.

        Returns
        -------
        frequencies : ndarray, shape (6n,)
        shapes : ndarray, shape (6n, nbodies, 6)
            ``shapes[k, b]`` is body b's centroid motion in mode k.
        """
        if any(m.frequency_dependent for m in self.mounts):
            raise SolverError("the Newton–Euler eigenproblem needs a constant stiffness; this "
                              "model has tabulated joints: use method='mstmm', which counts "
                              "modes with K(Ω)")
        chol_inv = scipy.linalg.block_diag(*[
            scipy.linalg.solve_triangular(scipy.linalg.cholesky(b.mass_matrix), np.eye(6))
            for b in self.spec.bodies.values()])
        factor = np.sqrt(self.mount_stiffness)[:, None] * (self.incidence @ chol_inv)
        # A tree has a joint (6 rows or more) per body, so F is never wider than tall.
        _, sigma, vt = scipy.linalg.svd(factor, full_matrices=False)
        order = np.argsort(sigma, kind="stable")
        vectors = chol_inv @ vt[order].T
        return sigma[order] / (2 * np.pi), vectors.T.reshape(len(sigma), -1, 6)
