"""A refined FRF peak: where, how high, how wide."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Peak"]


@dataclass(frozen=True)
class Peak:
    """A local maximum of |H|: where, how high, and how wide (half-power band)."""

    frequency_hz: float
    magnitude: float
    half_power_bandwidth_hz: float   # NaN when the half-power points are not within ±50 %
    grid_spacing_hz: float           # spacing of the user's grid around the peak

    @property
    def grid_too_coarse(self) -> bool:
        return bool(np.isfinite(self.half_power_bandwidth_hz)
                    and self.grid_spacing_hz > self.half_power_bandwidth_hz)

    def to_dict(self) -> dict:
        """JSON-ready: frequency, magnitude, half-power bandwidth (None when not found)."""
        bandwidth = self.half_power_bandwidth_hz
        return {"frequency_hz": self.frequency_hz, "magnitude": self.magnitude,
                "half_power_bandwidth_hz": bandwidth if np.isfinite(bandwidth) else None,
                "grid_spacing_hz": self.grid_spacing_hz}
