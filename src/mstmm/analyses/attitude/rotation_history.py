"""Rotation-vector histories φ(t) of a platform, sampled with their time derivative φ̇.

The strapdown simulation (:mod:`mstmm.analyses.attitude.time_domain`) asks a history
for φ and φ̇ on shifted uniform grids, t = start + k·step + offset_j (the
quadrature nodes inside each update interval).  Three histories:

* :class:`SinusoidalRotation`: φ = Σ Re(Φ̂ e^{iΩt}), exact (steady sine vibration);
* :class:`PeriodicRotation`: a band-limited periodic record given by its spectral lines
  (random vibration synthesised by FFT), evaluated exactly on shifted grids by inverse FFTs
  with the phase factor e^{iΩ_k δ} of each offset δ;
* :class:`SampledRotation`: samples on a fine uniform grid, interpolated by a quintic
  spline (error about (Ω dt)⁶ relative for content at Ω).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
import scipy.interpolate

from ...errors import SelectionError
from ...time_axis import Time

__all__ = ["PeriodicRotation", "RotationHistory", "SampledRotation", "SinusoidalRotation"]


class RotationHistory(Protocol):
    """What the strapdown simulation needs from a rotation history."""

    @property
    def max_frequency_hz(self) -> float: ...

    def sample_grid(self, start: float, step: float, n: int, offsets: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
        """φ and φ̇ at t = start + k·step + offsets[j], each of shape (n, len(offsets), 3)."""
        ...


def _grid(start, step, n, offsets):
    return start + step * np.arange(n)[:, None] + np.asarray(offsets, float)[None, :]


@dataclass(frozen=True)
class SinusoidalRotation:
    """φ(t) = Σ_m Re(Φ̂_m e^{iΩ_m t}) (rad), for complex amplitudes ``amplitude`` (nf, 3).

    Examples
    --------
    >>> motion = SinusoidalRotation([50.0], [[1e-4, 1e-4j, 0]])
    >>> angle, rate = motion.sample_grid(0.0, 0.005, 2, np.array([0.0]))
    >>> angle[:, 0].round(12).tolist()
    [[0.0001, 0.0, 0.0], [0.0, -0.0001, 0.0]]
    """

    frequency_hz: np.ndarray
    amplitude: np.ndarray

    def __post_init__(self) -> None:
        f = np.atleast_1d(np.asarray(self.frequency_hz, float))
        a = np.asarray(self.amplitude, complex).reshape(len(f), 3)
        if not (np.all(np.isfinite(f) & (f > 0)) and np.all(np.isfinite(a))):
            raise SelectionError("sine rotation: frequencies must be > 0 Hz and amplitudes "
                                 "finite")
        object.__setattr__(self, "frequency_hz", f)
        object.__setattr__(self, "amplitude", a)

    @property
    def max_frequency_hz(self) -> float:
        return float(self.frequency_hz.max())

    def sample_grid(self, start, step, n, offsets):
        t = _grid(start, step, n, offsets)
        omega = 2 * np.pi * self.frequency_hz
        phase = np.exp(1j * t[..., None] * omega)                     # (n, j, nf)
        angle = np.real(phase @ self.amplitude)
        rate = np.real(phase @ (1j * omega[:, None] * self.amplitude))
        return angle, rate


@dataclass(frozen=True)
class PeriodicRotation:
    """φ(t) = Σ_k Re(c_k e^{2πi k t/T}), k = 0 … K: a periodic, band-limited record.

    Attributes
    ----------
    period : float
        T, s.
    lines : ndarray, shape (K + 1, 3), complex
        c_k (rad); line k is at k/T Hz.

    Examples
    --------
    >>> lines = np.zeros((5, 3), complex); lines[2] = [1e-4, 0, 0]
    >>> record = PeriodicRotation(1.0, lines)
    >>> angle, _ = record.sample_grid(0.0, 0.125, 3, np.array([0.0]))
    >>> angle[:, 0, 0].round(12).tolist()
    [0.0001, 0.0, -0.0001]
    """

    period: float
    lines: np.ndarray

    def __post_init__(self) -> None:
        lines = np.asarray(self.lines, complex)
        if lines.ndim != 2 or lines.shape[1] != 3 or not np.all(np.isfinite(lines)):
            raise SelectionError("periodic rotation: lines must be finite, shape (K + 1, 3)")
        object.__setattr__(self, "lines", lines)
        object.__setattr__(self, "period", float(self.period))

    @property
    def max_frequency_hz(self) -> float:
        nonzero = np.flatnonzero(np.any(self.lines != 0, axis=1))
        return float(nonzero[-1] / self.period) if len(nonzero) else 0.0

    def sample_grid(self, start, step, n, offsets):
        updates = self.period / step
        m = int(round(updates))
        if abs(updates - m) > 1e-9 * updates:
            raise SelectionError(f"the step {step!r} s must divide the record period "
                                 f"{self.period!r} s")
        k_max = len(self.lines) - 1
        p = max(1, int(np.ceil(2 * (k_max + 1) / m)))           # p m / 2 > K: no aliasing
        size = p * m
        padded = np.zeros((size // 2 + 1, 3), complex)
        padded[: k_max + 1] = self.lines
        padded[0] *= 2                     # irfft halves every line but k = 0 (the mean)
        omega = 2 * np.pi * np.arange(size // 2 + 1) / self.period
        index = (np.arange(n) * p) % size
        angle = np.empty((n, len(offsets), 3))
        rate = np.empty_like(angle)
        for j, delta in enumerate(np.asarray(offsets, float) + start):  # a few quadrature nodes
            shifted = padded * (size / 2) * np.exp(1j * omega * delta)[:, None]
            angle[:, j] = np.fft.irfft(shifted, n=size, axis=0)[index]
            rate[:, j] = np.fft.irfft(shifted * (1j * omega)[:, None], n=size, axis=0)[index]
        return angle, rate


@dataclass(frozen=True)
class SampledRotation:
    """φ sampled on a uniform ``time`` axis, interpolated by a quintic spline.

    Attributes
    ----------
    time : Time
    angle : ndarray, shape (n, 3), rad

    Examples
    --------
    >>> time = Time(1e-3, 101)
    >>> angle = np.outer(np.sin(2 * np.pi * 5 * time.seconds), [1e-3, 0, 0])
    >>> _, rate = SampledRotation(time, angle).sample_grid(0.0, 0.02, 2, np.array([0.0]))
    >>> exact = 2 * np.pi * 5 * 1e-3 * np.cos(2 * np.pi * 5 * np.array([0, 0.02]))
    >>> bool(np.allclose(rate[:, 0, 0], exact, rtol=1e-6, atol=0))
    True
    """

    time: Time
    angle: np.ndarray
    _spline: Any = field(init=False, repr=False, compare=False)  # set from the samples

    def __post_init__(self) -> None:
        angle = np.asarray(self.angle, float)
        if angle.shape != (len(self.time), 3) or not np.all(np.isfinite(angle)):
            raise SelectionError(f"sampled rotation: expected {len(self.time)} finite rows of "
                                 f"(rx, ry, rz), got shape {angle.shape}")
        if len(self.time) < 6:
            raise SelectionError("sampled rotation: a quintic spline needs at least 6 samples")
        object.__setattr__(self, "angle", angle)
        spline = scipy.interpolate.make_interp_spline(self.time.seconds, angle, k=5, axis=0)
        object.__setattr__(self, "_spline", spline)

    @property
    def max_frequency_hz(self) -> float:
        return 0.5 / self.time.step

    def sample_grid(self, start, step, n, offsets):
        t = _grid(start, step, n, offsets)
        lo, hi = self.time.start, self.time.start + self.time.duration
        if t.min() < lo - 1e-12 * max(1.0, abs(lo)) or t.max() > hi + 1e-12 * max(1.0, hi):
            raise SelectionError(f"the simulation needs the rotation from {t.min():g} to "
                                 f"{t.max():g} s; the samples span {lo:g} to {hi:g} s")
        spline = self._spline
        return spline(t), spline.derivative()(t)
