"""The beams' own inertia under base acceleration: loads on the bodies, motion inside.

Notes
-----
In coordinates relative to the base's rigid motion w (6-vector at the origin), the
absolute motion X = x + R w of every body and beam point.  Let D(Ω) be the dynamic
stiffness of the whole model; the rigid motion leaves the residual D [R w; w] = ρ(Ω) w,
so D x = −ρ w.  The joints' part of ρ is zero (their static null space is rigid), the
bodies' is −Ω² M R, and a beam adds, to each body c welded to it at P_c,
L_cᵀ r_c(Ω) point_map(P₀), with r(Ω) = D_beam [rigid] its end forces when it moves rigidly
with its ``from`` end (`BeamElement.rigid_forces`, O(Ω²), from ΔD = D − K_static alone) and
L_c = point_map(P_c − C_c).  Per unit base acceleration a = −Ω² w the relative motion
solves

    D(Ω) x = −M R + Σ_beams L_cᵀ r_c(Ω) point_map(P₀) / Ω²,

finite and exact at every Ω.  As Ω → 0, r/Ω² → −M_cons [rigid]: the beam's consistent
inertial load (for a uniform translation a: ρAL a/2 at each end and ±ρAL² a/12 end moments
in bending, ρAL a/2 axially), which reproduces the exact static deflection of an
Euler–Bernoulli beam at its ends.  ΔD/Ω² keeps full relative precision as Ω → 0 and its
remainder is O(β²) (axial, torsion) and O(β⁴) (bending): below `STATIC_BETA` it is replaced
by its value at the Ω where every β equals `STATIC_BETA` (remainder below 1e-17).

Inside a beam, cut at ξ into exact beams a, b joined by a massless node (as
`BeamElement.interior_map`), the node's motion relative to the rigid one is

    u(ξ) − point_map(P_ξ) w = F(Ω) u_ends,rel − N⁻¹ (r_a + r_b) w,   N = D^a_22 + D^b_11,

r_a, r_b the node rows of the segments' rigid end forces: per unit base acceleration the
second term is N⁻¹ (r_a + r_b)/Ω², the particular solution of the segment between the ends
under its own inertia (at Ω = 0 the static deflection under the distributed load, which a
cubic between the end motions misses).
"""

from __future__ import annotations

import dataclasses
from typing import Sequence

import numpy as np

from ..elements import point_map
from ..elements.beam import BeamElement
from ..model.spec import BASE, ModelSpec

__all__ = ["STATIC_BETA", "beam_inertial_loads", "interior_particular", "static_omega"]

#: Frequency parameter below which ΔD/Ω² is taken at its static limit.
STATIC_BETA = 1e-8


def static_omega(beam: BeamElement) -> float:
    """The Ω (rad/s) at which the beam's largest frequency parameter β is `STATIC_BETA`."""
    s = beam.spec
    L = beam.length
    axial = L * np.sqrt(s.density / s.E)
    torsion = L * np.sqrt(s.density * (s.Iy + s.Iz) / (s.G * s.J))
    bending = L * (s.density * s.area / (s.E * min(s.Iy, s.Iz))) ** 0.25   # β per √Ω
    return float(min(STATIC_BETA / axial, STATIC_BETA / torsion,
                     (STATIC_BETA / bending) ** 2))


def _per_acceleration(beam: BeamElement, omega: np.ndarray, damped: bool,
                      limit: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(r(Ω)/Ω² with the small Ω replaced by the static limit, (nf, 12, 6)), Ω used."""
    tiny = static_omega(beam) if limit is None else limit
    used = np.where(np.abs(omega) < tiny, tiny, np.abs(omega))
    r = beam.rigid_forces(used, 0, damped)
    return r / (used**2)[:, None, None], used


def beam_inertial_loads(spec: ModelSpec, omega: np.ndarray, columns: Sequence[int],
                        damped: bool = True) -> np.ndarray:
    """(nf, nbodies, 6, ncol) the beams' part of the load per unit base acceleration.

    Body order is the file's (``spec.bodies``, free-end nodes included); ``columns`` the
    base DOFs excited (0..5 at the origin).  Add −M R for the bodies themselves.
    """
    omega = np.abs(np.asarray(omega, dtype=float))
    index = {name: i for i, name in enumerate(spec.bodies)}
    cols = list(columns)
    out = np.zeros((len(omega), len(spec.bodies), 6, len(cols)),
                   complex if damped and any(b.loss_factor for b in spec.beams) else float)
    for spec_beam in spec.beams:
        beam = BeamElement(spec_beam)
        per, _ = _per_acceleration(beam, omega, damped)
        rigid = point_map(spec_beam.start)[:, cols]          # the from end's rigid motion
        for end, body in enumerate(spec_beam.connects):
            if body == BASE:
                continue
            point = beam.end_points()[end]
            lever = point_map(point - spec.bodies[body].centroid)
            out[:, index[body]] += lever.T @ per[:, 6 * end:6 * end + 6] @ rigid
    return out


def interior_particular(beam: BeamElement, xi: float, omega: np.ndarray,
                        damped: bool = True) -> np.ndarray:
    """(nf, 6, 6): motion at ``beam.point(xi)`` relative to the rigid motion, per unit base
    acceleration (6-vector at the origin), with both ends moving rigidly with the base.

    The motion with the ends moving otherwise adds ``interior_map`` applied to the ends'
    relative motions.  Zero at the ends.
    """
    omega = np.abs(np.asarray(omega, dtype=float))
    dtype = complex if damped and beam.spec.loss_factor else float
    if xi <= 0.0 or xi >= 1.0:
        return np.zeros((len(omega), 6, 6), dtype)
    middle = beam.point(xi)
    a = BeamElement(dataclasses.replace(beam.spec, end=middle))
    b = BeamElement(dataclasses.replace(beam.spec, start=middle))
    # The whole beam's limit: the segments are shorter, so their β is smaller still.
    limit = static_omega(beam)
    ra, used = _per_acceleration(a, omega, damped, limit)
    rb, _ = _per_acceleration(b, omega, damped, limit)
    node = a.dynamic_stiffness(used, damped)[:, 6:, 6:] + b.dynamic_stiffness(used, damped)[
        :, :6, :6]
    load = ra[:, 6:] @ point_map(beam.spec.start) + rb[:, :6] @ point_map(middle)
    return np.linalg.solve(node, load).astype(dtype, copy=False)
