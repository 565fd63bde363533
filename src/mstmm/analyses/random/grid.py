"""PSD arithmetic shared by the random-vibration analyses: grids, input scaling, integrals."""

from __future__ import annotations

from typing import Sequence

import numpy as np
import scipy.integrate

from ...environments import RandomSpectrum
from ...frequency import Frequency
from ...units import STANDARD_GRAVITY
from ..selection import parse_excitation

__all__ = ["DEFAULT_POINTS", "analysis_grid", "input_scale", "input_unit", "integrate_on_grid"]

#: Size of the log integration grid of every random analysis (random, attitude, report,
#: study metrics): one default, so a study point equals the direct analysis.
DEFAULT_POINTS = 4000


def analysis_grid(spectra: Sequence[RandomSpectrum], points: int = DEFAULT_POINTS) -> Frequency:
    """Log grid over the union of the spectra's ranges, breakpoints included."""
    lo = min(s.frequency_hz[0] for s in spectra)
    hi = max(s.frequency_hz[-1] for s in spectra)
    grid = np.geomspace(lo, hi, points)
    return Frequency(np.unique(np.concatenate([grid, *[s.frequency_hz for s in spectra]])))


def input_scale(excite: str) -> float:
    """SI per PSD unit: g for translational inputs, 1 for rotational ones (rad/s²)."""
    return STANDARD_GRAVITY if parse_excitation(excite) < 3 else 1.0


def input_unit(excite: str) -> str:
    """Amplitude unit of an input PSD: ``g`` for translations, ``rad/s^2`` for rotations."""
    return "g" if parse_excitation(excite) < 3 else "rad/s^2"


def integrate_on_grid(frequency_hz: np.ndarray, psd: np.ndarray) -> np.ndarray:
    """∫ psd df along axis 0 by Simpson's rule in ln f."""
    return scipy.integrate.simpson(psd * frequency_hz.reshape((-1,) + (1,) * (psd.ndim - 1)),
                                   x=np.log(frequency_hz), axis=0)
