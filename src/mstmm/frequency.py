"""The frequency axis carried by every result (after scikit-rf's ``Frequency``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import FrequencyError

__all__ = ["Frequency", "FrequencyError"]



@dataclass(frozen=True)
class Frequency:
    """A frequency axis, stored in Hz.

    Examples
    --------
    >>> f = Frequency.from_range(10, 1000, 3, log=True)
    >>> f.hz.tolist()
    [10.0, 100.0, 1000.0]
    >>> Frequency.parse("1:5:5").hz.tolist()
    [1.0, 2.0, 3.0, 4.0, 5.0]
    """

    hz: np.ndarray

    def __post_init__(self) -> None:
        hz = np.atleast_1d(np.asarray(self.hz, dtype=float))
        if hz.ndim != 1 or not np.all(np.isfinite(hz)) or np.any(hz < 0):
            raise FrequencyError("frequencies must be a 1-D array of finite values >= 0 Hz")
        hz.setflags(write=False)
        object.__setattr__(self, "hz", hz)

    @classmethod
    def from_range(cls, start: float, stop: float, npoints: int, log: bool = False) -> "Frequency":
        """Evenly spaced points from ``start`` to ``stop`` Hz (log-spaced if ``log``)."""
        if npoints < 1:
            raise FrequencyError(f"need at least 1 frequency point, got {npoints}")
        if log:
            if start <= 0 or stop <= 0:
                raise FrequencyError("a log-spaced range needs start and stop > 0 Hz")
            return cls(np.geomspace(start, stop, npoints))
        return cls(np.linspace(start, stop, npoints))

    @classmethod
    def parse(cls, text: str, log: bool = False) -> "Frequency":
        """Read ``"START:STOP:N"`` (Hz) or a single frequency ``"F"``."""
        parts = text.split(":")
        try:
            if len(parts) == 1:
                return cls(np.array([float(parts[0])]))
            if len(parts) == 3:
                return cls.from_range(float(parts[0]), float(parts[1]), int(parts[2]), log)
        except ValueError:
            pass
        raise FrequencyError(f"cannot read frequencies {text!r}; write START:STOP:N in Hz, "
                             "e.g. 1:500:1000, or a single value")

    @property
    def omega(self) -> np.ndarray:
        """Angular frequencies, rad/s."""
        return 2 * np.pi * self.hz

    def __len__(self) -> int:
        return len(self.hz)
