"""Damping declared as ``damping_ratio``, re-derived at every design point.

A mount declared with ``damping_ratio`` gets its viscous damping from its
stiffness and the load it carries (:mod:`mstmm.model.damping`) when the
model file is read.  A study that moves anything that conversion reads (a
stiffness or position of any mount between the same two bodies, the mass,
centroid or inertia of a carried body or beam, or the ratio itself) converts again
at every point, for the whole batch at once, so that a study point equals
the direct analysis of the file with the varied value written in.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from ..errors import ModelError
from ..model import ModelSpec
from ..model.damping import RatioPlan, beam_masses
from ..model.orientation import rotate_axes
from .beam_parameters import apply_beam_values

__all__ = ["check_damping_kind", "ratio_damping"]

#: Mount fields the conversion reads.
_MOUNT_INPUTS = ("at", "stiffness", "damping_ratio", "tilt")


def ratio_damping(spec: ModelSpec, values: Mapping[tuple, np.ndarray]
                  ) -> dict[tuple[str, int], np.ndarray]:
    """Damping of every ``damping_ratio`` mount whose conversion a parameter moves.

    Parameters
    ----------
    spec : ModelSpec
        The base model.
    values : mapping
        Leaf key -> values at every point (from
        :func:`mstmm.studies.parameters.resolve_leaves`).

    Returns
    -------
    dict
        (joint name, mount index) -> damping, ndarray (npoints, 6).  Mounts whose
        conversion reads nothing that moves are left out (their damping is as loaded).

    Examples
    --------
    >>> from mstmm.model import parse_model
    >>> spec = parse_model({
    ...     "bodies": {"m": {"mass": 4.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
    ...     "joints": {"s": {"connects": ["base", "m"], "at": [0, 0, 0],
    ...                      "stiffness": [1e4] * 6, "damping_ratio": 0.05}}})
    >>> c = ratio_damping(spec, {("body", "m", "mass"): np.array([4.0, 16.0])})
    >>> c[("s", 0)][:, 0].tolist()    # 2 * 0.05 * sqrt(1e4 * m)
    [20.0, 40.0]
    """
    if not values:
        return {}
    rods, links = beam_masses(spec.beams)          # the beams' mass as rigid rods
    every_body = {**spec.bodies, **rods}
    plan = RatioPlan.of(every_body, spec.joints, links=links)
    if plan is None:
        return {}
    npoints = len(next(iter(values.values())))
    names = {name: i for i, name in enumerate(plan.bodies)}
    flat = {(spec.joints[i].name, k): f for f, (i, k) in enumerate(plan.mounts)}
    group = plan.group_of()
    touched: set[int] = set()
    moved_beams = sorted({k[1] for k in values if k[0] == "beam"})
    for name in moved_beams:
        touched.update(plan.groups_carrying(names[f"beams.{name}"]))
    every_value = values
    # temperature: re-derived after T; the beams' rods are rebuilt below
    values = {k: v for k, v in values.items() if k[0] not in ("temperature", "beam")}
    for key in values:
        if key[0] == "body":
            touched.update(plan.groups_carrying(names[key[1]]))
        elif key[3] in _MOUNT_INPUTS and (key[1], key[2]) in flat:
            touched.add(int(group[flat[key[1], key[2]]]))
    if not touched:
        return {}
    bodies = [every_body[n] for n in plan.bodies]
    mounts = [spec.joints[i].mounts[k] for i, k in plan.mounts]

    def repeat(rows) -> np.ndarray:
        return np.repeat(np.array(rows, dtype=float)[None], npoints, axis=0)

    mass, centroid = repeat([b.mass for b in bodies]), repeat([b.centroid for b in bodies])
    inertia = repeat([b.inertia for b in bodies])
    arrays = {"at": repeat([m.at for m in mounts]),
              "stiffness": repeat([m.stiffness for m in mounts]),
              "damping_ratio": repeat([np.zeros(6) if m.damping_ratio is None
                                       else m.damping_ratio for m in mounts])}
    angles = np.zeros((npoints, len(mounts), 3))
    for key, column in values.items():
        if key[0] == "mount" and key[3] == "tilt":
            if (key[1], key[2]) in flat:
                angles[:, flat[key[1], key[2]], key[4]] = column
            continue
        if key[0] == "body":
            b = names[key[1]]
            if key[2] == "mass":
                mass[:, b] = column
            elif key[2] == "centroid":
                centroid[:, b, key[3]] = column
            else:  # the tensor is symmetric: [i][j] moves [j][i]
                inertia[:, b, key[3], key[4]] = inertia[:, b, key[4], key[3]] = column
        elif key[3] in _MOUNT_INPUTS and (key[1], key[2]) in flat:
            arrays[key[3]][:, flat[key[1], key[2]], key[4]] = column
    if moved_beams and touched:   # a moved beam's rod at every point (mass, centre, inertia)
        for point in range(npoints):
            for name, rod in beam_masses(apply_beam_values(spec, every_value, point))[0].items():
                b = names[name]
                mass[point, b], centroid[point, b], inertia[point, b] = (
                    rod.mass, rod.centroid, rod.inertia)
    axes = None
    if any(m.oriented for m in mounts) or angles.any():
        axes = np.stack([rotate_axes(m.axes, angles[:, f]) for f, m in enumerate(mounts)],
                        axis=1)
    damping = plan.damping(mass, centroid, inertia, arrays["at"], arrays["stiffness"],
                           arrays["damping_ratio"], axes)
    return {(spec.joints[i].name, k): damping[:, f] for f, (i, k) in enumerate(plan.mounts)
            if plan.ratio[f] and int(group[f]) in touched}


def check_damping_kind(spec: ModelSpec, path: str, leaves, where: str) -> None:
    """A parameter moves ``damping`` only on mounts that give it, and ``damping_ratio``
    only on mounts declared with one; errors name ``where``."""
    head, _, last = path.rpartition(".")
    for leaf in leaves:
        if leaf.key[0] != "mount" or leaf.key[3] not in ("damping", "damping_ratio"):
            continue
        joint, m, field = leaf.key[1:4]
        mount = next(j for j in spec.joints if j.name == joint).mounts[m]
        declared = f"joints.{joint}.mounts[{m}]"
        if field == "damping" and mount.damping_ratio is not None:
            other = f"{head}.{last.replace('damping', 'damping_ratio', 1)}"
            raise ModelError(f"{path!r}: {declared} declares damping_ratio, so its damping is "
                             "derived from the stiffness and the carried load at every point; "
                             f"vary {other!r} instead (the damping is proportional to it)",
                             where)
        if field == "damping_ratio" and mount.damping_ratio is None:
            other = f"{head}.{last.replace('damping_ratio', 'damping', 1)}"
            raise ModelError(f"{path!r}: {declared} gives damping (N*s/m), not damping_ratio; "
                             f"vary {other!r}, or declare damping_ratio in the model file",
                             where)
