"""Beams in the Riccati sweep: a two-ended element entered through its dynamic stiffness.

A beam welded to body c (child) at P_c and to body p (parent) at P_p, with D(Ω) in the
end order (c, p), applies −L_cᵀ(D_cc L_c x_c + D_cp L_p x_p) to c, L = point_map(P − C).
With D̃ = blockdiag(L_c, L_p)ᵀ D blockdiag(L_c, L_p) the child's pivot gains D̃_cc and
its coupling −D̃_cp, exactly as a hinge's L_cᵀ Ẑ L_c and L_cᵀ Ẑ L_p; the solve and the
back-substitution are unchanged.  The impedance passed to the parent is

    S = D̃_pp − D̃_pc Π⁻¹ D̃_cp,      Π = A_c + D̃_cc,

which cancels catastrophically at low frequency if formed so.  With T the rigid map
x_c = T x_p (T = point_map(C_c − C_p), the transpose of the hinge's ``transfer_t``) and
R̃ = D̃ [T; I] the end forces of the beam moving rigidly with p (O(Ω²), from ΔD = D − K_static alone,
`mstmm.elements.beam.BeamElement.rigid_forces`), D̃ symmetric gives exactly

    S = Tᵀ A_c Y_Q + R̃_p + Tᵀ R̃_c − R̃_cᵀ T + R̃_cᵀ Y_Q,     Y_Q = Π⁻¹ Q.

The first term is what the condense kernel already returns for a hinge; the others are
the `HingeBeam.correction`, small where the cancellation would have struck.  Joints in
parallel with the beam contribute nothing to R̃ (their static null space is rigid), so the
correction holds for the sum.

A beam to the base adds D̃_cc to the body's impedance and −L_cᵀ D_cb L_b per unit base
motion to its forcing (L_b = point_map(P_b), the base motion given at the origin).
"""

from __future__ import annotations

import numpy as np

from ...elements.beam import BeamElement
from ...elements.kinematics import point_map

__all__ = ["BaseBeam", "HingeBeam", "clamped_count", "pole_factor"]


def _blocks(beam: BeamElement, body_end: int):
    own = slice(0, 6) if body_end == 0 else slice(6, 12)
    other = slice(6, 12) if body_end == 0 else slice(0, 6)
    return own, other


class BaseBeam:
    """A beam between a body (end ``body_end``) and the base."""

    def __init__(self, beam: BeamElement, body_end: int, centroid: np.ndarray) -> None:
        self.beam, self.body_end = beam, body_end
        points = beam.end_points()
        self.lever = point_map(points[body_end] - centroid)
        self.lever_base = point_map(np.asarray(points[1 - body_end]))

    def terms(self, omega: np.ndarray, damped: bool) -> tuple[np.ndarray, np.ndarray]:
        """(impedance added to the body, forcing per unit base motion), (nf, 6, 6) each."""
        d = self.beam.dynamic_stiffness(omega, damped)
        own, other = _blocks(self.beam, self.body_end)
        lt = self.lever.T
        return lt @ d[:, own, own] @ self.lever, -(lt @ d[:, own, other] @ self.lever_base)


class HingeBeam:
    """A beam between a child body (end ``child_end``) and its parent."""

    def __init__(self, beam: BeamElement, child_end: int, child_centroid: np.ndarray,
                 parent_centroid: np.ndarray) -> None:
        self.beam, self.child_end = beam, child_end
        points = beam.end_points()
        self.to_child = point_map(points[child_end] - child_centroid)
        self.to_parent = point_map(points[1 - child_end] - parent_centroid)
        self.rigid = point_map(child_centroid - parent_centroid)   # T

    def parts(self, omega: np.ndarray, damped: bool) -> tuple[np.ndarray, ...]:
        """(pivot D̃_cc, coupling −D̃_cp, R̃_c, R̃_p), each (nf, 6, 6); ``damped``: with the
        beam's loss factor (undamped sweeps, the mode counts, take it without)."""
        d = self.beam.dynamic_stiffness(omega, damped)
        own, other = _blocks(self.beam, self.child_end)
        r = self.beam.rigid_forces(omega, 1 - self.child_end, damped)  # rigid with the parent
        lc, lp = self.to_child, self.to_parent
        return (lc.T @ d[:, own, own] @ lc, -(lc.T @ d[:, own, other] @ lp),
                lc.T @ r[:, own] @ lp, lp.T @ r[:, other] @ lp)

    def correction(self, r_child: np.ndarray, r_parent: np.ndarray, yq: np.ndarray
                   ) -> np.ndarray:
        """S − Tᵀ A_c Y_Q for the gains ``yq`` (nf, 6, 6)."""
        t = self.rigid
        return (r_parent + t.T @ r_child - np.swapaxes(r_child, -1, -2) @ t
                + np.swapaxes(r_child, -1, -2) @ yq)


def clamped_count(beams, omega: np.ndarray) -> np.ndarray:
    """Σ J₀ over ``beams`` (BeamElement): their clamped–clamped frequencies below Ω."""
    total = np.zeros(len(omega), dtype=int)
    for beam in beams:
        total += beam.clamped_count(omega)
    return total


def pole_factor(beams, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Sign and log|∏ f| over ``beams``: det D · ∏ f has no poles."""
    sign, log = np.ones(len(omega)), np.zeros(len(omega))
    for beam in beams:
        s, g = beam.pole_factor(omega)
        sign, log = sign * s, log + g
    return sign, log
