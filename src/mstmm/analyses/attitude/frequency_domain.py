"""Attitude (coning) and velocity (sculling) errors under vibration, after Savage.

P. G. Savage, "Strapdown inertial navigation integration algorithm design",
JGCD 21(1-2), 1998, and *Strapdown Analytics*.

Conventions
-----------
* The body's small rotation is θ(t) = Re(Θ̂ e^{iΩt}) (complex amplitudes Θ̂
  of rx, ry, rz, from the FRF); body and global axes coincide to first order.
* Gyros measure ω = θ̇; the attitude algorithm integrates their increments
  over update intervals h (two sub-intervals τ = h/2 for two-sample).
* **Error rate = attitude drift computed by the algorithm minus the true
  drift**, in rad/s (reported in deg/h); likewise for velocity in m/s².

Notes
-----
With S = [Im(Θ̂y* Θ̂z), Im(Θ̂z* Θ̂x), Im(Θ̂x* Θ̂y)] and x = Ωh:

* true coning rate (mean of ½ θ × θ̇): ω_cone = −½ Ω S;
* uncompensated algorithm (φ = Σ Δθ): ε̇ = ½ Ω S (1 − sin x / x);
* two-sample (φ = Δθ1 + Δθ2 + ⅔ Δθ1 × Δθ2):
  ε̇ = ½ Ω S (1 − sin x / x) − (4/3) S (1 − cos Ωτ) sin Ωτ / h → Ω S x⁴/960.

For the specific force a(t) = Re(Â e^{iΩt}) at an accelerometer, with
R = Re(Θ̂ × Â*):

* true sculling rate (mean of ½(α × a + υ × ω)): ½ R;
* uncompensated (rotation compensation ½ Δθ × Δυ only): −½ R (1 − sin x / x);
* two-sample (+ ⅔(Δθ1 × Δυ2 + Δυ1 × Δθ2)):
  −½ R (1 − sin x / x) + (4/3) R (1 − cos Ωτ) sin Ωτ / x → −R x⁴/960.

Under random vibration each frequency band of width df acts as a sinusoid
of mean square G df, so the mean rates are the same factors integrated
against the quadrature part of the cross-PSD of the responses, e.g.
E[ε̇_z] = ∫ 2 e(Ω) Im G_{θy θx}(f) df, which for one input is
∫ Ω Im(H_x* H_y) G_u (1 − sin x / x) df (uncompensated).
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from ...environments import RandomSpectrum, SineInput
from ...errors import SelectionError
from ...results.attitude import AttitudeRandomResult, AttitudeSineResult
from ...units import DEG_PER_H
from ..protocols import SupportsFrf
from .rates import attitude_rates
from .savage import (ALGORITHMS, coning_error_factor, coning_vector,
                     sculling_error_factor, sculling_vector)
from ..random.grid import DEFAULT_POINTS, analysis_grid, input_scale, integrate_on_grid
from ..random.rms import DEFAULT_RTOL

__all__ = ["ALGORITHMS", "AttitudeRandomResult", "AttitudeSineResult", "DEG_PER_H",
           "coning_error_factor", "coning_vector", "sculling_error_factor",
           "sculling_vector", "attitude_error_sine", "attitude_error_random", "DEFAULT_INTERVAL"]

#: Attitude update interval of every attitude analysis unless given (s).
DEFAULT_INTERVAL = 0.020


def _rotations(model, freq, excite, body, method):
    return model.frf(freq, excite, [f"{body}.rx", f"{body}.ry", f"{body}.rz"], method=method)


def _accelerations(model, freq, excite, point, method):
    return model.frf(freq, excite, [f"{point}.x", f"{point}.y", f"{point}.z"], method=method,
                     quantity="acceleration", per="displacement")


def attitude_error_sine(model: SupportsFrf, sine: SineInput, body: str, interval: float,
                        algorithm: str = "uncompensated", accelerometer: str | None = None,
                        method: str = "mstmm") -> AttitudeSineResult:
    """Coning and attitude-algorithm error rates of ``body`` under a sine input.

    Parameters
    ----------
    model : Model
    sine : SineInput
    body : str
        The body carrying the gyros.
    interval : float
        Attitude update interval h, s.
    algorithm : {"uncompensated", "two-sample"}
    accelerometer : str, optional
        ``BODY.POINT`` (or ``BODY``) whose specific force gives the sculling error.
    """
    if not interval > 0:
        raise SelectionError(f"the update interval must be positive, got {interval!r} s")
    omega = sine.frequency.omega
    theta = _rotations(model, sine.frequency, sine.excite, body, method) * sine.displacement[
        :, None]
    s = coning_vector(theta)
    result = dict(coning_rate=-0.5 * omega[:, None] * s,
                  error_rate=coning_error_factor(omega, interval, algorithm)[:, None] * s)
    if accelerometer:
        accel = _accelerations(model, sine.frequency, sine.excite, accelerometer, method)
        r = sculling_vector(theta, accel * sine.displacement[:, None])
        result.update(accelerometer=accelerometer, sculling_rate=0.5 * r,
                      velocity_error_rate=sculling_error_factor(omega, interval,
                                                                algorithm)[:, None] * r)
    return AttitudeSineResult(sine.frequency, body=body, algorithm=algorithm,
                              interval=interval, **result)


def attitude_error_random(model: SupportsFrf, inputs: Mapping[str, RandomSpectrum], body: str,
                          interval: float, algorithm: str = "uncompensated",
                          accelerometer: str | None = None, method: str = "mstmm",
                          points: int | None = None, rtol: float = DEFAULT_RTOL
                          ) -> AttitudeRandomResult:
    """Mean coning and attitude error rates under uncorrelated random base accelerations.

    Each input's PSD (g²/Hz for translations) is turned into a base
    displacement PSD, G_u/Ω⁴ in SI; the rates integrate 2 e(Ω) times the
    quadrature part of the rotations' cross-PSD.  The mean rates are
    integrated adaptively to ``rtol`` (`analyses.attitude_psd.attitude_rates`);
    the error-rate density is sampled on a log grid for plots and CSV.
    ``points`` (expert override) integrates on that fixed grid instead.
    """
    if not interval > 0:
        raise SelectionError(f"the update interval must be positive, got {interval!r} s")
    frequency = analysis_grid(list(inputs.values()),
                              DEFAULT_POINTS if points is None else int(points))
    f, omega = frequency.hz, frequency.omega
    s_density = np.zeros((len(f), 3))
    r_density = np.zeros((len(f), 3))
    for excite, spectrum in inputs.items():
        displacement_psd = spectrum(f) * input_scale(excite) ** 2 / omega**4
        theta = _rotations(model, frequency, excite, body, method)
        # Im(H_a* H_b) G is the quadrature part of the cross-PSD of the two rotations.
        s_density += coning_vector(theta) * displacement_psd[:, None]
        if accelerometer:
            accel = _accelerations(model, frequency, excite, accelerometer, method)
            r_density += sculling_vector(theta, accel) * displacement_psd[:, None]
    coning_density = 2 * (-0.5 * omega)[:, None] * s_density
    error_density = 2 * coning_error_factor(omega, interval, algorithm)[:, None] * s_density
    extra: dict[str, Any] = {}
    if accelerometer:
        extra = dict(accelerometer=accelerometer,
                     mean_sculling_rate=integrate_on_grid(f, 2 * 0.5 * r_density),
                     mean_velocity_error_rate=integrate_on_grid(
                         f, 2 * sculling_error_factor(omega, interval, algorithm)[:, None]
                         * r_density))
    means: dict[str, Any] = dict(mean_coning_rate=integrate_on_grid(f, coning_density),
                 mean_error_rate=integrate_on_grid(f, error_density), **extra)
    if points is None and getattr(model, "spec", None) is not None:
        rates = attitude_rates(model, inputs, body, interval, algorithm, accelerometer, method,
                               rtol=rtol)
        means.update(mean_coning_rate=rates.mean_coning_rate,
                     mean_error_rate=rates.mean_error_rate)
        if accelerometer:
            means.update(mean_sculling_rate=rates.mean_sculling_rate,
                         mean_velocity_error_rate=rates.mean_velocity_error_rate)
    return AttitudeRandomResult(frequency, error_rate_density=error_density, body=body,
                                algorithm=algorithm, interval=interval, **means)
