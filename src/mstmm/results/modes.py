"""Undamped natural frequencies and mode shapes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..io import write_csv
from ._base import ResultMixin

__all__ = ["ModeShapes"]

_DOFS = ("x", "y", "z", "rx", "ry", "rz")


@dataclass(frozen=True)
class ModeShapes(ResultMixin):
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
    """

    frequencies_hz: np.ndarray
    shapes: np.ndarray
    bodies: tuple[str, ...]

    def to_dict(self) -> dict:
        return {"frequencies_hz": self.frequencies_hz.tolist(),
                "bodies": list(self.bodies),
                "reference": "body centroids, global axes; mass-normalised",
                "shapes": [{b: s[i].tolist() for i, b in enumerate(self.bodies)}
                           for s in self.shapes]}

    def to_csv(self, path) -> None:
        """One row per mode: frequency, then every body's six shape entries."""
        header = ["mode", "frequency_hz"] + [
            f"{b}.{d}_{'rad' if k >= 3 else 'm'}_per_sqrt_kg"
            for b in self.bodies for k, d in enumerate(_DOFS)]
        n = len(self.frequencies_hz)
        write_csv(path, header, [np.arange(1, n + 1), self.frequencies_hz,
                                 self.shapes.reshape(n, -1)])
