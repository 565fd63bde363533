"""Savage's error factors of strapdown attitude and velocity algorithms under vibration.

See `mstmm.analyses.attitude.frequency_domain` for the derivation and conventions.
"""

from __future__ import annotations

import numpy as np

from ...errors import SelectionError

__all__ = ["ALGORITHMS", "check_algorithm", "coning_error_factor", "coning_vector",
           "sculling_error_factor", "sculling_vector"]

ALGORITHMS = ("uncompensated", "two-sample")


def _sinc(x: np.ndarray) -> np.ndarray:
    return np.sinc(x / np.pi)


def check_algorithm(algorithm: str) -> None:
    if algorithm not in ALGORITHMS:
        raise SelectionError(f"unknown algorithm {algorithm!r}; use one of "
                             f"{', '.join(ALGORITHMS)}")


def coning_vector(theta: np.ndarray) -> np.ndarray:
    """S = [Im(θy* θz), Im(θz* θx), Im(θx* θy)] of complex rotation amplitudes (..., 3)."""
    t = np.asarray(theta)
    return np.stack([np.imag(t[..., 1].conj() * t[..., 2]), np.imag(t[..., 2].conj() * t[..., 0]),
                     np.imag(t[..., 0].conj() * t[..., 1])], axis=-1)


def sculling_vector(theta: np.ndarray, accel: np.ndarray) -> np.ndarray:
    """R = Re(θ × a*) of complex rotation and specific-force amplitudes (..., 3)."""
    return np.real(np.cross(theta, np.conj(accel)))


def coning_error_factor(omega: np.ndarray, interval: float, algorithm: str) -> np.ndarray:
    """e(Ω) with attitude error rate = e · S (rad/s per rad²)."""
    check_algorithm(algorithm)
    x = np.asarray(omega) * interval
    e = 0.5 * np.asarray(omega) * (1 - _sinc(x))
    if algorithm == "two-sample":
        y = 0.5 * x
        e = e - (4 / 3) * (1 - np.cos(y)) * np.sin(y) / interval
    return e


def sculling_error_factor(omega: np.ndarray, interval: float, algorithm: str) -> np.ndarray:
    """e(Ω) with velocity error rate = e · R (per unit of R = rad · m/s²)."""
    check_algorithm(algorithm)
    x = np.asarray(omega) * interval
    e = -0.5 * (1 - _sinc(x))
    if algorithm == "two-sample":
        y = 0.5 * x
        e = e + (4 / 3) * (1 - np.cos(y)) * np.sin(y) / x
    return e
