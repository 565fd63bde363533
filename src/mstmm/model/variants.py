"""Model variants: copies of a validated model with some joint coefficients changed."""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import ModelError
from .spec import ModelSpec

__all__ = ["scale_joint"]


def scale_joint(spec: ModelSpec, joint: str, stiffness: float = 1.0,
                damping: float = 1.0) -> ModelSpec:
    """Copy of ``spec`` with every mount of ``joint`` scaled in stiffness and damping.

    Examples
    --------
    >>> import mstmm
    >>> spec = mstmm.load(mstmm.example_path()).spec
    >>> damped = scale_joint(spec, "platform_isolators", damping=2.0)
    >>> float(damped.joints[3].mounts[0].damping[1] / spec.joints[3].mounts[0].damping[1])
    2.0
    """
    names = [j.name for j in spec.joints]
    if joint not in names:
        raise ModelError(f"unknown joint {joint!r}; joints: {', '.join(names)}", "joints")
    if not (stiffness > 0 and damping >= 0):
        raise ModelError(f"scale factors must be stiffness > 0 and damping >= 0, got "
                         f"{stiffness!r}, {damping!r}", f"joints.{joint}")
    def scaled(mount):
        table = mount.stiffness_table
        if table is not None:
            table = dataclasses.replace(table, values=table.values * stiffness)
        ratio = mount.damping_ratio
        if ratio is not None:  # c = 2ζ sqrt(k m): ζ scales as c / sqrt(k)
            ratio = ratio * (damping / np.sqrt(stiffness))
        return dataclasses.replace(mount, stiffness=mount.stiffness * stiffness,
                                   damping=mount.damping * damping, stiffness_table=table,
                                   damping_ratio=ratio)
    joints = tuple(dataclasses.replace(j, mounts=tuple(scaled(m) for m in j.mounts))
                   if j.name == joint else j for j in spec.joints)
    return dataclasses.replace(spec, joints=joints)
