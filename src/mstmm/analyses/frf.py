"""Frequency responses per unit base motion."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..errors import SelectionError
from ..model.spec import ModelSpec
from .selection import ResponsePoint, parse_excitation, parse_response

__all__ = ["QUANTITIES", "response_units", "select_responses"]

#: Response quantity -> power of iΩ applied to the displacement response.
QUANTITIES = {"displacement": 0, "velocity": 1, "acceleration": 2}


def select_responses(motion: np.ndarray, omega: np.ndarray, spec: ModelSpec, excite: str,
                     responses: Sequence[str], quantity: str = "displacement") -> np.ndarray:
    """Pick response DOFs out of the motion of every body.

    Parameters
    ----------
    motion : ndarray, shape (nf, nbodies, 6, 6)
        Centroid motions per unit base motion, as returned by the solvers.
    omega : ndarray, shape (nf,)
    spec : ModelSpec
    excite : str
        ``base.DOF``.
    responses : sequence of str
        ``BODY.DOF`` or ``BODY.POINT.DOF``.
    quantity : {"displacement", "velocity", "acceleration"}
        The response is multiplied by (iΩ)^n; the input stays a base
        displacement (or rotation).

    Returns
    -------
    ndarray, shape (nf, nresp), complex
    """
    if quantity not in QUANTITIES:
        raise SelectionError(f"unknown quantity {quantity!r}; use one of {', '.join(QUANTITIES)}")
    column = parse_excitation(excite)
    index = {name: i for i, name in enumerate(spec.bodies)}
    points = [parse_response(name, spec) for name in responses]
    out = np.stack([motion[:, index[p.body], :, column] @ p.selector for p in points], axis=1)
    return out * ((1j * omega) ** QUANTITIES[quantity])[:, None]


def response_units(point: ResponsePoint, excite: str, quantity: str) -> str:
    """SI units of one FRF, e.g. ``"(m/s^2)/m"``."""
    base = "rad" if parse_excitation(excite) >= 3 else "m"
    unit = "rad" if point.is_rotation else "m"
    suffix = {"displacement": "", "velocity": "/s", "acceleration": "/s^2"}[quantity]
    return f"({unit}{suffix})/{base}" if suffix else f"{unit}/{base}"
