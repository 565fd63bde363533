"""Random vibration input spectra: breakpoint PSDs joined on log-log axes.

A test-standard spectrum (MIL-STD-810, NASA GEVS, Nastran ``TABRND1``
LOG/LOG) is a list of breakpoints (f_i, P_i).  Between breakpoints the
PSD is a straight line on log-log axes, P(f) = P_i (f/f_i)^n_i, and it is
zero outside the first and last breakpoint.

Notes
-----
The exact area of a segment is::

    ∫ P df = P1 f1 (r^(n+1) − 1)/(n + 1),   r = f2/f1,  n = ln(P2/P1)/ln r

which tends to P1 f1 ln r as n → −1.  It is evaluated as
P1 f1 ln r · expm1(x)/x with x = (n + 1) ln r, which is exact at n = −1 and
loses no digits near it.  A slope of s dB/octave gives P2 = P1·10^(s/10·log2 r).
"""

from __future__ import annotations

import csv
import dataclasses
import io
import math
import numbers
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from ..errors import ModelError
from ..io import MAX_INPUT_BYTES, MAX_TOML_BYTES, read_input_text
from ..model.spec import dof_is_rotation
from ..units import MAX_MAGNITUDE

__all__ = ["RandomSpectrum"]


_TOML_KEYS = {"breakpoints", "start", "slopes", "scale_to_grms", "name"}
_LOG_MAX, _LOG_MIN = math.log(np.finfo(float).max), math.log(np.finfo(float).tiny)


@dataclass(frozen=True)
class RandomSpectrum:
    """A one-sided acceleration PSD given by breakpoints, in g²/Hz ((rad/s²)²/Hz for a rotation).

    Attributes
    ----------
    frequency_hz : ndarray
        Strictly increasing breakpoint frequencies, > 0.
    level : ndarray
        PSD at the breakpoints, g²/Hz (or (rad/s²)²/Hz when it drives a rotation), > 0.
    name : str
    rotational : bool
        True when the spectrum drives a rotational DOF: its levels are then
        (rad/s²)²/Hz and its RMS is in rad/s², never "Grms".

    Examples
    --------
    >>> gevs = RandomSpectrum([20, 50, 800, 2000], [0.026, 0.16, 0.16, 0.026])
    >>> round(gevs.grms, 1), gevs.rms_label
    (14.1, 'Grms')
    >>> gevs.for_excitation("base.rx").rms_label
    'rad/s^2 RMS'
    >>> RandomSpectrum.from_slopes(20, 0.01, [(80, 3), (350, 0), (2000, -3)]).level.round(3).tolist()
    [0.01, 0.04, 0.04, 0.007]
    """

    frequency_hz: np.ndarray
    level: np.ndarray
    name: str = ""
    rotational: bool = False

    def __post_init__(self) -> None:
        where = self.name or "PSD"
        try:
            f = np.asarray(self.frequency_hz, dtype=float)
            p = np.asarray(self.level, dtype=float)
        except (TypeError, ValueError):
            raise ModelError("breakpoints must be numbers (frequency in Hz, level in "
                             f"{self._level_units()}), one level per frequency", where) from None
        if f.ndim != 1 or f.shape != p.shape or len(f) < 2:
            raise ModelError("a PSD needs at least 2 breakpoints (frequency, level) of equal "
                             "count", where)
        if not (np.all(np.isfinite(f)) and np.all(f > 0) and np.all(np.diff(f) > 0)):
            raise ModelError("breakpoint frequencies must be positive and strictly increasing, "
                             f"got {f.tolist()}", where)
        if not (np.all(np.isfinite(p)) and np.all(p > 0)):
            raise ModelError("PSD levels must be positive (log-log interpolation), got "
                             f"{p.tolist()}", where)
        with np.errstate(over="ignore"):
            area = float(np.sum(_segment_areas(f, p)))
        if not math.isfinite(area):
            raise ModelError(f"the area under the PSD overflows (levels up to {p.max():g} "
                             f"{self._level_units()}); check the levels' exponent", where)
        f.setflags(write=False)
        p.setflags(write=False)
        object.__setattr__(self, "frequency_hz", f)
        object.__setattr__(self, "level", p)
        object.__setattr__(self, "rotational", bool(self.rotational))

    # -- construction ----------------------------------------------------------

    @classmethod
    def from_slopes(cls, start_hz: float, start_level: float,
                    segments: Sequence[tuple[float, float]], name: str = "") -> "RandomSpectrum":
        """Start level plus (end frequency, slope in dB/octave) segments."""
        f, p = [float(start_hz)], [float(start_level)]
        for end, slope in segments:
            p.append(p[-1] * 10 ** (slope / 10 * np.log2(end / f[-1])))
            f.append(float(end))
        return cls(np.array(f), np.array(p), name)

    @classmethod
    def read(cls, path: str | Path) -> "RandomSpectrum":
        """Read a CSV (header ``frequency_hz,g2_per_hz``) or TOML breakpoint file.

        TOML files hold ``breakpoints = [[f, P], ...]``, or ``start = [f, P]``
        with ``slopes = [[f_end, dB_per_octave], ...]``; either may add
        ``scale_to_grms`` (> 0) and ``name``.

        Raises
        ------
        ModelError
            Naming the file (and the key or row) for an unreadable, binary or
            malformed file.
        """
        path = Path(path)
        toml = path.suffix.lower() == ".toml"
        # A regular file of bounded size, never a FIFO or device; a byte-order mark is dropped.
        text = read_input_text(path, "PSD file", MAX_TOML_BYTES if toml else MAX_INPUT_BYTES,
                               form="CSV or TOML text")
        try:
            if toml:
                return cls._from_toml(text, path)
            return cls._from_csv(text, path)
        except ModelError as exc:
            raise exc.with_source(str(path)) from None

    @classmethod
    def _from_csv(cls, text: str, path: Path) -> "RandomSpectrum":
        rows = [(i, r) for i, r in enumerate(csv.reader(io.StringIO(text)), 1)
                if r and not r[0].lstrip().startswith("#")]
        if not rows or [c.strip() for c in rows[0][1]] != ["frequency_hz", "g2_per_hz"]:
            raise ModelError("the first line must be the header frequency_hz,g2_per_hz (two "
                             "columns)", f"line {rows[0][0] if rows else 1}")
        values = []
        for i, row in rows[1:]:
            if len(row) != 2:
                raise ModelError(f"expected two columns (frequency_hz, g2_per_hz), got "
                                 f"{len(row)}: {','.join(row)[:60]!r}; remove the extra "
                                 "columns", f"line {i}")
            try:
                values.append([float(row[0]), float(row[1])])
            except ValueError:
                raise ModelError(f"expected two numbers, got {','.join(row)[:60]!r}",
                                 f"line {i}") from None
        data = np.array(values).reshape(-1, 2)
        return cls(data[:, 0], data[:, 1], path.stem)

    @classmethod
    def _from_toml(cls, text: str, path: Path) -> "RandomSpectrum":
        from ..model.schema import load_toml_text
        data = load_toml_text(text, "")
        for key in data:
            if key not in _TOML_KEYS:
                raise ModelError(f"unknown key {key!r}; allowed keys: "
                                 f"{', '.join(sorted(_TOML_KEYS))}", key)
        name = data.get("name", path.stem)
        if not isinstance(name, str):
            raise ModelError(f"expected a string, got {type(name).__name__}", "name")
        if "breakpoints" in data:
            points = _pairs(data["breakpoints"], "breakpoints", "[frequency_hz, g2_per_hz]")
            spectrum = cls(points[:, 0], points[:, 1], name)
        elif "start" in data and "slopes" in data:
            (f0, p0), = _pairs([data["start"]], "start", "[frequency_hz, g2_per_hz]")
            slopes = _pairs(data["slopes"], "slopes", "[f_end_hz, dB_per_octave]")
            spectrum = cls.from_slopes(f0, p0, [tuple(s) for s in slopes], name)
        else:
            raise ModelError("give breakpoints = [[f, P], ...] or start = [f, P] with "
                             "slopes = [[f_end, dB_per_octave], ...]")
        if "scale_to_grms" in data:
            spectrum = spectrum.scaled_to(_positive(data["scale_to_grms"], "scale_to_grms"))
        return spectrum

    # -- properties ------------------------------------------------------------

    @property
    def slopes(self) -> np.ndarray:
        """Log-log exponent n of each segment (P ∝ f^n)."""
        return np.diff(np.log(self.level)) / np.diff(np.log(self.frequency_hz))

    @property
    def slopes_db_per_octave(self) -> np.ndarray:
        return 10 * np.log10(2) * self.slopes

    @property
    def segment_areas(self) -> np.ndarray:
        """Exact ∫P df of each segment, g²."""
        return _segment_areas(self.frequency_hz, self.level)

    @property
    def mean_square(self) -> float:
        """Exact area under the PSD, g²."""
        return float(np.sum(self.segment_areas))

    @property
    def grms(self) -> float:
        """Root mean square, g."""
        return float(np.sqrt(self.mean_square))

    def __call__(self, freq_hz) -> np.ndarray:
        """PSD level at ``freq_hz``, log-log interpolated, zero outside the breakpoints."""
        f = np.asarray(freq_hz, dtype=float)
        inside = (f >= self.frequency_hz[0]) & (f <= self.frequency_hz[-1])
        out = np.zeros_like(f)
        logs = np.interp(np.log(f[inside]), np.log(self.frequency_hz), np.log(self.level))
        out[inside] = np.exp(logs)
        return out

    @property
    def rms(self) -> float:
        """Root mean square in :attr:`rms_units` (the same number as :attr:`grms`)."""
        return self.grms

    @property
    def rms_units(self) -> str:
        """``"g"``, or ``"rad/s^2"`` for a rotational spectrum."""
        return "rad/s^2" if self.rotational else "g"

    @property
    def level_units(self) -> str:
        """``"g^2/Hz"``, or ``"(rad/s^2)^2/Hz"`` for a rotational spectrum."""
        return self._level_units()

    def _level_units(self) -> str:
        return "(rad/s^2)^2/Hz" if self.rotational else "g^2/Hz"

    @property
    def rms_label(self) -> str:
        """How to print the RMS: ``"Grms"``, or ``"rad/s^2 RMS"`` for a rotation."""
        return "rad/s^2 RMS" if self.rotational else "Grms"

    def for_excitation(self, excite: str) -> "RandomSpectrum":
        """The same levels, marked rotational when ``excite`` (``base.rx``) is a rotation."""
        rotational = dof_is_rotation(excite)
        return dataclasses.replace(self, rotational=rotational)

    def scaled_to(self, grms: float) -> "RandomSpectrum":
        """The same shape with levels scaled to an overall RMS (> 0, in :attr:`rms_units`)."""
        grms = _positive(grms, "scale_to_grms")
        if grms > MAX_MAGNITUDE:
            raise ModelError(f"{grms:g} is out of range: an RMS of at most {MAX_MAGNITUDE:g} "
                             f"{self.rms_units} is taken; give the RMS in {self.rms_units}, "
                             "e.g. 6.03", "scale_to_grms")
        # Checked in logarithms: (1e308 / 0.1)**2 would raise OverflowError.
        log_level = np.log(self.level) + 2 * (math.log(grms) - math.log(self.grms))
        if log_level.max() > _LOG_MAX or log_level.min() < _LOG_MIN:
            raise ModelError(f"scaling to {grms:g} {self.rms_units} takes the PSD levels out "
                             "of the range of a double; give the RMS in "
                             f"{self.rms_units}, e.g. 6.03", "scale_to_grms")
        ratio = grms / self.grms  # level * ratio is in range when both ends are
        return dataclasses.replace(self, level=self.level * ratio * ratio)

    def to_csv_text(self) -> str:
        """The breakpoints as a CSV file that :meth:`read` reads back."""
        lines = ["frequency_hz,g2_per_hz"]
        lines += [f"{f!r},{p!r}" for f, p in zip(self.frequency_hz.tolist(), self.level.tolist())]
        return "\n".join(lines) + "\n"


def _segment_areas(f: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Exact ∫P df of each log-log segment (module notes)."""
    f1, p1 = f[:-1], p[:-1]
    log_ratio = np.log(f[1:] / f1)
    x = (np.diff(np.log(p)) / np.diff(np.log(f)) + 1) * log_ratio
    factor = np.ones_like(x)
    nonzero = x != 0
    factor[nonzero] = np.expm1(x[nonzero]) / x[nonzero]
    return p1 * f1 * log_ratio * factor


def _pairs(value, key: str, form: str) -> np.ndarray:
    """A TOML list of number pairs as an (n, 2) array; errors name the entry."""
    if not isinstance(value, list) or not value:
        raise ModelError(f"expected a list of pairs {form}, got {type(value).__name__}", key)
    out = np.zeros((len(value), 2))
    for i, pair in enumerate(value):
        if (not isinstance(pair, list) or len(pair) != 2
                or not all(isinstance(v, numbers.Real) and not isinstance(v, bool)
                           for v in pair)):
            raise ModelError(f"expected a pair of numbers {form}, got {pair!r}"[:120],
                             f"{key}[{i}]")
        try:
            out[i] = [float(v) for v in pair]
        except OverflowError:
            raise ModelError("number out of range", f"{key}[{i}]") from None
    return out


def _positive(value, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ModelError(f"expected a positive number, got {type(value).__name__} {value!r}",
                         key)
    try:
        value = float(value)
    except OverflowError:
        raise ModelError("number out of range", key) from None
    if not (math.isfinite(value) and value > 0):
        raise ModelError(f"must be a positive, finite RMS, got {value!r}", key)
    return value
