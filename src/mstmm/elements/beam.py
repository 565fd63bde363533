"""A uniform spatial beam: its exact 12x12 dynamic stiffness D(Ω), vectorised over Ω.

In the beam's local axes (x along ``from`` → ``to``, y and z the section's axes) the
12 end DOFs (u, v, w, θx, θy, θz at ``from``, then at ``to``) separate into four
families, each exact (distributed mass, no discretisation):

* axial (u): EA, ρA, β = ΩL √(ρ/E);
* torsion (θx): GJ, ρ(Iy + Iz), β = ΩL √(ρ(Iy + Iz)/(GJ));
* bending in the xy plane (v, θz = v'): EIz, ρA, β⁴ = ρAΩ²L⁴/(EIz);
* bending in the xz plane (w, θy = −w'): EIy, ρA, β⁴ = ρAΩ²L⁴/(EIy)

(Euler–Bernoulli: no shear deformation, no rotary inertia).  With ``theory =
"timoshenko"`` each bending plane is the exact Timoshenko member (shear rigidity κGA,
rotary inertia ρIz or ρIy; ψ the section rotation in place of v′, −w′), solved by
`.timoshenko.TimoshenkoPlane`.  A loss factor η makes the
moduli E(1 + iη), G(1 + iη) in damped solves (hysteretic damping, as for the mounts).  The entries are the
classical frequency-dependent stiffnesses (e.g. axial (EA/L) β cot β); they are
evaluated by `.beam_functions`, stably at every β.  D(Ω) = K_static + ΔD(Ω): the static
part has the rigid motions in its null space exactly, ΔD keeps full relative precision
as Ω → 0, and `rigid_forces` (the end forces of a rigid motion, O(Ω²)) is formed from ΔD
alone, which keeps the Riccati condensation free of the cancellation K − K(A + K)⁻¹K.

Force convention: D maps the end motions to the wrenches applied *to* the beam at its
ends; the beam applies −D u to the bodies it is welded to.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import ModelError
from ..model.beams import BeamSpec
from . import beam_functions as bf
from .kinematics import point_map
from .timoshenko import TimoshenkoPlane, timoshenko_plane

__all__ = ["BeamElement"]

# local DOF indices: end 1 = 0..5, end 2 = 6..11, each (u, v, w, θx, θy, θz)
_AXIAL_DOFS = (0, 6)
_TORSION_DOFS = (3, 9)
_PLANE_XY = ((1, 5, 7, 11), np.array([1.0, 1.0, 1.0, 1.0]))    # θz = v'
_PLANE_XZ = ((2, 4, 8, 10), np.array([1.0, -1.0, 1.0, -1.0]))  # θy = −w'


class BeamElement:
    """The dynamic stiffness of one beam of a model.

    Parameters
    ----------
    spec : BeamSpec

    Examples
    --------
    >>> import numpy as np
    >>> from mstmm.model.beams import BeamSpec
    >>> spec = BeamSpec("b", ("base", "tip"), np.zeros(3), np.array([0.5, 0, 0]),
    ...                 E=70e9, G=26e9, density=2700.0, area=1e-4, Iy=1e-9, Iz=2e-9,
    ...                 J=2e-9, axes=np.eye(3))
    >>> d = BeamElement(spec).dynamic_stiffness(np.array([0.0]))[0]
    >>> round(float(d[1, 1] / (12 * 70e9 * 2e-9 / 0.5**3)), 12)   # 12 EIz/L³
    1.0
    """

    def __init__(self, spec: BeamSpec) -> None:
        self.spec = spec
        self.name = spec.name
        self.length = float(np.linalg.norm(spec.end - spec.start))
        lam = np.asarray(spec.axes, dtype=float)
        self._g12 = np.kron(np.eye(4), lam)   # global → local, 12 DOFs
        self._g6 = np.kron(np.eye(2), lam)
        s = spec
        rho_ip = s.density * (s.Iy + s.Iz)
        L = self.length
        # β per unit Ω (axial, torsion) and per unit √Ω (bending planes)
        self._axial = (s.E * s.area / L, L * np.sqrt(s.density / s.E))
        self._torsion = (s.G * s.J / L, L * np.sqrt(rho_ip / (s.G * s.J)))
        self._bend_z = (s.E * s.Iz / L, L * (s.density * s.area / (s.E * s.Iz)) ** 0.25)
        self._bend_y = (s.E * s.Iy / L, L * (s.density * s.area / (s.E * s.Iy)) ** 0.25)
        # Timoshenko: the bending planes (xy: EIz, ρIz; xz: EIy, ρIy) solved exactly
        self._planes: tuple[TimoshenkoPlane, TimoshenkoPlane] | None = None
        if s.theory == "timoshenko":
            if not s.shear_coefficient or s.shear_coefficient <= 0:
                raise ModelError("a Timoshenko beam needs a positive shear_coefficient "
                                 "(0.85 for a rectangle, about 0.9 for a circle)",
                                 f"beams.{s.name}.shear_coefficient")
            shear = float(s.shear_coefficient) * s.G * s.area
            self._planes = (
                timoshenko_plane(s.E * s.Iz, shear, s.density * s.area, s.density * s.Iz, L),
                timoshenko_plane(s.E * s.Iy, shear, s.density * s.area, s.density * s.Iy, L))
        self._static = self._evaluate(np.zeros(1), False, dynamic_part=False)[0]  # K_static
        self._last: tuple[tuple, np.ndarray] | None = None   # (key, ΔD) of the last call

    def __getstate__(self) -> dict:
        # the last evaluation (megabytes at a few thousand frequencies) is not sent to
        # study workers
        return {**self.__dict__, "_last": None}

    @property
    def mass(self) -> float:
        return self.spec.density * self.spec.area * self.length

    # -- local matrices -------------------------------------------------------

    def _local(self, omega: np.ndarray, dynamic_part: bool, damped: bool = False
               ) -> np.ndarray:
        """(nf, 12, 12) local D (or ΔD = D − K_static with ``dynamic_part``); ``damped``:
        with the complex moduli E(1 + iη), G(1 + iη) (complex β, principal roots).

        D is formed as K_static (1 + iη) + ΔD from the one evaluation of ΔD, which is
        kept for the next call at the same frequencies: a sweep asks for D and for the
        rigid-body forces (ΔD) of each beam at every frequency.
        """
        omega = np.abs(np.asarray(omega, dtype=float))
        key = (omega.tobytes(), bool(damped and self.spec.loss_factor))
        if self._last is None or self._last[0] != key:
            delta = self._evaluate(omega, damped)
            delta.flags.writeable = False                 # shared by the callers
            self._last = (key, delta)
        delta = self._last[1]
        if dynamic_part:
            return delta
        eta = self.spec.loss_factor if damped else 0.0
        return delta + self._static * (1 + 1j * eta if eta else 1.0)

    def _evaluate(self, omega: np.ndarray, damped: bool, dynamic_part: bool = True
                  ) -> np.ndarray:
        """(nf, 12, 12) local ΔD (or D) evaluated (``omega`` ≥ 0)."""
        eta = self.spec.loss_factor if damped else 0.0
        modulus: complex | float = 1 + 1j * eta if eta else 1.0
        out = np.zeros((len(omega), 12, 12), complex if eta else float)
        for (stiff, per), dofs in ((self._axial, _AXIAL_DOFS), (self._torsion, _TORSION_DOFS)):
            beta = per * omega / np.sqrt(modulus)
            d11 = stiff * modulus * bf.evaluate(bf.AXIAL, (0, 0), beta, dynamic_part)
            d12 = stiff * modulus * bf.evaluate(bf.AXIAL, (0, 1), beta, dynamic_part)
            i, j = dofs
            out[:, i, i] = out[:, j, j] = d11
            out[:, i, j] = out[:, j, i] = d12
        if self._planes is not None:
            for timoshenko, (plane, sign) in zip(self._planes, (_PLANE_XY, _PLANE_XZ)):
                block = timoshenko.matrix(omega**2 / modulus, dynamic_part) * modulus
                idx = np.array(plane)
                out[:, idx[:, None], idx[None, :]] = block * np.outer(sign, sign)
            return out
        L = self.length
        scale = np.array([1 / L, 1.0, 1 / L, 1.0])
        for (stiff, per), (plane, sign) in ((self._bend_z, _PLANE_XY), (self._bend_y, _PLANE_XZ)):
            beta = per * np.sqrt(omega) / modulus ** 0.25
            block = np.zeros((len(omega), 4, 4), out.dtype)
            for (r, c), _ in bf.BENDING.static.items():
                value = bf.evaluate(bf.BENDING, (r, c), beta, dynamic_part)
                block[:, r, c] = block[:, c, r] = value
            # mirror symmetry: D33 = D11, D34 = −D12, D44 = D22
            block[:, 2, 2], block[:, 3, 3] = block[:, 0, 0], block[:, 1, 1]
            block[:, 2, 3] = block[:, 3, 2] = -block[:, 0, 1]
            factor = stiff * modulus * (scale * sign)[:, None] * (scale * sign)[None, :]
            idx = np.array(plane)
            out[:, idx[:, None], idx[None, :]] = block * factor
        return out

    def _rigid_local(self, fixed_end: int) -> np.ndarray:
        """(12, 6) local end motions of a rigid motion of end ``fixed_end`` (0 or 1)."""
        offset = np.array([self.length if fixed_end == 0 else -self.length, 0.0, 0.0])
        out = np.zeros((12, 6))
        own, other = (slice(0, 6), slice(6, 12)) if fixed_end == 0 else (slice(6, 12),
                                                                         slice(0, 6))
        out[own] = np.eye(6)
        out[other] = point_map(offset)
        return out

    # -- global matrices ------------------------------------------------------

    def dynamic_stiffness(self, omega: np.ndarray, damped: bool = False) -> np.ndarray:
        """(nf, 12, 12) D(Ω) in global axes, DOFs (x, y, z, rx, ry, rz) at ``from`` then
        at ``to``: real, or complex with ``damped`` and a loss factor."""
        local = self._local(omega, False, damped)
        return self._g12.T @ local @ self._g12

    def dynamic_part(self, omega: np.ndarray, damped: bool = False) -> np.ndarray:
        """(nf, 12, 12) D(Ω) − D(0) in global axes, to full relative precision."""
        return self._g12.T @ self._local(omega, True, damped) @ self._g12

    def rigid_forces(self, omega: np.ndarray, fixed_end: int, damped: bool = False
                     ) -> np.ndarray:
        """(nf, 12, 6) D(Ω) applied to the rigid motions of end ``fixed_end`` (global
        6-vectors at that end point), from ΔD alone (the static part gives exactly 0)."""
        local = self._local(omega, True, damped) @ self._rigid_local(fixed_end)
        return self._g12.T @ local @ self._g6

    def end_points(self) -> tuple[np.ndarray, np.ndarray]:
        return self.spec.start, self.spec.end

    def point(self, xi: float) -> np.ndarray:
        """The point at the fraction ``xi`` of the length from ``from``."""
        return self.spec.start + xi * (self.spec.end - self.spec.start)

    def interior_map(self, xi: float, omega: np.ndarray, damped: bool = True) -> np.ndarray:
        """(nf, 6, 12): the motion (global, at `point` (xi)) per end motions (global 6-vectors
        at ``from`` then at ``to``): the field solution of the beam between its ends.

        The beam is cut at ξ into two exact beams a = [0, ξ], b = [ξ, 1] joined by a
        massless node, whose equilibrium (D_a,22 + D_b,11) u = −D_a,21 u₁ − D_b,12 u₂ gives
        its motion: the same stable D(Ω) as the ends, no growing exponentials.
        """
        omega = np.asarray(omega, dtype=float)
        out = np.zeros((len(omega), 6, 12), complex if damped and self.spec.loss_factor
                       else float)
        if xi <= 0.0 or xi >= 1.0:
            out[:, range(6), range(6) if xi <= 0.0 else range(6, 12)] = 1.0
            return out
        middle = self.point(xi)
        a = BeamElement(dataclasses.replace(self.spec, end=middle))
        b = BeamElement(dataclasses.replace(self.spec, start=middle))
        da, db = a.dynamic_stiffness(omega, damped), b.dynamic_stiffness(omega, damped)
        node = da[:, 6:, 6:] + db[:, :6, :6]
        out[:, :, :6] = -np.linalg.solve(node, da[:, 6:, :6])
        out[:, :, 6:] = -np.linalg.solve(node, db[:, :6, 6:])
        return out

    # -- Wittrick–Williams ----------------------------------------------------

    def _betas(self, omega: np.ndarray):
        omega = np.abs(np.asarray(omega, dtype=float))
        return ((bf.AXIAL, self._axial[1] * omega), (bf.AXIAL, self._torsion[1] * omega),
                (bf.BENDING, self._bend_z[1] * np.sqrt(omega)),
                (bf.BENDING, self._bend_y[1] * np.sqrt(omega)))

    def clamped_count(self, omega: np.ndarray) -> np.ndarray:
        """J₀: natural frequencies of the beam clamped at both ends below each Ω."""
        total = np.zeros(len(np.atleast_1d(omega)), dtype=int)
        for family, beta in self._betas(omega):
            if family is bf.BENDING and self._planes is not None:
                continue
            total += (bf.bending_clamped_count(beta) if family is bf.BENDING
                      else bf.axial_clamped_count(beta))
        for plane in self._planes or ():
            total += plane.clamped_count(np.atleast_1d(omega).astype(float) ** 2)
        return total

    def pole_factor(self, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Sign and log| f(Ω) |, f the product of the families' normalised clamped–clamped
        characteristic functions: det D_system · f has no poles (they cancel D's)."""
        sign = np.ones(len(np.atleast_1d(omega)))
        log = np.zeros(len(sign))
        for family, beta in self._betas(omega):
            if family is bf.BENDING and self._planes is not None:
                continue
            s, g = bf.pole_factor(family, beta)
            sign, log = sign * s, log + g
        for plane in self._planes or ():
            s, g = plane.pole_factor(np.atleast_1d(omega).astype(float) ** 2)
            sign, log = sign * s, log + g
        return sign, log
