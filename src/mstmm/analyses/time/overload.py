"""Static overload: sustained base acceleration (MIL-STD-810H Method 513).

Notes
-----
With the base accelerating at a constant a along an axis, in coordinates
relative to the base (theory.md §7) the bodies carry the d'Alembert loads
f_b = −M_b R_b a e_axis and the mounts the static problem K x = f.  It is the
tree elimination at s = 0 (:meth:`TreeStepper.static`): no global matrix.
Base accelerating along +y ⇒ the bodies lag, relative displacement along −y.
Joints with a loss factor or a stiffness table enter with their static
(reference) stiffness.  Snubbers act beyond their travel with their static law
k_s p + k_h p³ (:func:`mstmm.solvers.contact_static.static_with_contacts`: Newton on the
stop axes through their flexibility, an active-set iteration on which are engaged).

Flexible beams enter with their exact static stiffness (in the tree elimination) and
their distributed inertia as consistent end loads, the static limit of
:func:`mstmm.analyses.beam_loads.beam_inertial_loads` (a uniform beam under a uniform
acceleration: ρAL a/2 per end, ±ρAL² a/12 end moments in bending): exact at the ends for
Euler–Bernoulli beams.  A point inside a beam (``beams.NAME[xi].DOF`` in ``responses``) adds
to the cubic between the end motions the particular solution of the distributed load
(:func:`~mstmm.analyses.beam_loads.interior_particular`), so its deflection is exact too.
"""

from __future__ import annotations

import numpy as np

from typing import Sequence

from ...errors import ModelError, SelectionError, TransientError
from ...model.spec import DOFS, ModelSpec
from ...results.transient import MountTable, OverloadResult
from ...results.contact import ContactTable
from ...solvers.contact import ContactSet, refuse_with_cuts
from ...solvers.contact_static import static_with_contacts
from ...solvers.transient import TreeStepper
from ..beam_loads import beam_inertial_loads
from .overload_points import point_deflections
from .transient_signals import mount_signals

__all__ = ["static_overload"]


def static_overload(spec: ModelSpec, acceleration_si: float, axis: str,
                    responses: Sequence[str] = ()) -> OverloadResult:
    """Static displacement of every body and every mount's deflection under n g.

    Parameters
    ----------
    spec : ModelSpec
    acceleration_si : float
        Base acceleration, m/s² (rad/s² for a rotation axis); the API and
        CLI convert from g.
    axis : str
        ``x`` ... ``rz`` or ``base.x`` ... ``base.rz``.
    responses : sequence of str
        Static displacements wanted besides the centroids': ``BODY[.POINT].DOF`` or, inside
        a beam, ``beams.NAME[xi].DOF`` (relative to the base; m, rad).

    Returns
    -------
    OverloadResult

    Raises
    ------
    ModelError
        If the static stiffness leaves a rigid-body mode (a mechanism).

    Examples
    --------
    >>> import mstmm
    >>> spec = mstmm.Model.from_dict({
    ...     "bodies": {"m": {"mass": 2.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
    ...     "joints": {"k": {"connects": ["base", "m"], "at": [0, 0, 0],
    ...                      "stiffness": [1e5] * 6}}}).spec
    >>> result = static_overload(spec, 15 * 9.80665, "y")
    >>> round(float(result.displacement[0, 1]) * 1e3, 6)    # mm: -m a / k
    -2.941995
    """
    name = axis.split(".")[-1]
    if name not in DOFS or (axis.count(".") and not axis.startswith("base.")):
        raise SelectionError(f"unknown axis {axis!r}; use one of {', '.join(DOFS)}")
    if not np.isfinite(acceleration_si):
        raise TransientError(f"acceleration: expected a finite number, got {acceleration_si!r}")
    stepper = TreeStepper(spec, static=True)
    a = np.zeros(6)
    a[DOFS.index(name)] = acceleration_si
    d = stepper.data
    loads = np.empty((len(d.names), 6))
    loads[d.index] = -np.einsum("bij,bjk,k->bi", d.mass, d.rigid_map, a)
    if spec.beams:   # their distributed inertia, as its consistent end loads
        loads += beam_inertial_loads(spec, np.zeros(1), range(6), damped=False)[0] @ a
    if spec.has_snubbers:
        if spec.beams:
            names = ", ".join(b.name for b in spec.beams)
            raise ModelError(f"the overload with snubbers does not take flexible beams "
                             f"({names}) yet; remove the snubbers (or the beams)", "snubbers")
        refuse_with_cuts(stepper)
    contacts = ContactSet.from_spec(spec, stepper) if spec.has_snubbers else None
    if contacts is None:
        x = stepper.static(loads)
    else:
        x, side, force = static_with_contacts(stepper, contacts, loads)
    signals, mounts = mount_signals(spec, stepper)
    deflection = np.zeros(len(signals))
    xp = x[d.index]                                  # processing order
    for s in range(len(signals)):
        for t in range(2):
            b = signals.body[s, t]
            if b >= 0:
                deflection[s] = deflection[s] + signals.selector[s, t] @ xp[b]
    table = MountTable(tuple(n for n, _ in mounts), np.abs(deflection).reshape(-1, 3), None,
                       tuple(getattr(m, "travel", None) for _, m in mounts),
                       tuple(bool(getattr(m, "oriented", False)) for _, m in mounts),
                       np.maximum(deflection, 0).reshape(-1, 3),
                       np.maximum(-deflection, 0).reshape(-1, 3),
                       tuple(getattr(m, "travel_negative", None) for _, m in mounts))
    engaged = None
    if contacts is not None:
        rows = np.flatnonzero(side)
        gaps = np.where(side[rows] > 0, contacts.gap_positive[rows], contacts.gap_negative[rows])
        lookup = {n: s for n, s in zip(signals.names, deflection)}
        depth = np.array([abs(lookup[contacts.names[j]]) for j in rows]) - gaps
        nan = np.full(len(rows), np.nan)
        engaged = ContactTable(tuple(contacts.names[j] for j in rows), side[rows], gaps, nan,
                               nan, depth, nan, np.abs(force[rows]), nan, len(contacts), nan,
                               nan)
    values = point_deflections(spec, responses, x, a)
    return OverloadResult(float(acceleration_si), name, tuple(spec.bodies), x, table, engaged,
                          tuple(responses), values)
