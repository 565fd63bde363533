"""Static equilibrium with snubbers: K x + Gᵀ φ(G x) = f on the tree (overload)."""

from __future__ import annotations

import numpy as np

from ..errors import TransientError
from . import _contact_kernels as ckernels
from . import _transient_kernels as kernels
from .contact import ContactSet
from .transient import TreeStepper

__all__ = ["static_with_contacts"]


def static_with_contacts(stepper: TreeStepper, contacts: ContactSet, loads: np.ndarray
                         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Solve K x + Gᵀ φ(G x) = f for centroid loads (nbodies, 6) in file order.

    The static contact law is φ = k_s p + k_h p³ beyond the travel.  Through the
    flexibility F = G K⁻¹ Gᵀ of the stop axes (one tree solve per axis) the problem
    is u = u_lin − F φ(u) on the stop axes alone: an active-set iteration (engage the
    axes beyond their travel, release those pulled back within it) with Newton on the
    engaged axes, until the set repeats.

    Returns the displacements (nbodies, 6) in file order, and per stop axis the
    engaged side (+1, −1, 0) and the contact force, N.
    """
    d = stepper.data
    pinv, gain = d.factor(0.0, 0.0)
    local = np.ascontiguousarray(np.asarray(loads, float)[d.index])
    x = kernels.solve(d.parent, pinv, gain, local)
    nc = len(contacts)
    if nc == 0:
        out = np.empty_like(x)
        out[d.index] = x
        return out, np.zeros(0, dtype=np.int64), np.zeros(0)
    w, flex = contacts.flexibility(d.parent, pinv, gain, np.arange(nc))
    u_lin = contacts.coordinates(x)
    side = np.where(u_lin > contacts.gap_positive, 1,
                    np.where(u_lin < -contacts.gap_negative, -1, 0)).astype(np.int64)
    force = np.zeros(nc)
    seen = set()
    for _ in range(4 * nc + 8):
        active = np.flatnonzero(side).astype(np.int64)
        f = np.zeros(len(active))
        if len(active) and not ckernels._contact_forces(
                1.0, active, side, u_lin, np.zeros(nc), np.ascontiguousarray(flex[:, active]),
                contacts.gap_positive, contacts.gap_negative, contacts.stiffness,
                contacts.hardening, np.zeros(nc), f):
            raise TransientError("the static snubber forces did not converge; check the "
                                 "snubbers' hardening")
        force = np.zeros(nc)
        force[active] = f
        u = u_lin - flex @ force
        new = side.copy()
        new[(side == 0) & (u > contacts.gap_positive)] = 1
        new[(side == 0) & (u < -contacts.gap_negative)] = -1
        new[(side > 0) & (u < contacts.gap_positive)] = 0
        new[(side < 0) & (u > -contacts.gap_negative)] = 0
        if np.array_equal(new, side):
            break
        key = tuple(new.tolist())
        if key in seen:
            raise TransientError("the static contact set cycles between states; the stops "
                                 "are on the verge of closing: change the load slightly")
        seen.add(key)
        side = new
    else:
        raise TransientError("the static contact set did not settle")
    x = x - np.einsum("j,jbi->bi", force, w)
    out = np.empty_like(x)
    out[d.index] = x
    return out, side, force
