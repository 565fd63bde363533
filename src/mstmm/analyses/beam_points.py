"""Responses at interior points of a beam: ``beams.NAME[ξ].DOF``.

ξ is the fraction of the beam's length from its ``from`` end (0 ≤ ξ ≤ 1; ``[0]`` and
``[1]`` are the ends); DOF one of x, y, z, rx, ry, rz in global axes.  The motion there
follows from the motions of the two ends (the welded bodies', or the base's) by the
beam's exact field solution (`mstmm.elements.beam.BeamElement.interior_map`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import NoReturn, Sequence

import numpy as np

from ..elements import point_map
from ..elements.beam import BeamElement
from ..errors import SelectionError
from ..model.spec import BASE, DOFS, ModelSpec

__all__ = ["BeamPoint", "beam_motion", "parse_beam_response"]

_BEAM = re.compile(r"^beams\.([^.\[\]]+)\[([^\]]*)\]\.([a-z]+)$")


@dataclass(frozen=True)
class BeamPoint:
    """A DOF of the motion at the fraction ``xi`` of a beam's length."""

    name: str
    beam: str
    xi: float
    dof: int
    sides: tuple[str, str]       # the beam's connects (a free end's node is a body)
    levers: np.ndarray           # (2, 6, 6): centroid (or origin) motion to the end point
    element: BeamElement

    @property
    def is_rotation(self) -> bool:
        return self.dof >= 3

    @property
    def bodies(self) -> tuple[str, ...]:
        return tuple(b for b in self.sides if b != BASE)

    def _not_a_body(self) -> NoReturn:
        raise SelectionError(f"{self.name} is a point of a beam; it is a response of frf, "
                             "sine, random, shock and overload only (use BODY.DOF here)")

    @property
    def body(self) -> str:
        self._not_a_body()

    @property
    def selector(self) -> np.ndarray:
        self._not_a_body()


def parse_beam_response(name: str, spec: ModelSpec) -> BeamPoint:
    """Read ``beams.NAME[ξ].DOF``.

    >>> import mstmm
    >>> model = mstmm.Model.from_dict({"bodies": {}, "beams": {"arm": {
    ...     "connects": ["base", "free"], "from": [0, 0, 0], "to": [0.3, 0, 0],
    ...     "E": 7e10, "nu": 0.3, "density": 2700,
    ...     "section": {"shape": "circle", "diameter": "6 mm"}}}})
    >>> p = parse_beam_response("beams.arm[0.5].z", model.spec)
    >>> p.xi, p.dof, p.sides
    (0.5, 2, ('base', 'arm:to'))
    """
    match = _BEAM.match(name) if isinstance(name, str) else None
    if not match:
        raise SelectionError(f"cannot read beam response {name!r}; write beams.NAME[xi].DOF "
                             "with xi the fraction of the length from the beam's 'from' end "
                             f"(0 to 1) and DOF one of {', '.join(DOFS)}")
    beam_name, text, dof = match.groups()
    beams = {b.name: b for b in spec.beams}
    if beam_name not in beams:
        raise SelectionError(f"unknown beam {beam_name!r} in response {name!r}; beams: "
                             f"{', '.join(beams) or 'none are defined'}")
    try:
        xi = float(text)
    except ValueError:
        xi = float("nan")
    if not 0.0 <= xi <= 1.0:
        raise SelectionError(f"the position [{text}] in response {name!r} must be a number "
                             "from 0 (the 'from' end) to 1 (the 'to' end)")
    if dof not in DOFS:
        raise SelectionError(f"unknown DOF {dof!r} in response {name!r}; use one of "
                             f"{', '.join(DOFS)}")
    beam = beams[beam_name]
    ends = (beam.start, beam.end)
    levers = np.array([point_map(ends[i] - (np.zeros(3) if side == BASE
                                            else spec.bodies[side].centroid))
                       for i, side in enumerate(beam.connects)])
    return BeamPoint(name, beam_name, xi, DOFS.index(dof), beam.connects, levers,
                     BeamElement(beam))


def beam_motion(motion: np.ndarray, bodies: Sequence[str], points: Sequence[BeamPoint],
                column: int, omega: np.ndarray) -> np.ndarray:
    """(nf, npoints) motions at beam points per unit motion of base DOF ``column``, from the
    centroid ``motion`` (nf, nbodies, 6) of ``bodies`` (holding every point's end bodies)."""
    index = {name: i for i, name in enumerate(bodies)}
    out = np.zeros((len(omega), len(points)), complex)
    for k, p in enumerate(points):
        ends = np.zeros((len(omega), 12), complex)
        for i, side in enumerate(p.sides):
            ends[:, 6 * i:6 * i + 6] = (p.levers[i][:, column] if side == BASE
                                        else motion[:, index[side]] @ p.levers[i].T)
        field = p.element.interior_map(p.xi, omega)[:, p.dof]   # (nf, 12)
        out[:, k] = np.einsum("fj,fj->f", field, ends)
    return out
