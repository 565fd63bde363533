"""The attitude error of strapdown algorithms, simulated in time (Savage's formulas checked).

The platform's linear rotation response φ(t) is taken as the rotation vector
of its true attitude, q(t) = exp(φ/2) (Hamilton, scalar first, body to
reference: q̇ = ½ q ⊗ ω with ω the body rate).  The gyros measure the body
rate, integrated over sub-intervals τ = h/2; the algorithm under test turns
the increments into rotation vectors per update interval h and chains them,
q_{k+1} = q_k ⊗ exp(φ_k/2), starting from the truth.  The error at t_k is the
rotation vector of q_k ⊗ q(t_k)⁻¹ (computed minus true, as in
:mod:`mstmm.analyses.attitude.frequency_domain`), in reference axes, and its mean rate is ε(T)/T.

The error is taken in reference axes on purpose: the body-axes error
q(t_k)⁻¹ ⊗ q_k is the same vector turned by the platform's attitude φ(t_k),
so its ε(T)/T would differ from the secular drift by a relative O(|φ(T)|),
first order in the amplitude; in reference axes the difference is O(|φ|²).

Notes
-----
**Body rate of q = exp(φ/2)** (the right Jacobian of the rotation vector)::

    ω = φ̇ − (1 − cos φ)/φ² (φ × φ̇) + (φ − sin φ)/φ³ (φ × (φ × φ̇)),   φ = |φ|

(to first order ω = φ̇ − ½ φ × φ̇: 2 q⁻¹ q̇ ≈ 2(1 − φ/2)(φ̇/2)).  theory.md §7
writes the + sign, which is the rate in reference axes (2 q̇ q⁻¹); the gyros
and the algorithms here work in body axes.  Then ∫ω over a sub-interval is
Δφ (exact, from the end values) plus the integral of the remainder
ω − φ̇ = O(φ φ̇), by n-point Gauss–Legendre with n = ⌈Ω_max τ⌉ + 6 (the
remainder's highest frequency is 2Ω_max), so the quadrature error sits far
below the coning term.  (1 − cos φ)/φ² is evaluated as ½ sinc²(φ/2) and
(φ − sin φ)/φ³ by its series below φ = 0.1, so neither loses digits.

**Algorithms**: ``uncompensated``, φ_k = Δθ₁ + Δθ₂; ``two-sample``,
φ_k = Δθ₁ + Δθ₂ + ⅔ Δθ₁ × Δθ₂.

**Mean rate.**  In steady sine vibration the error is a secular drift plus a
part periodic in the update index; over a whole number of motion periods
that is also a whole number of updates the periodic part returns to its start,
so ε(T)/T is the drift exactly (to fourth order in the amplitude, which the
formulas neglect; relative O(|Φ̂|²)).  :func:`attitude_error_sine_time` picks
such a duration.  A record synthesised by FFT is periodic, and over its period
the same holds.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Mapping, Sequence

import numba
import numpy as np

from ...environments import RandomSpectrum
from ...environments.synthesis import random_lines
from ...errors import SelectionError
from ...results.attitude_time import AttitudeTimeResult
from ...time_axis import Time
from .frequency_domain import ALGORITHMS, attitude_error_random, coning_error_factor, coning_vector
from ..random.response import SupportsFrf, input_scale, random_response
from .rotation_history import PeriodicRotation, RotationHistory, SinusoidalRotation

__all__ = ["attitude_error_random_time", "attitude_error_sine_time", "body_rate",
           "gyro_increments", "simulate_attitude_error"]


def _jacobian_coefficients(phi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(1 − cos φ)/φ² and (φ − sin φ)/φ³ without cancellation."""
    a = 0.5 * np.sinc(phi / (2 * np.pi)) ** 2
    p2 = phi * phi
    series = 1 / 6 - p2 / 120 * (1 - p2 / 42 * (1 - p2 / 72 * (1 - p2 / 110)))
    with np.errstate(divide="ignore", invalid="ignore"):
        direct = (phi - np.sin(phi)) / (phi * p2)
    return a, np.where(phi < 0.1, series, direct)


def body_rate(angle: np.ndarray, rate: np.ndarray) -> np.ndarray:
    """Body rate ω of the attitude exp(φ/2) from φ and φ̇ (shape (..., 3)), rad/s.

    Examples
    --------
    >>> body_rate(np.array([0.0, 0, 0]), np.array([1.0, 2, 3])).tolist()   # φ = 0: ω = φ̇
    [1.0, 2.0, 3.0]
    >>> w = body_rate(np.array([0.3, 0, 0]), np.array([0.0, 1, 0]))
    >>> bool(np.isclose(w[2], -(1 - np.cos(0.3)) / 0.3))     # − (1−cos φ)/φ² (φ × φ̇)
    True
    """
    phi = np.linalg.norm(angle, axis=-1)
    a, b = _jacobian_coefficients(phi)
    cross = np.cross(angle, rate)
    return rate - a[..., None] * cross + b[..., None] * np.cross(angle, cross)


def _quat_exp(phi: np.ndarray) -> np.ndarray:
    """exp(φ/2) as (w, x, y, z)."""
    norm = np.linalg.norm(phi, axis=-1, keepdims=True)
    return np.concatenate([np.cos(norm / 2), 0.5 * np.sinc(norm / (2 * np.pi)) * phi], axis=-1)


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    w1, v1 = a[..., :1], a[..., 1:]
    w2, v2 = b[..., :1], b[..., 1:]
    return np.concatenate([w1 * w2 - np.sum(v1 * v2, axis=-1, keepdims=True),
                           w1 * v2 + w2 * v1 + np.cross(v1, v2)], axis=-1)


def _quat_rotvec(q: np.ndarray) -> np.ndarray:
    """Rotation vector of unit quaternions (sign fixed to w ≥ 0)."""
    q = np.where(q[..., :1] < 0, -q, q)
    s = np.linalg.norm(q[..., 1:], axis=-1, keepdims=True)
    angle = 2 * np.arctan2(s, q[..., :1])
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.where(s > 0, angle / s, 2.0 / q[..., :1])
    return scale * q[..., 1:]


@numba.njit(cache=True, nogil=True)
def _chain(start, increments):
    """q_0 = start, q_{k+1} = q_k ⊗ increments_k (Hamilton products in order)."""
    n = increments.shape[0]
    out = np.empty((n + 1, 4))
    out[0] = start
    for k in range(n):
        w1, x1, y1, z1 = out[k, 0], out[k, 1], out[k, 2], out[k, 3]
        w2, x2, y2, z2 = increments[k, 0], increments[k, 1], increments[k, 2], increments[k, 3]
        out[k + 1, 0] = w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2
        out[k + 1, 1] = w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2
        out[k + 1, 2] = w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2
        out[k + 1, 3] = w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2
    return out


def gyro_increments(history: RotationHistory, interval: float, updates: int,
                    start: float = 0.0, nodes: int | None = None
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact gyro increments over the two halves of each update interval, and φ at t_k.

    Returns
    -------
    first, second : ndarray, shape (updates, 3)
        ∫ω over [t_k, t_k + h/2] and [t_k + h/2, t_k + h], rad.
    angle : ndarray, shape (updates + 1, 3)
        φ(t_k), t_k = start + k h.

    Examples
    --------
    Planar motion: the increments are the changes of φ.

    >>> motion = SinusoidalRotation([10.0], [[1e-3, 0, 0]])
    >>> first, second, angle = gyro_increments(motion, 0.01, 3)
    >>> bool(np.allclose(first + second, np.diff(angle, axis=0), rtol=0, atol=1e-18))
    True
    """
    tau = interval / 2
    if nodes is None:
        nodes = int(np.ceil(2 * np.pi * history.max_frequency_hz * tau)) + 6
    x, w = np.polynomial.legendre.leggauss(min(int(nodes), 60))
    inner = tau * (1 + x) / 2
    angle = history.sample_grid(start, interval, updates, np.array([0.0, tau, interval]))[0]
    first = angle[:, 1] - angle[:, 0]
    second = angle[:, 2] - angle[:, 1]
    # One quadrature node at a time (both halves), so memory stays O(updates).
    for node, weight in zip(inner, w):
        phi, rate = history.sample_grid(start, interval, updates, np.array([node, tau + node]))
        remainder = body_rate(phi, rate) - rate                     # (updates, 2, 3)
        first += (tau / 2) * weight * remainder[:, 0]
        second += (tau / 2) * weight * remainder[:, 1]
    return first, second, np.concatenate([angle[:, 0], angle[-1:, 2]])


def simulate_attitude_error(history: RotationHistory, interval: float, updates: int,
                            start: float = 0.0, algorithms: Sequence[str] = ALGORITHMS,
                            nodes: int | None = None, body: str = "",
                            formula_error_rate: np.ndarray | None = None
                            ) -> AttitudeTimeResult:
    """Run strapdown attitude algorithms on the exact gyro increments of ``history``.

    Parameters
    ----------
    history : RotationHistory
        The platform's rotation vector φ(t), rad.
    interval : float
        Update interval h, s.
    updates : int
        Number of update intervals simulated (T = updates · h).
    start : float
        Time of the first update, s; the algorithms start from the true attitude there.
    algorithms : sequence of {"uncompensated", "two-sample"}
    nodes : int, optional
        Gauss–Legendre nodes per sub-interval (default ⌈Ω_max h/2⌉ + 6).
    formula_error_rate : ndarray, shape (nalg, 3), optional
        Frequency-domain values to keep beside the simulated ones.

    Examples
    --------
    >>> motion = SinusoidalRotation([50.0], [[1e-3, 1e-3j, 0]])
    >>> result = simulate_attitude_error(motion, 0.004, 50, algorithms=["uncompensated"])
    >>> formula = coning_error_factor(np.array([2 * np.pi * 50]), 0.004, "uncompensated")[0]
    >>> rate_z = formula * coning_vector(motion.amplitude[0])[2]
    >>> bool(abs(result.mean_error_rate[0, 2] / rate_z - 1) < 1e-5)
    True
    """
    if not (np.isfinite(interval) and interval > 0):
        raise SelectionError(f"the update interval must be > 0 s, got {interval!r}")
    if int(updates) != updates or updates < 1:
        raise SelectionError(f"need at least one update interval, got {updates!r}")
    for algorithm in algorithms:
        if algorithm not in ALGORITHMS:
            raise SelectionError(f"unknown algorithm {algorithm!r}; use one of "
                                 f"{', '.join(ALGORITHMS)}")
    updates = int(updates)
    first, second, angle = gyro_increments(history, interval, updates, start, nodes)
    truth = _quat_exp(angle)
    errors = []
    for algorithm in algorithms:
        phi = first + second
        if algorithm == "two-sample":
            phi = phi + (2 / 3) * np.cross(first, second)
        computed = _chain(truth[0], np.ascontiguousarray(_quat_exp(phi)))
        conj = truth * np.array([1.0, -1, -1, -1])
        errors.append(_quat_rotvec(_quat_mul(computed, conj)))
    error = np.stack(errors)
    duration = updates * interval
    return AttitudeTimeResult(Time(interval, updates + 1, start), tuple(algorithms), error,
                              error[:, -1] / duration, interval, body=body,
                              formula_error_rate=formula_error_rate)


def attitude_error_sine_time(amplitude: np.ndarray, frequency_hz: float, interval: float,
                             algorithms: Sequence[str] = ALGORITHMS, min_updates: int = 200,
                             body: str = "", nodes: int | None = None) -> AttitudeTimeResult:
    """Simulated error under steady sine rotation Re(Φ̂ e^{iΩt}), beside Savage's formulas.

    Parameters
    ----------
    amplitude : ndarray, shape (3,), complex
        Φ̂ of (rx, ry, rz), rad, e.g. ``model.frf(f, excite, [body.rx, body.ry, body.rz])``
        times the base amplitude.
    frequency_hz : float
    interval : float
        Update interval h, s.
    min_updates : int
        The duration is the shortest whole number of periods that is also a whole
        number of updates (f h = p/q, q ≤ 10⁶) and at least this many updates.  When
        f h is not such a fraction, ``min_updates`` updates are used and the periodic
        part of the error leaves an O(1/T) residue in the mean rate.

    Examples
    --------
    >>> result = attitude_error_sine_time(np.array([1e-4, 0.7e-4 * np.exp(1.1j), 0]),
    ...                                   50.0, 0.0025, min_updates=80)
    >>> relative = result.mean_error_rate[:, 2] / result.formula_error_rate[:, 2] - 1
    >>> bool(np.all(np.abs(relative) < 1e-6)), len(result.time)
    (True, 81)
    """
    theta = np.asarray(amplitude, complex).reshape(3)
    ratio = Fraction(float(frequency_hz) * float(interval)).limit_denominator(10**6)
    if abs(float(ratio) - frequency_hz * interval) <= 1e-12 * frequency_hz * interval:
        q = ratio.denominator
        updates = q * int(np.ceil(min_updates / q))
    else:
        updates = int(min_updates)
    omega = np.array([2 * np.pi * float(frequency_hz)])
    formula = np.stack([coning_error_factor(omega, interval, a)[0] * coning_vector(theta)
                        for a in algorithms])
    motion = SinusoidalRotation(np.array([float(frequency_hz)]), theta[None])
    return simulate_attitude_error(motion, interval, updates, algorithms=algorithms,
                                   nodes=nodes, body=body, formula_error_rate=formula)


def attitude_error_random_time(model: SupportsFrf, inputs: Mapping[str, RandomSpectrum],
                               body: str, interval: float, duration: float,
                               realisations: int = 8, seed: int = 0,
                               algorithms: Sequence[str] = ALGORITHMS,
                               amplitudes: str = "gaussian", method: str = "mstmm",
                               points: int = 4000) -> AttitudeTimeResult:
    """Monte Carlo attitude error under random base vibration, beside the PSD formulas.

    Each realisation synthesises every input's acceleration as spectral lines
    f_k = k/T up to the highest breakpoint (:func:`~mstmm.environments.synthesis.random_lines`,
    independent inputs), turns them into the body's rotation lines through the
    model's FRF (displacement FRF / (−Ω²), g → m/s²), and runs
    :func:`simulate_attitude_error` over the record's period T.  The result holds
    the mean over realisations with its standard error (sample std / √R), the
    frequency-domain :func:`~mstmm.analyses.attitude.frequency_domain.attitude_error_random` rates,
    and the RMS of φ (Parseval over the period) beside
    :func:`~mstmm.analyses.random.response.random_response`.

    Parameters
    ----------
    model : Model
    inputs : mapping of base DOF to RandomSpectrum
    body : str
        The body carrying the gyros.
    interval : float
        Update interval h, s; it must divide ``duration``.
    duration : float
        Record length T, s (frequency resolution 1/T).
    realisations : int
        Independent records (at least 2, for the standard error).
    seed : int
        Seed of the ``numpy.random.Generator``.
    amplitudes : {"gaussian", "fixed"}
        Rayleigh amplitudes with random phases, or random phases only.

    Examples
    --------
    >>> import mstmm
    >>> model = mstmm.load(mstmm.example_path())
    >>> psd = mstmm.PRESETS["navmat-p9492"].spectrum
    >>> result = attitude_error_random_time(model, {"base.y": psd}, "platform", 0.01, 0.5,
    ...                                     realisations=2, amplitudes="fixed")
    >>> result.mean_error_rate.shape, result.realisations, len(result.time)
    ((2, 3), 2, 51)
    """
    updates = duration / interval
    if not (np.isfinite(updates) and abs(updates - round(updates)) < 1e-9 * updates
            and round(updates) >= 1):
        raise SelectionError(f"the update interval {interval!r} s must divide the duration "
                             f"{duration!r} s a whole number of times")
    if int(realisations) != realisations or realisations < 2:
        raise SelectionError(f"need at least 2 realisations for a standard error, got "
                             f"{realisations!r}")
    updates = int(round(updates))
    f_max = max(float(s.frequency_hz[-1]) for s in inputs.values())
    k_max = int(np.ceil(f_max * duration))
    step = duration / (2 * (k_max + 1))
    f = np.arange(1, k_max + 1) / duration
    omega = 2 * np.pi * f
    names = [f"{body}.{axis}" for axis in ("rx", "ry", "rz")]
    transfer = {e: model.frf(f, e, names, method=method) * (input_scale(e) / -omega**2)[:, None]
                for e in inputs}
    rng = np.random.default_rng(seed)
    rate_list: list[np.ndarray] = []
    square_list: list[np.ndarray] = []
    result = None
    for _ in range(int(realisations)):
        lines = np.zeros((k_max + 1, 3), complex)
        for excite, spectrum in inputs.items():
            c = random_lines(spectrum, duration, step, rng, amplitudes)[1]
            lines[1:] += transfer[excite] * c[1:k_max + 1, None]
        result = simulate_attitude_error(PeriodicRotation(duration, lines), interval, updates,
                                         algorithms=algorithms, body=body)
        rate_list.append(result.mean_error_rate)
        square_list.append(np.sum(np.abs(lines) ** 2, axis=0) / 2)
    assert result is not None  # at least 2 realisations (checked above)
    rates, mean_squares = np.array(rate_list), np.array(square_list)
    formula = np.stack([attitude_error_random(model, inputs, body, interval, a, method=method,
                                              points=points).mean_error_rate
                        for a in algorithms])
    rms = np.sqrt(mean_squares.mean(axis=0))
    ms_error = mean_squares.std(axis=0, ddof=1) / np.sqrt(len(mean_squares))
    formula_rms = random_response(model, inputs, names, quantity="displacement", method=method,
                                  points=points).rms
    return AttitudeTimeResult(
        result.time, tuple(algorithms), result.error, rates.mean(axis=0), interval, body=body,
        formula_error_rate=formula,
        standard_error=rates.std(axis=0, ddof=1) / np.sqrt(len(rates)),
        realisations=int(realisations), rotation_rms=rms, formula_rotation_rms=formula_rms,
        rotation_rms_standard_error=ms_error / (2 * rms))
