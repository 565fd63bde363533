"""The attitude error simulated in time: error histories and mean rates, formulas beside them."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..io import write_csv
from ..time_axis import Time
from ..units import DEG_PER_H
from ._base import Result, dataset, plot_with

__all__ = ["AttitudeTimeResult"]


@dataclass(frozen=True)
class AttitudeTimeResult(Result):
    """Attitude error histories of strapdown algorithms (computed minus true), in time.

    Attributes
    ----------
    time : Time
        Update instants t_k (the first is the start, where the error is zero).
    algorithms : tuple of str
    error : ndarray, shape (nalg, n, 3)
        Rotation vector of q_computed ⊗ q_true⁻¹ (reference axes) at each t_k, rad (the
        last realisation's when there are several).
    mean_error_rate : ndarray, shape (nalg, 3)
        ε(T)/T, rad/s (the mean over realisations when there are several).
    interval : float
        Update interval h, s.
    body : str
    formula_error_rate : ndarray, shape (nalg, 3), optional
        The frequency-domain value (Savage), rad/s.
    standard_error : ndarray, shape (nalg, 3), optional
        Standard error of ``mean_error_rate`` over the realisations, rad/s.
    realisations : int
    rotation_rms, formula_rotation_rms : ndarray, shape (3,), optional
        RMS of φ (rad) in the simulation (mean over realisations of the mean square) and
        from the frequency-domain random response.
    rotation_rms_standard_error : ndarray, shape (3,), optional
    """

    time: Time
    algorithms: tuple[str, ...]
    error: np.ndarray
    mean_error_rate: np.ndarray
    interval: float
    body: str = ""
    formula_error_rate: np.ndarray | None = None
    standard_error: np.ndarray | None = None
    realisations: int = 1
    rotation_rms: np.ndarray | None = None
    formula_rotation_rms: np.ndarray | None = None
    rotation_rms_standard_error: np.ndarray | None = None

    def to_dict(self) -> dict:
        """JSON-ready; rates in deg/h, the error histories in deg."""
        def deg_h(a):
            return None if a is None else (np.asarray(a) * DEG_PER_H).tolist()

        out = {"body": self.body, "interval_s": self.interval, "realisations": self.realisations,
               "convention": "error = computed minus true attitude, reference axes",
               "time_s": self.time.seconds.tolist(), "algorithms": {}}
        for i, name in enumerate(self.algorithms):
            entry = {"mean_error_rate_deg_per_h": deg_h(self.mean_error_rate[i]),
                     "error_deg": np.degrees(self.error[i]).tolist()}
            if self.formula_error_rate is not None:
                entry["formula_error_rate_deg_per_h"] = deg_h(self.formula_error_rate[i])
            if self.standard_error is not None:
                entry["standard_error_deg_per_h"] = deg_h(self.standard_error[i])
            out["algorithms"][name] = entry
        if self.rotation_rms is not None:
            out["rotation_rms_rad"] = self.rotation_rms.tolist()
            out["formula_rotation_rms_rad"] = (None if self.formula_rotation_rms is None
                                               else self.formula_rotation_rms.tolist())
        return out

    def to_csv(self, path: str | Path) -> None:
        """time_s, then the error (deg) about x, y, z of each algorithm."""
        header = ["time_s"] + [f"{name}.error_{axis}_deg" for name in self.algorithms
                               for axis in "xyz"]
        columns = [self.time.seconds] + [np.degrees(e) for e in self.error]
        write_csv(path, header, columns)

    def to_xarray(self):
        """Error histories (deg) per algorithm, time and axis; mean rates (deg/h)."""
        variables = {"error": (("algorithm", "time_s", "axis"), np.degrees(self.error), "deg"),
                     "mean_error_rate": (("algorithm", "axis"),
                                         self.mean_error_rate * DEG_PER_H, "deg/h")}
        if self.formula_error_rate is not None:
            variables["formula_error_rate"] = (("algorithm", "axis"),
                                               self.formula_error_rate * DEG_PER_H, "deg/h")
        return dataset(variables, {"algorithm": list(self.algorithms),
                                   "time_s": self.time.seconds, "axis": list("xyz")},
                       {"body": self.body, "interval_s": self.interval,
                        "realisations": self.realisations})

    def plot(self, ax=None):
        """Error histories with the formula's drift as dashed lines; returns the figure."""
        return plot_with("attitude_time.plot_attitude_time", self, ax=ax)
