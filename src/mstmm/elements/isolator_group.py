"""Elastic joints: a group of point isolators and its special case, one spring-damper."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..model.spec import Mount
from .base import Element
from .kinematics import skew

__all__ = ["IsolatorGroup", "SpringDamper", "static_stiffness_is_singular"]


class IsolatorGroup(Element):
    """Massless zero-length point isolators between two bodies (the paper's equivalent hinge).

    Parameters
    ----------
    mounts : sequence of Mount
        Each with a position, diagonal stiffness and damping (6 values).
    reference : array_like, shape (3,)
        Point P at which the equivalent stiffness is expressed; input and
        output ends of the element coincide there.

    Notes
    -----
    Mount i at offset ρ_i = at_i − P sees the relative motion
    δ_i = R_i L(ρ_i) (u_out − u_in) in its own axes, with ``L = point_map`` and
    R_i = blockdiag(A_i, A_i) (:attr:`Mount.local_map`, the identity for a mount
    along global axes).  Its wrench reduced to P is (R_i L(ρ_i))ᵀ K̂_i δ_i, so the
    equivalent dynamic stiffness is

        K_eq(Ω) = Σ_i (R_i L(ρ_i))ᵀ (K_i + iΩ C_i) (R_i L(ρ_i))

    with K_i, C_i diagonal in the mount's axes.

    in the DOF order (x, y, z, rx, ry, rz) → (force, moment).  With
    F = K_eq⁻¹ the transfer matrix is identity except for the blocks
    [r; Θ] rows × [m, q] columns = −[[F_rΘ, F_rr], [F_ΘΘ, F_Θr]].

    Examples
    --------
    >>> import numpy as np
    >>> from mstmm.model import Mount
    >>> k = np.array([1e5, 1e5, 2e5, 0, 0, 0])
    >>> mounts = [Mount(at=p, stiffness=k, damping=0 * k)
    ...           for p in ([.1, 0, 0], [-.1, 0, 0], [0, .1, 0], [0, -.1, 0])]
    >>> group = IsolatorGroup(mounts, reference=[0, 0, 0])
    >>> float(group.stiffness[2, 2])   # four vertical springs in parallel
    800000.0
    """

    def __init__(self, mounts: Sequence[Mount], reference: np.ndarray) -> None:
        self.mounts = tuple(mounts)
        self.reference = np.asarray(reference, dtype=float)
        offsets = np.array([m.at for m in self.mounts]) - self.reference
        levers = np.zeros((len(self.mounts), 6, 6))
        levers[:, range(6), range(6)] = 1.0
        levers[:, :3, 3:] = -skew(offsets)  # point_map of every mount at once
        # Into each mount's own axes, so its coefficients stay diagonal.
        self._levers = np.array([m.local_map for m in self.mounts]) @ levers
        k = np.array([m.stiffness for m in self.mounts])
        c = np.array([m.damping for m in self.mounts])
        eta_k = k * np.array([m.loss_factor for m in self.mounts])
        stiffness, damping, loss = self._reduce(np.stack([k, c, eta_k]))
        #: Static (reference) stiffness, real, for checks and Newton–Euler modes.
        self.stiffness = stiffness
        #: Viscous damping matrix.
        self.damping = damping
        #: Frequency-independent complex stiffness K (1 + iη), used when no mount is tabulated.
        self.complex_stiffness = stiffness + 1j * loss
        self.frequency_dependent = any(m.frequency_dependent for m in self.mounts)

    def _reduce(self, coefficients: np.ndarray) -> np.ndarray:
        """Σ_m L_mᵀ diag(c_m) L_m for coefficients (..., nmounts, 6)."""
        return np.einsum("mai,...ma,maj->...ij", self._levers, coefficients, self._levers)

    def impedance(self, omega: np.ndarray) -> np.ndarray:
        """Equivalent dynamic stiffness at the reference point, shape (nf, 6, 6).

        K(1 + iη) + iΩC, with tabulated mounts evaluated at each frequency.
        """
        omega = np.asarray(omega, dtype=float)
        if self.frequency_dependent:
            return self._reduce(np.stack([m.dynamic_stiffness(omega) for m in self.mounts],
                                         axis=1))
        return self.complex_stiffness + 1j * omega[:, None, None] * self.damping

    def transfer_matrix(self, omega: np.ndarray) -> np.ndarray:
        flexibility = np.linalg.inv(self.impedance(omega))
        f_rr, f_rt = flexibility[:, :3, :3], flexibility[:, :3, 3:]
        f_tr, f_tt = flexibility[:, 3:, :3], flexibility[:, 3:, 3:]
        u = np.broadcast_to(np.eye(12, dtype=complex), (len(omega), 12, 12)).copy()
        u[:, 0:3, 6:9], u[:, 0:3, 9:12] = -f_rt, -f_rr
        u[:, 3:6, 6:9], u[:, 3:6, 9:12] = -f_tt, -f_tr
        return u


class SpringDamper(IsolatorGroup):
    """A single zero-length spatial spring-damper (one mount with 6 coefficients).

    Its transfer matrix is identity except for the displacement-row ×
    force-column block −K̂t⁻¹ and the rotation-row × moment-column block −K̂r⁻¹.
    """

    def __init__(self, mount: Mount) -> None:
        super().__init__([mount], reference=mount.at)


def static_stiffness_is_singular(stiffness: np.ndarray, tol: float = 1e-10) -> np.ndarray:
    """True where a static 6x6 stiffness (..., 6, 6) leaves a direction unrestrained.

    The matrix is equilibrated by its diagonal first, so the test does not
    depend on units or on the size of the mount pattern.
    """
    stiffness = np.asarray(stiffness).real
    diag = np.diagonal(stiffness, axis1=-2, axis2=-1)
    safe = np.where(diag > 0, diag, 1.0)
    scale = 1 / np.sqrt(safe)
    equilibrated = stiffness * scale[..., :, None] * scale[..., None, :]
    return (np.linalg.eigvalsh(equilibrated)[..., 0] < tol) | np.any(diag <= 0, axis=-1)
