"""Frequency responses per unit base motion."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ...errors import SelectionError
from ...frequency import Frequency
from ...model import ModelSpec
from ...results.frf import FrequencyResponse
from ...units import quantity_unit
from ..conventions import default_per, squeeze_responses
from ..protocols import SupportsBaseResponse
from .mount_response import mount_deflection, mount_force
from ..beam_points import BeamPoint, beam_motion
from ..selection import MountPoint, ResponsePoint, parse_excitation, parse_response

__all__ = ["PER", "FRF_QUANTITIES", "SolverFrf", "frequency_response", "response_units",
           "select_responses"]

#: Response quantity -> power of iΩ applied to the displacement response.  ``force``
#: is for mount responses only (``joints.J.mounts[i].DOF``): dynamic stiffness × deflection.
FRF_QUANTITIES = {"displacement": 0, "velocity": 1, "acceleration": 2, "force": 0}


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
    if quantity not in FRF_QUANTITIES:
        raise SelectionError(f"unknown quantity {quantity!r}; use one of {', '.join(FRF_QUANTITIES)}")
    if quantity == "force":
        raise SelectionError(f"quantity 'force' is for mount responses "
                             f"(joints.J.mounts[i].DOF), not {points[0].name!r}")
    index = {name: i for i, name in enumerate(bodies)}
    out = np.stack([motion[:, index[p.body]] @ p.selector for p in points], axis=1)
    return out * ((1j * omega) ** FRF_QUANTITIES[quantity])[:, None]


#: What an FRF is per: unit base displacement (or rotation) or unit base acceleration.
PER = ("displacement", "acceleration")


def response_units(point: ResponsePoint | MountPoint | BeamPoint, excite: str, quantity: str,
                   per: str = "displacement") -> str:
    """SI units of one FRF, e.g. ``"(m/s^2)/m"``; ``"1"`` for a transmissibility."""
    rotation_in = parse_excitation(excite) >= 3
    unit = quantity_unit(point.is_rotation, quantity, si=True)
    base = quantity_unit(rotation_in, per, si=True)
    if unit == base:
        return "1"
    def wrap(u: str) -> str:
        return f"({u})" if "/" in u else u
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
        ``BODY.DOF``, ``BODY.POINT.DOF``, or a mount deflection
        ``joints.J.mounts[i].DOF`` (``joints.J.DOF`` for a single spring-damper; see
        :mod:`mstmm.analyses.frequency.mount_response`).
    quantity : {"displacement", "velocity", "acceleration", "force"}
        ``force`` (N, or N*m for rotations) is for mount responses only.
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
    if quantity not in FRF_QUANTITIES:
        raise SelectionError(f"unknown quantity {quantity!r}; use one of {', '.join(FRF_QUANTITIES)}")
    if per not in PER:
        raise SelectionError(f"unknown per {per!r}; use one of {', '.join(PER)}")
    if quantity == "force":
        bad = [p.name for p in points if not isinstance(p, MountPoint)]
        if bad:
            raise SelectionError(f"quantity 'force' is for mount responses "
                                 f"(joints.J.mounts[i].DOF), not {bad[0]!r}")
    bodies = list(dict.fromkeys(b for p in points for b in p.bodies))
    omega = frequency.omega
    motion = (solver.base_response(omega, bodies=bodies, columns=[column])[..., 0] if bodies
              else np.zeros((len(omega), 0, 6), complex))
    values = np.zeros((len(omega), len(points)), complex)
    on_bodies = [k for k, p in enumerate(points) if isinstance(p, ResponsePoint)]
    on_mounts = [k for k, p in enumerate(points) if isinstance(p, MountPoint)]
    on_beams = [k for k, p in enumerate(points) if isinstance(p, BeamPoint)]
    if on_bodies:
        values[:, on_bodies] = select_responses(
            motion, omega, bodies, [p for p in points if isinstance(p, ResponsePoint)], quantity)
    if on_beams:  # beams.NAME[xi].DOF: the beam's field solution between its ends
        values[:, on_beams] = beam_motion(motion, bodies,
                                          [p for p in points if isinstance(p, BeamPoint)],
                                          column, omega) * (
            (1j * omega) ** FRF_QUANTITIES[quantity])[:, None]
    if on_mounts:
        mounts = [p for p in points if isinstance(p, MountPoint)]
        delta = mount_deflection(motion, bodies, mounts, column)
        values[:, on_mounts] = (mount_force(spec, mounts, omega, delta) if quantity == "force"
                                else delta * ((1j * omega) ** FRF_QUANTITIES[quantity])[:, None])
    if per == "acceleration":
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
                           quantity: str = "displacement",
                           per: str | None = None) -> FrequencyResponse:
        if method not in (None, self.method):
            raise SelectionError(f"this model answers with method {self.method!r} only")
        frequency = freq_hz if isinstance(freq_hz, Frequency) else Frequency(freq_hz)
        names = [response] if isinstance(response, str) else list(response)
        return frequency_response(self.spec, self.solver, frequency, excite, names, quantity,
                                  self.method, default_per(quantity, per))

    def natural_frequencies(self, max_hz: float) -> np.ndarray:
        """Undamped natural frequencies below ``max_hz`` (Hz), as `Model.natural_frequencies`
        (the adaptive PSD integrals need them for tabulated joints)."""
        from ..modal.search import find_natural_frequencies
        solver = getattr(self.solver, "riccati_solver", self.solver)
        return find_natural_frequencies(solver, 2 * np.pi * float(max_hz)) / (2 * np.pi)

    def frf(self, freq_hz, excite: str = "base.y", response: str | Sequence[str] = (),
            method: str | None = None, quantity: str = "displacement",
            per: str | None = None, squeeze: bool | None = None) -> np.ndarray:
        result = self.frequency_response(freq_hz, excite, response, method, quantity, per)
        return squeeze_responses(result.values, response, squeeze)
