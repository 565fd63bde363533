"""Random response: output PSD, RMS and the vibration-reduction index.

For base inputs u with one-sided cross-spectral matrix G_u(f) (diagonal when
the DOFs are uncorrelated) and transfer functions T(f) from input
acceleration to the response quantity, the output PSD is
G_y = T G_u Tᴴ; for one input G_y = |T|² G_u.  By Wiener–Khintchine at τ = 0
the mean square is ∫ G_y df.  The RMS is integrated adaptively around the
model's poles to a guaranteed relative error (`analyses.psd_integrals.random_rms`,
``rtol``); the PSD curves are sampled on a log grid for plots, CSV and the
slope of the index.  ``points`` (expert override) integrates on that fixed
grid instead, with no error estimate.
"""

from __future__ import annotations

from typing import Callable, Mapping, Sequence

import numpy as np

from ...environments import RandomSpectrum
from ...errors import SelectionError
from ...results.random import IndexVerdict, RandomResponse
from ...units import STANDARD_GRAVITY, quantity_unit, unit_scale
from ..frequency.frf import FRF_QUANTITIES
from ..protocols import SupportsFrf
from .grid import DEFAULT_POINTS, analysis_grid, input_scale, input_unit, integrate_on_grid
from ..selection import names_rotation, parse_response
from .rms import DEFAULT_RTOL, random_rms

#: Sizes of the fixed integration grid ``points`` may ask for: below 100 the log grid
#: integrates between breakpoints only; 1e6 points of the LGSIMU take 14 s and 0.34 GB.
MIN_POINTS, MAX_POINTS = 100, 1_000_000

__all__ = ["IndexVerdict", "MAX_POINTS", "MIN_POINTS", "RandomResponse", "STANDARD_GRAVITY",
           "SupportsFrf", "analysis_grid", "random_response"]


def random_response(model: SupportsFrf, inputs: Mapping[str, RandomSpectrum],
                    responses: str | Sequence[str], quantity: str = "acceleration",
                    method: str = "mstmm", points: int | None = None,
                    cross_psd: Mapping[tuple[str, str], Callable] | None = None,
                    rtol: float = DEFAULT_RTOL) -> RandomResponse:
    """Response PSDs and RMS to random base accelerations.

    Parameters
    ----------
    model : Model
    inputs : mapping of base DOF to RandomSpectrum
        E.g. ``{"base.y": spectrum}``; levels in g²/Hz for translations and
        (rad/s²)²/Hz for rotations.  DOFs are uncorrelated unless ``cross_psd``
        gives G_ab(f) (complex, same units) for a pair.
    responses : str or sequence of str
        ``BODY.DOF`` or ``BODY.POINT.DOF``.
    quantity : {"acceleration", "velocity", "displacement"}
        Output in g²/Hz for translational acceleration, SI units² per Hz otherwise.
    points : int, optional
        Expert override: integrate the RMS on a fixed log grid of this size
        (Simpson in ln f) instead of adaptively; no error estimate then.
    rtol : float
        Relative tolerance of the adaptive mean square (RMS to ``rtol``/2).

    Examples
    --------
    >>> import mstmm
    >>> from mstmm.environments import PRESETS
    >>> model = mstmm.load(mstmm.example_path())
    >>> psd = PRESETS["navmat-p9492"].spectrum
    >>> result = random_response(model, {"base.y": psd}, "platform.y")
    >>> bool(result.rms[0] < psd.grms)   # the isolators reduce the vibration
    True
    """
    names = [responses] if isinstance(responses, str) else list(responses)
    excites = list(inputs)
    spectra = [inputs[e] for e in excites]
    if not spectra:
        raise SelectionError("give at least one input spectrum")
    if quantity not in FRF_QUANTITIES:
        raise SelectionError(f"unknown quantity {quantity!r}; use one of {', '.join(FRF_QUANTITIES)}")
    if points is not None and not (MIN_POINTS <= points <= MAX_POINTS):
        raise SelectionError(f"points {points!r}: a fixed grid takes {MIN_POINTS:,} to "
                             f"{MAX_POINTS:,} points (fewer integrate between breakpoints "
                             "only; memory grows with the points)")
    frequency = analysis_grid(spectra, DEFAULT_POINTS if points is None else int(points))
    f, omega = frequency.hz, frequency.omega
    scales = np.array([input_scale(e) for e in excites])
    g_in = np.zeros((len(f), len(excites), len(excites)), complex)
    for k, s in enumerate(spectra):
        g_in[:, k, k] = s(f)
    for (a, b), func in (cross_psd or {}).items():
        i, j = excites.index(a), excites.index(b)
        g_in[:, i, j] = func(f)
        g_in[:, j, i] = np.conj(g_in[:, i, j])
    g_in = g_in * scales[:, None] * scales[None, :]  # to SI
    # Transfer from base acceleration to the response quantity.
    transfer = np.stack([model.frf(frequency, e, names, method=method, quantity=quantity,
                                   per="displacement")
                         for e in excites], axis=-1) / (-omega**2)[:, None, None]
    g_out = np.einsum("fri,fij,frj->fr", transfer, g_in, transfer.conj()).real
    spec = getattr(model, "spec", None)
    rotation = [parse_response(n, spec).is_rotation if spec is not None
                else names_rotation(n) for n in names]
    units = [quantity_unit(r, quantity) for r in rotation]
    g_out = g_out / np.array([unit_scale(u) for u in units]) ** 2
    rms, error, how = _rms(model, inputs, names, quantity, method, points, cross_psd, rtol,
                           f, g_out)
    return RandomResponse(frequency, np.column_stack([s(f) for s in spectra]), g_out,
                          tuple(excites), tuple(names), quantity, tuple(units),
                          np.array([s.grms for s in spectra]), rms, error,
                          input_units=tuple(input_unit(e) for e in excites), rms_method=how)


def _rms(model, inputs, names, quantity, method, points, cross_psd, rtol, f, g_out):
    """(rms, error estimate, method): adaptive at any size unless ``points`` is given (then
    Simpson on the output grid, no estimate) or the model has no ``spec`` to place panels."""
    if points is None and getattr(model, "spec", None) is not None:
        result = random_rms(model, inputs, names, quantity, method, rtol=rtol,
                            cross_psd=cross_psd)
        return result.rms, result.rms_error_estimate, result.method
    return (np.sqrt(integrate_on_grid(f, g_out)), np.full(len(names), np.nan),
            f"Simpson's rule in ln f on the output grid of {f.size} points (no error estimate)")
