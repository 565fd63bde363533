"""Deflection across mounts and the force they carry, per unit base motion.

The deflection of a mount is the motion of the first body of its joint's
``connects`` minus that of the second, both at the mount point, in global
axes, or in the mount's own axes for an oriented mount (one with ``axes`` or
``axis``: ``joints.J.mounts[i].x`` is then its local x, and its travel and force
act along the same axes); the convention of
:func:`mstmm.analyses.time.transient.mount_signals`::

         first body a                 second body b (or base)
            c_a  o----------+ at +----------o  c_b
                             \\ /
                       δ = u_a(at) − u_b(at)

Notes
-----
A body's centroid motion x = [r_C; Θ] moves the point ``at`` by
u(at) = L(at − c) x with L the :func:`mstmm.elements.point_map`.  The base's
motion w is prescribed at the global origin, so a base side moves the point
by L(at) w; per unit motion of base DOF j that is column j of L(at).  Hence,
per unit base motion,

    δ_d = (R L(at − c_a))[d] · x_a − (R L(at − c_b))[d] · x_b,

with R = blockdiag(A, A) the mount's :attr:`~mstmm.model.spec.Mount.local_map`
(the identity for a mount along global axes).

The mount's force (moment) along DOF d is the complex dynamic stiffness
times the deflection, F_d = (k_d(Ω)(1 + iη_d(Ω)) + iΩ c_d) δ_d
(:meth:`mstmm.model.spec.Mount.dynamic_stiffness`, tabulated stiffness at
Ω).  It is the force the mount exerts on the second body (the first feels
−F_d): a positive deflection pushes the second body along +d.
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from ...model.spec import BASE, DOFS, ModelSpec
from ...units import quantity_unit
from ..selection import MountPoint, parse_mount_response

__all__ = ["mount_deflection", "mount_force", "mount_names", "mount_summary"]


def mount_deflection(motion: np.ndarray, bodies: Sequence[str], points: Sequence[MountPoint],
                     column: int) -> np.ndarray:
    """Deflections per unit motion of base DOF ``column``.

    Parameters
    ----------
    motion : ndarray, shape (nf, nbodies, 6)
        Centroid motion of each of ``bodies`` per unit motion of base DOF ``column``
        (``RiccatiSolver.base_response(omega, bodies, [column])[..., 0]``).
    bodies : sequence of str
        Must hold every non-base body of the points' joints.
    points : sequence of MountPoint
    column : int
        Excited base DOF, 0..5 for x..rz at the global origin.

    Returns
    -------
    ndarray, shape (nf, npoints), complex

    Examples
    --------
    >>> import mstmm
    >>> from mstmm.analyses.selection import parse_mount_response
    >>> model = mstmm.load(mstmm.example_path())
    >>> j = next(j for j in model.spec.joints if j.to_base)
    >>> p = parse_mount_response(f"joints.{j.name}.mounts[0].y", model.spec)
    >>> x = model.riccati.base_response([2 * 3.141592653589793 * 0.01], bodies=p.bodies,
    ...                                 columns=[1])[..., 0]
    >>> bool(abs(mount_deflection(x, p.bodies, [p], 1)[0, 0]) < 1e-6)  # moves with the base
    True
    """
    index = {name: i for i, name in enumerate(bodies)}
    out = np.zeros((motion.shape[0], len(points)), complex)
    for k, p in enumerate(points):
        for sign, side, row in zip((1.0, -1.0), p.sides, p.selectors):
            if side == BASE:
                out[:, k] += sign * row[column]
            else:
                out[:, k] += sign * (motion[:, index[side]] @ row)
    return out


def mount_force(spec: ModelSpec, points: Sequence[MountPoint], omega: np.ndarray,
                deflection: np.ndarray) -> np.ndarray:
    """Force (moment for rx, ry, rz) of each mount from its deflection, shape (nf, npoints).

    ``deflection`` is (nf, npoints) from :func:`mount_deflection`; each column is
    multiplied by its mount's dynamic stiffness k(Ω)(1 + iη(Ω)) + iΩc along the DOF.
    """
    joints = {j.name: j for j in spec.joints}
    stiffness = np.column_stack([
        joints[p.joint].mounts[p.mount].dynamic_stiffness(omega)[:, p.dof] for p in points])
    return stiffness * deflection


def mount_names(spec: ModelSpec) -> list[str]:
    """Deflection responses of every mount: x, y, z, and rx, ry, rz where it has rotational
    stiffness.  Single spring-dampers are named ``joints.J.DOF``.

    >>> import mstmm
    >>> names = mount_names(mstmm.load(mstmm.example_path()).spec)
    >>> all(n.startswith("joints.") for n in names)
    True
    """
    out = []
    for joint in spec.joints:
        for i, mount in enumerate(joint.mounts):
            stem = f"joints.{joint.name}" + (f".mounts[{i}]" if len(joint.mounts) > 1 else "")
            rotational = bool(np.any(mount.stiffness[3:] > 0) or (
                mount.stiffness_table is not None and np.any(mount.stiffness_table.values[:, 3:])))
            out += [f"{stem}.{d}" for d in DOFS[:6 if rotational else 3]]
    return out


def mount_summary(spec: ModelSpec, names: Sequence[str], deflection: np.ndarray,
                  force: np.ndarray, frequency_hz: np.ndarray | None = None,
                  spread: float | None = None) -> list[dict]:
    """One row per mount DOF: its largest deflection and force, and the travel used.

    Parameters
    ----------
    spec : ModelSpec
    names : sequence of str
        Mount responses (:func:`mount_names`).
    deflection, force : ndarray, shape (nf, n) or (n,)
        Magnitudes (sine amplitudes, |FRF|) over frequency, or one value each (RMS).
    frequency_hz : ndarray, shape (nf,), optional
        With 2-D inputs: the grid; each row gives the grid maximum and its frequency.
    spread : float, optional
        For RMS inputs: the factor of the design value (3 for 3σ), stored as
        ``three_sigma_*`` and used for the share of travel.

    Returns
    -------
    list of dict
        ``name``, ``deflection``, ``deflection_units``, ``force``, ``force_units``,
        then ``frequency_hz`` (grid inputs) or ``three_sigma_deflection`` and
        ``three_sigma_force`` (RMS inputs), and ``travel_used`` (design deflection
        over the mount's travel along that axis; None without travel or for rotations),
        and ``axes``: ``"local"`` for an oriented mount (its own x, y, z), else ``"global"``.

    Examples
    --------
    >>> import mstmm
    >>> spec = mstmm.load(mstmm.example_path()).spec
    >>> rows = mount_summary(spec, ["joints.gyro_x_hinge.x"], np.array([1e-4]),
    ...                      np.array([2.0]), spread=3.0)
    >>> round(rows[0]["three_sigma_deflection"], 9), rows[0]["force_units"]
    (0.0003, 'N')
    """
    deflection, force = np.asarray(deflection, dtype=float), np.asarray(force, dtype=float)
    joints = {j.name: j for j in spec.joints}
    rows = []
    for k, name in enumerate(names):
        p = parse_mount_response(name, spec)
        mount = joints[p.joint].mounts[p.mount]
        travel = mount.travel
        row: dict[str, Any] = {
            "name": name, "deflection_units": quantity_unit(p.is_rotation, "displacement"),
            "force_units": quantity_unit(p.is_rotation, "force"),
            "axes": "local" if mount.oriented else "global"}
        if frequency_hz is not None:
            i = int(np.argmax(deflection[:, k]))
            row.update(deflection=float(deflection[i, k]), frequency_hz=float(frequency_hz[i]),
                       force=float(force[:, k].max()),
                       force_frequency_hz=float(frequency_hz[int(np.argmax(force[:, k]))]))
            design = row["deflection"]
        else:
            row.update(deflection=float(deflection[k]), force=float(force[k]))
            design = row["deflection"] * (spread or 1.0)
            if spread is not None:
                row.update(three_sigma_deflection=design,
                           three_sigma_force=float(force[k]) * spread)
        row["travel_used"] = (design / float(travel[p.dof]) if travel is not None
                              and not p.is_rotation else None)
        rows.append(row)
    return rows
