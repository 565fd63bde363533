"""Snubber contact events of a transient analysis."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..io import write_csv
from ._base import Result, plot_with

__all__ = ["ContactTable"]


@dataclass(frozen=True)
class ContactTable(Result):
    """Every engagement of a snubber during a shock: one row per event.

    Attributes
    ----------
    axes : tuple of str
        The mount axis of each event, ``joints.J.mounts[i].y`` (local axes for an
        oriented mount).
    side : ndarray of int
        +1: beyond the positive travel; −1: beyond the negative travel.
    travel_m : ndarray
        The travel on that side, m (where the stop begins).
    time_in_s, time_out_s : ndarray
        When the stop closed and opened again, s (NaN: still closed at the end).
    penetration_m, penetration_time_s : ndarray
        Largest penetration beyond the travel, m, and when.
    force_n, force_time_s : ndarray
        Largest |contact force|, N, and when.
    snubbers : int
        Mount axes with a stop in the model (0: the model has no snubbers).
    error_estimate_m, error_estimate_n : ndarray
        Estimated error of ``penetration_m`` and ``force_n``: their difference to the
        next coarser Richardson level (NaN where that level saw no such event).
    """

    axes: tuple[str, ...]
    side: np.ndarray
    travel_m: np.ndarray
    time_in_s: np.ndarray
    time_out_s: np.ndarray
    penetration_m: np.ndarray
    penetration_time_s: np.ndarray
    force_n: np.ndarray
    force_time_s: np.ndarray
    snubbers: int
    error_estimate_m: np.ndarray
    error_estimate_n: np.ndarray

    def __len__(self) -> int:
        return len(self.axes)

    @classmethod
    def empty(cls, snubbers: int = 0) -> "ContactTable":
        z = np.zeros(0)
        return cls((), np.zeros(0, dtype=int), z, z, z, z, z, z, z, snubbers, z, z)

    @property
    def largest_force(self) -> int | None:
        """Row of the event with the largest contact force (None without events)."""
        return int(np.argmax(self.force_n)) if len(self) else None

    def summary(self) -> str:
        """One line: where and when the first stop closes and the largest force, e.g.
        ``joints.upper.mounts[2].y bottoms out at 4 mm at 12.3 ms; snubber force 812 N
        peak (joints.upper.mounts[2].y at 13.1 ms)``; "" without events."""
        if not len(self):
            return ""
        k = self.largest_force
        assert k is not None
        if not np.all(np.isfinite(self.time_in_s)):          # a static load
            return (f"{len(self)} stop(s) closed; snubber force {self.force_n[k]:.4g} N on "
                    f"{self.axes[k]}, {self.penetration_m[k] * 1e3:.3g} mm past its "
                    f"{self.travel_m[k] * 1e3:.3g} mm travel")
        first = int(np.argmin(self.time_in_s))
        return (f"{self.axes[first]} bottoms out at {self.travel_m[first] * 1e3:.3g} mm at "
                f"{self.time_in_s[first] * 1e3:.4g} ms; snubber force {self.force_n[k]:.4g} N "
                f"peak ({self.axes[k]} at {self.force_time_s[k] * 1e3:.4g} ms, "
                f"{self.penetration_m[k] * 1e3:.3g} mm past its travel)")

    def to_dict(self) -> dict:
        events = [{"axis": name, "side": "positive" if self.side[k] > 0 else "negative",
                   "travel_m": float(self.travel_m[k]), "time_in_s": float(self.time_in_s[k]),
                   "time_out_s": float(self.time_out_s[k]),
                   "penetration_m": float(self.penetration_m[k]),
                   "penetration_time_s": float(self.penetration_time_s[k]),
                   "force_n": float(self.force_n[k]),
                   "force_time_s": float(self.force_time_s[k]),
                   "error_estimate_m": float(self.error_estimate_m[k]),
                   "error_estimate_n": float(self.error_estimate_n[k])}
                  for k, name in enumerate(self.axes)]
        return {"snubbers": self.snubbers, "events": events, "summary": self.summary()}

    def to_csv(self, path: str | Path) -> None:
        """One row per event (numbered as ``mount`` in the order of ``axes``), SI units."""
        header = ["mount", "side_1", "travel_m", "time_in_s", "time_out_s", "penetration_m",
                  "penetration_time_s", "force_n", "force_time_s", "error_estimate_m",
                  "error_estimate_n"]
        write_csv(path, header, [np.arange(len(self)), self.side, self.travel_m,
                                 self.time_in_s, self.time_out_s, self.penetration_m,
                                 self.penetration_time_s, self.force_n, self.force_time_s,
                                 self.error_estimate_m, self.error_estimate_n])

    def plot(self, ax=None):
        """A timeline of the events per mount axis, each labelled with its peak force."""
        return plot_with("mounts.plot_contacts", self, ax=ax)
