"""RMS of random responses to a guaranteed relative error (the adaptive integral's result)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..io import write_csv
from ..units import unit_suffix
from ._base import Result, plot_with

__all__ = ["RmsResult"]


@dataclass(frozen=True)
class RmsResult(Result):
    """RMS of responses to random base vibration, with the integral's error bound.

    Attributes
    ----------
    responses, units : tuple of str
        Response names and the unit of each RMS (g for translational accelerations).
    quantity : str
    mean_square, mean_square_error_estimate : ndarray, shape (nresp,)
        ∫ G_y df and the quadrature's bound on its error (NaN on a fixed grid).
    evaluations : int
        Frequencies at which the FRFs were evaluated.
    frequency_hz : ndarray, shape (nf,)
        Ascending nodes (adaptive) or the fixed grid.
    output_psd : ndarray, shape (nf, nresp)
        G_y at ``frequency_hz``.  Adaptive nodes cluster at the peaks: fit slopes
        or plot on a log grid instead.
    rtol : float or None
        Tolerance met (None on a fixed grid).
    method : str
        How the integral was computed (quadrature and how its panels were placed).
    quadrature : QuadratureResult or None
        The adaptive integral (`mstmm.analyses.random.quadrature.QuadratureResult`;
        None on a fixed grid).
    """

    responses: tuple[str, ...]
    units: tuple[str, ...]
    quantity: str
    mean_square: np.ndarray
    mean_square_error_estimate: np.ndarray
    evaluations: int
    frequency_hz: np.ndarray
    output_psd: np.ndarray
    rtol: float | None
    quadrature: Any = None
    method: str = ""

    @property
    def rms(self) -> np.ndarray:
        return np.sqrt(self.mean_square)

    @property
    def three_sigma(self) -> np.ndarray:
        return 3 * self.rms

    @property
    def rms_error_estimate(self) -> np.ndarray:
        """Bound on the RMS error: √I − √(I − E) ≥ |√(I ± E) − √I|, about E / (2 RMS)."""
        low = np.maximum(self.mean_square - self.mean_square_error_estimate, 0.0)
        return self.rms - np.sqrt(low)

    def to_dict(self) -> dict:
        """Quantity, evaluations, tolerance and each response's RMS, 3σ and error bound."""
        return {"quantity": self.quantity, "evaluations": self.evaluations, "rtol": self.rtol,
                "method": self.method,
                "responses": {n: {"units": u, "rms": float(r), "three_sigma": 3 * float(r),
                                  "rms_error_estimate": float(e) if np.isfinite(e) else None}
                              for n, u, r, e in zip(self.responses, self.units, self.rms,
                                                    self.rms_error_estimate)}}

    def to_csv(self, path: str | Path) -> None:
        """Write one row: each response's RMS, 3σ and RMS error bound, units in the header."""
        header, columns = [], []
        for name, unit, r, e in zip(self.responses, self.units, self.rms,
                                    self.rms_error_estimate):
            u = unit_suffix(unit)
            header += [f"{name}.rms_{u}", f"{name}.three_sigma_{u}",
                       f"{name}.rms_error_estimate_{u}"]
            columns += [[r], [3 * r], [e]]
        write_csv(path, header, columns)

    def to_xarray(self):
        """The output PSDs on the integration nodes (frequency_hz x response), RMS in coords."""
        from .._optional import optional_import
        xr = optional_import("xarray", "studies", feature="to_xarray()")
        return xr.DataArray(self.output_psd, dims=("frequency_hz", "response"),
                            coords={"frequency_hz": self.frequency_hz,
                                    "response": list(self.responses),
                                    "units": ("response", [f"({u})^2/Hz" for u in self.units]),
                                    "rms": ("response", self.rms)},
                            attrs={"quantity": self.quantity, "evaluations": self.evaluations})

    def plot(self, ax=None):
        """Output PSDs at the integration nodes (log-log), RMS in the legend; the figure."""
        return plot_with("summary.plot_rms", self, ax=ax)
