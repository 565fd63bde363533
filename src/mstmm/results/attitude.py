"""Attitude (coning) and velocity (sculling) error results, in the frequency domain."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..frequency import Frequency
from ..io import write_csv
from ..units import DEG_PER_H
from ._base import Result, dataset, plot_with

__all__ = ["AttitudeRandomResult", "AttitudeSineResult"]

_CONVENTION = "error = computed minus true drift, body = global axes"


@dataclass(frozen=True)
class AttitudeSineResult(Result):
    """Coning and attitude error rates at each sine frequency (rad/s, (nf, 3)).

    ``sculling_rate`` / ``velocity_error_rate`` (m/s², (nf, 3)) are present
    when an accelerometer point was given.
    """

    frequency: Frequency
    coning_rate: np.ndarray
    error_rate: np.ndarray
    body: str
    algorithm: str
    interval: float
    accelerometer: str | None = None
    sculling_rate: np.ndarray | None = None
    velocity_error_rate: np.ndarray | None = None

    @property
    def frequency_hz(self) -> np.ndarray:
        return self.frequency.hz

    def to_dict(self) -> dict:
        out = {"frequency_hz": self.frequency.hz.tolist(), "body": self.body,
               "algorithm": self.algorithm, "interval_s": self.interval,
               "convention": _CONVENTION,
               "coning_rate_deg_per_h": (self.coning_rate * DEG_PER_H).tolist(),
               "error_rate_deg_per_h": (self.error_rate * DEG_PER_H).tolist(),
               "error_rate_magnitude_deg_per_h":
                   (np.linalg.norm(self.error_rate, axis=1) * DEG_PER_H).tolist()}
        if self.sculling_rate is not None and self.velocity_error_rate is not None:
            out.update(accelerometer=self.accelerometer,
                       sculling_rate_m_per_s2=self.sculling_rate.tolist(),
                       velocity_error_rate_m_per_s2=self.velocity_error_rate.tolist())
        return out

    def to_csv(self, path) -> None:
        cols = [self.frequency.hz, self.coning_rate * DEG_PER_H, self.error_rate * DEG_PER_H]
        header = ["frequency_hz"] + [f"coning_{a}_deg_per_h" for a in "xyz"] + [
            f"error_{a}_deg_per_h" for a in "xyz"]
        if self.sculling_rate is not None:
            cols += [self.sculling_rate, self.velocity_error_rate]
            header += [f"sculling_{a}_m_per_s2" for a in "xyz"]
            header += [f"velocity_error_{a}_m_per_s2" for a in "xyz"]
        write_csv(path, header, cols)

    def to_xarray(self):
        """Rates per frequency and axis (deg/h; sculling and velocity error in m/s²)."""
        dims = ("frequency_hz", "axis")
        variables = {"coning_rate": (dims, self.coning_rate * DEG_PER_H, "deg/h"),
                     "error_rate": (dims, self.error_rate * DEG_PER_H, "deg/h")}
        if self.sculling_rate is not None:
            variables.update(sculling_rate=(dims, self.sculling_rate, "m/s^2"),
                             velocity_error_rate=(dims, self.velocity_error_rate, "m/s^2"))
        return dataset(variables, {"frequency_hz": self.frequency.hz, "axis": list("xyz")},
                       {"body": self.body, "algorithm": self.algorithm,
                        "interval_s": self.interval, "accelerometer": self.accelerometer,
                        "convention": _CONVENTION})

    def plot(self, ax=None, natural_frequencies_hz=None):
        """Coning and error rates against frequency; returns the figure."""
        return plot_with("plot_attitude_sine", self, ax=ax,
                         natural_frequencies_hz=natural_frequencies_hz)


@dataclass(frozen=True)
class AttitudeRandomResult(Result):
    """Mean coning and error rates under random vibration (rad/s, (3,)), with the error
    rate's spectral density per Hz on ``frequency`` for plotting."""

    frequency: Frequency
    mean_coning_rate: np.ndarray
    mean_error_rate: np.ndarray
    error_rate_density: np.ndarray
    body: str
    algorithm: str
    interval: float
    accelerometer: str | None = None
    mean_sculling_rate: np.ndarray | None = None
    mean_velocity_error_rate: np.ndarray | None = None

    @property
    def frequency_hz(self) -> np.ndarray:
        return self.frequency.hz

    def to_dict(self) -> dict:
        out = {"body": self.body, "algorithm": self.algorithm, "interval_s": self.interval,
               "convention": _CONVENTION,
               "mean_coning_rate_deg_per_h": (self.mean_coning_rate * DEG_PER_H).tolist(),
               "mean_error_rate_deg_per_h": (self.mean_error_rate * DEG_PER_H).tolist(),
               "mean_error_rate_magnitude_deg_per_h":
                   float(np.linalg.norm(self.mean_error_rate) * DEG_PER_H)}
        if self.mean_sculling_rate is not None and self.mean_velocity_error_rate is not None:
            out.update(accelerometer=self.accelerometer,
                       mean_sculling_rate_m_per_s2=self.mean_sculling_rate.tolist(),
                       mean_velocity_error_rate_m_per_s2=self.mean_velocity_error_rate.tolist())
        return out

    def to_csv(self, path) -> None:
        header = ["frequency_hz"] + [f"error_density_{a}_deg_per_h_per_hz" for a in "xyz"]
        write_csv(path, header, [self.frequency.hz, self.error_rate_density * DEG_PER_H])

    def to_xarray(self):
        """The error rate's spectral density per frequency and axis (deg/h per Hz); the mean
        rates (deg/h) as variables along ``axis``."""
        variables = {"error_rate_density": (("frequency_hz", "axis"),
                                            self.error_rate_density * DEG_PER_H, "deg/h/Hz"),
                     "mean_coning_rate": (("axis",), self.mean_coning_rate * DEG_PER_H, "deg/h"),
                     "mean_error_rate": (("axis",), self.mean_error_rate * DEG_PER_H, "deg/h")}
        return dataset(variables, {"frequency_hz": self.frequency.hz, "axis": list("xyz")},
                       {"body": self.body, "algorithm": self.algorithm,
                        "interval_s": self.interval, "accelerometer": self.accelerometer,
                        "convention": _CONVENTION})

    def plot(self, ax=None):
        """The error rate's spectral density against frequency; returns the figure."""
        return plot_with("plot_attitude_random", self, ax=ax)
