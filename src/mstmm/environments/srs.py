"""Shock response spectra by Smallwood's ramp-invariant recursive filter, and required SRS.

The SRS at natural frequency f_n is the extreme absolute acceleration of a
base-excited single-DOF oscillator, Q = 1/(2ζ)::

    z̈ + 2ζω_n ż + ω_n² z = −ü(t),     ÿ = ü + z̈ = −(2ζω_n ż + ω_n² z)

(z relative displacement, ü the base acceleration, ÿ the mass's absolute
acceleration; ÿ(s)/ü(s) = (2ζω_n s + ω_n²)/(s² + 2ζω_n s + ω_n²)).

Notes
-----
**Smallwood's filter** (D. O. Smallwood, Shock Vib. Bull. 51, 1981; ISO
18431-4).  For an input that is linear between samples (step h), the exact
discrete response obeys ``y_k = b0 u_k + b1 u_{k−1} + b2 u_{k−2} − a1 y_{k−1}
− a2 y_{k−2}`` with, for E = exp(−ζω_n h), K = ω_d h (ω_d = ω_n√(1 − ζ²)),
C = E cos K, S = E sin K and S' = S/K::

    b0 = 1 − S',   b1 = 2(S' − C),   b2 = E² − S',   a1 = −2C,   a2 = E²

The denominator holds the oscillator's poles, z = exp((−ζ ± i√(1−ζ²))ω_n h);
the numerator is the z-transform of the response to a unit ramp, differenced
twice (the ramp-invariant, or first-order-hold, discretisation), so the
filter is exact at the samples for piecewise-linear input; the tests check
it against closed-form SDOF responses and against pyyeti.srs.

**Sampling of the peaks.**  Extremes are taken at the samples; with p points
per cycle the peak can be missed by up to 1 − cos(π/p) (1.2 % at the default
p = 20, 4.9 % at 10).  Each frequency is therefore run at
``points_per_cycle`` or more points per cycle by splitting
every input step into m equal sub-steps (m = ⌈p f h⌉) with the input
interpolated linearly, which is the same piecewise-linear input the filter
assumes.  Before the first sample the input is zero (a jump at t = 0 becomes
a ramp over the step before it, as in pyyeti with ``ic="zero"``).

**Residual response.**  After the last sample the input ramps to zero over
one step, then the free, decaying oscillation is followed for
``residual_periods`` damped periods 1/(f_n √(1 − ζ²)) (default 1.5).  The
free response of ÿ is one damped sinusoid, e^{−ζω_n t} R cos(ω_d t − ψ), whose
successive peaks decrease, so its largest positive and negative excursions
lie in its first damped period.  No padded copy of the record is made.

It is a little longer than 400 lines because the Smallwood kernel, its coefficients and the requirement check form one job (the shock response spectrum).
"""

from __future__ import annotations

import csv
import io
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence, cast

import numpy as np

from ..errors import InputError

__all__ = ["RequiredSRS", "SRSCheck", "octave_frequencies", "shock_response_spectrum",
           "smallwood_coefficients"]


def smallwood_coefficients(frequency_hz: np.ndarray, step_s: float, q: float
                           ) -> tuple[np.ndarray, np.ndarray]:
    """Smallwood's absolute-acceleration filter coefficients (b0, b1, b2) and (1, a1, a2).

    Returns two arrays of shape (nf, 3); see the module notes.

    Examples
    --------
    >>> b, a = smallwood_coefficients(np.array([100.0]), 1e-3, 10.0)
    >>> b.round(6).tolist(), a.round(6).tolist()
    ([[0.09329, 0.244533, 0.032391]], [[1.0, -1.568887, 0.939101]])
    """
    wn = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
    zeta = 1 / (2 * q)
    e = np.exp(-zeta * wn * step_s)
    k = wn * np.sqrt(1 - zeta**2) * step_s
    c, s_prime = e * np.cos(k), e * np.sin(k) / k
    b = np.stack([1 - s_prime, 2 * (s_prime - c), e**2 - s_prime], axis=-1)
    a = np.stack([np.ones_like(c), -2 * c, e**2], axis=-1)
    return b, a


def shock_response_spectrum(acceleration: np.ndarray, step_s: float, frequency_hz: np.ndarray,
                            q: float = 10.0, points_per_cycle: int = 20,
                            residual_periods: float = 1.5
                            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Absolute-acceleration SRS of one or several uniformly sampled signals.

    Parameters
    ----------
    acceleration : ndarray, shape (n,) or (n, nsignals)
        Base acceleration at times k·step_s, k = 0..n−1 (any unit; the SRS has the same).
    step_s : float
        Sample interval, s.
    frequency_hz : ndarray, shape (nf,)
        Natural frequencies, Hz, > 0.
    q : float
        Quality factor Q = 1/(2ζ), > 0.5 (default 10).
    points_per_cycle : int
        Minimum samples per cycle at which the response is evaluated (0: the input's).
    residual_periods : float
        How long the free response after the input is followed, in damped periods.

    Returns
    -------
    positive, negative, maximax : ndarray, shape (nf,) or (nf, nsignals)
        max ÿ, −min ÿ (a magnitude) and the larger of the two.

    Examples
    --------
    A 30 g, 11 ms half-sine: at low frequency the SRS tends to 2π f ΔV.

    >>> from mstmm.environments.pulses import HalfSine
    >>> pulse = HalfSine(30.0, 0.011)
    >>> t = np.arange(0, 0.011 + 1e-5, 1e-5)
    >>> pos, neg, maximax = shock_response_spectrum(pulse(t), 1e-5, np.array([0.5, 100.0]))
    >>> round(float(maximax[0] / (2 * np.pi * 0.5 * pulse.velocity_change)), 2)
    0.93
    >>> round(float(maximax[1] / 30), 2)   # the amplification at f T = 1.1
    1.59
    """
    x = np.asarray(acceleration, dtype=float)
    single = x.ndim == 1
    x2 = x.reshape(len(x), -1) if x.ndim in (1, 2) else None
    if x2 is None or x2.shape[0] < 1 or x2.shape[1] < 1:
        raise InputError(f"expected shape (n,) or (n, nsignals), got {x.shape}", "acceleration")
    if not np.all(np.isfinite(x2)):
        row = int(np.argwhere(~np.isfinite(x2))[0, 0])
        raise InputError(f"sample {row} is not finite; remove or fill it", "acceleration")
    if isinstance(step_s, bool) or not (isinstance(step_s, (int, float, np.floating))
                                        and np.isfinite(step_s) and step_s > 0):
        raise InputError(f"must be a finite number > 0 s, got {step_s!r}", "step_s")
    f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
    if f.ndim != 1 or len(f) == 0 or not np.all(np.isfinite(f) & (f > 0)):
        raise InputError("natural frequencies must be a non-empty 1-D array of finite values "
                         "> 0 Hz", "frequency_hz")
    if isinstance(q, bool) or not (isinstance(q, (int, float, np.floating)) and q > 0.5
                                   and np.isfinite(q)):
        raise InputError(f"must be a finite number > 0.5 (underdamped), got {q!r}; "
                         "the usual value is 10", "q")
    if int(points_per_cycle) != points_per_cycle or points_per_cycle < 0:
        raise InputError(f"must be an integer >= 0, got {points_per_cycle!r}",
                         "points_per_cycle")
    if not (np.isfinite(residual_periods) and residual_periods >= 0):
        raise InputError(f"must be >= 0 periods, got {residual_periods!r}", "residual_periods")
    positive = np.empty((len(f), x2.shape[1]))
    negative = np.empty_like(positive)
    from ._srs_kernel import srs_kernel  # numba loads only when an SRS is computed
    srs_kernel(np.ascontiguousarray(x2), float(step_s), f, 1 / (2 * float(q)),
                int(points_per_cycle), float(residual_periods), positive, negative)
    maximax = np.maximum(positive, negative)
    if single:
        return positive[:, 0], negative[:, 0], maximax[:, 0]
    return positive, negative, maximax


def octave_frequencies(start_hz: float, stop_hz: float, n_per_octave: int = 12) -> np.ndarray:
    """Frequencies f_k = start · 2^(k/n) from ``start_hz`` up to ``stop_hz`` (inclusive).

    Examples
    --------
    >>> octave_frequencies(10, 80, 1).tolist()
    [10.0, 20.0, 40.0, 80.0]
    >>> len(octave_frequencies(10, 10000, 12))   # 12 log2(1000) = 119.6
    120
    """
    if not (np.isfinite(start_hz) and np.isfinite(stop_hz) and 0 < start_hz <= stop_hz):
        raise InputError(f"need 0 < start <= stop Hz, got {start_hz!r} and {stop_hz!r}",
                         "frequency")
    if int(n_per_octave) != n_per_octave or n_per_octave < 1:
        raise InputError(f"must be a positive integer, got {n_per_octave!r}", "octave")
    count = int(np.floor(n_per_octave * np.log2(stop_hz / start_hz) + 1e-9))
    return start_hz * 2.0 ** (np.arange(count + 1) / n_per_octave)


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
        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise InputError(f"cannot read the required SRS ({exc})", source=str(path)) from None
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
