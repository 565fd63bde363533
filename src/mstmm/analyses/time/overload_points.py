"""Static displacements at named points under a sustained acceleration (`static_overload`).

``BODY[.POINT].DOF`` is the body's rigid motion at the point; ``beams.NAME[xi].DOF`` the
exact static deflection inside a beam: the cubic between its end motions
(`BeamElement.interior_map` at Ω = 0) plus the particular solution of its distributed
inertial load (:func:`mstmm.analyses.beam_loads.interior_particular`).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ...errors import SelectionError
from ...model.spec import BASE, ModelSpec
from ..beam_loads import interior_particular
from ..beam_points import BeamPoint
from ..selection import ResponsePoint, parse_response

__all__ = ["point_deflections"]


def point_deflections(spec: ModelSpec, names: Sequence[str], displacement: np.ndarray,
                      acceleration: np.ndarray) -> np.ndarray:
    """(len(names),) static displacement (m, rad) relative to the base of each point.

    ``displacement`` (nbodies, 6) holds the centroid displacements in file order,
    ``acceleration`` (6,) the base acceleration at the origin.
    """
    index = {name: i for i, name in enumerate(spec.bodies)}
    zero = np.zeros(1)
    out = np.zeros(len(names))
    for k, name in enumerate(names):
        point = parse_response(name, spec)
        if isinstance(point, BeamPoint):
            ends = np.zeros(12)
            for i, side in enumerate(point.sides):
                if side != BASE:
                    ends[6 * i:6 * i + 6] = point.levers[i] @ displacement[index[side]]
            field = point.element.interior_map(point.xi, zero, damped=False)[0]
            local = interior_particular(point.element, point.xi, zero, damped=False)[0]
            out[k] = (field @ ends + local @ acceleration)[point.dof].real
        elif isinstance(point, ResponsePoint):
            out[k] = point.selector @ displacement[index[point.body]]
        else:
            raise SelectionError(f"{name}: a mount's static deflection is in the mount "
                                 "table; ask BODY.DOF or beams.NAME[xi].DOF here")
    return out
