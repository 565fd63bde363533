"""Mean attitude and velocity error rates under random vibration, with a guaranteed error.

The integrals of :func:`~mstmm.analyses.attitude.frequency_domain.attitude_error_random` (see its
notes for the densities), taken by the pole-aware adaptive quadrature of
:mod:`mstmm.analyses.random.quadrature` with the tolerance shared by every caller,
:data:`~mstmm.analyses.random.rms.DEFAULT_RTOL`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np

from ...environments import RandomSpectrum
from ...errors import SelectionError
from .savage import coning_error_factor, coning_vector, sculling_error_factor, sculling_vector
from ..random.rms import DEFAULT_RTOL, kinks_hz, model_poles, spectra_band
from ..random.quadrature import DEFAULT_MAX_EVALUATIONS, integrate_adaptive
from ..random.grid import analysis_grid, input_scale
from ..random.grid import integrate_on_grid

__all__ = ["AttitudeRates", "attitude_integrand", "attitude_rates", "rates_result"]


@dataclass(frozen=True)
class AttitudeRates:
    """Mean coning, attitude-error (and sculling, velocity-error) rates under random
    vibration, each (3,) in rad/s (m/s² for the velocity rates), with error bounds.

    ``error_estimates[name]`` bounds the error of each component of the rate
    ``name`` (one of ``mean_coning_rate``, ``mean_error_rate``, ``mean_sculling_rate``,
    ``mean_velocity_error_rate``); ``evaluations`` counts the frequencies solved.
    """

    body: str
    algorithm: str
    interval: float
    mean_coning_rate: np.ndarray
    mean_error_rate: np.ndarray
    error_estimates: Mapping[str, np.ndarray]
    evaluations: int
    frequency_hz: np.ndarray
    accelerometer: str | None = None
    mean_sculling_rate: np.ndarray | None = None
    mean_velocity_error_rate: np.ndarray | None = None


def attitude_rates(model, inputs: Mapping[str, RandomSpectrum], body: str, interval: float,
                   algorithm: str = "uncompensated", accelerometer: str | None = None,
                   method: str = "mstmm", rtol: float = DEFAULT_RTOL,
                   points: int | None = None,
                   poles: tuple[np.ndarray, np.ndarray] | None = None,
                   max_evaluations: int = DEFAULT_MAX_EVALUATIONS) -> AttitudeRates:
    """The integrals of ``attitude_error_random``, adaptively, to a guaranteed error.

    Each rate is a vector of three components integrated as one group: every
    component's error is below ``rtol`` × the largest ∫|density| df of the
    three (a component that cancels to nearly zero is judged on the vector's
    scale).  Arguments as in
    :func:`~mstmm.analyses.attitude.frequency_domain.attitude_error_random` and :func:`random_rms`.

    Examples
    --------
    >>> import mstmm
    >>> from mstmm.environments import RandomSpectrum
    >>> model = mstmm.load(mstmm.example_path())
    >>> psd = RandomSpectrum.read(mstmm.example_path("lgsimu-psd.csv"))
    >>> r = attitude_rates(model, {"base.y": psd}, "platform", 2.5e-3)
    >>> old = mstmm.attitude_error_random(model, {"base.y": psd}, "platform", 2.5e-3)
    >>> bool(abs(r.mean_error_rate - old.mean_error_rate).max()
    ...      < 1e-5 * abs(old.mean_error_rate).max())
    True
    """
    rotations = [f"{body}.rx", f"{body}.ry", f"{body}.rz"]
    point = [f"{accelerometer}.x", f"{accelerometer}.y", f"{accelerometer}.z"]

    def motion(f_hz: np.ndarray, excite: str):
        theta = model.frf(f_hz, excite, rotations, method=method)
        accel = (model.frf(f_hz, excite, point, method=method, quantity="acceleration",
                           per="displacement")
                 if accelerometer else None)
        return theta, accel

    evaluate, groups = attitude_integrand(motion, inputs, interval, algorithm,
                                          bool(accelerometer))
    spectra = list(inputs.values())
    if points is not None:
        f = analysis_grid(spectra, int(points)).hz
        value = integrate_on_grid(f, evaluate(f))
        error, evaluations = np.full(value.shape, np.nan), f.size
    else:
        band, breakpoints = spectra_band(spectra)
        pole_hz, width_hz = model_poles(model, band, poles)
        breakpoints = np.r_[breakpoints, kinks_hz(model.spec)]
        q = integrate_adaptive(evaluate, band, pole_hz, width_hz, breakpoints, rtol=rtol,
                          groups=groups, max_evaluations=max_evaluations)
        value, error, evaluations, f = q.value, q.error_estimate, q.evaluations, q.frequency_hz
    return rates_result(value, error, evaluations, f, body, algorithm, interval, accelerometer)


def attitude_integrand(motion: Callable[..., tuple], inputs: Mapping[str, RandomSpectrum],
                       interval: float, algorithm: str, with_accelerometer: bool
                       ) -> tuple[Callable[..., np.ndarray], np.ndarray]:
    """Densities of the mean rates, shape (nf, nrates, 3), and the channels' groups.

    ``motion(f_hz, excite, *args)`` returns the body's rotations (nf, 3) and
    the accelerometer's specific force (nf, 3, or None) per unit displacement
    of base DOF ``excite``; ``evaluate(f_hz, *args)`` passes ``args`` on.  The
    rates are coning, attitude error, then sculling and velocity error.

    Examples
    --------
    Planar motion (in-phase rotations) cones at no rate:

    >>> from mstmm.environments import RandomSpectrum
    >>> psd = RandomSpectrum([20.0, 2000.0], [0.04, 0.04])
    >>> planar = lambda f, e: (np.ones((f.size, 3)) * (1 + 0.5j), None)
    >>> evaluate, groups = attitude_integrand(planar, {"base.y": psd}, 2.5e-3,
    ...                                       "uncompensated", False)
    >>> evaluate(np.array([100.0])).shape, bool(np.all(evaluate(np.array([100.0])) == 0))
    ((1, 2, 3), True)
    """
    if not interval > 0:
        raise SelectionError(f"the update interval must be positive, got {interval!r} s")
    coning_error_factor(np.zeros(1), interval, algorithm)  # checks the algorithm's name
    if not inputs:
        raise SelectionError("give at least one input spectrum")

    def evaluate(f_hz: np.ndarray, *args) -> np.ndarray:
        omega = 2 * np.pi * f_hz
        s_density = np.zeros((f_hz.size, 3))
        r_density = np.zeros((f_hz.size, 3))
        for excite, spectrum in inputs.items():
            displacement_psd = spectrum(f_hz) * input_scale(excite) ** 2 / omega**4
            theta, accel = motion(f_hz, excite, *args)
            s_density += coning_vector(theta) * displacement_psd[:, None]
            if with_accelerometer:
                r_density += sculling_vector(theta, accel) * displacement_psd[:, None]
        out = [2 * (-0.5 * omega)[:, None] * s_density,
               2 * coning_error_factor(omega, interval, algorithm)[:, None] * s_density]
        if with_accelerometer:
            out += [r_density,
                    2 * sculling_error_factor(omega, interval, algorithm)[:, None] * r_density]
        return np.stack(out, axis=1)

    return evaluate, np.repeat(np.arange(4 if with_accelerometer else 2), 3)


def rates_result(value: np.ndarray, error: np.ndarray, evaluations: int, frequency_hz,
                 body: str, algorithm: str, interval: float,
                 accelerometer: str | None) -> AttitudeRates:
    """An :class:`AttitudeRates` from the integrals of :func:`attitude_integrand`."""
    names = ["mean_coning_rate", "mean_error_rate", "mean_sculling_rate",
             "mean_velocity_error_rate"][:len(value)]
    extra = {}
    if accelerometer:
        extra = dict(accelerometer=accelerometer, mean_sculling_rate=value[2],
                     mean_velocity_error_rate=value[3])
    return AttitudeRates(body, algorithm, interval, value[0], value[1],
                         dict(zip(names, error)), evaluations, frequency_hz, **extra)
