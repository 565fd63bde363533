"""The element on a tree edge that holds beams (with or without joints in parallel)."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from .beam import BeamElement
from .isolator_group import IsolatorGroup

__all__ = ["BeamHinge"]


class BeamHinge:
    """Beams welded between two bodies (or a body and the base), in parallel with the
    joints' isolator group ``group`` (None if there is none).

    It offers the attributes of an `IsolatorGroup` that the Riccati plan reads (the
    joints' part: zero without joints) and the ``beams``, which the plan adds per
    frequency (`mstmm.solvers.riccati.beams`).
    """

    def __init__(self, group: IsolatorGroup | None, beams: Sequence[BeamElement]) -> None:
        self.group = group
        self.beams = tuple(beams)
        zero = np.zeros((6, 6))
        self.reference = (group.reference if group is not None
                          else np.asarray(self.beams[0].spec.start, dtype=float))
        self.mounts = group.mounts if group is not None else ()
        self.stiffness = group.stiffness if group is not None else zero
        self.damping = group.damping if group is not None else zero
        self.complex_stiffness = (group.complex_stiffness if group is not None
                                  else zero.astype(complex))
        self.frequency_dependent = group.frequency_dependent if group is not None else False

    def transfer_matrix(self, omega: np.ndarray) -> np.ndarray:
        """Not defined: the plain products refuse beams (`mstmm.model.beams.refuse_beams`)."""
        raise NotImplementedError("beams have no 12x12 transfer matrix in the plain products")

    def impedance(self, omega: np.ndarray) -> np.ndarray:
        """The joints' dynamic stiffness (nf, 6, 6) at ``reference`` (zero without joints)."""
        if self.group is not None:
            return self.group.impedance(omega)
        return np.zeros((len(np.atleast_1d(omega)), 6, 6), complex)
