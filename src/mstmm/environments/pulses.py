"""Classical shock pulses (MIL-STD-810H Method 516) and sustained acceleration (Method 513).

Every pulse is a frozen dataclass holding its peak in m/s² and its duration
in s (build one from g with :meth:`Pulse.from_g` or :func:`pulse_from_name`).
It is a callable ``pulse(t_s) -> m/s²`` with exact analytic values, and it
also gives the exact base velocity and displacement (starting from rest at
t = 0), the times where the value or the slope jumps (``breakpoints``, so
that a solver can put samples there) and the net velocity change.

Shapes, on 0 ≤ s ≤ T after the main pulse starts (A = peak, T = duration)::

    half-sine               A sin(π s/T)
    haversine               A sin²(π s/T) = A (1 − cos(2π s/T))/2
    terminal-peak-sawtooth  A s/T          (drops to 0 at T)
    initial-peak-sawtooth   A (1 − s/T)    (jumps to A at 0)
    trapezoid               ramps up over rise·T, flat, ramps down over fall·T
                            (rise = fall = 0.1 by default; T includes the ramps)
    square                  A

At a jump (the ideal sawtooth edges, the square) the pulse takes its
larger-magnitude value, so the sawtooth reaches its peak; :meth:`Pulse.limits`
gives the exact left and right limits there, which a time-stepping solver
uses on either side of the jump.

Notes
-----
**Pre- and post-pulse compensation** (``compensation=p``).  MIL-STD-810H
Method 516 lets a shaker shock carry pre- and post-pulses so that the
table ends at rest; the standard bounds them but does not fix their shape.
This module uses one exact choice: a half-sine pre-pulse of amplitude −pA
and duration T₁ *before* the main pulse, and a half-sine post-pulse of
amplitude −pA and duration T₂ after it.  The time axis then starts at the
pre-pulse (the main pulse starts at ``main_start`` = T₁).

With ΔV = ∫a and M = ∫ s a ds the velocity change and first moment of the
main pulse about its start, a half-sine of amplitude −pA and duration τ
has area −2pAτ/π and centroid at its middle.  Zero net velocity and zero
net displacement (∫a = 0 and ∫ s a ds = 0 over the whole support, since the
displacement at the end is t_e ∫a − ∫ s a) give::

    T₁ + T₂ = S = π ΔV/(2pA)
    pA T₁²/π + M − (2pA/π) T₂ (T + T₂/2) = 0
    ⇒ T₂ = (S² + π M/(pA)) / (2 (S + T)),   T₁ = S − T₂

For the half-sine this is T₁ = T₂ = T/(2p).  After the post-pulse the base
is at rest where it started.

Examples
--------
>>> pulse = pulse_from_name("half-sine", peak_g=30, duration_s=0.011)
>>> round(pulse.peak, 4), pulse.duration
(294.1995, 0.011)
>>> round(pulse.velocity_change, 4)   # 2 A T / π
2.0602
>>> compensated = HalfSine.from_g(30, 0.011, compensation=0.1)
>>> round(compensated.main_start, 4), bool(abs(compensated.velocity(compensated.end)) < 1e-12)
(0.055, True)

It is a little longer than 400 lines because the six pulse shapes share one base class and one compensation rule; splitting the shapes apart would scatter their closed-form integrals.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from ..units import STANDARD_GRAVITY
from ..errors import InputError

__all__ = ["HalfSine", "Haversine", "InitialPeakSawtooth", "PULSES", "Pulse", "Square",
           "SustainedAcceleration", "TerminalPeakSawtooth", "Trapezoid", "pulse_from_name"]

# A piece: (start, end, c0, c1, k, w, phase) with value c0 + c1 τ + k sin(w τ + phase),
# τ = t − start, on start ≤ t ≤ end.  Pieces without a sine have k = 0 and w = 1.
_Piece = tuple[float, float, float, float, float, float, float]


def _positive(value: float, name: str, unit: str, hint: str) -> float:
    number = float(value) if isinstance(value, (int, float, np.floating)) else np.nan
    if isinstance(value, bool) or not (np.isfinite(number) and number > 0):
        raise InputError(f"must be a finite number > 0 {unit}, got {value!r}; {hint}", name)
    return number


@dataclass(frozen=True)
class Pulse:
    """Base class of the classical pulses (see the module notes for the shapes).

    Attributes
    ----------
    peak : float
        Peak acceleration, m/s², > 0 (the excited axis gives the direction).
    duration : float
        Duration of the main pulse, s, > 0.
    compensation : float or None
        Amplitude of the half-sine pre- and post-pulses as a fraction of the
        peak (0 < p ≤ 1), or None for the bare pulse.
    """

    peak: float
    duration: float
    compensation: float | None = None
    _pieces: np.ndarray = field(init=False, repr=False, compare=False)

    name: ClassVar[str] = ""

    def __post_init__(self) -> None:
        peak = _positive(self.peak, "peak", "m/s^2", "give the peak magnitude, e.g. 30 g")
        duration = _positive(self.duration, "duration", "s", "e.g. 0.011 for 11 ms")
        object.__setattr__(self, "peak", peak)
        object.__setattr__(self, "duration", duration)
        main = np.array(self._shape(peak, duration), dtype=float).reshape(-1, 7)
        main = main[main[:, 1] > main[:, 0]]
        pieces = main
        if self.compensation is not None:
            p = self.compensation
            if isinstance(p, bool) or not (isinstance(p, (int, float)) and 0 < p <= 1):
                raise InputError(f"must be a fraction of the peak in (0, 1], got {p!r}; "
                                 "e.g. 0.1 for pre- and post-pulses of 10 % of the peak",
                                 "compensation")
            dv, disp = _integrals(main, np.array([duration]))
            moment = duration * dv[0] - disp[0]
            total = np.pi * dv[0] / (2 * p * peak)
            t2 = (total**2 + np.pi * moment / (p * peak)) / (2 * (total + duration))
            t1 = total - t2
            if not (t1 > 0 and t2 > 0):  # pragma: no cover - positive for every shape here
                raise InputError(f"no positive pre/post-pulse durations for p = {p}",
                                 "compensation")
            pre = (0.0, t1, 0.0, 0.0, -p * peak, np.pi / t1, 0.0)
            post = (t1 + duration, t1 + duration + t2, 0.0, 0.0, -p * peak, np.pi / t2, 0.0)
            shifted = main.copy()
            shifted[:, :2] += t1
            pieces = np.vstack([pre, shifted, post])
        pieces.setflags(write=False)
        object.__setattr__(self, "_pieces", pieces)

    def _shape(self, peak: float, duration: float) -> list[_Piece]:
        raise NotImplementedError

    # -- construction -----------------------------------------------------------------------

    @classmethod
    def from_g(cls, peak_g: float, duration_s: float, **options) -> "Pulse":
        """The pulse with its peak given in g (standard gravity) and its duration in s.

        Examples
        --------
        >>> Square.from_g(2, 0.5).velocity_change       # 2 g for 0.5 s
        9.80665
        """
        peak_g = _positive(peak_g, "peak", "g", "e.g. --peak 30")
        return cls(peak_g * STANDARD_GRAVITY, duration_s, **options)

    # -- properties -------------------------------------------------------------------------

    @property
    def peak_g(self) -> float:
        """Peak acceleration in g."""
        return self.peak / STANDARD_GRAVITY

    @property
    def main_start(self) -> float:
        """Start of the main pulse, s (after the pre-pulse when compensated)."""
        return float(self._pieces[1, 0]) if self.compensation is not None else 0.0

    @property
    def end(self) -> float:
        """End of the whole input (main pulse plus post-pulse), s; zero afterwards."""
        return float(self._pieces[-1, 1])

    @property
    def breakpoints(self) -> np.ndarray:
        """Times where the value or the slope jumps (piece ends), s, increasing."""
        return np.unique(self._pieces[:, :2])

    @property
    def velocity_change(self) -> float:
        """Net velocity change of the base over the whole input, m/s (0 when compensated)."""
        return float(self.velocity(np.array([self.end]))[0])

    # -- values -----------------------------------------------------------------------------

    def __call__(self, t_s: np.ndarray) -> np.ndarray:
        """Acceleration at times ``t_s`` (any shape), m/s²; zero outside the support."""
        t = np.asarray(t_s, dtype=float)
        start, end, c0, c1, k, w, phase = (c.reshape((-1,) + (1,) * t.ndim)
                                           for c in self._pieces.T)
        tau = t - start
        values = np.where((t >= start) & (t <= end), c0 + c1 * tau + k * np.sin(w * tau + phase),
                          0.0)
        pick = np.argmax(np.abs(values), axis=0)
        return np.take_along_axis(values, pick[None], axis=0)[0]

    def limits(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Left and right limits of the acceleration at times ``t_s``, m/s².

        They differ only at a jump (the sawtooth edges, the square's ends):
        there the left limit belongs to the piece ending at t, the right limit
        to the piece starting at t (zero outside the support).

        Examples
        --------
        >>> left, right = TerminalPeakSawtooth(10.0, 0.002).limits(np.array([0.0, 0.002]))
        >>> left.tolist(), right.tolist()
        ([0.0, 10.0], [0.0, 0.0])
        """
        t = np.asarray(t_s, dtype=float)
        start, end, c0, c1, k, w, phase = (c.reshape((-1,) + (1,) * t.ndim)
                                           for c in self._pieces.T)
        tau = t - start
        value = c0 + c1 * tau + k * np.sin(w * tau + phase)
        # Pieces meet only at their ends: at most one is open on each side of t.
        left = np.where((t > start) & (t <= end), value, 0.0).sum(axis=0)
        right = np.where((t >= start) & (t < end), value, 0.0).sum(axis=0)
        return left, right

    def velocity(self, t_s: np.ndarray) -> np.ndarray:
        """Exact base velocity ∫₀ᵗ a, m/s, from rest at t = 0."""
        return _integrals(self._pieces, np.asarray(t_s, dtype=float))[0]

    def displacement(self, t_s: np.ndarray) -> np.ndarray:
        """Exact base displacement ∫₀ᵗ (t − s) a(s) ds, m, from rest at t = 0."""
        return _integrals(self._pieces, np.asarray(t_s, dtype=float))[1]


def _integrals(pieces: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Velocity and displacement of a piecewise input (closed forms, summed over pieces).

    Within a piece, with τ = t − start clipped to its length L::

        V(τ) = c0 τ + c1 τ²/2 + (k/w)(cos φ − cos(wτ + φ))
        D(τ) = c0 τ²/2 + c1 τ³/6 + (k/w)(τ cos φ − (sin(wτ + φ) − sin φ)/w)

    and after it the piece adds V(L) to the velocity and D(L) + V(L)(t − end)
    to the displacement.
    """
    start, end, c0, c1, k, w, phase = (c.reshape((-1,) + (1,) * t.ndim) for c in pieces.T)
    tau = np.clip(t - start, 0.0, end - start)
    after = np.maximum(t - end, 0.0)
    v = c0 * tau + c1 * tau**2 / 2 + k / w * (np.cos(phase) - np.cos(w * tau + phase))
    d = (c0 * tau**2 / 2 + c1 * tau**3 / 6
         + k / w * (tau * np.cos(phase) - (np.sin(w * tau + phase) - np.sin(phase)) / w))
    return v.sum(axis=0), (d + v * after).sum(axis=0)


@dataclass(frozen=True)
class HalfSine(Pulse):
    """A sin(π s/T) (see :class:`Pulse`)."""

    name: ClassVar[str] = "half-sine"

    def _shape(self, peak, duration):
        return [(0.0, duration, 0.0, 0.0, peak, np.pi / duration, 0.0)]


@dataclass(frozen=True)
class Haversine(Pulse):
    """A sin²(π s/T) (see :class:`Pulse`)."""

    name: ClassVar[str] = "haversine"

    def _shape(self, peak, duration):
        return [(0.0, duration, peak / 2, 0.0, peak / 2, 2 * np.pi / duration, -np.pi / 2)]


@dataclass(frozen=True)
class TerminalPeakSawtooth(Pulse):
    """A s/T, dropping to zero at T (see :class:`Pulse`)."""

    name: ClassVar[str] = "terminal-peak-sawtooth"

    def _shape(self, peak, duration):
        return [(0.0, duration, 0.0, peak / duration, 0.0, 1.0, 0.0)]


@dataclass(frozen=True)
class InitialPeakSawtooth(Pulse):
    """A (1 − s/T), jumping to A at 0 (see :class:`Pulse`)."""

    name: ClassVar[str] = "initial-peak-sawtooth"

    def _shape(self, peak, duration):
        return [(0.0, duration, peak, -peak / duration, 0.0, 1.0, 0.0)]


@dataclass(frozen=True)
class Trapezoid(Pulse):
    """Linear rise over ``rise``·T, flat at A, linear fall over ``fall``·T (T includes both).

    Attributes
    ----------
    rise, fall : float
        Ramp times as fractions of the duration, ≥ 0, rise + fall ≤ 1 (default 0.1 each).
    """

    rise: float = 0.1
    fall: float = 0.1

    name: ClassVar[str] = "trapezoid"

    def _shape(self, peak, duration):
        for key in ("rise", "fall"):
            value = getattr(self, key)
            if isinstance(value, bool) or not (isinstance(value, (int, float)) and
                                               0 <= value <= 1):
                raise InputError(f"must be a fraction of the duration in [0, 1], got "
                                 f"{value!r}; e.g. 0.1 for 10 % of the duration", key)
        if self.rise + self.fall > 1:
            raise InputError(f"rise + fall = {self.rise + self.fall:g} exceeds the duration; "
                             "make their sum at most 1", "rise")
        r, f = self.rise * duration, self.fall * duration
        return [(0.0, r, 0.0, peak / r if r else 0.0, 0.0, 1.0, 0.0),
                (r, duration - f, peak, 0.0, 0.0, 1.0, 0.0),
                (duration - f, duration, peak, -peak / f if f else 0.0, 0.0, 1.0, 0.0)]


@dataclass(frozen=True)
class Square(Pulse):
    """A on 0 ≤ s ≤ T (see :class:`Pulse`)."""

    name: ClassVar[str] = "square"

    def _shape(self, peak, duration):
        return [(0.0, duration, peak, 0.0, 0.0, 1.0, 0.0)]


#: CLI name -> pulse class.
PULSES: dict[str, type[Pulse]] = {cls.name: cls for cls in (
    HalfSine, Haversine, TerminalPeakSawtooth, InitialPeakSawtooth, Trapezoid, Square)}


def pulse_from_name(name: str, peak_g: float, duration_s: float, **options) -> Pulse:
    """Build a pulse from its CLI name, peak in g and duration in s.

    Parameters
    ----------
    name : str
        A key of :data:`PULSES`.
    peak_g : float
        Peak, g, > 0.
    duration_s : float
        Duration of the main pulse, s, > 0.
    **options
        ``compensation`` (any pulse), ``rise`` and ``fall`` (trapezoid).

    Examples
    --------
    >>> pulse_from_name("trapezoid", 20, 0.01, rise=0.2).breakpoints.round(6).tolist()
    [0.0, 0.002, 0.009, 0.01]
    >>> pulse_from_name("sine", 20, 0.01)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    mstmm.errors.InputError: pulse: unknown pulse 'sine'; use one of ...
    """
    if name not in PULSES:
        raise InputError(f"unknown pulse {name!r}; use one of {', '.join(PULSES)}", "pulse")
    cls = PULSES[name]
    allowed = {"compensation"} | ({"rise", "fall"} if cls is Trapezoid else set())
    unknown = sorted(set(options) - allowed)
    if unknown:
        raise InputError(f"{name} takes no option {unknown[0]!r}; its options are "
                         f"{', '.join(sorted(allowed))}", unknown[0])
    return cls.from_g(peak_g, duration_s, **options)


_AXES = ("x", "y", "z")


@dataclass(frozen=True)
class SustainedAcceleration:
    """A constant base acceleration of ``n_g`` g along a base axis (MIL-STD-810H Method 513).

    Attributes
    ----------
    n_g : float
        Acceleration in g, finite and non-zero; negative values act along −axis.
    axis : {"x", "y", "z"}
        Base axis (``"base.y"`` is accepted too).

    Examples
    --------
    >>> load = SustainedAcceleration(15, "y")
    >>> load.excite, round(load.acceleration, 4), load.vector.tolist()[:3]
    ('base.y', 147.0998, [0.0, 147.09975, 0.0])
    """

    n_g: float
    axis: str

    def __post_init__(self) -> None:
        axis = self.axis[5:] if isinstance(self.axis, str) and self.axis.startswith("base.") \
            else self.axis
        if axis not in _AXES:
            raise InputError(f"unknown axis {self.axis!r}; use x, y or z", "axis")
        value = float(self.n_g) if isinstance(self.n_g, (int, float)) and not isinstance(
            self.n_g, bool) else np.nan
        if not (np.isfinite(value) and value != 0):
            raise InputError(f"must be a finite non-zero number of g, got {self.n_g!r}; "
                             "e.g. 15", "n_g")
        object.__setattr__(self, "axis", axis)
        object.__setattr__(self, "n_g", value)

    @property
    def acceleration(self) -> float:
        """The acceleration along ``axis``, m/s²."""
        return self.n_g * STANDARD_GRAVITY

    @property
    def excite(self) -> str:
        """The base DOF selector, e.g. ``"base.y"``."""
        return f"base.{self.axis}"

    @property
    def peak(self) -> float:
        """|acceleration|, m/s²."""
        return abs(self.acceleration)

    @property
    def breakpoints(self) -> np.ndarray:
        """The step at t = 0, s."""
        return np.array([0.0])

    @property
    def vector(self) -> np.ndarray:
        """Base acceleration as 6 values (x, y, z, rx, ry, rz), SI."""
        out = np.zeros(6)
        out[_AXES.index(self.axis)] = self.acceleration
        return out

    def limits(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Left and right limits at ``t_s`` (they differ at t = 0, the step), m/s²."""
        t = np.asarray(t_s, dtype=float)
        return np.where(t > 0, self.acceleration, 0.0), np.where(t >= 0, self.acceleration, 0.0)

    def __call__(self, t_s: np.ndarray) -> np.ndarray:
        """``acceleration`` at every t ≥ 0, zero before, m/s²."""
        t = np.asarray(t_s, dtype=float)
        return np.where(t >= 0, self.acceleration, 0.0)
