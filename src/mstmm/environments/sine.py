"""Sinusoidal base motion: one frequency or a sweep, amplitude as displacement or acceleration."""

from __future__ import annotations

from dataclasses import dataclass

import re

import numpy as np

from ..errors import ModelError
from ..frequency import Frequency
from ..model.spec import DOFS
from ..units import to_si

__all__ = ["SineInput", "parse_amplitude"]


#: Accepted amplitude forms, by whether the excited DOF is a rotation.
_FORMS = {False: (("displacement", "length"), ("acceleration", "acceleration")),
          True: (("displacement", "angle"), ("acceleration", "angular_acceleration"))}
_EXAMPLES = {False: "'0.2 mm' (displacement) or '5 g' (acceleration)",
             True: "'0.5 deg' or '0.01 rad' (rotation) or '10 rad/s^2' (angular acceleration)"}


def parse_amplitude(text: str | float, rotation: bool = False,
                    option: str = "amplitude") -> tuple[float, str]:
    """Read a sine amplitude with its unit: ``"0.2 mm"``, ``"5 g"``; for a rotational
    base DOF ``"0.5 deg"``, ``"0.01 rad"`` or ``"10 rad/s^2"``.

    Returns the SI value (m, m/s², rad, rad/s²) and its kind: ``"displacement"``
    or ``"acceleration"``.  A number without a unit is refused (it could be a
    displacement or an acceleration), as is a unit of the wrong kind for the
    DOF (a length on a rotation, ``g`` on ``base.rx``), and any amplitude that is
    not finite and positive.

    >>> value, kind = parse_amplitude("5 g")
    >>> round(value, 5), kind
    (49.03325, 'acceleration')
    >>> parse_amplitude("0.5 deg", rotation=True)[1]
    'displacement'
    """
    forms = _EXAMPLES[rotation]
    if isinstance(text, bool) or not isinstance(text, (str, int, float)):
        raise ModelError(f"cannot read amplitude {text!r}; write {forms}", option)
    if isinstance(text, (int, float)) or not re.search(r"[A-Za-z°]", text):
        raise ModelError(f"amplitude {text!r} has no unit; write {forms}", option)
    for kind, dimension in _FORMS[rotation]:
        try:
            value = to_si(text, dimension, option)
        except ModelError as exc:
            if _unit_reads_as(text, dimension):  # the unit fits: the number is the problem
                raise ModelError(f"amplitude {exc.message}", option) from None
            continue
        if not (np.isfinite(value) and value > 0):
            raise ModelError(f"amplitude {text!r} must be finite and > 0", option)
        return value, kind
    other = _EXAMPLES[not rotation]
    hint = (f" (that is an amplitude for a {'translational' if rotation else 'rotational'} "
            "DOF)") if any(_reads_as(text, d) for _, d in _FORMS[not rotation]) else ""
    kind_of_dof = "rotational" if rotation else "translational"
    raise ModelError(f"cannot read amplitude {text!r} for a {kind_of_dof} base DOF{hint}; "
                     f"write {forms}" + ("" if hint else f", not {other}"), option)


def _unit_reads_as(text: str, dimension: str) -> bool:
    """Whether the unit of ``text`` (its number replaced by 1) is one of ``dimension``."""
    number = re.match(r"\s*[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?", text)
    if number is None or number.end() == len(text):
        return False
    return _reads_as("1" + text[number.end():], dimension)


def _reads_as(text: str, dimension: str) -> bool:
    try:
        to_si(text, dimension)
    except ModelError:
        return False
    return True


@dataclass(frozen=True)
class SineInput:
    """Sinusoidal motion of one base DOF, w(t) = W sin(Ωt), at each frequency.

    Attributes
    ----------
    frequency : Frequency
    amplitude : float
        SI amplitude of ``kind``: m (or rad) for displacement, m/s² (rad/s²) for acceleration.
    kind : {"displacement", "acceleration"}
    excite : str
        Base DOF, e.g. ``base.y``.
    """

    frequency: Frequency
    amplitude: float
    kind: str = "displacement"
    excite: str = "base.y"

    def __post_init__(self) -> None:
        if self.kind not in ("displacement", "acceleration"):
            raise ModelError(f"unknown amplitude kind {self.kind!r}; use 'displacement' or "
                             "'acceleration'", "amplitude")
        if not (np.isfinite(self.amplitude) and self.amplitude > 0):
            raise ModelError(f"the sine amplitude must be finite and > 0, got {self.amplitude!r}",
                             "amplitude")
        if np.any(self.frequency.hz <= 0):
            raise ModelError("sine frequencies must be > 0 Hz", "frequency")

    @classmethod
    def parse(cls, freq: str, amplitude: str, excite: str = "base.y",
              log: bool | None = None) -> "SineInput":
        """From ``"START:STOP:N"`` (or ``"F"``) Hz and an amplitude with its unit."""
        dof = excite.rsplit(".", 1)[-1]
        rotation = dof in DOFS and DOFS.index(dof) >= 3
        value, kind = parse_amplitude(amplitude, rotation)
        return cls(Frequency.parse(freq, log=log), value, kind, excite)

    @property
    def displacement(self) -> np.ndarray:
        """Base displacement amplitude at each frequency, m (or rad)."""
        if self.kind == "displacement":
            return np.full(len(self.frequency), self.amplitude)
        return self.amplitude / self.frequency.omega**2
