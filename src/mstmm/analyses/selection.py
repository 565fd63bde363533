"""Names of excitations and responses: ``base.y``, ``platform.y``, ``platform.acc1.rz``,
and mount deflections ``joints.J.mounts[i].x`` (``joints.J.x`` for a single spring-damper)."""

from __future__ import annotations

from dataclasses import dataclass

import re
from typing import TYPE_CHECKING, NoReturn

import numpy as np

from ..elements import point_map
from ..errors import SelectionError
from ..model.spec import BASE, DOFS, ModelSpec, dof_is_rotation

if TYPE_CHECKING:
    from .beam_points import BeamPoint

__all__ = ["MountPoint", "ResponsePoint", "names_rotation", "parse_excitation",
           "parse_mount_response", "parse_response"]

_MOUNT = re.compile(r"^joints\.([^.\[\]]+)(?:\.mounts\[(\d+)\])?\.([a-z]+)$")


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

    @property
    def bodies(self) -> tuple[str, ...]:
        """The bodies whose motion the response needs."""
        return (self.body,)


@dataclass(frozen=True)
class MountPoint:
    """A DOF of the deflection across one mount, in global axes at the mount point.

    The deflection is the motion of the first body of the joint's ``connects``
    minus that of the second, both taken at the mount point ``at``::

        δ = L(at − c_a)[dof] · x_a − L(at − c_b)[dof] · x_b

    with x the centroid motion and L the :func:`mstmm.elements.point_map`.
    A ``base`` side moves with ``L(at)[dof]`` of the unit base motion (given
    at the global origin).  ``signs`` is (+1, −1) for (first, second).
    """

    name: str
    joint: str
    mount: int
    dof: int
    sides: tuple[str, str]       # the joint's connects (either may be "base")
    selectors: np.ndarray        # (2, 6): the point's DOF row of L(at − c) (or L(at) for base)

    @property
    def is_rotation(self) -> bool:
        return self.dof >= 3

    @property
    def bodies(self) -> tuple[str, ...]:
        """The (non-base) bodies whose motion the deflection needs."""
        return tuple(b for b in self.sides if b != BASE)

    def _not_a_body(self) -> NoReturn:
        raise SelectionError(f"{self.name} is a mount deflection; it is a response of frf, "
                             "sine and random only (use BODY.DOF here)")

    @property
    def body(self) -> str:
        self._not_a_body()

    @property
    def selector(self) -> np.ndarray:
        self._not_a_body()


def parse_mount_response(name: str, spec: ModelSpec) -> MountPoint:
    """Read ``joints.J.mounts[i].DOF``, or ``joints.J.DOF`` for a one-mount joint.

    >>> import mstmm
    >>> spec = mstmm.load(mstmm.example_path()).spec
    >>> j = next(j for j in spec.joints if len(j.mounts) > 1)
    >>> p = parse_mount_response(f"joints.{j.name}.mounts[1].z", spec)
    >>> p.mount, p.dof, p.sides == j.connects
    (1, 2, True)
    """
    match = _MOUNT.match(name) if isinstance(name, str) else None
    if not match:
        raise SelectionError(f"cannot read mount response {name!r}; write "
                             f"joints.JOINT.mounts[i].DOF (or joints.JOINT.DOF for a single "
                             f"spring-damper) with DOF one of {', '.join(DOFS)}")
    joint_name, index, dof = match.groups()
    joints = {j.name: j for j in spec.joints}
    if joint_name not in joints:
        raise SelectionError(f"unknown joint {joint_name!r} in response {name!r}; joints: "
                             f"{', '.join(joints)}")
    joint = joints[joint_name]
    if index is None and len(joint.mounts) != 1:
        raise SelectionError(f"joint {joint_name!r} has {len(joint.mounts)} mounts; write "
                             f"joints.{joint_name}.mounts[i].{dof} with i in "
                             f"0..{len(joint.mounts) - 1}")
    mount = 0 if index is None else int(index)
    if mount >= len(joint.mounts):
        raise SelectionError(f"joint {joint_name!r} has no mount [{mount}] in response "
                             f"{name!r}; use 0..{len(joint.mounts) - 1}")
    if dof not in DOFS:
        raise SelectionError(f"unknown DOF {dof!r} in response {name!r}; use one of "
                             f"{', '.join(DOFS)}")
    k = DOFS.index(dof)
    at = joint.mounts[mount].at
    local = joint.mounts[mount].local_map  # an oriented mount's DOFs are its own axes
    rows = [(local @ point_map(at - (np.zeros(3) if side == BASE
                                     else spec.bodies[side].centroid)))[k]
            for side in joint.connects]
    return MountPoint(name, joint_name, mount, k, joint.connects, np.array(rows))


def parse_excitation(name: str) -> int:
    """Index of the base DOF named ``base.DOF``."""
    parts = name.split(".")
    if len(parts) != 2 or parts[0] != BASE or parts[1] not in DOFS:
        raise SelectionError(f"unknown excitation {name!r}; the input is a base DOF: "
                             f"{', '.join(BASE + '.' + d for d in DOFS)}")
    return DOFS.index(parts[1])


def parse_response(name: str, spec: ModelSpec) -> "ResponsePoint | MountPoint | BeamPoint":
    """Read ``BODY.DOF`` (at the centroid) or ``BODY.POINT.DOF``; a name starting with
    ``joints.`` is a mount deflection (:func:`parse_mount_response`)."""
    if isinstance(name, str) and name.startswith("joints.") and "joints" not in spec.bodies:
        return parse_mount_response(name, spec)
    if isinstance(name, str) and name.startswith("beams.") and spec.beams:
        from .beam_points import parse_beam_response  # beams.NAME[xi].DOF
        return parse_beam_response(name, spec)
    parts = name.split(".")
    if len(parts) not in (2, 3):
        raise SelectionError(f"cannot read response {name!r}; write BODY.DOF, "
                             "BODY.POINT.DOF, joints.J.mounts[i].DOF or beams.NAME[xi].DOF "
                             f"with DOF one of {', '.join(DOFS)}")
    body_name, dof = parts[0], parts[-1]
    beam = body_name.partition("[")[0]
    if body_name not in spec.bodies and beam in {b.name for b in spec.beams}:
        raise SelectionError(f"{beam!r} in response {name!r} is a beam; write a point inside "
                             f"it as beams.{name}")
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
    return dof_is_rotation(name)
