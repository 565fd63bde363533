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
import io
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from ..errors import ModelError

__all__ = ["RandomSpectrum"]


@dataclass(frozen=True)
class RandomSpectrum:
    """A one-sided acceleration PSD given by breakpoints, in g²/Hz.

    Attributes
    ----------
    frequency_hz : ndarray
        Strictly increasing breakpoint frequencies, > 0.
    level : ndarray
        PSD at the breakpoints, g²/Hz (or (rad/s²)²/Hz when it drives a rotation), > 0.
    name : str

    Examples
    --------
    >>> gevs = RandomSpectrum([20, 50, 800, 2000], [0.026, 0.16, 0.16, 0.026])
    >>> round(gevs.grms, 1)
    14.1
    >>> RandomSpectrum.from_slopes(20, 0.01, [(80, 3), (350, 0), (2000, -3)]).level.round(3).tolist()
    [0.01, 0.04, 0.04, 0.007]
    """

    frequency_hz: np.ndarray
    level: np.ndarray
    name: str = ""

    def __post_init__(self) -> None:
        f = np.asarray(self.frequency_hz, dtype=float)
        p = np.asarray(self.level, dtype=float)
        where = self.name or "PSD"
        if f.ndim != 1 or f.shape != p.shape or len(f) < 2:
            raise ModelError("a PSD needs at least 2 breakpoints (frequency, level) of equal "
                             "count", where)
        if not (np.all(np.isfinite(f)) and np.all(f > 0) and np.all(np.diff(f) > 0)):
            raise ModelError("breakpoint frequencies must be positive and strictly increasing, "
                             f"got {f.tolist()}", where)
        if not (np.all(np.isfinite(p)) and np.all(p > 0)):
            raise ModelError("PSD levels must be positive (log-log interpolation), got "
                             f"{p.tolist()}", where)
        f.setflags(write=False)
        p.setflags(write=False)
        object.__setattr__(self, "frequency_hz", f)
        object.__setattr__(self, "level", p)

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
        ``scale_to_grms`` and ``name``.
        """
        path = Path(path)
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise ModelError(f"cannot read the PSD file ({exc.strerror or exc})",
                             source=str(path)) from None
        try:
            if path.suffix.lower() == ".toml":
                return cls._from_toml(text, path)
            return cls._from_csv(text, path)
        except ModelError as exc:
            raise exc.with_source(str(path)) from None

    @classmethod
    def _from_csv(cls, text: str, path: Path) -> "RandomSpectrum":
        rows = [r for r in csv.reader(io.StringIO(text)) if r and not r[0].startswith("#")]
        if not rows or [c.strip() for c in rows[0]] != ["frequency_hz", "g2_per_hz"]:
            raise ModelError("the first line must be the header frequency_hz,g2_per_hz", "line 1")
        values = []
        for i, row in enumerate(rows[1:], 2):
            try:
                values.append([float(row[0]), float(row[1])])
            except (ValueError, IndexError):
                raise ModelError(f"expected two numbers, got {','.join(row)!r}",
                                 f"row {i}") from None
        data = np.array(values).reshape(-1, 2)
        return cls(data[:, 0], data[:, 1], path.stem)

    @classmethod
    def _from_toml(cls, text: str, path: Path) -> "RandomSpectrum":
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ModelError(f"TOML syntax error: {exc}") from None
        name = str(data.get("name", path.stem))
        if "breakpoints" in data:
            points = np.asarray(data["breakpoints"], dtype=float)
            if points.ndim != 2 or points.shape[1] != 2:
                raise ModelError("expected [[frequency_hz, g2_per_hz], ...]", "breakpoints")
            spectrum = cls(points[:, 0], points[:, 1], name)
        elif "start" in data and "slopes" in data:
            (f0, p0), slopes = data["start"], data["slopes"]
            spectrum = cls.from_slopes(f0, p0, [tuple(s) for s in slopes], name)
        else:
            raise ModelError("give breakpoints = [[f, P], ...] or start = [f, P] with "
                             "slopes = [[f_end, dB_per_octave], ...]")
        if "scale_to_grms" in data:
            spectrum = spectrum.scaled_to(float(data["scale_to_grms"]))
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
        f1, p1 = self.frequency_hz[:-1], self.level[:-1]
        log_ratio = np.log(self.frequency_hz[1:] / f1)
        x = (self.slopes + 1) * log_ratio
        factor = np.ones_like(x)
        nonzero = x != 0
        factor[nonzero] = np.expm1(x[nonzero]) / x[nonzero]
        return p1 * f1 * log_ratio * factor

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

    def scaled_to(self, grms: float) -> "RandomSpectrum":
        """The same shape with levels scaled to the given overall Grms."""
        return RandomSpectrum(self.frequency_hz, self.level * (grms / self.grms) ** 2, self.name)

    def to_csv_text(self) -> str:
        lines = ["frequency_hz,g2_per_hz"]
        lines += [f"{f!r},{p!r}" for f, p in zip(self.frequency_hz.tolist(), self.level.tolist())]
        return "\n".join(lines) + "\n"
