"""Frequency responses per unit base motion."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..errors import SelectionError
from .selection import ResponsePoint, parse_excitation

__all__ = ["QUANTITIES", "response_units", "select_responses"]

#: Response quantity -> power of iΩ applied to the displacement response.
QUANTITIES = {"displacement": 0, "velocity": 1, "acceleration": 2}


def select_responses(motion: np.ndarray, omega: np.ndarray, bodies: Sequence[str],
                     points: Sequence[ResponsePoint], quantity: str = "displacement") -> np.ndarray:
    """Response DOFs from the centroid motions of the bodies that carry them.

    Parameters
    ----------
    motion : ndarray, shape (nf, nbodies, 6)
        Centroid motion of each of ``bodies`` per unit base motion.
    omega : ndarray, shape (nf,)
    bodies : sequence of str
    points : sequence of ResponsePoint
    quantity : {"displacement", "velocity", "acceleration"}
        The response is multiplied by (iΩ)^n; the input stays a base
        displacement (or rotation).

    Returns
    -------
    ndarray, shape (nf, npoints), complex
    """
    if quantity not in QUANTITIES:
        raise SelectionError(f"unknown quantity {quantity!r}; use one of {', '.join(QUANTITIES)}")
    index = {name: i for i, name in enumerate(bodies)}
    out = np.stack([motion[:, index[p.body]] @ p.selector for p in points], axis=1)
    return out * ((1j * omega) ** QUANTITIES[quantity])[:, None]


def response_units(point: ResponsePoint, excite: str, quantity: str) -> str:
    """SI units of one FRF, e.g. ``"(m/s^2)/m"``."""
    base = "rad" if parse_excitation(excite) >= 3 else "m"
    unit = "rad" if point.is_rotation else "m"
    suffix = {"displacement": "", "velocity": "/s", "acceleration": "/s^2"}[quantity]
    return f"({unit}{suffix})/{base}" if suffix else f"{unit}/{base}"
