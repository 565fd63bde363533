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

import dataclasses

import numpy as np

from ...model.spec import ModelSpec
from ...solvers import NewtonEulerModel

__all__ = ["DENSE_DOF", "dense_pencil_applies", "half_power_bandwidths", "modal_damping"]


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
    dissipation = np.zeros(len(omega))
    if spec.joints:   # the mounts (beams excluded: their terms follow)
        ne = NewtonEulerModel(dataclasses.replace(spec, beams=()) if spec.beams else spec)
        relative = ne.incidence @ shapes.reshape(len(omega), -1).T    # (6 nmounts, nmodes)
        dissipation += np.einsum("mj,jm->m", ne.mount_coefficients(omega).imag, relative**2)
    if spec.beams:    # Im D ≈ η (D + Ω² M_eff): η times each beam's 2V (`.beam_energy`)
        from .beam_energy import beam_modal_terms
        strain = beam_modal_terms(spec, omega, shapes).strain.sum(axis=2)   # (nmodes, nbeams)
        dissipation += strain @ np.array([b.loss_factor for b in spec.beams])
    return np.maximum(dissipation, 0.0) / (2 * np.pi * omega)


#: Largest model (degrees of freedom) whose damped pencil is solved densely.
DENSE_DOF = 600


def dense_pencil_applies(spec: ModelSpec) -> bool:
    """Whether `modal_damping` solves the damped pencil (viscous, at most `DENSE_DOF`,
    no beams)."""
    if spec.beams:
        return False
    ne = NewtonEulerModel(spec)
    return ne.mass.shape[0] <= DENSE_DOF and not ne.frequency_dependent


def modal_damping(spec: ModelSpec, frequencies_hz: np.ndarray, shapes: np.ndarray | None
                  ) -> tuple[np.ndarray, np.ndarray, str]:
    """Modal damping ratios and damped natural frequencies of the lowest modes.

    Parameters
    ----------
    spec : ModelSpec
    frequencies_hz : ndarray, shape (nmodes,)
        The undamped natural frequencies (the lowest ``nmodes``), Hz.
    shapes : ndarray, shape (nmodes, nbodies, 6), or None
        Their mass-normalised shapes (used by the Rayleigh quotient; may be None where
        `dense_pencil_applies`).

    Returns
    -------
    zeta : ndarray, shape (nmodes,)
    damped_hz : ndarray, shape (nmodes,)
        Im λ / 2π of the complex modes (NaN for an overdamped one).
    method : {"damped pencil", "rayleigh quotient"}
        ``damped pencil``: the exact complex eigenvalues λ of M λ² + C λ + K (Newton–Euler
        matrices, dense), for viscous models of at most `DENSE_DOF` degrees of freedom:
        ζ = −Re λ / |λ|, the modes taken in order of |λ|.  Otherwise (larger models,
        loss factors or frequency tables) the Rayleigh quotient of
        `half_power_bandwidths`: ζ = Δf / 2f, f_d = f √(1 − ζ²), first order in ζ.
        Models with beams always take the Rayleigh quotient, each beam dissipating
        η · 2V of its exact field.
    """
    hz = np.asarray(frequencies_hz, dtype=float)
    if spec.beams:   # no finite pencil: the Rayleigh quotient, beams' loss factors included
        if not hz.size:
            return np.zeros(0), np.zeros(0), "rayleigh quotient"
        if shapes is None:
            raise ValueError("modal_damping: the Rayleigh quotient needs the mode shapes")
        zeta = half_power_bandwidths(spec, 2 * np.pi * hz, shapes) / (2 * hz)
        return zeta, hz * np.sqrt(np.clip(1 - zeta**2, 0, None)), "rayleigh quotient"
    ne = NewtonEulerModel(spec)
    n = ne.mass.shape[0]
    if n <= DENSE_DOF and not ne.frequency_dependent and hz.size:
        import scipy.linalg
        zero, eye = np.zeros((n, n)), np.eye(n)
        a = np.block([[zero, eye], [-ne.stiffness, -ne.damping]])
        b = np.block([[eye, zero], [zero, ne.mass]])
        lam = scipy.linalg.eigvals(a, b)
        # one root per mode: the upper half plane, and for overdamped (real) pairs
        # the root nearer zero; modes in order of |λ|
        under = lam[lam.imag > 1e-12 * np.abs(lam)]
        real = np.sort(np.abs(lam[np.abs(lam.imag) <= 1e-12 * np.abs(lam)].real))
        roots = np.r_[under, -real[: max(0, n - len(under))]]
        roots = roots[np.argsort(np.abs(roots), kind="stable")][: hz.size]
        zeta = -roots.real / np.abs(roots)
        damped = np.where(roots.imag > 0, roots.imag, np.nan) / (2 * np.pi)
        return zeta, damped, "damped pencil"
    if not hz.size:
        return np.zeros(0), np.zeros(0), "rayleigh quotient"
    if shapes is None:
        raise ValueError("modal_damping: the Rayleigh quotient needs the mode shapes")
    zeta = half_power_bandwidths(spec, 2 * np.pi * hz, shapes) / (2 * hz)
    return zeta, hz * np.sqrt(np.clip(1 - zeta**2, 0, None)), "rayleigh quotient"
