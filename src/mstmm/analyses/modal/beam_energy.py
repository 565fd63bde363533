"""The energies, participation and rigid mass of the beams in a mode, from their end motions.

An exact beam member carries, at frequency Ω, the field w(x) driven by its end motions u
(12 global DOFs); its dynamic stiffness D(Ω) maps u to the end wrenches.  Integrating the
field equation against w twice by parts (the end terms are the end work uᵀ D u):

    uᵀ D(Ω) u = ∫ (EA u'² + GJ θ'² + EI w''²) dx − Ω² ∫ (ρA |w|² + ρ I_p θ²) dx
              = 2V − 2T/Ω² · Ω²,

with V the strain and T the kinetic energy amplitudes of the field.  D is stationary in
the field (Rayleigh), so differentiating at fixed u acts on the explicit Ω² only:

    uᵀ (−∂D/∂Ω²) u = ∫ (ρA |w|² + ρ I_p θ²) dx = 2T/Ω²,

hence, with M_eff = −∂D/∂Ω² (`.beam_modes.beam_mass`),

    2T/Ω² = uᵀ M_eff u,        2V = uᵀ (D + Ω² M_eff) u.

These are the beam's terms of the modal tables' kinetic (φᵀMφ) and strain (φᵀKφ) sums.
D and M_eff are block-diagonal in the local families (axial, torsion, bending in the xy
and xz planes), so each splits exactly into four family terms.  The static part is
applied to the end motions relative to a rigid motion of end 1 (K_static annihilates
rigid motions), so a beam that moves almost rigidly keeps an accurate small V.

Base motion.  Against a rigid field r (r'' = 0, r' = 0 for axial and torsion) the same
integration by parts leaves only the inertia term: u_rᵀ D(Ω) u = −Ω² ∫ ρA r·w dx (plus
ρ I_p for torsion), so the beam's share of the participation factor Γ = ∫ ρ r·w is

    Γ_beam = −(D(Ω) u_r)ᵀ u / Ω²,

D u_r the beam's end forces under a rigid motion (`BeamElement.rigid_forces`, formed
from ΔD, full precision as Ω → 0).  As Ω → 0, −D(Ω)/Ω² on rigid motions tends to the
consistent mass on them, which is exact for a rigid field: the beam's rigid mass
−u_rᵀ ΔD(Ω₀) u_r / Ω₀² at a tiny Ω₀ (β⁴ ≈ 1e-16) is ρAL, and its inertia about the origin.

A loss factor η multiplies both moduli by (1 + iη); D(λE, λG, Ω²) = λ D(E, G, Ω²/λ)
gives E ∂D/∂E + G ∂D/∂G = D + Ω² M_eff, so Im D ≈ η (D + Ω² M_eff): the beam dissipates
η · 2V per radian, to first order in η (the Rayleigh quotient of `.damping`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...elements import point_map
from ...elements.beam import BeamElement
from ...model.spec import ModelSpec
from .beam_modes import beam_end_motions, beam_mass

__all__ = ["BEAM_FAMILIES", "BeamModalTerms", "beam_modal_terms", "beam_rigid_mass"]

#: The four families of a beam's local DOFs, in the order of the energy tables.
BEAM_FAMILIES = ("axial", "torsion", "bending_xy", "bending_xz")
_FAMILY_DOFS = ((0, 6), (3, 9), (1, 5, 7, 11), (2, 4, 8, 10))


@dataclass(frozen=True)
class BeamModalTerms:
    """The beams' terms of the modal sums, unnormalised.

    Attributes
    ----------
    kinetic : ndarray, shape (nmodes, nbeams, 4)
        uᵀ M_eff u per family (2T/Ω²; the bodies' counterpart is φᵀ M φ).
    strain : ndarray, shape (nmodes, nbeams, 4)
        uᵀ (D + Ω² M_eff) u per family (2V; the mounts' counterpart is k δ²).
    participation : ndarray, shape (nmodes, 6)
        Σ_beams Γ_beam per base direction (kg^½, rotations kg^½ m).
    rigid_mass : ndarray, shape (6, 6)
        Σ_beams of the rigid mass about the global origin.
    """

    kinetic: np.ndarray
    strain: np.ndarray
    participation: np.ndarray
    rigid_mass: np.ndarray


def _rigid_ends(beam: BeamElement) -> np.ndarray:
    """(12, 6) end motions per unit rigid base motion at the global origin."""
    start, end = beam.end_points()
    return np.vstack([point_map(start), point_map(end)])


def _family_forms(beam: BeamElement, matrices: np.ndarray, u: np.ndarray) -> np.ndarray:
    """(n, 4) family parts of uᵀ A u for global (n, 12, 12) A and (n, 12) u: the local
    matrices are block-diagonal in the families, so the parts add up to uᵀ A u."""
    g = np.kron(np.eye(4), np.asarray(beam.spec.axes, dtype=float))  # global → local
    local_u = u @ g.T
    local_image = np.einsum("ij,njk,nk->ni", g, matrices, u)
    terms = local_u * local_image
    return np.stack([terms[:, list(dofs)].sum(axis=1) for dofs in _FAMILY_DOFS], axis=1)


def beam_rigid_mass(beam: BeamElement) -> np.ndarray:
    """(6, 6) the beam's rigid-body mass about the global origin (mass ρAL, inertia).

    −u_rᵀ ΔD(Ω₀) u_r / Ω₀² with Ω₀ where the bending β⁴ is 1e-16: the consistent mass on
    rigid motions, exact to O(β⁴).
    """
    s = beam.spec
    slowest = np.sqrt(s.E * min(s.Iy, s.Iz) / (s.density * s.area * beam.length**4))
    omega0 = 1e-8 * slowest
    rigid = _rigid_ends(beam)
    dynamic = beam.dynamic_part(np.array([omega0]))[0]
    out = -rigid.T @ dynamic @ rigid / omega0**2
    return 0.5 * (out + out.T)


def beam_modal_terms(spec: ModelSpec, omega: np.ndarray, shapes: np.ndarray
                     ) -> BeamModalTerms:
    """The beams' kinetic and strain energies, participation and rigid mass at the modes.

    Parameters
    ----------
    spec : ModelSpec
    omega : ndarray, shape (nmodes,)
        Natural frequencies, rad/s (> 0).
    shapes : ndarray, shape (nmodes, nbodies, 6)
        Centroid motions of every body of ``spec`` (free-end nodes included).

    Returns
    -------
    BeamModalTerms
    """
    omega = np.asarray(omega, dtype=float)
    n, nbeams = len(omega), len(spec.beams)
    kinetic, strain = np.zeros((n, nbeams, 4)), np.zeros((n, nbeams, 4))
    participation, rigid_mass = np.zeros((n, 6)), np.zeros((6, 6))
    for b, beam_spec in enumerate(spec.beams):
        beam = BeamElement(beam_spec)
        u = beam_end_motions(spec, beam, shapes)
        mass = beam_mass(beam, omega)
        kinetic[:, b] = _family_forms(beam, mass, u)
        # static part on the motion relative to end 1's rigid motion (K u_rigid = 0)
        start, end = beam.end_points()
        relative = np.zeros_like(u)
        relative[:, 6:] = u[:, 6:] - u[:, :6] @ point_map(end - start).T
        static = beam.dynamic_stiffness(np.zeros(1))
        strain[:, b] = (_family_forms(beam, np.broadcast_to(static, (n, 12, 12)), relative)
                        + _family_forms(beam, beam.dynamic_part(omega)
                                        + omega[:, None, None]**2 * mass, u))
        rigid_forces = beam.rigid_forces(omega, 0) @ point_map(start)   # (n, 12, 6)
        participation -= np.einsum("nj,njd->nd", u, rigid_forces) / omega[:, None]**2
        rigid_mass += beam_rigid_mass(beam)
    return BeamModalTerms(kinetic, strain, participation, rigid_mass)
