"""A refined FRF peak: where, how high, how wide."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import SelectionError

__all__ = ["Peak", "RefinablePeaks"]


@dataclass(frozen=True)
class Peak:
    """A local maximum of |H|: where, how high, and how wide (half-power band).

    ``at_range_end``: the maximum sits on an end of the frequency range (|H| still rises
    beyond it), so it is the largest value asked for, not a resonance peak.
    """

    frequency_hz: float
    magnitude: float
    half_power_bandwidth_hz: float   # NaN when the half-power points are not within ±50 %
    grid_spacing_hz: float           # spacing of the user's grid around the peak
    at_range_end: bool = False

    @property
    def grid_too_coarse(self) -> bool:
        return bool(np.isfinite(self.half_power_bandwidth_hz)
                    and self.grid_spacing_hz > self.half_power_bandwidth_hz)

    def to_dict(self) -> dict:
        """JSON-ready: frequency, magnitude, half-power bandwidth (None when not found)."""
        bandwidth = self.half_power_bandwidth_hz
        return {"frequency_hz": self.frequency_hz, "magnitude": self.magnitude,
                "half_power_bandwidth_hz": bandwidth if np.isfinite(bandwidth) else None,
                "grid_spacing_hz": self.grid_spacing_hz, "at_range_end": self.at_range_end}


class RefinablePeaks:
    """``peaks()`` of a result whose analysis bound a ``peak_finder`` to its model."""

    peak_finder: Any

    def peaks(self) -> list[list[Peak]]:
        """True peaks of each response's magnitude, largest first, refined between grid
        points to 1e-6 relative in frequency on the model that computed this result, seeded
        from the grid and the natural frequencies, with half-power bandwidths
        (:func:`mstmm.analyses.frequency.peaks.frf_peaks`).

        Raises
        ------
        SelectionError
            For a result built by hand, which has no model to refine its peaks on.
        """
        if self.peak_finder is None:
            raise SelectionError(f"this {type(self).__name__} was not computed from a model, "
                                 "so its peaks cannot be refined between grid points; compute "
                                 "it with the Model's method")
        return self.peak_finder()
