"""The frequency axis carried by every result (after scikit-rf's ``Frequency``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import FrequencyError

__all__ = ["MAX_HZ", "MAX_POINTS", "Frequency", "FrequencyError"]

#: Largest frequency accepted, Hz: far above any rigid-body model's validity.
MAX_HZ = 1e8
#: Largest number of frequency points in one axis (memory guard).
MAX_POINTS = 10_000_000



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
        if hz.size and hz.max() > MAX_HZ:
            raise FrequencyError(f"frequency {hz.max():g} Hz is above the {MAX_HZ:g} Hz that a "
                                 "rigid-body model can mean")
        hz.setflags(write=False)
        object.__setattr__(self, "hz", hz)

    @classmethod
    def from_range(cls, start: float, stop: float, npoints: int,
                   log: bool | None = False) -> "Frequency":
        """Evenly spaced points from ``start`` to ``stop`` Hz (log-spaced if ``log``).

        ``log=None`` chooses: log spacing when the range spans more than a
        decade and starts above 0 Hz, linear otherwise.
        """
        for name, value in (("start", start), ("stop", stop)):
            if not np.isfinite(value) or value < 0:
                raise FrequencyError(f"the {name} frequency must be finite and >= 0 Hz, "
                                     f"got {value!r}")
            if value > MAX_HZ:
                raise FrequencyError(f"the {name} frequency {value:g} Hz is above the "
                                     f"{MAX_HZ:g} Hz that a rigid-body model can mean")
        if stop < start:
            raise FrequencyError(f"the range must increase: start {start:g} Hz > stop "
                                 f"{stop:g} Hz")
        if int(npoints) != npoints or npoints < 1:
            raise FrequencyError(f"need a whole number of frequency points >= 1, got {npoints!r}")
        if npoints > MAX_POINTS:
            raise FrequencyError(f"{int(npoints):,} frequency points asked for; at most "
                                 f"{MAX_POINTS:,} are allowed (about "
                                 f"{MAX_POINTS * 16 * 36 / 2**30:.0f} GiB of 6x6 complex "
                                 "matrices per body); use fewer or split the range")
        if log is None:
            log = start > 0 and stop > 10 * start
        if log:
            if start <= 0 or stop <= 0:
                raise FrequencyError("a log-spaced range needs start and stop > 0 Hz")
            return cls(np.geomspace(start, stop, int(npoints)))
        return cls(np.linspace(start, stop, int(npoints)))

    @classmethod
    def parse(cls, text: str, log: bool | None = None) -> "Frequency":
        """Read ``"START:STOP:N"`` (Hz) or a single frequency ``"F"``.

        Ranges over more than a decade are log-spaced unless ``log`` says otherwise.
        """
        parts = text.split(":")
        hint = "write START:STOP:N in Hz, e.g. 1:500:1000, or a single value"
        try:
            numbers = [float(p) for p in parts]
        except ValueError:
            raise FrequencyError(f"cannot read frequencies {text!r}: not numbers; {hint}"
                                 ) from None
        if len(parts) == 1:
            return cls.from_range(numbers[0], numbers[0], 1)
        if len(parts) != 3:
            raise FrequencyError(f"cannot read frequencies {text!r}: {len(parts)} fields; {hint}")
        if not (np.isfinite(numbers[2]) and numbers[2] == int(numbers[2])):
            raise FrequencyError(f"cannot read frequencies {text!r}: the count N must be a "
                                 f"whole number; {hint}")
        return cls.from_range(numbers[0], numbers[1], int(numbers[2]), log)

    @property
    def omega(self) -> np.ndarray:
        """Angular frequencies, rad/s."""
        return 2 * np.pi * self.hz

    def __len__(self) -> int:
        return len(self.hz)
