"""Rigid body element with one output end and any number of input ends."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..errors import ModelError
from ..model.spec import Body
from .base import Element
from .kinematics import skew

__all__ = ["RigidBody"]


class RigidBody(Element):
    """A rigid body with input ends I1..In and one output end O.

    Parameters
    ----------
    body : Body
    inputs : sequence of array_like, shape (3,)
        Global positions of the input ends; the first is the main input.
    output : array_like, shape (3,)
        Global position of the output end.

    Notes
    -----
    With r_IO = O − I1, r_IC = C − I1, r_CO = O − C (``~`` = skew)::

        U_B = [[ I,          -r~IO,                   0,  0    ],
               [ 0,           I,                      0,  0    ],
               [ -mΩ² r~CO,   Ω²(J_C + m r~CO r~IC),  I, -r~IO ],
               [  mΩ² I,     -mΩ² r~IC,               0,  I    ]]

    from r_O = r_I − r~IO Θ, Θ_O = Θ_I, −mΩ² r_C = q_I − q_O and Euler's
    equation about C.  An auxiliary input k only carries its wrench:
    U_k is zero except [[I, −r~IkO], [0, I]] acting on (m, q).  Each
    auxiliary input adds 6 geometric equations G_k z_I1 − [I 0] z_Ik = 0 with
    G_k = [[I, −r~(I1→Ik), 0, 0], [0, I, 0, 0]].
    """

    def __init__(self, body: Body, inputs: Sequence[np.ndarray], output: np.ndarray) -> None:
        if not inputs:
            raise ModelError("a rigid body element needs at least one input end")
        self.body = body
        self.inputs = [np.asarray(p, dtype=float) for p in inputs]
        self.output = np.asarray(output, dtype=float)

    def transfer_matrix(self, omega: np.ndarray) -> np.ndarray:
        omega = np.asarray(omega, dtype=float)
        w2 = (omega**2)[:, None, None]
        m, inertia = self.body.mass, self.body.inertia
        main = self.inputs[0]
        r_io = skew(self.output - main)
        r_ic = skew(self.body.centroid - main)
        r_co = skew(self.output - self.body.centroid)
        u = np.zeros((len(omega), 12, 12), dtype=complex)
        eye = np.eye(3)
        u[:, 0:3, 0:3] = eye
        u[:, 0:3, 3:6] = -r_io
        u[:, 3:6, 3:6] = eye
        u[:, 6:9, 0:3] = -m * w2 * r_co
        u[:, 6:9, 3:6] = w2 * (inertia + m * r_co @ r_ic)
        u[:, 6:9, 6:9] = eye
        u[:, 6:9, 9:12] = -r_io
        u[:, 9:12, 0:3] = m * w2 * eye
        u[:, 9:12, 3:6] = -m * w2 * r_ic
        u[:, 9:12, 9:12] = eye
        return u

    def auxiliary_transfer_matrix(self, k: int) -> np.ndarray:
        """Frequency-independent 12x12 matrix U_k of auxiliary input ``k`` (k >= 1)."""
        u = np.zeros((12, 12))
        u[6:9, 6:9] = np.eye(3)
        u[6:9, 9:12] = -skew(self.output - self.inputs[k])
        u[9:12, 9:12] = np.eye(3)
        return u

    def geometric_matrix(self, k: int) -> np.ndarray:
        """6x12 matrix G_k relating the main input's state to auxiliary input ``k``'s motion."""
        g = np.zeros((6, 12))
        g[0:3, 0:3] = np.eye(3)
        g[0:3, 3:6] = -skew(self.inputs[k] - self.inputs[0])
        g[3:6, 3:6] = np.eye(3)
        return g
