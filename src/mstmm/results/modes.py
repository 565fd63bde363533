"""Undamped natural frequencies and mode shapes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import SelectionError
from ..io import write_csv
from ._base import Result, plot_with

__all__ = ["ModeShapes"]

_DOFS = ("x", "y", "z", "rx", "ry", "rz")


@dataclass(frozen=True)
class ModeShapes(Result):
    """Undamped modes of a model, base fixed.

    Attributes
    ----------
    frequencies_hz : ndarray, shape (nmodes,)
    shapes : ndarray, shape (nmodes, nbodies, 6)
        Motion of each body's centroid (x, y, z in m, rx, ry, rz in rad, global
        axes) in each mode, mass-normalised (φᵀ M φ = 1 with M the bodies' 6x6
        mass matrices at their centroids), sign chosen so that the largest entry
        is positive.
    bodies : tuple of str
    mass : ndarray, shape (nbodies, 6, 6), optional
        The bodies' mass matrices at their centroids (for energy shares).
    beams : tuple of str
        ``beams.NAME`` of the model's flexible beams (empty without beams).
    beam_xi : ndarray, shape (npoints,), optional
        Fractions of each beam's length (from its ``from`` end) where ``beam_shapes`` holds
        the mode shape.
    beam_shapes : ndarray, shape (nmodes, nbeams, npoints, 6), optional
        The motion of each beam's axis at ``beam_xi`` (global x, y, z, rx, ry, rz, same
        normalisation as ``shapes``): the beam's exact field at the mode
        (:func:`mstmm.analyses.modal.beam_modes.beam_deflections`).

    With beams, ``shapes`` are normalised with the beams' exact mass as well
    (xᵀ M_eff x = 1, M_eff = −∂D/∂Ω²) and ``mass`` is None.
    """

    frequencies_hz: np.ndarray
    shapes: np.ndarray
    bodies: tuple[str, ...]
    mass: np.ndarray | None = None
    beams: tuple[str, ...] = ()
    beam_xi: np.ndarray | None = None
    beam_shapes: np.ndarray | None = None

    def kinetic_energy_shares(self, mode: int) -> np.ndarray:
        """Share of mode ``mode``'s kinetic energy per body and DOF, (nbodies, 6), sums to 1.

        With φᵀMφ = 1 the share of body b, DOF i is φ_bi (M_b φ_b)_i: the
        diagonal terms of the energy, with the cross terms of each body's
        mass matrix split between the DOFs they couple.
        """
        if self.mass is None:
            raise SelectionError("these mode shapes carry no mass matrices; get them from "
                                 "Model.mode_shapes")
        phi = self.shapes[mode]
        energy = phi * np.einsum("bij,bj->bi", self.mass, phi)
        return energy / energy.sum()

    def dominant(self, mode: int) -> str:
        """``BODY.DOF (NN% of kinetic energy)`` of the largest share."""
        shares = self.kinetic_energy_shares(mode)
        b, d = np.unravel_index(np.argmax(shares), shares.shape)
        return f"{self.bodies[b]}.{_DOFS[d]} ({100 * shares[b, d]:.0f}% of kinetic energy)"

    def to_dict(self) -> dict:
        out = {"frequencies_hz": self.frequencies_hz.tolist(),
               "bodies": list(self.bodies),
               "reference": "body centroids, global axes; mass-normalised",
               "shapes": [{b: s[i].tolist() for i, b in enumerate(self.bodies)}
                          for s in self.shapes]}
        if self.beams and self.beam_shapes is not None and self.beam_xi is not None:
            # per mode, per beam: the axis motion at each xi, as for a body (x ... rz)
            out["beam_xi"] = self.beam_xi.tolist()
            out["beam_shapes"] = [{b: s[i].tolist() for i, b in enumerate(self.beams)}
                                  for s in self.beam_shapes]
        return out

    def to_csv(self, path) -> None:
        """One row per mode: frequency, then every body's six shape entries."""
        header = ["mode", "frequency_hz"] + [
            f"{b}.{d}_{'rad' if k >= 3 else 'm'}_per_sqrt_kg"
            for b in self.bodies for k, d in enumerate(_DOFS)]
        n = len(self.frequencies_hz)
        columns = [np.arange(1, n + 1), self.frequencies_hz, self.shapes.reshape(n, -1)]
        if self.beams and self.beam_shapes is not None and self.beam_xi is not None:
            # beams.NAME[xi].DOF, as the responses inside a beam are named
            header += [f"{b}[{x:g}].{d}_{'rad' if k >= 3 else 'm'}_per_sqrt_kg"
                       for b in self.beams for x in self.beam_xi for k, d in enumerate(_DOFS)]
            columns.append(self.beam_shapes.reshape(n, -1))
        write_csv(path, header, columns)

    def plot(self, ax=None):
        """Kinetic-energy share of each body in each mode (stacked bars); the figure."""
        return plot_with("summary.plot_mode_energy", self, ax=ax)
