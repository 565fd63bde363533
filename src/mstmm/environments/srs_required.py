"""Required shock response spectra: breakpoints on log-log axes with a tolerance band, and
the check of an SRS against them (:class:`RequiredSRS`, :class:`SRSCheck`)."""

from __future__ import annotations

import csv
import io
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence, cast

import numpy as np

from ..errors import InputError
from ..io import MAX_TOML_BYTES, read_input_text

__all__ = ["RequiredSRS", "SRSCheck"]


@dataclass(frozen=True)
class SRSCheck:
    """An SRS against a requirement, frequency by frequency.

    Attributes
    ----------
    frequency_hz, value, required, lower, upper : ndarray
        Frequencies inside the requirement's range, the SRS there, the
        requirement and its tolerance band (same units).
    margin_db : ndarray
        dB inside the band (20 log10 of the distance to the nearer edge); negative outside.
    passed : ndarray of bool
    """

    frequency_hz: np.ndarray
    value: np.ndarray
    required: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    margin_db: np.ndarray
    passed: np.ndarray

    @property
    def all_passed(self) -> bool:
        return bool(np.all(self.passed))

    @property
    def worst_margin_db(self) -> float:
        return float(np.min(self.margin_db))

    @property
    def worst_frequency_hz(self) -> float:
        return float(self.frequency_hz[np.argmin(self.margin_db)])

    def to_dict(self) -> dict:
        return {"passed": self.all_passed, "worst_margin_db": self.worst_margin_db,
                "worst_frequency_hz": self.worst_frequency_hz,
                "frequency_hz": self.frequency_hz.tolist(), "margin_db": self.margin_db.tolist(),
                "passed_per_frequency": self.passed.tolist()}


@dataclass(frozen=True)
class RequiredSRS:
    """A required SRS: breakpoints joined on log-log axes, with a tolerance band in dB.

    Attributes
    ----------
    frequency_hz : ndarray
        Strictly increasing breakpoint frequencies, > 0.
    level : ndarray
        Required SRS at the breakpoints (g for translations), > 0.
    tolerance_db : (float, float)
        Allowed band below and above, dB (20 log10), both ≥ 0; a single value is used
        for both.
    name : str

    Examples
    --------
    >>> required = RequiredSRS([100, 1000, 10000], [10, 100, 100], tolerance_db=3)
    >>> round(float(required(np.array([316.227766]))[0]), 3)
    31.623
    >>> required.check(np.array([100.0, 1000.0]), np.array([12.0, 150.0])).passed.tolist()
    [True, False]
    """

    frequency_hz: np.ndarray
    level: np.ndarray
    tolerance_db: tuple[float, float] | float = 3.0
    name: str = ""

    def __post_init__(self) -> None:
        f = np.asarray(self.frequency_hz, dtype=float)
        p = np.asarray(self.level, dtype=float)
        where = "required SRS"
        if f.ndim != 1 or f.shape != p.shape or len(f) < 2:
            raise InputError("needs at least 2 breakpoints (frequency_hz, level) of equal count",
                             where)
        if not (np.all(np.isfinite(f) & (f > 0)) and np.all(np.diff(f) > 0)):
            raise InputError(f"breakpoint frequencies must be positive and strictly "
                             f"increasing, got {f.tolist()}", where)
        if not np.all(np.isfinite(p) & (p > 0)):
            raise InputError(f"levels must be positive (log-log interpolation), got "
                             f"{p.tolist()}", where)
        tol: Any = self.tolerance_db  # as given: checked here
        tol = (tol, tol) if isinstance(tol, (int, float)) and not isinstance(tol, bool) else tol
        try:
            lower, upper = (float(v) for v in tol)
        except (TypeError, ValueError):
            raise InputError(f"expected one number or [below, above] in dB, got {tol!r}",
                             "tolerance_db") from None
        if not (np.isfinite(lower) and np.isfinite(upper) and lower >= 0 and upper >= 0):
            raise InputError(f"tolerances are magnitudes in dB, >= 0, got {tol!r}",
                             "tolerance_db")
        f.setflags(write=False)
        p.setflags(write=False)
        object.__setattr__(self, "frequency_hz", f)
        object.__setattr__(self, "level", p)
        object.__setattr__(self, "tolerance_db", (lower, upper))

    def __call__(self, frequency_hz: np.ndarray) -> np.ndarray:
        """The required level, log-log interpolated; NaN outside the breakpoints."""
        f = np.asarray(frequency_hz, dtype=float)
        inside = (f >= self.frequency_hz[0]) & (f <= self.frequency_hz[-1])
        logf = np.log(np.where(inside, f, self.frequency_hz[0]))
        value = np.exp(np.interp(logf, np.log(self.frequency_hz), np.log(self.level)))
        return np.where(inside, value, np.nan)

    def band(self, frequency_hz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper edges of the tolerance band at ``frequency_hz``."""
        required = self(frequency_hz)
        below, above = cast(tuple[float, float], self.tolerance_db)  # a pair once built
        return required * 10 ** (-below / 20), required * 10 ** (above / 20)

    def check(self, srs, values: np.ndarray | None = None, signal: int = 0) -> SRSCheck:
        """Check an SRS against the band at the frequencies inside the breakpoint range.

        Parameters
        ----------
        srs : ShockSpectrum or ndarray
            A result with ``frequency`` and ``maximax`` (column ``signal`` is
            checked), or the frequencies in Hz when ``values`` is given.
        values : ndarray, optional
            SRS values at those frequencies (same units as the levels).
        """
        if values is None:
            f = np.asarray(srs.frequency.hz)
            values = np.asarray(srs.maximax)[:, signal]
        else:
            f = np.asarray(srs, dtype=float)
            values = np.asarray(values, dtype=float)
        inside = (f >= self.frequency_hz[0]) & (f <= self.frequency_hz[-1])
        if not np.any(inside):
            raise InputError(f"no SRS frequency lies inside the requirement's range "
                             f"{self.frequency_hz[0]:g}-{self.frequency_hz[-1]:g} Hz; "
                             "compute the SRS over that range", "required SRS")
        f, v = f[inside], values[inside]
        lower, upper = self.band(f)
        with np.errstate(divide="ignore"):
            margin = np.minimum(20 * np.log10(v / lower), 20 * np.log10(upper / v))
        return SRSCheck(f, v, self(f), lower, upper, margin, margin >= 0)

    @classmethod
    def read(cls, path: str | Path) -> "RequiredSRS":
        """Read a CSV (header ``frequency_hz,g``) or TOML file (``breakpoints = [[f, g], ...]``,
        optional ``tolerance_db = 3`` or ``[below, above]`` and ``name``)."""
        path = Path(path)
        text = read_input_text(path, "required SRS file", MAX_TOML_BYTES, InputError)
        try:
            if path.suffix.lower() == ".toml":
                try:
                    data = tomllib.loads(text)
                except tomllib.TOMLDecodeError as exc:
                    raise InputError(f"TOML syntax error: {exc}") from None
                points = np.asarray(data.get("breakpoints", []), dtype=float)
                if points.ndim != 2 or points.shape[1] != 2:
                    raise InputError("expected [[frequency_hz, g], ...]", "breakpoints")
                return cls(points[:, 0], points[:, 1], data.get("tolerance_db", 3.0),
                           str(data.get("name", path.stem)))
            return cls.from_rows(list(csv.reader(io.StringIO(text))), name=path.stem)
        except InputError as exc:
            raise exc.with_source(str(path)) from None

    @classmethod
    def from_rows(cls, rows: Sequence[Sequence], tolerance_db=3.0, name: str = ""
                  ) -> "RequiredSRS":
        """From CSV rows (a ``frequency_hz,g`` header first) or a list of (f, level) pairs."""
        rows = [r for r in rows if len(r) and not str(r[0]).startswith("#")]
        start = 0
        if rows and isinstance(rows[0][0], str):
            if [str(c).strip() for c in rows[0]] != ["frequency_hz", "g"]:
                raise InputError("the first line must be the header frequency_hz,g", "line 1")
            start = 1
        values = []
        for i, row in enumerate(rows[start:], start + 1):
            try:
                if len(row) != 2:
                    raise ValueError
                values.append([float(row[0]), float(row[1])])
            except (TypeError, ValueError):
                raise InputError(f"expected two numbers, got {row!r}", f"row {i}") from None
        data = np.array(values, dtype=float).reshape(-1, 2)
        return cls(data[:, 0], data[:, 1], tolerance_db, name)
