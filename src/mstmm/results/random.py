"""Random response: output PSDs, RMS and the vibration-reduction index verdict."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import SelectionError
from ..frequency import Frequency
from ..io import write_csv
from ..units import unit_suffix
from .._optional import optional_import
from ._base import Result, plot_with

__all__ = ["IndexVerdict", "RandomResponse"]


@dataclass(frozen=True)
class IndexVerdict(Result):
    """Pass/fail of a vibration-reduction index, with the numbers."""

    passed: bool
    rms: float
    rms_limit: float
    band_start_hz: float
    slope_db_per_octave: float
    required_slope_db_per_octave: float | None
    units: str
    response: str = ""

    def to_dict(self) -> dict:
        return dict(self.__dict__)

    def to_csv(self, path) -> None:
        """One row: the RMS and its limit in ``units``, the slope and the required slope
        (dB/octave), the band start (Hz) and the verdict (1 pass, 0 fail)."""
        u = unit_suffix(self.units)
        required = (np.nan if self.required_slope_db_per_octave is None
                    else self.required_slope_db_per_octave)
        write_csv(path, [f"rms_{u}", f"rms_limit_{u}", "slope_db_per_octave",
                         "required_slope_db_per_octave", "band_start_hz", "passed"],
                  [[self.rms], [self.rms_limit], [self.slope_db_per_octave], [required],
                   [self.band_start_hz], [float(self.passed)]])

    def plot(self, ax=None):
        """The RMS against its limit, verdict in the title; returns the figure."""
        return plot_with("summary.plot_index_verdict", self, ax=ax)

    def __str__(self) -> str:
        lines = [f"RMS {self.rms:.4g} {self.units} {'<' if self.rms < self.rms_limit else '>='} "
                 f"limit {self.rms_limit:g} {self.units}"]
        if self.required_slope_db_per_octave is not None:
            lines.append(f"PSD slope above {self.band_start_hz:g} Hz "
                         f"{self.slope_db_per_octave:.2f} dB/oct (required <= "
                         f"{-self.required_slope_db_per_octave:g} dB/oct)")
        who = f" {self.response}" if self.response else ""
        return f"{'PASS' if self.passed else 'FAIL'}{who}: " + "; ".join(lines)


@dataclass(frozen=True)
class RandomResponse(Result):
    """Output PSDs and RMS of responses to random base vibration.

    Attributes
    ----------
    frequency : Frequency
    input_psd : ndarray, shape (nf, ninputs)
        Input PSD in its own units (``input_units`` squared per Hz: g²/Hz for
        translations, (rad/s^2)²/Hz for rotations).
    output_psd : ndarray, shape (nf, nresp)
        In ``units`` squared per Hz (g²/Hz for translational accelerations).
    inputs, responses : tuple of str
    quantity : str
    units : tuple of str
        Unit of each response's amplitude; the PSD is that unit squared per Hz.
    input_rms : ndarray, shape (ninputs,)
        Exact (closed-form) RMS of each input spectrum.
    rms : ndarray, shape (nresp,)
        RMS of each response (the integral of its PSD, by the analysis).
    rms_method : str
        How the RMS was integrated (the adaptive quadrature and how its panels were
        placed, or the fixed grid given by ``points``).
    rms_error_estimate : ndarray, shape (nresp,), optional
        Estimated absolute error of ``rms`` when the integrator provides one.
    """

    frequency: Frequency
    input_psd: np.ndarray
    output_psd: np.ndarray
    inputs: tuple[str, ...]
    responses: tuple[str, ...]
    quantity: str
    units: tuple[str, ...]
    input_rms: np.ndarray
    rms: np.ndarray
    rms_error_estimate: np.ndarray | None = None
    input_units: tuple[str, ...] = ()
    rms_method: str = ""

    @property
    def three_sigma(self) -> np.ndarray:
        return 3 * self.rms

    def check(self, rms_limit: float, band_start_hz: float = 200.0,
              min_drop_db_per_octave: float | None = None, response: int = 0) -> IndexVerdict:
        """Vibration-reduction index: RMS below ``rms_limit`` (in this response's
        ``units``) and, optionally, the output PSD falling by at least
        ``min_drop_db_per_octave`` above ``band_start_hz``.

        The slope is the least-squares fit of 10 log10 G against log2 f over the
        band from ``band_start_hz`` to the top of the input spectrum.
        """
        f = self.frequency.hz
        band = f >= band_start_hz
        psd = self.output_psd[:, response]
        if band.sum() < 2 or np.any(psd[band] <= 0):
            raise SelectionError(f"no positive output PSD above {band_start_hz:g} Hz to fit "
                                 "a slope; lower the band start (--band-start)")
        slope = float(np.polyfit(np.log2(f[band]), 10 * np.log10(psd[band]), 1)[0])
        rms = float(self.rms[response])
        passed = rms < rms_limit
        if min_drop_db_per_octave is not None:
            passed = passed and slope <= -min_drop_db_per_octave
        return IndexVerdict(passed, rms, rms_limit, band_start_hz, slope, min_drop_db_per_octave,
                            self.units[response], self.responses[response])

    def to_dict(self) -> dict:
        out = {"frequency_hz": self.frequency.hz.tolist(), "inputs": list(self.inputs),
               "quantity": self.quantity,
               "input_rms": self.input_rms.tolist(),
               "input_psd": self.input_psd.T.tolist(),
               "responses": {name: {"units": unit, "rms": float(r), "three_sigma": 3 * float(r),
                                    "output_psd": self.output_psd[:, i].tolist()}
                             for i, (name, unit, r) in enumerate(zip(self.responses, self.units,
                                                                     self.rms))}}
        out["rms_method"] = self.rms_method
        if self.rms_error_estimate is not None:
            for name, e in zip(self.responses, self.rms_error_estimate):
                out["responses"][name]["rms_error_estimate"] = float(e)
        return out

    def to_csv(self, path) -> None:
        units = self.input_units or ("",) * len(self.inputs)
        header = ["frequency_hz", *[f"input_{n}_psd_{unit_suffix(u)}2_per_hz".replace("_2_", "_")
                                    for n, u in zip(self.inputs, units)],
                  *[f"{n}_psd_{unit_suffix(u)}2_per_hz" for n, u in zip(self.responses,
                                                                       self.units)]]
        write_csv(path, header, [self.frequency.hz, self.input_psd, self.output_psd])

    def to_xarray(self):
        """Output PSDs and RMS as an ``xarray.Dataset``."""
        xr = optional_import("xarray", "studies", feature="to_xarray()")
        return xr.Dataset(
            {"output_psd": (("frequency_hz", "response"), self.output_psd),
             "input_psd": (("frequency_hz", "input"), self.input_psd),
             "rms": ("response", self.rms), "units": ("response", list(self.units))},
            coords={"frequency_hz": self.frequency.hz, "response": list(self.responses),
                    "input": list(self.inputs)}, attrs={"quantity": self.quantity})

    def plot(self, ax=None, verdict=None):
        return plot_with("plot_random_response", self, ax=ax, verdict=verdict)
