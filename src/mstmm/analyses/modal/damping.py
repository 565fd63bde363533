"""Modal damping at any model size: half-power bandwidths from the Rayleigh quotient.

For a mass-normalised undamped mode φ (φᵀMφ = 1) at Ω, the dissipative part of the
elastic forces, Im D(Ω) = Ω C + Im K(Ω) (viscous dampers and loss factors), gives the
modal damping ratio 2ζΩ² ≈ φᵀ Im D(Ω) φ, so the half-power bandwidth is

    Δf = 2ζ f ≈ φᵀ Im D(Ω) φ / (2π Ω).

It is exact for a single mode and for classically damped models, and first-order
accurate in the damping otherwise (the mode's damped shape differs from φ by terms
of order ζ).  It needs no eigenproblem of the damped pencil: the undamped modes come
from the Sturm-count search and inverse iteration (O(N) per sweep), and the quadratic
form from the sparse mount incidence B (O(N) per mode).  The adaptive PSD integrals
only use it to grade their panels, so its approximation never reaches a result: their
error estimate is computed from the integrand itself.
"""

from __future__ import annotations

import numpy as np

from ...model.spec import ModelSpec
from ...solvers import NewtonEulerModel

__all__ = ["half_power_bandwidths"]


def half_power_bandwidths(spec: ModelSpec, omega: np.ndarray, shapes: np.ndarray
                          ) -> np.ndarray:
    """Half-power bandwidths Δf (Hz) of undamped modes by the Rayleigh quotient of Im D.

    Parameters
    ----------
    spec : ModelSpec
    omega : ndarray, shape (nmodes,)
        Undamped natural frequencies, rad/s.
    shapes : ndarray, shape (nmodes, nbodies, 6)
        Mass-normalised mode shapes at the centroids (as `ModeShapes.shapes`).

    Examples
    --------
    A mass on one spring-damper: Δf = c / (2π m) exactly.

    >>> import numpy as np, mstmm
    >>> model = mstmm.Model.from_dict({
    ...     "bodies": {"m": {"mass": 2.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
    ...     "joints": {"s": {"connects": ["base", "m"], "at": [0, 0, 0],
    ...                      "stiffness": [8e5] * 6, "damping": [80.0] * 6}}})
    >>> modes = model.mode_shapes(200)
    >>> width = half_power_bandwidths(model.spec, 2 * np.pi * modes.frequencies_hz,
    ...                               modes.shapes)
    >>> bool(abs(width[0] - 80.0 / (2 * np.pi * 2.0)) < 1e-12 * width[0])
    True
    """
    omega = np.asarray(omega, dtype=float)
    if omega.size == 0:
        return np.zeros(0)
    ne = NewtonEulerModel(spec)
    relative = ne.incidence @ shapes.reshape(len(omega), -1).T        # (6 nmounts, nmodes)
    dissipation = np.einsum("mj,jm->m", ne.mount_coefficients(omega).imag, relative**2)
    return np.maximum(dissipation, 0.0) / (2 * np.pi * omega)
