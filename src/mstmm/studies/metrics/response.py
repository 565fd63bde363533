"""Frequency-response metrics: peak transmissibility and sine amplitudes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...analyses.frequency.peaks import refine_frf_peaks
from ...analyses.selection import names_rotation, parse_excitation, parse_response
from ...analyses.frequency.sine import sine_response
from ...environments import SineInput
from ...environments.sine import parse_amplitude
from ...errors import ModelError
from ...frequency import Frequency
from ...units import quantity_unit
from .base import REQUIRED, Metric, Variable, check_points

__all__ = ["PeakTransmissibility", "SineAmplitude", "check_response"]


def check_response(spec, excite: str, response) -> None:
    if not isinstance(response, str) or not response:
        raise ModelError(f"response must be a string such as 'platform.y', got {response!r}",
                         "response")
    if not isinstance(excite, str):
        raise ModelError(f"excite must be a string such as 'base.y', got {excite!r}", "excite")
    parse_excitation(excite)
    parse_response(response, spec)


@dataclass(frozen=True, kw_only=True)
class PeakTransmissibility(Metric):
    """Largest |response / base motion| in a band (the true peak, refined between the
    points of a log grid), and its frequency."""

    kind = "peak_transmissibility"
    response: str = REQUIRED
    excite: str = "base.y"
    band_hz: tuple[float, float] = (1.0, 2000.0)
    points: int = 2000

    def check(self, spec) -> None:
        check_response(spec, self.excite, self.response)
        self._frequency()

    def _frequency(self) -> Frequency:
        lo, hi = self.band_hz
        return Frequency.from_range(lo, hi, check_points(self.points, 2), log=True)

    def grids(self):
        return [(self._frequency(), parse_excitation(self.excite), [self.response.split(".")[0]])]

    def variables(self):
        return [Variable(self._prefixed("peak_transmissibility"), units="1",
                         description=f"max |{self.response} / {self.excite}|"),
                Variable(self._prefixed("peak_frequency_hz"), units="Hz",
                         description="frequency of the peak (refined to 1e-6)")]

    def evaluate(self, model):
        freq = self._frequency()
        h = np.abs(model.frf(freq, self.excite, self.response))
        peaks = refine_frf_peaks(lambda f: np.abs(model.frf(f, self.excite, self.response)),
                             freq.hz, h)
        top = peaks[0]
        return {self._prefixed("peak_transmissibility"): top.magnitude,
                self._prefixed("peak_frequency_hz"): top.frequency_hz}


@dataclass(frozen=True, kw_only=True)
class SineAmplitude(Metric):
    """Response amplitude to a sine input at chosen frequencies."""

    kind = "sine"
    response: str = REQUIRED
    frequencies_hz: tuple[float, ...] = REQUIRED
    excite: str = "base.y"
    amplitude: str = "1 g"
    quantity: str = "acceleration"

    def check(self, spec) -> None:
        check_response(spec, self.excite, self.response)
        if self.quantity not in ("displacement", "velocity", "acceleration"):
            raise ModelError(f"unknown quantity {self.quantity!r}", "quantity")
        self._input()

    def _input(self) -> SineInput:
        value, kind = parse_amplitude(self.amplitude, names_rotation(self.excite), "amplitude")
        return SineInput(Frequency(np.asarray(self.frequencies_hz, float)), value, kind,
                         self.excite)

    def grids(self):
        return [(self._input().frequency, parse_excitation(self.excite),
                 [self.response.split(".")[0]])]

    def variables(self):
        unit = quantity_unit(names_rotation(self.response), self.quantity)
        dim = self._prefixed("sine_frequency_hz")
        return [Variable(self._prefixed("sine_amplitude"), (dim,),
                         {dim: list(self.frequencies_hz)}, unit,
                         f"{self.response} amplitude under {self.amplitude} at {self.excite}")]

    def evaluate(self, model):
        result = sine_response(model, self._input(), self.response, self.quantity)
        return {self._prefixed("sine_amplitude"): result.amplitude[:, 0]}
