"""Shock response spectra, exact for an input linear between samples, and required SRS.

The SRS at natural frequency f_n is the extreme absolute acceleration of a
base-excited single-DOF oscillator, Q = 1/(2ζ)::

    z̈ + 2ζω_n ż + ω_n² z = −ü(t),     ÿ = ü + z̈ = −(2ζω_n ż + ω_n² z)

(z relative displacement, ü the base acceleration, ÿ the mass's absolute
acceleration; ÿ(s)/ü(s) = (2ζω_n s + ω_n²)/(s² + 2ζω_n s + ω_n²)).

Notes
-----
**Exact maximax.**  For an input linear between samples the response is
known in closed form inside every step (the ramp-invariant solution): with
σ = ζω_n, ω_d = ω_n√(1 − ζ²) and the input u0 + s τ over the step::

    ÿ(τ) = u0 + s τ + e^{−στ} (P cos ω_d τ + Q sin ω_d τ)

(the forced part of ÿ is the input itself).  P and Q follow from ÿ and its
derivative at the step's start, which are carried from step to step.  The
extremes inside a step are the roots of the derivative of this closed form,
found by a few safeguarded Newton steps (:mod:`._srs_kernel`), so the SRS is
the exact maximax of the oscillator, not a sampled one; steps longer than a
quarter of a damped period are cut so that no extremum is missed.

**Jumps.**  Where the input jumps by Δ (a sample with different left and
right limits, the start of a record that does not start at zero, the end
of one that does not end there) ÿ is continuous and its derivative jumps by
2ζω_n Δ (z, ż are continuous; z̈ jumps by −Δ).  The input is zero before the
first sample and after the last: it jumps there.  A pulse or any callable
with breakpoints is sampled with its breakpoints and both limits at each
(:func:`shock_response_spectrum_of`), finely enough between them that the
chord of its curve is within ``rtol`` of its peak.

**Residual response.**  After the last sample the free, decaying
oscillation is followed for ``residual_periods`` damped periods
1/(f_n √(1 − ζ²)) (default 1.5).  The free response of ÿ is one damped
sinusoid, e^{−ζω_n t} R cos(ω_d t − ψ), whose successive peaks decrease, so its
largest positive and negative excursions lie in its first damped period.

**Smallwood's filter** (D. O. Smallwood, Shock Vib. Bull. 51, 1981; ISO
18431-4) is the same ramp-invariant solution read at the samples only, as a
recursive filter; :func:`smallwood_coefficients` gives its coefficients
(what pyyeti.srs uses).

**Records.**  A record sampled at f_s holds no information about its
spectrum above about f_s/10 (the linear interpolation shapes it):
:func:`warn_above_record_band` warns when an SRS frequency lies there.

Required SRS and their checks are in :mod:`.srs_required` (re-exported here).
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError, MstmmWarning
from .srs_required import RequiredSRS, SRSCheck   # the requirement side, same namespace

__all__ = ["RECORD_BAND_FRACTION", "RequiredSRS", "SRSCheck", "octave_frequencies",
           "record_frequencies", "sample_with_breakpoints", "shock_response_spectrum",
           "shock_response_spectrum_of",
           "smallwood_coefficients", "warn_above_record_band"]

#: Fraction of a record's sample rate above which its SRS holds no information.
RECORD_BAND_FRACTION = 0.1
#: Chord error (relative to the peak) of the piecewise-linear sampling of a callable.
SAMPLING_RTOL = 1e-8
#: Most frequencies per octave, and in all, of :func:`octave_frequencies`.
MAX_PER_OCTAVE = 100
MAX_FREQUENCIES = 10_000
#: Most samples between two breakpoints of a callable.
MAX_SAMPLES_PER_PART = 2**20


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
                            q: float = 10.0, points_per_cycle: int = 0,
                            residual_periods: float = 1.5, left: np.ndarray | None = None
                            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact absolute-acceleration SRS of one or several uniformly sampled signals.

    Parameters
    ----------
    acceleration : ndarray, shape (n,) or (n, nsignals)
        Base acceleration at times k·step_s, k = 0..n−1 (any unit; the SRS has the same),
        linear between samples, zero before the first and after the last.
    step_s : float
        Sample interval, s.
    frequency_hz : ndarray, shape (nf,)
        Natural frequencies, Hz, > 0.
    q : float
        Quality factor Q = 1/(2ζ), > 0.5 (default 10).
    points_per_cycle : int
        Sub-steps per cycle at least (0 default: four per cycle are always used; the result
        is exact either way, to rounding).
    residual_periods : float
        How long the free response after the input is followed, in damped periods.
    left : ndarray, optional
        Left limits of the input at the samples, same shape as ``acceleration`` (which
        holds the right limits): where they differ, the input jumps.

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
    x2, single = _signals(acceleration, "acceleration")
    if left is None:
        left2 = x2
    else:
        left2, _ = _signals(left, "left")
        if left2.shape != x2.shape:
            raise InputError(f"expected the shape of the acceleration {x2.shape}, got "
                             f"{left2.shape}", "left")
    if isinstance(step_s, bool) or not (isinstance(step_s, (int, float, np.floating))
                                        and np.isfinite(step_s) and step_s > 0):
        raise InputError(f"must be a finite number > 0 s, got {step_s!r}", "step_s")
    times = step_s * np.arange(len(x2), dtype=float)
    return _run(times, float(step_s), x2, left2, frequency_hz, q, points_per_cycle,
                residual_periods, single)


def shock_response_spectrum_of(function, frequency_hz: np.ndarray, q: float = 10.0,
                               start_s: float = 0.0, end_s: float | None = None,
                               residual_periods: float = 1.5, rtol: float = SAMPLING_RTOL
                               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact SRS of an input given as a callable: a pulse, a record channel, any function.

    The callable is sampled by :func:`sample_with_breakpoints` from ``start_s``
    to ``end_s`` (default: its last breakpoint), zero outside, and its SRS is
    that of the piecewise-linear input, exact, with every jump at a breakpoint
    kept.  A record channel (``time`` and ``values``) is taken on its own
    samples.  Returns ``(positive, negative, maximax)``, each (nf,).

    Examples
    --------
    >>> from mstmm.environments.pulses import TerminalPeakSawtooth
    >>> pos, neg, mm = shock_response_spectrum_of(TerminalPeakSawtooth(1.0, 0.006), [48.0])
    >>> round(float(mm[0]), 6)     # exact maximax per unit peak at 48 Hz, Q = 10
    0.769378
    """
    samples = getattr(function, "values", None)
    record_time = getattr(function, "time", None)
    if samples is not None and record_time is not None:
        # A record channel: its samples are the piecewise-linear input, on a uniform step.
        values = np.asarray(samples, dtype=float)[:, None]
        return _run(record_time.seconds, record_time.step, values, values, frequency_hz, q, 0,
                    residual_periods, True)
    t, right, left = sample_with_breakpoints(function, start_s, end_s, rtol)
    return _run(t, 0.0, right[:, None], left[:, None], frequency_hz, q, 0,
                residual_periods, True)


def sample_with_breakpoints(function, start_s: float = 0.0, end_s: float | None = None,
                            rtol: float = SAMPLING_RTOL
                            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Times, right and left limits of a callable, linear between them to ``rtol`` of its peak.

    Every breakpoint of ``function`` (its ``breakpoints`` attribute) in
    [start_s, end_s] is a sample, with both limits (``function.limits`` when
    it has them, else read just beside the breakpoint).  Between breakpoints
    the samples are uniform, halved until the chord's distance to the curve at
    every mid-point is below ``rtol`` times the largest |value|.
    """
    points = np.asarray(getattr(function, "breakpoints", ()), dtype=float)
    end = float(points.max()) if end_s is None and points.size else end_s
    if end is None or not (np.isfinite(end) and np.isfinite(start_s) and end > start_s):
        raise InputError(f"need an end after the start {start_s!r} s (the callable has no "
                         "breakpoints); give end_s", "end_s")
    knots = np.unique(np.r_[start_s, points[(points > start_s) & (points < end)], end])
    times, values = [], []
    for a, b in zip(knots[:-1], knots[1:]):
        n = 1
        while True:
            t = np.linspace(a, b, n + 1)
            inner = np.asarray(function(t[1:-1]), dtype=float) if n > 1 else np.zeros(0)
            ends = _limits(function, np.array([a, b]))
            v = np.r_[ends[1][0], inner, ends[0][1]]       # right limit at a, left at b
            # The chord is checked at a half and a third of every interval: a curve can
            # meet its chord at the mid-points (a haversine's at n = 2), not at both.
            checks = [(w, np.asarray(function(t[:-1] + w * (t[1:] - t[:-1])), dtype=float))
                      for w in (0.5, 1 / 3)]
            if not (np.all(np.isfinite(v)) and all(np.all(np.isfinite(c)) for _, c in checks)):
                raise InputError("the input is not finite between its breakpoints", "input")
            scale = max(float(np.max(np.abs(v))), 1e-300)
            error = max(float(np.max(np.abs(c - (1 - w) * v[:-1] - w * v[1:])))
                        for w, c in checks)
            if error <= rtol * scale or n >= MAX_SAMPLES_PER_PART:
                break
            n *= 2
        times.append(t)
        values.append(v)
    t = np.concatenate(times)
    v = np.concatenate(values)
    # Consecutive parts share a breakpoint: one sample there, right limit of the later part,
    # left limit of the earlier one.
    keep = np.r_[True, t[1:] != t[:-1]]
    right = v.copy()
    left = v.copy()
    shared = np.flatnonzero(~keep)
    right[shared - 1] = v[shared]
    left[shared - 1] = v[shared - 1]
    left[0] = np.asarray(_limits(function, np.array([start_s]))[0])[0]
    return t[keep], right[keep], left[keep]


def _limits(function, t: np.ndarray):
    if hasattr(function, "limits"):
        left, right = function.limits(t)
        return np.asarray(left, dtype=float), np.asarray(right, dtype=float)
    eps = 1e-10 * max(float(np.max(np.abs(t))), 1e-300)
    return (np.asarray(function(t - eps), dtype=float),
            np.asarray(function(t + eps), dtype=float))


def record_frequencies(step_s: float, per_octave: int = 12, min_hz: float = 10.0,
                       max_hz: float | None = None) -> np.ndarray:
    """SRS frequencies for a record sampled every ``step_s``: ``per_octave`` per octave from
    ``min_hz`` to ``max_hz`` (default: a tenth of the sample rate, the band the record
    holds, at most 10 kHz).

    Examples
    --------
    >>> record_frequencies(1e-4, 1).tolist()     # 10 kHz sampling: up to 1 kHz
    [10.0, 20.0, 40.0, 80.0, 160.0, 320.0, 640.0]
    """
    top = max_hz if max_hz is not None else min(10_000.0, RECORD_BAND_FRACTION / step_s)
    return octave_frequencies(min_hz, top, per_octave)


def warn_above_record_band(frequency_hz: np.ndarray, step_s: float, what: str = "the record"
                           ) -> None:
    """Warn (MstmmWarning) when an SRS frequency lies above a tenth of a record's sample
    rate, where the record holds no information."""
    f = np.asarray(frequency_hz, dtype=float)
    limit = RECORD_BAND_FRACTION / step_s
    above = f > limit * (1 + 1e-9)
    if np.any(above):
        import warnings
        warnings.warn(f"{int(above.sum())} SRS frequencies ({f[above].min():.4g} to "
                      f"{f[above].max():.4g} Hz) lie above a tenth of the sample rate of "
                      f"{what} ({limit:.4g} Hz): the record holds no information there; "
                      "ask frequencies below it (--max-hz) or give a finer record",
                      MstmmWarning, stacklevel=3)


def _signals(acceleration, name: str) -> tuple[np.ndarray, bool]:
    x = np.asarray(acceleration, dtype=float)
    single = x.ndim == 1
    x2 = x.reshape(len(x), -1) if x.ndim in (1, 2) else None
    if x2 is None or x2.shape[0] < 1 or x2.shape[1] < 1:
        raise InputError(f"expected shape (n,) or (n, nsignals), got {x.shape}", name)
    if not np.all(np.isfinite(x2)):
        row = int(np.argwhere(~np.isfinite(x2))[0, 0])
        raise InputError(f"sample {row} is not finite; remove or fill it", name)
    return x2, single


def _run(times, step, right, left, frequency_hz, q, points_per_cycle, residual_periods,
         single):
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
    positive = np.empty((len(f), right.shape[1]))
    negative = np.empty_like(positive)
    from ._srs_kernel import srs_kernel  # numba loads only when an SRS is computed
    srs_kernel(np.ascontiguousarray(times), step, np.ascontiguousarray(right),
               np.ascontiguousarray(left), f, 1 / (2 * float(q)), int(points_per_cycle),
               float(residual_periods), positive, negative)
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
    if isinstance(n_per_octave, bool) or not isinstance(n_per_octave, (int, float, np.number)) \
            or not np.isfinite(n_per_octave) or int(n_per_octave) != n_per_octave \
            or n_per_octave < 1:
        raise InputError(f"must be a positive integer, got {n_per_octave!r}", "octave")
    if n_per_octave > MAX_PER_OCTAVE:
        raise InputError(f"at most {MAX_PER_OCTAVE} frequencies per octave, got "
                         f"{n_per_octave!r} (1/12 or 1/24 octave is usual)", "octave")
    count = int(np.floor(n_per_octave * np.log2(stop_hz / start_hz) + 1e-9))
    if count + 1 > MAX_FREQUENCIES:
        raise InputError(f"{count + 1} frequencies from {start_hz:g} to {stop_hz:g} Hz at "
                         f"{n_per_octave:g} per octave; at most {MAX_FREQUENCIES}: narrow the "
                         "range or use fewer per octave", "octave")
    return start_hz * 2.0 ** (np.arange(count + 1) / n_per_octave)
