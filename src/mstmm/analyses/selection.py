"""Names of excitations and responses: ``base.y``, ``platform.y``, ``platform.acc1.rz``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..elements import point_map
from ..errors import SelectionError
from ..model.spec import BASE, DOFS, ModelSpec

__all__ = ["ResponsePoint", "names_rotation", "parse_excitation", "parse_response"]


@dataclass(frozen=True)
class ResponsePoint:
    """A DOF of a point on a body.

    ``selector`` maps the body's 6-vector centroid motion to the point's DOF.
    """

    name: str
    body: str
    dof: int
    selector: np.ndarray  # (6,)

    @property
    def is_rotation(self) -> bool:
        return self.dof >= 3


def parse_excitation(name: str) -> int:
    """Index of the base DOF named ``base.DOF``."""
    parts = name.split(".")
    if len(parts) != 2 or parts[0] != BASE or parts[1] not in DOFS:
        raise SelectionError(f"unknown excitation {name!r}; the input is a base DOF: "
                             f"{', '.join(BASE + '.' + d for d in DOFS)}")
    return DOFS.index(parts[1])


def parse_response(name: str, spec: ModelSpec) -> ResponsePoint:
    """Read ``BODY.DOF`` (at the centroid) or ``BODY.POINT.DOF``."""
    parts = name.split(".")
    if len(parts) not in (2, 3):
        raise SelectionError(f"cannot read response {name!r}; write BODY.DOF or "
                             f"BODY.POINT.DOF with DOF one of {', '.join(DOFS)}")
    body_name, dof = parts[0], parts[-1]
    if body_name not in spec.bodies:
        raise SelectionError(f"unknown body {body_name!r} in response {name!r}; bodies: "
                             f"{', '.join(spec.bodies)}")
    if dof not in DOFS:
        raise SelectionError(f"unknown DOF {dof!r} in response {name!r}; use one of "
                             f"{', '.join(DOFS)}")
    body = spec.bodies[body_name]
    offset = np.zeros(3)
    if len(parts) == 3:
        if parts[1] not in body.points:
            known = ", ".join(body.points) or "none are defined"
            raise SelectionError(f"unknown point {parts[1]!r} on body {body_name!r} in "
                                 f"response {name!r}; its points: {known} "
                                 f"(define them in [bodies.{body_name}.points])")
        offset = body.points[parts[1]] - body.centroid
    index = DOFS.index(dof)
    return ResponsePoint(name, body_name, index, point_map(offset)[index])


def names_rotation(name: str) -> bool:
    """Whether the DOF that ends a response name (``BODY[.POINT].DOF``) is a rotation.

    >>> names_rotation("platform.acc1.rz"), names_rotation("platform.y")
    (True, False)
    """
    dof = name.rsplit(".", 1)[-1]
    if dof not in DOFS:
        raise SelectionError(f"cannot read the DOF of {name!r}; end it with one of "
                             f"{', '.join(DOFS)}")
    return DOFS.index(dof) >= 3
