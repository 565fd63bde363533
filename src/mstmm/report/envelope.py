"""The report's temperature envelope: its verdicts at the operating temperatures.

A model whose mounts are tabulated against temperature is judged at each of its
operating temperatures (``operating_temperatures`` in the model file, or ``mstmm report
--temperatures``; :mod:`mstmm.model.operating`), each by :meth:`Model.at_temperature`:
the natural frequencies, the peak of the acceleration transmissibility, the
vibration-reduction index (Grms), the shock's peak and its mounts against their travel,
and the sustained overload's mounts against their travel.

The summary verdict is the worst over the temperatures.  Which temperature governs is
the one with the largest demand-to-capacity ratio of any check: RMS / limit, the
required PSD slope / the slope found (both as attenuations), and peak deflection /
travel; a check FAILS exactly when its ratio reaches 1 or more, so the ratio that
governs a FAIL is a failing one, and for a PASS it is the least margin.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from ..analyses.random.response import random_response
from ..analyses.selection import names_rotation
from ..api import Model
from ..environments import HalfSine, RandomSpectrum
from ..frequency import Frequency
from ..plots import plot_frequency_response
from ..results import IndexVerdict
from ..units import unit_suffix
from .sections import Section
from .shock import beam_shock

__all__ = ["Envelope", "TemperaturePoint", "compute_envelope", "temperature_labels"]

#: Natural frequencies shown per temperature (the lowest ones).
MODES_SHOWN = 6
CHECKS = {"index": "vibration-reduction index", "shock": "shock travel",
          "overload": "overload travel"}


@dataclass(frozen=True)
class TemperaturePoint:
    """The report's checks at one operating temperature."""

    temperature_c: float
    label: str                               # "cold", "room", "hot" or ""
    frequencies_hz: np.ndarray               # the lowest MODES_SHOWN natural frequencies
    peak_transmissibility: float
    peak_hz: float
    index: IndexVerdict
    shock_peak: float
    shock_unit: str
    shock_mounts: Any                        # MountTable of the shock (None: not computed)
    overload_mounts: Any                     # MountTable of the overload
    ratios: dict = field(default_factory=dict)   # check -> demand / capacity (NaN: not judged)
    worst_mount: dict = field(default_factory=dict)  # check -> mount name
    shock_sway: str = ""                     # the snubbers' answer (sway_summary), if any
    snubber_force_n: float = np.nan          # the largest snubber force in the shock
    shock_missing: str = ""                  # why the shock was not computed (beams)

    @property
    def name(self) -> str:
        return f"{self.temperature_c:g} degC" + (f" ({self.label})" if self.label else "")

    def passed(self, check: str) -> bool | None:
        """The check's verdict at this temperature (None: not judged)."""
        if check == "index":
            return self.index.passed
        mounts = self.shock_mounts if check == "shock" else self.overload_mounts
        if mounts is None:
            return None
        judged = [v for v in (mounts.passed(k) for k in range(len(mounts.names)))
                  if v is not None]
        return all(judged) if judged else None

    @property
    def overall(self) -> bool | None:
        """PASS when every judged check passes (None when none is judged)."""
        verdicts = [v for v in (self.passed(c) for c in CHECKS) if v is not None]
        return all(verdicts) if verdicts else None


@dataclass(frozen=True)
class Envelope:
    """The checks at every operating temperature, and the worst of them."""

    points: list[TemperaturePoint]
    governing: int                           # index into points
    governing_check: str                     # a key of CHECKS ("" if nothing is judged)
    passed: bool | None
    summary: str
    unit: str                                # of the transmissibility

    def table(self) -> tuple[list[str], list[np.ndarray]]:
        """The envelope as CSV columns, one row per temperature."""
        p = self.points
        header = (["temperature_c"] + [f"mode_{i + 1}_hz" for i in range(MODES_SHOWN)]
                  + [f"peak_transmissibility_{unit_suffix(self.unit)}",
                     "peak_transmissibility_hz", f"rms_{unit_suffix(p[0].index.units)}",
                     "index_passed",
                     f"shock_peak_{unit_suffix(p[0].shock_unit)}", "shock_travel_ratio",
                     "snubber_force_n", "overload_travel_ratio", "passed"])
        modes = np.array([_padded(q.frequencies_hz) for q in p])
        flag = [np.array([np.nan if v is None else float(v) for v in values]) for values in (
            [q.index.passed for q in p], [q.overall for q in p])]
        columns = [np.array([q.temperature_c for q in p]), modes,
                   np.array([q.peak_transmissibility for q in p]),
                   np.array([q.peak_hz for q in p]), np.array([q.index.rms for q in p]),
                   flag[0], np.array([q.shock_peak for q in p]),
                   np.array([q.ratios["shock"] for q in p]),
                   np.array([q.snubber_force_n for q in p]),
                   np.array([q.ratios["overload"] for q in p]), flag[1]]
        return header, columns


def _padded(hz: np.ndarray) -> np.ndarray:
    out = np.full(MODES_SHOWN, np.nan)
    out[:min(len(hz), MODES_SHOWN)] = hz[:MODES_SHOWN]
    return out


def temperature_labels(temperatures: Sequence[float], room: float | None) -> list[str]:
    """"cold" for the lowest, "hot" for the highest and "room" for the one nearest
    ``room`` (the model's reference temperature, else 20 degC) strictly between them.

    >>> temperature_labels([-40.0, 20.0, 70.0], None)
    ['cold', 'room', 'hot']
    >>> temperature_labels([-40.0, 0.0, 25.0, 70.0], 23.0)
    ['cold', '', 'room', 'hot']
    """
    n = len(temperatures)
    if n < 2:
        return [""] * n
    labels = ["cold"] + [""] * (n - 2) + ["hot"]
    if n > 2:
        target = 20.0 if room is None else room
        inner = range(1, n - 1)
        labels[min(inner, key=lambda i: abs(temperatures[i] - target))] = "room"
    return labels


def _travel_ratio(mounts) -> tuple[float, str]:
    """Largest peak deflection / travel over the mounts that declare a travel."""
    best, name = np.nan, ""
    for t, p, n in zip(mounts.travel, mounts.peak_deflection, mounts.names):
        if t is None:
            continue
        r = float(np.max(p / t))
        if not r <= best:
            best, name = r, n
    return best, name


def _index_ratio(verdict: IndexVerdict) -> float:
    ratios = []
    if verdict.rms_limit is not None:
        ratios.append(verdict.rms / verdict.rms_limit)
    if verdict.slope_passed is not None:
        slope, required = verdict.slope_db_per_octave, verdict.required_slope_db_per_octave
        ratios.append(required / -slope if slope < 0 else np.inf)
    return max(ratios) if ratios else np.nan


def compute_envelope(model: Model, temperatures: Sequence[float], spectrum: RandomSpectrum,
                     settings: Any, response: str, limit: float) -> tuple[Envelope, Section]:
    """The envelope over ``temperatures`` (degC) and its figure, the transmissibility of
    ``response`` per unit ``settings.excite`` at each temperature.

    ``settings`` is the report's :class:`~mstmm.report.compute.ReportSettings` (not
    imported: compute imports this module); ``limit`` its RMS limit, in the judged
    response's unit (:func:`mstmm.analyses.limits.parse_limit`).
    """
    excite = settings.excite
    shock_excite = "base.y" if names_rotation(excite) else excite
    translational = not (names_rotation(excite) or names_rotation(response))
    lo, hi, count = settings.frf_range_hz
    freq = Frequency.from_range(lo, hi, count, log=True)
    pulse = HalfSine.from_g(settings.shock_peak_g, settings.shock_duration_s)
    room = model.spec.reference_temperature_c
    labels = temperature_labels(list(temperatures), room if room is not None
                                else model.spec.temperature_c)
    points, curves = [], []
    for t, label in zip(temperatures, labels):
        at = model.at_temperature(f"{t!r} degC")
        hz = at.natural_frequencies(settings.modes_max_hz)
        frf = (at.frequency_response(freq, excite, response, quantity="acceleration",
                                     per="acceleration") if translational
               else at.frequency_response(freq, excite, response))
        curves.append(frf)
        magnitude = np.abs(frf.values[:, 0])
        k = int(np.argmax(magnitude))
        index = random_response(at, {excite: spectrum}, response).check(
            limit, settings.band_start_hz, settings.min_drop_db_per_octave)
        shock, missing = beam_shock(at, {shock_excite: pulse}, response)
        static = at.overload(settings.overload_g, shock_excite.split(".")[-1])
        shock_ratio, shock_mount = (np.nan, "") if shock is None else _travel_ratio(
            shock.mounts)
        static_ratio, static_mount = _travel_ratio(static.mounts)
        contacts = None if shock is None else shock.contacts
        points.append(TemperaturePoint(
            float(t), label, np.asarray(hz, dtype=float), float(magnitude[k]),
            float(freq.hz[k]), index, np.nan if shock is None else float(shock.peak[0]),
            index.units if shock is None else shock.units[0],
            None if shock is None else shock.mounts,
            static.mounts, {"index": _index_ratio(index), "shock": shock_ratio,
                            "overload": static_ratio},
            {"shock": shock_mount, "overload": static_mount},
            shock.sway_summary() if contacts is not None and len(contacts) else "",
            float(contacts.force_n.max()) if contacts is not None and len(contacts)
            else np.nan, missing))
    envelope = _worst(points, curves[0].units[0], settings)
    return envelope, _figure(points, curves, settings, response)


def _worst(points: list[TemperaturePoint], unit: str, settings: Any) -> Envelope:
    judged = [(q.ratios[c], i, c) for i, q in enumerate(points) for c in CHECKS
              if not np.isnan(q.ratios[c])]
    overall = [q.overall for q in points if q.overall is not None]
    passed = all(overall) if overall else None
    span = (f"{points[0].temperature_c:g} .. {points[-1].temperature_c:g} degC"
            if len(points) > 1 else f"{points[0].temperature_c:g} degC")
    if not judged:
        return Envelope(points, 0, "", None, f"NOT JUDGED over {span}: no check is judged",
                        unit)
    ratio, i, check = max(judged)
    q = points[i]
    word = {True: "PASS", False: "FAIL", None: "NOT JUDGED"}[passed]
    if check == "index":
        what = str(q.index)
    else:
        load = (f"{settings.shock_peak_g:g} g, {settings.shock_duration_s * 1e3:g} ms shock"
                if check == "shock" else f"{settings.overload_g:g} g overload")
        what = (f"{load}: {q.worst_mount[check]} deflects {ratio:.3g}x its travel")
        if check == "shock" and q.shock_sway:
            what += f" (the snubbers catch it: {q.shock_sway})"
    how = "governed by" if passed is False else "least margin at"
    others = []
    for other in CHECKS:   # every other check that fails somewhere, and where
        where = [p.temperature_c for p in points if p.passed(other) is False
                 and (other != check or p is not q)]
        if where:
            others.append(f"{CHECKS[other]} at {', '.join(f'{t:g}' for t in where)} degC")
    missing = next((p.shock_missing for p in points if p.shock_missing), "")
    summary = (f"{word} over {len(points)} operating temperatures ({span}); {how} "
               f"{q.name}, {CHECKS[check]}: {what}"
               + (f". Also failing: {'; '.join(others)}" if others else "")
               + (". Shock travel not judged (the shock was not computed: see its section)"
                  if missing else ""))
    return Envelope(points, i, check, passed, summary, unit)


def _figure(points: list[TemperaturePoint], curves: list, settings: Any,
            response: str) -> Section:
    fig = plot_frequency_response(curves, labels=[q.name for q in points])
    unit = curves[0].units[0]
    peaks = "; ".join(f"{q.name}: {q.peak_transmissibility:.3g} at {q.peak_hz:.3g} Hz"
                      for q in points)
    return Section(
        f"temperature envelope: transmissibility of {response} per unit {settings.excite} at "
        f"{', '.join(f'{q.temperature_c:g}' for q in points)} degC", fig,
        "envelope-transmissibility",
        ["frequency_hz"] + [f"{q.temperature_c:g}_degC_abs_{unit_suffix(unit)}"
                            for q in points],
        [curves[0].frequency.hz, *[np.abs(c.values[:, 0]) for c in curves]],
        f"Each curve is the model at that temperature (its temperature tables interpolated). "
        f"Peaks (on the grid): {peaks}.")
