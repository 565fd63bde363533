"""Name a zero-frequency mechanism: which bodies move freely, in which DOFs, and the
joints that would restrain them.

The static elimination finds *that* K is singular (a pivot is); this module
says *what* is free, from the null space of the Newton–Euler stiffness K
(K v = 0: no mount deforms).  Bodies with a non-zero part of v move; the
joints that join a moving body to the base or to a body that stays put are
the ones whose stiffness would restrain the motion.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from ..model.spec import BASE, DOFS, ModelSpec
from .newton_euler import NewtonEulerModel

__all__ = ["describe_mechanism"]

#: Largest model (6 x bodies) whose null space is found densely.
_DENSE_LIMIT = 3000


def describe_mechanism(spec: ModelSpec, fallback_body: str) -> tuple[str, str]:
    """A one-sentence description of the free motion and the key path to blame.

    Parameters
    ----------
    spec : ModelSpec
    fallback_body : str
        Body whose static pivot was singular, named when the model is too
        large for a dense null space.

    Returns
    -------
    message, path : str
    """
    n = 6 * len(spec.bodies)
    if n > _DENSE_LIMIT or spec.beams:  # (the dense model has no beams)
        names = [j.name for j in spec.joints if fallback_body in j.connects]
        return (f"body {fallback_body} (or the bodies it carries) is free to move at zero "
                f"frequency; joints {', '.join(names)} do not restrain it (a mechanism): add "
                "stiffness or non-collinear mounts",
                f"joints.{names[0]}" if len(names) == 1 else "joints")
    ne = NewtonEulerModel(spec)
    k = ne.stiffness
    values, vectors = scipy.linalg.eigh(k)
    tol = 1e-9 * max(abs(values).max(), 1e-300)
    null = vectors[:, np.abs(values) <= tol]
    if null.shape[1] == 0:  # the pivot test was more sensitive: take the softest direction
        null = vectors[:, :1]
    # Length-scale the rotations so that moving = "moves by a visible amount".
    names = list(spec.bodies)
    blocks = null.reshape(len(names), 6, -1)
    size = np.linalg.norm(blocks, axis=(1, 2))
    moving = [b for b, s in zip(names, size) if s > 1e-6 * size.max()]
    dofs = {}
    for b in moving:
        part = np.linalg.norm(blocks[names.index(b)], axis=1)
        dofs[b] = [d for d, v in zip(DOFS, part) if v > 1e-6 * part.max()]
    moving_set = set(moving)
    restraining = [j.name for j in spec.joints
                   if (set(j.connects) & moving_set)
                   and (BASE in j.connects or not set(j.connects) <= moving_set)]
    if not restraining:  # everything moves together: only its joints to the base can hold it
        restraining = [j.name for j in spec.joints if BASE in j.connects]
    what = "; ".join(f"{b} in {', '.join(dofs[b])}" for b in moving)
    count = null.shape[1]
    freedoms = f"{count} free motion{'s' if count > 1 else ''}"
    fix = " or ".join(restraining) if restraining else "a joint to the base"
    return (f"the static stiffness is singular, a zero-frequency mechanism ({freedoms}): "
            f"{what} move(s) without deforming any mount; joint(s) {', '.join(restraining) or '(none)'} leave it free "
            f"(e.g. mounts on one line, or 3-value springs with no rotational stiffness): add "
            f"stiffness in those DOFs to {fix}, or non-collinear mounts",
            f"joints.{restraining[0]}" if len(restraining) == 1 else "joints")
