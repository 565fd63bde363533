"""Newton–Euler reference model: global M, C, K with 6 DOF per body at its centroid.

This is the paper's independent check.  It is assembled from the individual
mounts (never from the MSTMM hinge elements), so it shares no formula with
the transfer-matrix solvers beyond the model data.

Notes
-----
Body b has DOFs x_b = [r_C; Θ].  A zero-length mount at p between bodies a
and b has relative motion δ = L_b(p) x_b − L_a(p) x_a with
L(p) = [[I, −skew(p − c)], [0, I]]; it adds Lᵀ K L to K and Lᵀ C L to C.
The base is a rigid body whose motion w is prescribed at the global origin;
its columns go to the right-hand side::

    (K − Ω² M + iΩ C) x = (K_b + iΩ C_b) w
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from ..elements.kinematics import skew
from ..model.spec import BASE, ModelSpec

__all__ = ["NewtonEulerModel"]


def _lever(point: np.ndarray, centre: np.ndarray) -> np.ndarray:
    lever = np.zeros((6, 6))
    lever[:3, :3] = lever[3:, 3:] = np.eye(3)
    lever[:3, 3:] = -skew(point - centre)
    return lever


class NewtonEulerModel:
    """Global matrices of a model, base fixed, plus the base-motion coupling.

    Attributes
    ----------
    mass, stiffness, damping : ndarray, shape (6n, 6n)
    base_stiffness, base_damping : ndarray, shape (6n, 6)
        Forcing per unit base motion (DOF order x, y, z, rx, ry, rz at the origin).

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
        self.spec = spec
        names = list(spec.bodies)
        index = {name: i for i, name in enumerate(names)}
        n = 6 * len(names)
        self.mass = np.zeros((n, n))
        for name, body in spec.bodies.items():
            s = slice(6 * index[name], 6 * index[name] + 6)
            self.mass[s, s] = body.mass_matrix
        self.stiffness = np.zeros((n, n))
        self.damping = np.zeros((n, n))
        self.base_stiffness = np.zeros((n, 6))
        self.base_damping = np.zeros((n, 6))
        for joint in spec.joints:
            for mount in joint.mounts:
                # Incidence row block: δ = B x_bodies − B_base w
                incidence = np.zeros((6, n))
                base_incidence = np.zeros((6, 6))
                for sign, name in zip((-1.0, 1.0), joint.connects):
                    if name == BASE:
                        base_incidence = -sign * _lever(mount.at, np.zeros(3))
                    else:
                        s = slice(6 * index[name], 6 * index[name] + 6)
                        incidence[:, s] = sign * _lever(mount.at, spec.bodies[name].centroid)
                for target, base_target, values in (
                        (self.stiffness, self.base_stiffness, mount.stiffness),
                        (self.damping, self.base_damping, mount.damping)):
                    target += incidence.T @ np.diag(values) @ incidence
                    base_target += incidence.T @ np.diag(values) @ base_incidence

    def base_response(self, omega: np.ndarray, damped: bool = True,
                      refine: int = 2) -> np.ndarray:
        """Centroid motion per unit base motion, shape (nf, nbodies, 6, 6).

        One batched dense solve.  The motion is split as x = x_rigid + y,
        where x_rigid follows the base rigidly and strains no mount, so
        (K + iΩC) x_rigid = (K_b + iΩC_b) w exactly and
        (K − Ω²M + iΩC) y = Ω² M x_rigid.  Solving for y instead of x keeps
        full relative precision at low frequency, where x − x_rigid is tiny.

        ``refine`` steps of iterative refinement with residuals in extended
        precision make small components accurate to their own size, not only
        to the norm of the whole solution, so the model can serve as a
        reference for element-wise tolerances.
        """
        omega = np.asarray(omega, dtype=float)
        w2 = omega[:, None, None] ** 2
        w = omega[:, None, None] if damped else 0.0
        dynamic = self.stiffness - w2 * self.mass + 1j * w * self.damping
        rhs = w2 * (self.mass @ self.rigid_motion)
        y = np.linalg.solve(dynamic, rhs)
        if refine:
            wide = dynamic.astype(np.clongdouble)
            rhs_wide = rhs.astype(np.clongdouble)
            for _ in range(refine):
                residual = rhs_wide - wide @ y.astype(np.clongdouble)
                y = (y.astype(np.clongdouble)
                     + np.linalg.solve(dynamic, residual.astype(complex))).astype(complex)
        return (self.rigid_motion + y).reshape(len(omega), -1, 6, 6)

    @property
    def rigid_motion(self) -> np.ndarray:
        """(6n, 6) centroid motion of every body when all follow the base rigidly."""
        return np.vstack([_lever(body.centroid, np.zeros(3)) for body in self.spec.bodies.values()])

    def natural_frequencies(self) -> tuple[np.ndarray, np.ndarray]:
        """Undamped natural frequencies (Hz, ascending) and M-normalised mode shapes.

        Returns
        -------
        frequencies : ndarray, shape (6n,)
        shapes : ndarray, shape (6n, nbodies, 6)
            ``shapes[k, b]`` is body b's centroid motion in mode k.
        """
        eigenvalues, vectors = scipy.linalg.eigh(self.stiffness, self.mass)
        frequencies = np.sqrt(np.clip(eigenvalues, 0, None)) / (2 * np.pi)
        return frequencies, vectors.T.reshape(len(eigenvalues), -1, 6)
