"""Frequency responses per unit base motion."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..errors import SelectionError
from ..frequency import Frequency
from ..model import ModelSpec
from ..results.frf import FrequencyResponse
from ..units import quantity_unit
from .protocols import SupportsBaseResponse
from .selection import ResponsePoint, parse_excitation, parse_response

__all__ = ["PER", "QUANTITIES", "SolverFrf", "frequency_response", "response_units",
           "select_responses"]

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


#: What an FRF is per: unit base displacement (or rotation) or unit base acceleration.
PER = ("displacement", "acceleration")


def response_units(point: ResponsePoint, excite: str, quantity: str,
                   per: str = "displacement") -> str:
    """SI units of one FRF, e.g. ``"(m/s^2)/m"``; ``"1"`` for a transmissibility."""
    rotation_in = parse_excitation(excite) >= 3
    unit = quantity_unit(point.is_rotation, quantity, si=True)
    base = quantity_unit(rotation_in, per, si=True)
    if unit == base:
        return "1"
    wrap = (lambda u: f"({u})" if "/" in u else u)
    return f"{wrap(unit)}/{wrap(base)}"


def frequency_response(spec: ModelSpec, solver: SupportsBaseResponse, frequency: Frequency,
                       excite: str, responses: Sequence[str], quantity: str = "displacement",
                       method: str = "mstmm", per: str = "displacement") -> FrequencyResponse:
    """FRFs of ``responses`` per unit motion of the base DOF ``excite``.

    Parameters
    ----------
    spec : ModelSpec
    solver : SupportsBaseResponse
        Gives centroid motions per unit base motion (a `RiccatiSolver`, a
        `NewtonEulerModel`, or one member of a design batch).
    frequency : Frequency
    excite : str
        ``base.x`` ... ``base.rz``.
    responses : sequence of str
        ``BODY.DOF`` or ``BODY.POINT.DOF``.
    quantity : {"displacement", "velocity", "acceleration"}
    method : str
        Label stored in the result.
    per : {"displacement", "acceleration"}
        Per unit base displacement (rotation), or per unit base acceleration:
        with ``quantity="acceleration"`` the latter is the transmissibility
        (acceleration out over acceleration in, dimensionless).
    """
    names = list(responses)
    if not names or not all(isinstance(n, str) and n for n in names):
        raise SelectionError("give at least one response, e.g. response='platform.y'")
    points = [parse_response(name, spec) for name in names]
    column = parse_excitation(excite)
    if quantity not in QUANTITIES:
        raise SelectionError(f"unknown quantity {quantity!r}; use one of {', '.join(QUANTITIES)}")
    bodies = list(dict.fromkeys(p.body for p in points))
    motion = solver.base_response(frequency.omega, bodies=bodies, columns=[column])[..., 0]
    if per not in PER:
        raise SelectionError(f"unknown per {per!r}; use one of {', '.join(PER)}")
    values = select_responses(motion, frequency.omega, bodies, points, quantity)
    if per == "acceleration":
        omega = frequency.omega
        if np.any(omega == 0):
            raise SelectionError("an FRF per unit base acceleration is undefined at 0 Hz; "
                                 "start the frequencies above 0")
        values = values / (-omega**2)[:, None]
    return FrequencyResponse(frequency, values, tuple(names), excite, quantity,
                             tuple(response_units(p, excite, quantity, per) for p in points),
                             method, per)


class SolverFrf:
    """``frf`` / ``frequency_response`` of one model from any `SupportsBaseResponse` solver.

    This is how studies run the analyses on one member of a design batch
    without going through the `Model` facade.
    """

    def __init__(self, spec: ModelSpec, solver: SupportsBaseResponse,
                 method: str = "mstmm") -> None:
        self.spec, self.solver, self.method = spec, solver, method

    def frequency_response(self, freq_hz, excite: str = "base.y",
                           response: str | Sequence[str] = (), method: str | None = None,
                           quantity: str = "displacement") -> FrequencyResponse:
        if method not in (None, self.method):
            raise SelectionError(f"this model answers with method {self.method!r} only")
        frequency = freq_hz if isinstance(freq_hz, Frequency) else Frequency(freq_hz)
        names = [response] if isinstance(response, str) else list(response)
        return frequency_response(self.spec, self.solver, frequency, excite, names, quantity,
                                  self.method)

    def frf(self, freq_hz, excite: str = "base.y", response: str | Sequence[str] = (),
            method: str | None = None, quantity: str = "displacement") -> np.ndarray:
        result = self.frequency_response(freq_hz, excite, response, method, quantity)
        return result.values[:, 0] if isinstance(response, str) else result.values
