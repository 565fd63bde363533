"""Random response: output PSD, RMS and the vibration-reduction index.

For base inputs u with one-sided cross-spectral matrix G_u(f) (diagonal when
the DOFs are uncorrelated) and transfer functions T(f) from input
acceleration to the response quantity, the output PSD is
G_y = T G_u Tᴴ; for one input G_y = |T|² G_u.  By Wiener–Khintchine at τ = 0
the mean square is ∫ G_y df.  The integral is taken by Simpson's rule in
ln f on a dense log grid that contains every breakpoint of the inputs.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Callable, Mapping, Protocol, Sequence

import numpy as np
import scipy.integrate

from ..environments import RandomSpectrum
from ..errors import SelectionError
from ..frequency import Frequency
from ..io import write_csv
from .frf import QUANTITIES
from .selection import parse_excitation

__all__ = ["IndexVerdict", "RandomResponse", "SupportsFrf", "random_response",
           "STANDARD_GRAVITY", "analysis_grid"]

from ..units import STANDARD_GRAVITY  # noqa: E402  (re-exported)


class SupportsFrf(Protocol):
    def frf(self, freq_hz, excite: str, response, method: str = ...,
            quantity: str = ...) -> np.ndarray: ...


def analysis_grid(spectra: Sequence[RandomSpectrum], points: int = 4000) -> Frequency:
    """Log grid over the union of the spectra's ranges, breakpoints included."""
    lo = min(s.frequency_hz[0] for s in spectra)
    hi = max(s.frequency_hz[-1] for s in spectra)
    grid = np.geomspace(lo, hi, points)
    return Frequency(np.unique(np.concatenate([grid, *[s.frequency_hz for s in spectra]])))


def input_scale(excite: str) -> float:
    """SI per PSD unit: g for translational inputs, 1 for rotational ones (rad/s²)."""
    return STANDARD_GRAVITY if parse_excitation(excite) < 3 else 1.0


def integrate_psd(frequency_hz: np.ndarray, psd: np.ndarray) -> np.ndarray:
    """∫ psd df along axis 0 by Simpson's rule in ln f."""
    return scipy.integrate.simpson(psd * frequency_hz.reshape((-1,) + (1,) * (psd.ndim - 1)),
                                   x=np.log(frequency_hz), axis=0)


@dataclass(frozen=True)
class IndexVerdict:
    """Pass/fail of a vibration-reduction index, with the numbers."""

    passed: bool
    rms: float
    rms_limit: float
    band_start_hz: float
    slope_db_per_octave: float
    required_slope_db_per_octave: float | None
    units: str

    def to_dict(self) -> dict:
        return dict(self.__dict__)

    def __str__(self) -> str:
        lines = [f"RMS {self.rms:.4g} {self.units} {'<' if self.rms < self.rms_limit else '>='} "
                 f"limit {self.rms_limit:g} {self.units}"]
        if self.required_slope_db_per_octave is not None:
            lines.append(f"PSD slope above {self.band_start_hz:g} Hz "
                         f"{self.slope_db_per_octave:.2f} dB/oct (required <= "
                         f"{-self.required_slope_db_per_octave:g} dB/oct)")
        return f"{'PASS' if self.passed else 'FAIL'}: " + "; ".join(lines)


@dataclass(frozen=True)
class RandomResponse:
    """Output PSDs and RMS of responses to random base vibration.

    Attributes
    ----------
    frequency : Frequency
    input_psd : ndarray, shape (nf, ninputs)
        Input PSD in its own units (g²/Hz for translations).
    output_psd : ndarray, shape (nf, nresp)
        In g²/Hz for translational accelerations; SI otherwise (see ``units``).
    inputs, responses : tuple of str
    quantity : str
    units : tuple of str
        Unit of each response's amplitude; the PSD is that unit squared per Hz.
    input_rms : ndarray, shape (ninputs,)
        Exact (closed-form) RMS of each input spectrum.
    """

    frequency: Frequency
    input_psd: np.ndarray
    output_psd: np.ndarray
    inputs: tuple[str, ...]
    responses: tuple[str, ...]
    quantity: str
    units: tuple[str, ...]
    input_rms: np.ndarray
    rms: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "rms", np.sqrt(integrate_psd(self.frequency.hz,
                                                              self.output_psd)))

    @property
    def three_sigma(self) -> np.ndarray:
        return 3 * self.rms

    def check(self, rms_limit: float, band_start_hz: float = 200.0,
              min_drop_db_per_octave: float | None = None, response: int = 0) -> IndexVerdict:
        """Vibration-reduction index: RMS below ``rms_limit`` and, optionally, the output
        PSD falling by at least ``min_drop_db_per_octave`` above ``band_start_hz``.

        The slope is the least-squares fit of 10 log10 G against log2 f over the
        band from ``band_start_hz`` to the top of the input spectrum.
        """
        f = self.frequency.hz
        band = f >= band_start_hz
        psd = self.output_psd[:, response]
        if band.sum() < 2 or np.any(psd[band] <= 0):
            raise SelectionError(f"no positive output PSD above {band_start_hz:g} Hz to fit "
                                 "a slope; lower band_start_hz")
        slope = float(np.polyfit(np.log2(f[band]), 10 * np.log10(psd[band]), 1)[0])
        rms = float(self.rms[response])
        passed = rms < rms_limit
        if min_drop_db_per_octave is not None:
            passed = passed and slope <= -min_drop_db_per_octave
        return IndexVerdict(passed, rms, rms_limit, band_start_hz, slope, min_drop_db_per_octave,
                            self.units[response])

    def to_dict(self) -> dict:
        out = {"frequency_hz": self.frequency.hz.tolist(), "inputs": list(self.inputs),
               "quantity": self.quantity,
               "input_rms": self.input_rms.tolist(),
               "input_psd": self.input_psd.T.tolist(),
               "responses": {name: {"units": unit, "rms": float(r), "three_sigma": 3 * float(r),
                                    "output_psd": self.output_psd[:, i].tolist()}
                             for i, (name, unit, r) in enumerate(zip(self.responses, self.units,
                                                                     self.rms))}}
        return out

    def to_json(self) -> str:
        return json.dumps(self.to_dict())

    def to_csv(self, path) -> None:
        header = ["frequency_hz", *[f"input_{n}" for n in self.inputs],
                  *[f"{n}_psd" for n in self.responses]]
        write_csv(path, header, [self.frequency.hz, self.input_psd, self.output_psd])

    def plot(self, ax=None):
        from ..plots import plot_random_response
        return plot_random_response(self, ax=ax)


def random_response(model: SupportsFrf, inputs: Mapping[str, RandomSpectrum],
                    responses: str | Sequence[str], quantity: str = "acceleration",
                    method: str = "mstmm", points: int = 4000,
                    cross_psd: Mapping[tuple[str, str], Callable] | None = None
                    ) -> RandomResponse:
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
    points : int
        Size of the log integration grid.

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
    if quantity not in QUANTITIES:
        raise SelectionError(f"unknown quantity {quantity!r}; use one of {', '.join(QUANTITIES)}")
    frequency = analysis_grid(spectra, points)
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
    transfer = np.stack([model.frf(frequency, e, names, method=method, quantity=quantity)
                         for e in excites], axis=-1) / (-omega**2)[:, None, None]
    g_out = np.einsum("fri,fij,frj->fr", transfer, g_in, transfer.conj()).real
    units, out_scale = [], []
    for name in names:
        rotation = name.split(".")[-1].startswith("r")
        translational_acc = quantity == "acceleration" and not rotation
        suffix = {"displacement": "", "velocity": "/s", "acceleration": "/s^2"}[quantity]
        units.append("g" if translational_acc else ("rad" if rotation else "m") + suffix)
        out_scale.append(STANDARD_GRAVITY if translational_acc else 1.0)
    g_out = g_out / np.array(out_scale) ** 2
    return RandomResponse(frequency, np.column_stack([s(f) for s in spectra]), g_out,
                          tuple(excites), tuple(names), quantity, tuple(units),
                          np.array([s.grms for s in spectra]))
