"""Study metrics: what is computed at every design point.

Each metric says which frequency responses it needs (:meth:`Metric.grids`),
so that a batch of design points is solved once, with a leading design
axis, for all of them; it then reads its numbers with the same analysis
functions the single-model API uses (:mod:`mstmm.analyses`), so a study
point and a direct analysis of the same model agree exactly.  Natural
frequencies are found for the whole batch at once
(:func:`~mstmm.analyses.modes.bisect_design_natural_frequencies`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar, Mapping, Sequence

import numpy as np

from ..analyses.attitude import DEG_PER_H, attitude_error_random, attitude_error_sine
from ..analyses.modes import bisect_design_natural_frequencies
from ..analyses.random import STANDARD_GRAVITY, analysis_grid, random_response
from ..analyses.selection import names_rotation, parse_excitation, parse_response
from ..analyses.sine import sine_response
from ..environments import SineInput, spectrum_from
from ..environments.sine import parse_amplitude
from ..errors import MstmmError, ModelError
from ..frequency import Frequency
from ..units import quantity_unit, to_si

__all__ = ["METRICS", "Metric", "Variable", "parse_metric"]


@dataclass(frozen=True)
class Variable:
    """One result variable: extra dimensions beyond ``point``, their coordinates, units."""

    name: str
    dims: tuple[str, ...] = ()
    coords: Mapping[str, Sequence] = field(default_factory=dict)
    units: str = ""
    description: str = ""

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(self.coords[d]) for d in self.dims)


class Metric:
    """Base class: a metric of one kind with its settings."""

    kind: ClassVar[str]
    #: Settings: key -> (default or REQUIRED, description).
    options: ClassVar[dict[str, Any]]

    def __init__(self, **settings) -> None:
        self.settings = settings

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.settings})"

    def __eq__(self, other) -> bool:
        return type(self) is type(other) and self.settings == other.settings

    def grids(self) -> list[tuple[Frequency, int, list[str]]]:
        """Frequency responses it needs: (frequencies, base DOF, bodies)."""
        return []

    def variables(self) -> list[Variable]:
        raise NotImplementedError

    def check(self, model) -> None:
        """Raise a clear error now if the metric cannot be evaluated on ``model``."""

    def evaluate(self, model) -> dict[str, np.ndarray]:
        """Values at one design point; ``model`` answers ``frf`` from the batch."""
        raise NotImplementedError

    def evaluate_batch(self, batch, models) -> dict[str, np.ndarray] | None:
        """Values for every point at once, or None to use :meth:`evaluate` per point."""
        return None

    def _prefixed(self, name: str) -> str:
        label = self.settings.get("name") or ""
        return f"{label}_{name}" if label else name


REQUIRED = object()


class NaturalFrequencies(Metric):
    """The first ``first`` undamped natural frequencies, or those in ``band_hz``."""

    kind = "natural_frequencies"
    options = {"first": None, "band_hz": None, "max_modes": 12, "name": ""}

    def check(self, model) -> None:
        first, band = self.settings["first"], self.settings["band_hz"]
        if (first is None) == (band is None):
            raise ModelError("give either first = N or band_hz = [LOW, HIGH]", "first")
        if first is not None and not (isinstance(first, int) and first > 0):
            raise ModelError(f"first must be a positive integer, got {first!r}", "first")
        if band is not None and not (len(band) == 2 and 0 <= band[0] < band[1]):
            raise ModelError(f"band_hz must be [LOW, HIGH] with 0 <= LOW < HIGH, got {band!r}",
                             "band_hz")

    @property
    def _size(self) -> int:
        return self.settings["first"] or self.settings["max_modes"]

    def variables(self) -> list[Variable]:
        mode = self._prefixed("mode")
        out = [Variable(self._prefixed("natural_frequency_hz"), (mode,),
                        {mode: list(range(1, self._size + 1))}, "Hz",
                        "undamped natural frequency, base fixed")]
        if self.settings["band_hz"] is not None:
            out.append(Variable(self._prefixed("modes_in_band"), units="1",
                                description=f"number of modes in {self.settings['band_hz']} Hz"))
        return out

    def evaluate_batch(self, batch, models) -> dict[str, np.ndarray]:
        n = len(models)
        first, band = self.settings["first"], self.settings["band_hz"]
        owners = np.arange(n)
        if band is not None:
            top = np.full(n, 2 * np.pi * band[1])
        else:  # widen until every design has `first` modes below the limit
            top = np.full(n, 2 * np.pi * 100.0)
            for _ in range(40):
                short = batch.mode_count(top, owners) < first
                if not short.any():
                    break
                top[short] *= 4
        roots, owner = bisect_design_natural_frequencies(
            batch.mode_count, top, determinant=batch.determinant, first=first)
        hz = roots / (2 * np.pi)
        lowest = 0.0 if band is None else band[0]
        inside = hz >= lowest
        hz, owner = hz[inside], owner[inside]
        out = np.full((n, self._size), np.nan)
        counts = np.bincount(owner, minlength=n)
        rank = np.arange(len(owner)) - np.r_[0, np.cumsum(counts)[:-1]][owner]
        fits = rank < self._size
        out[owner[fits], rank[fits]] = hz[fits]
        result = {self._prefixed("natural_frequency_hz"): out}
        if band is not None:
            result[self._prefixed("modes_in_band")] = counts.astype(float)
        return result


class _ResponseMetric(Metric):
    """Shared parsing of ``excite`` and ``response``."""

    def check(self, model) -> None:
        parse_excitation(self.settings["excite"])
        parse_response(self.settings["response"], model.spec)


class PeakTransmissibility(_ResponseMetric):
    """Largest |response / base motion| over a log grid, and where it occurs."""

    kind = "peak_transmissibility"
    options = {"excite": "base.y", "response": REQUIRED, "band_hz": [1.0, 2000.0],
               "points": 2000, "name": ""}

    def _frequency(self) -> Frequency:
        lo, hi = self.settings["band_hz"]
        return Frequency.from_range(lo, hi, int(self.settings["points"]), log=True)

    def grids(self):
        return [(self._frequency(), parse_excitation(self.settings["excite"]),
                 [self.settings["response"].split(".")[0]])]

    def variables(self):
        return [Variable(self._prefixed("peak_transmissibility"), units="1",
                         description=f"max |{self.settings['response']} / "
                                     f"{self.settings['excite']}|"),
                Variable(self._prefixed("peak_frequency_hz"), units="Hz",
                         description="frequency of the peak (grid point)")]

    def evaluate(self, model):
        freq = self._frequency()
        h = np.abs(model.frf(freq, self.settings["excite"], self.settings["response"]))
        k = int(np.argmax(h))
        return {self._prefixed("peak_transmissibility"): h[k],
                self._prefixed("peak_frequency_hz"): freq.hz[k]}


class SineAmplitude(_ResponseMetric):
    """Response amplitude to a sine input at chosen frequencies."""

    kind = "sine"
    options = {"excite": "base.y", "response": REQUIRED, "frequencies_hz": REQUIRED,
               "amplitude": "1 g", "quantity": "acceleration", "name": ""}

    def _input(self) -> SineInput:
        value, kind = parse_amplitude(self.settings["amplitude"])
        return SineInput(Frequency(self.settings["frequencies_hz"]), value, kind,
                         self.settings["excite"])

    def grids(self):
        return [(self._input().frequency, parse_excitation(self.settings["excite"]),
                 [self.settings["response"].split(".")[0]])]

    def variables(self):
        unit = quantity_unit(names_rotation(self.settings["response"]),
                             self.settings["quantity"])
        dim = self._prefixed("sine_frequency_hz")
        return [Variable(self._prefixed("sine_amplitude"), (dim,),
                         {dim: list(self.settings["frequencies_hz"])}, unit,
                         f"{self.settings['response']} amplitude under "
                         f"{self.settings['amplitude']} at {self.settings['excite']}")]

    def evaluate(self, model):
        result = sine_response(model, self._input(), self.settings["response"],
                               self.settings["quantity"])
        return {self._prefixed("sine_amplitude"): result.amplitude[:, 0]}


class _RandomMetric(_ResponseMetric):
    def _spectrum(self):
        return spectrum_from(str(self.settings["psd"]))

    def _grid(self) -> Frequency:
        return analysis_grid([self._spectrum()], int(self.settings["points"]))

    def grids(self):
        bodies = [self.settings[k].split(".")[0] for k in ("response", "body",
                                                          "accelerometer")
                  if self.settings.get(k)]
        return [(self._grid(), parse_excitation(self.settings["excite"]), bodies)]

    def _random(self, model):
        return random_response(model, {self.settings["excite"]: self._spectrum()},
                               self.settings["response"], points=int(self.settings["points"]))


class RandomRms(_RandomMetric):
    """RMS acceleration (Grms for translations) under a random base input."""

    kind = "random"
    options = {"excite": "base.y", "response": REQUIRED, "psd": REQUIRED, "points": 1000,
               "name": ""}

    def check(self, model):
        super().check(model)
        self._spectrum()

    def variables(self):
        unit = quantity_unit(names_rotation(self.settings["response"]), "acceleration")
        return [Variable(self._prefixed("grms"), units=unit,
                         description=f"RMS acceleration of {self.settings['response']}")]

    def evaluate(self, model):
        return {self._prefixed("grms"): self._random(model).rms[0]}


class ReductionIndex(RandomRms):
    """Vibration-reduction index: RMS < limit and, optionally, a PSD roll-off."""

    kind = "index"
    options = {**RandomRms.options, "limit": REQUIRED, "band_start_hz": 200.0,
               "min_drop_db_per_octave": None}

    def _limit(self) -> float:
        limit = self.settings["limit"]
        return to_si(limit, "acceleration", "limit") / STANDARD_GRAVITY if isinstance(
            limit, str) else float(limit)

    def check(self, model):
        super().check(model)
        self._limit()

    def variables(self):
        return [Variable(self._prefixed("index_pass"), units="1",
                         description=f"1 if the index holds (RMS < {self.settings['limit']})"),
                Variable(self._prefixed("index_rms"), units="g"),
                Variable(self._prefixed("index_slope_db_per_octave"), units="dB/octave",
                         description=f"fitted PSD slope above "
                                     f"{self.settings['band_start_hz']} Hz")]

    def evaluate(self, model):
        verdict = self._random(model).check(self._limit(), self.settings["band_start_hz"],
                                            self.settings["min_drop_db_per_octave"])
        return {self._prefixed("index_pass"): float(verdict.passed),
                self._prefixed("index_rms"): verdict.rms,
                self._prefixed("index_slope_db_per_octave"): verdict.slope_db_per_octave}


def _interval(value) -> float:
    return to_si(value, "time", "interval")


class AttitudeRandom(_RandomMetric):
    """Mean coning and attitude-error rates (and sculling) under random vibration."""

    kind = "attitude"
    options = {"excite": "base.y", "body": REQUIRED, "psd": REQUIRED, "interval": "2.5 ms",
               "algorithm": "uncompensated", "accelerometer": None, "points": 1000, "name": ""}

    def check(self, model):
        parse_excitation(self.settings["excite"])
        parse_response(f"{self.settings['body']}.rx", model.spec)
        if self.settings["accelerometer"]:
            parse_response(f"{self.settings['accelerometer']}.x", model.spec)
        self._spectrum()
        _interval(self.settings["interval"])

    def variables(self):
        axis = {"axis": ["x", "y", "z"]}
        out = [Variable(self._prefixed("mean_coning_rate_deg_per_h"), ("axis",), axis, "deg/h"),
               Variable(self._prefixed("mean_attitude_error_rate_deg_per_h"), ("axis",), axis,
                        "deg/h", f"{self.settings['algorithm']} algorithm"),
               Variable(self._prefixed("mean_attitude_error_magnitude_deg_per_h"), (), {},
                        "deg/h", "norm of the mean attitude error rate vector")]
        if self.settings["accelerometer"]:
            out += [Variable(self._prefixed("mean_sculling_rate_m_per_s2"), ("axis",), axis,
                             "m/s^2"),
                    Variable(self._prefixed("mean_velocity_error_rate_m_per_s2"), ("axis",),
                             axis, "m/s^2")]
        return out

    def evaluate(self, model):
        r = attitude_error_random(model, {self.settings["excite"]: self._spectrum()},
                                  self.settings["body"], _interval(self.settings["interval"]),
                                  self.settings["algorithm"], self.settings["accelerometer"],
                                  points=int(self.settings["points"]))
        out = {self._prefixed("mean_coning_rate_deg_per_h"): r.mean_coning_rate * DEG_PER_H,
               self._prefixed("mean_attitude_error_rate_deg_per_h"):
                   r.mean_error_rate * DEG_PER_H,
               self._prefixed("mean_attitude_error_magnitude_deg_per_h"):
                   np.linalg.norm(r.mean_error_rate) * DEG_PER_H}
        if self.settings["accelerometer"]:
            out[self._prefixed("mean_sculling_rate_m_per_s2")] = r.mean_sculling_rate
            out[self._prefixed("mean_velocity_error_rate_m_per_s2")] = \
                r.mean_velocity_error_rate
        return out


class SineAttitude(Metric):
    """Largest attitude-error rate magnitude over a sine sweep, and its frequency."""

    kind = "sine_attitude"
    options = {"excite": "base.y", "body": REQUIRED, "amplitude": "1 g",
               "band_hz": [5.0, 2000.0], "points": 1000, "interval": "2.5 ms",
               "algorithm": "uncompensated", "name": ""}

    def _input(self) -> SineInput:
        value, kind = parse_amplitude(self.settings["amplitude"])
        lo, hi = self.settings["band_hz"]
        return SineInput(Frequency.from_range(lo, hi, int(self.settings["points"]), log=True),
                         value, kind, self.settings["excite"])

    def check(self, model):
        parse_excitation(self.settings["excite"])
        parse_response(f"{self.settings['body']}.rx", model.spec)
        _interval(self.settings["interval"])

    def grids(self):
        return [(self._input().frequency, parse_excitation(self.settings["excite"]),
                 [self.settings["body"]])]

    def variables(self):
        return [Variable(self._prefixed("max_attitude_error_rate_deg_per_h"), units="deg/h",
                         description=f"max over the sweep, {self.settings['amplitude']}"),
                Variable(self._prefixed("max_attitude_error_frequency_hz"), units="Hz")]

    def evaluate(self, model):
        sine = self._input()
        r = attitude_error_sine(model, sine, self.settings["body"],
                                _interval(self.settings["interval"]), self.settings["algorithm"])
        magnitude = np.linalg.norm(r.error_rate, axis=1) * DEG_PER_H
        k = int(np.argmax(magnitude))
        return {self._prefixed("max_attitude_error_rate_deg_per_h"): magnitude[k],
                self._prefixed("max_attitude_error_frequency_hz"): sine.frequency.hz[k]}


#: Metric kinds by name.
METRICS: dict[str, type[Metric]] = {cls.kind: cls for cls in (
    NaturalFrequencies, PeakTransmissibility, SineAmplitude, RandomRms, ReductionIndex,
    AttitudeRandom, SineAttitude)}


def parse_metric(data: Mapping[str, Any], where: str, model, base_dir=None) -> Metric:
    """A metric from its study-file table, checked against ``model``.

    Raises
    ------
    ModelError
        Naming ``where`` (e.g. ``metrics[2].psd``) for unknown kinds or keys,
        missing keys and settings the model cannot satisfy.
    """
    if not isinstance(data, Mapping) or "kind" not in data:
        raise ModelError(f"each metric is a table with kind = one of {', '.join(METRICS)}",
                         where)
    kind = data["kind"]
    if kind not in METRICS:
        raise ModelError(f"unknown metric kind {kind!r}; use one of {', '.join(METRICS)}",
                         f"{where}.kind")
    cls = METRICS[kind]
    extra = set(data) - set(cls.options) - {"kind"}
    if extra:
        raise ModelError(f"unknown key {sorted(extra)[0]!r} for a {kind} metric; allowed: "
                         f"{', '.join(cls.options)}", f"{where}.{sorted(extra)[0]}")
    settings = {}
    for key, default in cls.options.items():
        if key not in data and default is REQUIRED:
            raise ModelError(f"missing key {key!r}; a {kind} metric needs it", where)
        settings[key] = data.get(key, default)
    if settings.get("psd") and base_dir is not None:
        path = base_dir / str(settings["psd"])
        settings["psd"] = str(path) if path.exists() else settings["psd"]
    metric = cls(**settings)
    try:
        metric.check(model)
    except ModelError as exc:
        raise ModelError(exc.message, f"{where}.{exc.path}" if exc.path else where) from None
    except MstmmError as exc:
        raise ModelError(str(exc), where) from None
    return metric
