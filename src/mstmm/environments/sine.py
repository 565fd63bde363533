"""Sinusoidal base motion: one frequency or a sweep, amplitude as displacement or acceleration."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import MstmmError, ModelError
from ..frequency import Frequency
from ..units import to_si

__all__ = ["SineInput", "parse_amplitude"]


def parse_amplitude(text: str | float) -> tuple[float, str]:
    """Read ``"0.2 mm"`` (displacement), ``"5 g"`` (acceleration) or ``"0.01 rad"``.

    Returns the SI value and its kind: ``"displacement"`` or ``"acceleration"``.
    A bare number is a displacement in metres (or radians).
    """
    if isinstance(text, (int, float)):
        return float(text), "displacement"
    for kind, dimension in (("displacement", "length"), ("acceleration", "acceleration"),
                            ("displacement", "dimensionless")):
        try:
            return to_si(text, dimension), kind
        except ModelError:
            continue
    raise ModelError(f"cannot read amplitude {text!r}; write a displacement such as '0.2 mm' "
                     "or an acceleration such as '5 g'", "amplitude")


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
            raise MstmmError(f"unknown amplitude kind {self.kind!r}")
        if np.any(self.frequency.hz <= 0):
            raise MstmmError("sine frequencies must be > 0 Hz")

    @classmethod
    def parse(cls, freq: str, amplitude: str, excite: str = "base.y",
              log: bool = False) -> "SineInput":
        value, kind = parse_amplitude(amplitude)
        return cls(Frequency.parse(freq, log=log), value, kind, excite)

    @property
    def displacement(self) -> np.ndarray:
        """Base displacement amplitude at each frequency, m (or rad)."""
        if self.kind == "displacement":
            return np.full(len(self.frequency), self.amplitude)
        return self.amplitude / self.frequency.omega**2
