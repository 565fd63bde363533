"""Random-vibration metrics: RMS, the reduction index, attitude errors (random and sine).

Every default comes from the analysis the metric calls (`DEFAULT_POINTS`,
`DEFAULT_INTERVAL`), so a study point equals the direct analysis.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ...analyses.attitude.frequency_domain import (ALGORITHMS, DEFAULT_INTERVAL, attitude_error_random,
                                  attitude_error_sine)
from ...analyses.limits import parse_limit
from ...analyses.random.grid import DEFAULT_POINTS, analysis_grid
from ...analyses.random.response import random_response
from ...analyses.selection import names_rotation, parse_excitation, parse_response
from ...environments import RandomSpectrum, SineInput, spectrum_from
from ...environments.sine import parse_amplitude
from ...errors import ModelError, MstmmError
from ...frequency import Frequency
from ...units import DEG_PER_H, quantity_unit, to_si
from .base import REQUIRED, Metric, Variable, check_points
from .response import check_response

__all__ = ["AttitudeRandom", "RandomRms", "ReductionIndex", "SineAttitude"]


def _interval(value) -> float:
    seconds = value if isinstance(value, float) else to_si(value, "time", "interval")
    if not (0 < seconds < np.inf):
        raise ModelError(f"interval must be > 0, e.g. '20 ms', got {value!r}", "interval")
    return seconds


def _check_algorithm(algorithm) -> None:
    if algorithm not in ALGORITHMS:
        raise ModelError(f"unknown algorithm {algorithm!r}; use one of {', '.join(ALGORITHMS)}",
                         "algorithm")


@dataclass(frozen=True, kw_only=True)
class _RandomMetric(Metric):
    psd: str | RandomSpectrum = REQUIRED
    excite: str = "base.y"
    points: int | None = None          # None: the analyses' default grid

    @cached_property
    def spectrum(self) -> RandomSpectrum:
        """The input PSD, read once (not at every evaluation)."""
        if isinstance(self.psd, RandomSpectrum):
            return self.psd
        if not isinstance(self.psd, str):
            raise ModelError(f"psd must be a preset name or a PSD file path, got {self.psd!r}",
                             "psd")
        try:
            return spectrum_from(self.psd)
        except MstmmError as exc:
            raise ModelError(str(exc), "psd") from None

    @property
    def _points(self) -> int | None:
        """The fixed-grid override, or None for the analyses' adaptive default."""
        if self.points is None:
            return None
        return check_points(self.points, 100)

    def _check_inputs(self) -> None:
        """Read the PSD and check ``points`` now, not at the first design point (each
        raises on a bad setting)."""
        _ = (self.spectrum, self._points)

    def _bodies(self) -> list[str]:
        return []

    def grids(self):
        return [(analysis_grid([self.spectrum], self._points or DEFAULT_POINTS),
                 parse_excitation(self.excite), self._bodies())]


@dataclass(frozen=True, kw_only=True)
class RandomRms(_RandomMetric):
    """RMS acceleration (Grms for translations) under a random base input."""

    kind = "random"
    response: str = REQUIRED

    def check(self, spec):
        check_response(spec, self.excite, self.response)
        self._check_inputs()

    def _bodies(self):
        return [self.response.split(".")[0]]

    def variables(self):
        unit = quantity_unit(names_rotation(self.response), "acceleration")
        return [Variable(self._prefixed("grms"), units=unit,
                         description=f"RMS acceleration of {self.response}")]

    def _random(self, model):
        return random_response(model, {self.excite: self.spectrum}, self.response,
                               points=self._points)

    def evaluate(self, model):
        return {self._prefixed("grms"): self._random(model).rms[0]}


@dataclass(frozen=True, kw_only=True)
class ReductionIndex(RandomRms):
    """Vibration-reduction index: RMS < limit and, optionally, a PSD roll-off."""

    kind = "index"
    limit: str | float = REQUIRED
    band_start_hz: float = 200.0
    min_drop_db_per_octave: float | None = None

    def _limit(self) -> float:
        text = self.limit if isinstance(self.limit, str) else f"{self.limit!r} g"
        if isinstance(self.limit, bool) or not isinstance(self.limit, (str, int, float)):
            raise ModelError(f"limit must be like '2 g', got {self.limit!r}", "limit")
        return parse_limit(text, "acceleration", names_rotation(self.response), self.response)

    def check(self, spec):
        super().check(spec)
        try:
            self._limit()
        except MstmmError as exc:
            raise ModelError(str(exc), "limit") from None

    def variables(self):
        return [Variable(self._prefixed("index_pass"), units="1",
                         description=f"1 if the index holds (RMS < {self.limit})"),
                Variable(self._prefixed("index_rms"),
                         units=quantity_unit(names_rotation(self.response), "acceleration")),
                Variable(self._prefixed("index_slope_db_per_octave"), units="dB/octave",
                         description=f"fitted PSD slope above {self.band_start_hz} Hz")]

    def evaluate(self, model):
        verdict = self._random(model).check(self._limit(), self.band_start_hz,
                                            self.min_drop_db_per_octave)
        return {self._prefixed("index_pass"): float(verdict.passed),
                self._prefixed("index_rms"): verdict.rms,
                self._prefixed("index_slope_db_per_octave"): verdict.slope_db_per_octave}


@dataclass(frozen=True, kw_only=True)
class AttitudeRandom(_RandomMetric):
    """Mean coning and attitude-error rates (and sculling) under random vibration."""

    kind = "attitude"
    body: str = REQUIRED
    interval: str | float = DEFAULT_INTERVAL
    algorithm: str = "uncompensated"
    accelerometer: str | None = None

    def check(self, spec):
        parse_excitation(self.excite)
        parse_response(f"{self.body}.rx", spec)
        if self.accelerometer:
            parse_response(f"{self.accelerometer}.x", spec)
        self._check_inputs()
        _interval(self.interval)
        _check_algorithm(self.algorithm)

    def _bodies(self):
        return [b.split(".")[0] for b in (self.body, self.accelerometer) if b]

    def variables(self):
        axis = {"axis": ["x", "y", "z"]}
        out = [Variable(self._prefixed("mean_coning_rate_deg_per_h"), ("axis",), axis, "deg/h"),
               Variable(self._prefixed("mean_attitude_error_rate_deg_per_h"), ("axis",), axis,
                        "deg/h", f"{self.algorithm} algorithm"),
               Variable(self._prefixed("mean_attitude_error_magnitude_deg_per_h"), (), {},
                        "deg/h", "norm of the mean attitude error rate vector")]
        if self.accelerometer:
            out += [Variable(self._prefixed("mean_sculling_rate_m_per_s2"), ("axis",), axis,
                             "m/s^2"),
                    Variable(self._prefixed("mean_velocity_error_rate_m_per_s2"), ("axis",),
                             axis, "m/s^2")]
        return out

    def evaluate(self, model):
        r = attitude_error_random(model, {self.excite: self.spectrum}, self.body,
                                  _interval(self.interval), self.algorithm, self.accelerometer,
                                  points=self._points)
        out = {self._prefixed("mean_coning_rate_deg_per_h"): r.mean_coning_rate * DEG_PER_H,
               self._prefixed("mean_attitude_error_rate_deg_per_h"):
                   r.mean_error_rate * DEG_PER_H,
               self._prefixed("mean_attitude_error_magnitude_deg_per_h"):
                   np.linalg.norm(r.mean_error_rate) * DEG_PER_H}
        if self.accelerometer:
            out[self._prefixed("mean_sculling_rate_m_per_s2")] = r.mean_sculling_rate
            out[self._prefixed("mean_velocity_error_rate_m_per_s2")] = \
                r.mean_velocity_error_rate
        return out


@dataclass(frozen=True, kw_only=True)
class SineAttitude(Metric):
    """Largest attitude-error rate magnitude over a sine sweep, and its frequency."""

    kind = "sine_attitude"
    body: str = REQUIRED
    excite: str = "base.y"
    amplitude: str = "1 g"
    band_hz: tuple[float, float] = (5.0, 2000.0)
    points: int = 1000
    interval: str | float = DEFAULT_INTERVAL
    algorithm: str = "uncompensated"

    def _input(self) -> SineInput:
        value, kind = parse_amplitude(self.amplitude, names_rotation(self.excite), "amplitude")
        lo, hi = self.band_hz
        return SineInput(Frequency.from_range(lo, hi, check_points(self.points, 2), log=True), value, kind,
                         self.excite)

    def check(self, spec):
        parse_excitation(self.excite)
        parse_response(f"{self.body}.rx", spec)
        _interval(self.interval)
        _check_algorithm(self.algorithm)
        self._input()

    def grids(self):
        return [(self._input().frequency, parse_excitation(self.excite), [self.body])]

    def variables(self):
        return [Variable(self._prefixed("max_attitude_error_rate_deg_per_h"), units="deg/h",
                         description=f"max over the sweep (grid points), {self.amplitude}"),
                Variable(self._prefixed("max_attitude_error_frequency_hz"), units="Hz",
                         description="grid point of the largest error")]

    def evaluate(self, model):
        sine = self._input()
        r = attitude_error_sine(model, sine, self.body, _interval(self.interval), self.algorithm)
        magnitude = np.linalg.norm(r.error_rate, axis=1) * DEG_PER_H
        k = int(np.argmax(magnitude))
        return {self._prefixed("max_attitude_error_rate_deg_per_h"): magnitude[k],
                self._prefixed("max_attitude_error_frequency_hz"): sine.frequency.hz[k]}
