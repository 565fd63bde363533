"""The time axis carried by every time-domain result (the counterpart of `Frequency`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import TimeError

__all__ = ["Time", "TimeError"]



@dataclass(frozen=True)
class Time:
    """A uniform time axis: ``n`` samples ``start + k * step`` seconds.

    Examples
    --------
    >>> t = Time(step=1e-3, n=4)
    >>> t.seconds.tolist()
    [0.0, 0.001, 0.002, 0.003]
    >>> t.duration
    0.003
    """

    step: float
    n: int
    start: float = 0.0

    def __post_init__(self) -> None:
        step, start = float(self.step), float(self.start)
        if not (np.isfinite(step) and step > 0):
            raise TimeError(f"the time step must be finite and > 0 s, got {self.step!r}")
        if not np.isfinite(start):
            raise TimeError(f"the start time must be finite, got {self.start!r}")
        if int(self.n) != self.n or self.n < 1:
            raise TimeError(f"need at least 1 time sample, got {self.n!r}")
        object.__setattr__(self, "step", step)
        object.__setattr__(self, "start", start)
        object.__setattr__(self, "n", int(self.n))

    @classmethod
    def from_duration(cls, duration: float, step: float, start: float = 0.0) -> "Time":
        """Samples from ``start`` to at least ``start + duration`` at ``step``."""
        return cls(step, int(np.ceil(round(duration / step, 9))) + 1, start)

    @property
    def seconds(self) -> np.ndarray:
        """Sample times, s."""
        return self.start + self.step * np.arange(self.n)

    @property
    def duration(self) -> float:
        """Time from the first to the last sample, s."""
        return self.step * (self.n - 1)

    def __len__(self) -> int:
        return self.n
