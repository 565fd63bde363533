"""Stationary Gaussian records synthesised from a one-sided PSD (random-phase FFT synthesis).

Notes
-----
A record of duration T on N samples (step dt = T/N, N even) is the periodic
sum of spectral lines f_k = k/T, k = 1 … N/2 − 1::

    a(t) = Σ_k Re(c_k e^{iΩ_k t}),   mean square = Σ_k |c_k|²/2

* ``amplitudes="gaussian"``: c_k = √(G(f_k) Δf) (n₁ + i n₂) with n₁, n₂
  independent standard normals, so E|c_k|² = 2 G Δf, the phase is uniform and
  a(t) is exactly Gaussian and stationary; each realisation's mean square
  scatters about Σ G(f_k) Δf.
* ``amplitudes="fixed"``: |c_k| = √(2 G(f_k) Δf) with a uniform random phase
  only; the mean square is Σ G(f_k) Δf in every realisation (the record is
  Gaussian only as the number of lines grows).

Σ G(f_k) Δf is the Riemann sum of ∫ G df; the PSD is zero outside its
breakpoints.  ``record_from_lines`` evaluates the sum at the N samples with
one inverse real FFT (X_k = N c_k / 2).
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from .spectrum import RandomSpectrum

__all__ = ["random_lines", "record_from_lines"]


def random_lines(spectrum: RandomSpectrum, duration_s: float, step_s: float,
                 rng: np.random.Generator, amplitudes: str = "gaussian",
                 scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies and complex amplitudes c_k of a random record with one-sided PSD ``spectrum``.

    Parameters
    ----------
    spectrum : RandomSpectrum
        One-sided PSD (g²/Hz for translations).
    duration_s, step_s : float
        Record length T and sample step dt; T/dt must be an even integer.
    rng : numpy.random.Generator
        Seeded by the caller, for repeatable records.
    amplitudes : {"gaussian", "fixed"}
        Rayleigh amplitudes and uniform phases, or fixed amplitudes and uniform phases.
    scale : float
        Multiplies the amplitudes (e.g. 9.80665 for g → m/s²).

    Returns
    -------
    frequency_hz : ndarray, shape (N/2 + 1,)
        k/T, k = 0 … N/2.
    lines : ndarray, shape (N/2 + 1,), complex
        c_k (zero at k = 0 and at the Nyquist line).

    Examples
    --------
    >>> psd = RandomSpectrum([20, 2000], [0.04, 0.04])
    >>> f, c = random_lines(psd, 2.0, 1e-4, np.random.default_rng(1), amplitudes="fixed")
    >>> a = record_from_lines(c, 20000)
    >>> round(float(np.sqrt(np.mean(a**2))), 3), round(psd.grms, 3)   # Riemann sum of the area
    (8.901, 8.899)
    """
    n = _samples(duration_s, step_s)
    frequency = np.arange(n // 2 + 1) / duration_s
    level = np.zeros_like(frequency)
    inside = slice(1, n // 2)
    level[inside] = spectrum(frequency[inside])
    df = 1.0 / duration_s
    if amplitudes == "gaussian":
        noise = rng.standard_normal((2, len(frequency)))
        lines = np.sqrt(level * df) * (noise[0] + 1j * noise[1])
    elif amplitudes == "fixed":
        lines = np.sqrt(2 * level * df) * np.exp(2j * np.pi * rng.random(len(frequency)))
    else:
        raise InputError(f"unknown amplitudes {amplitudes!r}; use gaussian or fixed",
                         "amplitudes")
    lines[0] = lines[-1] = 0.0
    return frequency, lines * scale


def record_from_lines(lines: np.ndarray, n: int) -> np.ndarray:
    """Σ_k Re(c_k e^{2πi k j/n}) at samples j = 0 … n−1 (lines on axis 0, any trailing axes).

    The lines k = 0 … n/2 − 1 are used; a line at the Nyquist frequency must be zero
    (its phase is not defined on the samples).

    Examples
    --------
    >>> record_from_lines(np.array([0.5, 1.0j]), 4).round(12).tolist()   # 0.5 − sin(2π j/4)
    [0.5, -0.5, 0.5, 1.5]
    """
    lines = np.array(lines, dtype=complex)
    if len(lines) > n // 2 and np.any(lines[n // 2:] != 0):
        raise InputError(f"lines at or above the Nyquist index {n // 2} must be zero",
                         "lines")
    x = np.zeros((n // 2 + 1,) + lines.shape[1:], complex)
    x[:min(len(lines), n // 2)] = lines[:n // 2] * (n / 2)
    x[0] *= 2                              # irfft halves every line but k = 0 (the mean)
    return np.fft.irfft(x, n=n, axis=0)


def _samples(duration_s: float, step_s: float) -> int:
    if not (np.isfinite(duration_s) and np.isfinite(step_s) and duration_s > 0 and step_s > 0):
        raise InputError(f"need a duration and a step > 0 s, got {duration_s!r} and "
                         f"{step_s!r}", "duration")
    n = int(round(duration_s / step_s))
    if n < 4 or n % 2 or abs(n * step_s - duration_s) > 1e-9 * duration_s:
        raise InputError(f"the duration {duration_s!r} s must be an even number (>= 4) of "
                         f"steps of {step_s!r} s", "duration")
    return n
