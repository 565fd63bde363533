"""The shock response spectrum result: positive, negative and maximax SRS of several signals."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence, cast

import numpy as np

from ..errors import InputError
from ..model.spec import dof_is_rotation
from ..environments.srs import (RequiredSRS, SRSCheck, shock_response_spectrum,
                                shock_response_spectrum_of, warn_above_record_band)
from ..frequency import Frequency
from ..io import write_csv
from ..units import STANDARD_GRAVITY
from ._base import Result, dataset, plot_with

__all__ = ["ShockSpectrum"]

_SCALE = {"g": STANDARD_GRAVITY, "m/s^2": 1.0, "rad/s^2": 1.0}


@dataclass(frozen=True)
class ShockSpectrum(Result):
    """Absolute-acceleration SRS of named signals at natural frequencies ``frequency``.

    Attributes
    ----------
    frequency : Frequency
    q : float
        Quality factor Q = 1/(2ζ).
    names : tuple of str
        One per signal (e.g. ``"input"``, ``"platform.y"``).
    positive, negative, maximax : ndarray, shape (nf, nsignals)
        max ÿ, −min ÿ (a magnitude) and the larger, in ``units``.
    units : tuple of str
        ``"g"`` for translations, ``"rad/s^2"`` for rotations.
    requirement : RequiredSRS, optional
        Drawn and checked when given.

    Examples
    --------
    >>> from mstmm.environments.pulses import HalfSine
    >>> from mstmm.environments.srs import octave_frequencies
    >>> pulse = HalfSine.from_g(30, 0.011)
    >>> t = np.arange(0, 0.011, 2e-5)
    >>> srs = ShockSpectrum.compute({"input": pulse(t)}, 2e-5, octave_frequencies(10, 2000, 6))
    >>> srs.units, round(float(srs.maximax.max()), 1)
    (('g',), 49.5)
    """

    frequency: Frequency
    q: float
    names: tuple[str, ...]
    positive: np.ndarray
    negative: np.ndarray
    maximax: np.ndarray
    units: tuple[str, ...]
    requirement: RequiredSRS | None = None

    @classmethod
    def compute(cls, signals: Mapping[str, np.ndarray], step_s: float, frequency_hz,
                q: float = 10.0, units: str | Sequence[str] = "g",
                requirement: RequiredSRS | None = None, span_s: tuple[float, float] | None = None,
                **options) -> "ShockSpectrum":
        """Exact SRS of signals given in SI (m/s², rad/s²): samples on one uniform time
        step, or callables (a pulse, a record channel).

        ``units`` (one for all or one per signal) is the unit of the result:
        ``"g"`` divides by standard gravity.  A callable is taken over ``span_s``
        (start, end) when given, else over its breakpoints
        (:func:`~mstmm.environments.srs.shock_response_spectrum_of`).  ``options``
        go to :func:`~mstmm.environments.srs.shock_response_spectrum`.
        """
        names = tuple(signals)
        units = (units,) * len(names) if isinstance(units, str) else tuple(units)
        for unit in units:
            if unit not in _SCALE:
                raise InputError(f"unknown SRS unit {unit!r}; use one of {', '.join(_SCALE)}",
                                 "units")
        frequency = Frequency(np.asarray(frequency_hz, float))
        shape = (len(frequency.hz), len(names))
        pos, neg = np.empty(shape), np.empty(shape)
        sampled = [i for i, n in enumerate(names) if not callable(signals[n])]
        if sampled:
            scale = np.array([_SCALE[units[i]] for i in sampled])
            data = np.column_stack([np.asarray(signals[names[i]], float) for i in sampled])
            pos[:, sampled], neg[:, sampled], _ = shock_response_spectrum(
                data / scale, step_s, frequency.hz, q=q, **options)
        for i, name in enumerate(names):
            if callable(signals[name]):
                start, end = span_s if span_s is not None else (0.0, None)
                p, n, _ = shock_response_spectrum_of(
                    signals[name], frequency.hz, q=q, start_s=start, end_s=end,
                    residual_periods=options.get("residual_periods", 1.5))
                pos[:, i], neg[:, i] = p / _SCALE[units[i]], n / _SCALE[units[i]]
        return cls(frequency, float(q), names, pos, neg, np.maximum(pos, neg), units,
                   requirement)

    @classmethod
    def from_record(cls, record, frequency_hz, q: float = 10.0,
                    requirement: RequiredSRS | None = None, **options) -> "ShockSpectrum":
        """SRS of every column of a measured :class:`~mstmm.environments.records.Record`
        (translations in g, rotations in rad/s²).  Warns (MstmmWarning) for frequencies
        above a tenth of the record's sample rate, where it holds no information.

        Examples
        --------
        >>> from mstmm.environments.records import Record
        >>> from mstmm.time_axis import Time
        >>> record = Record(Time(1e-4, 3), {"base.y": np.array([0.0, 9.80665, 0.0])})
        >>> ShockSpectrum.from_record(record, [100.0]).units
        ('g',)
        """
        units = ["rad/s^2" if dof_is_rotation(name) else "g"
                 for name in record.acceleration]
        warn_above_record_band(frequency_hz, record.time.step, record.source or "the record")
        return cls.compute(record.acceleration, record.time.step, frequency_hz, q=q,
                           units=units, requirement=requirement, **options)

    def check(self, signal: int | str = 0) -> SRSCheck:
        """The maximax SRS of one signal against ``requirement``."""
        if self.requirement is None:
            raise InputError("no required SRS was given; pass requirement=RequiredSRS(...)",
                             "requirement")
        index = self.names.index(signal) if isinstance(signal, str) else signal
        return self.requirement.check(self.frequency.hz, self.maximax[:, index])

    def to_dict(self) -> dict:
        """JSON-ready: ``{"frequency_hz", "q", NAME: {"units", "positive", "negative",
        "maximax"}, ...}``, plus ``requirement`` (band and check of the first signal)."""
        out = {"frequency_hz": self.frequency.hz.tolist(), "q": self.q}
        for i, (name, unit) in enumerate(zip(self.names, self.units)):
            out[name] = {"units": unit, "positive": self.positive[:, i].tolist(),
                         "negative": self.negative[:, i].tolist(),
                         "maximax": self.maximax[:, i].tolist()}
        if self.requirement is not None:
            lower, upper = self.requirement.band(self.frequency.hz)
            out["requirement"] = {
                "name": self.requirement.name,
                "breakpoints": np.c_[self.requirement.frequency_hz,
                                     self.requirement.level].tolist(),
                "tolerance_db": list(cast(tuple[float, float],  # a pair once built
                                          self.requirement.tolerance_db)),
                "lower": [None if np.isnan(v) else v for v in lower.tolist()],
                "upper": [None if np.isnan(v) else v for v in upper.tolist()],
                "check": self.check(0).to_dict()}
        return out

    def to_xarray(self):
        """Positive, negative and maximax SRS (frequency_hz x signal), units per signal."""
        dims = ("frequency_hz", "signal")
        unit = ", ".join(sorted(set(self.units)))
        return dataset({"positive": (dims, self.positive, unit),
                        "negative": (dims, self.negative, unit),
                        "maximax": (dims, self.maximax, unit)},
                       {"frequency_hz": self.frequency.hz, "signal": list(self.names),
                        "units": ("signal", list(self.units))}, {"q": self.q})

    def to_csv(self, path: str | Path) -> None:
        """frequency_hz, then positive, negative and maximax of each signal."""
        header, columns = ["frequency_hz"], [self.frequency.hz]
        for i, (name, unit) in enumerate(zip(self.names, self.units)):
            unit_tag = unit.replace("/", "_per_").replace("^", "")
            header += [f"{name}.{kind}_{unit_tag}" for kind in ("positive", "negative",
                                                               "maximax")]
            columns += [self.positive[:, i], self.negative[:, i], self.maximax[:, i]]
        write_csv(path, header, columns)

    def plot(self, ax=None, which: Sequence[str] = ("maximax",)):
        """Log-log SRS with the requirement band when given; returns the figure."""
        return plot_with("srs.plot_shock_spectrum", self, ax=ax, which=which)
