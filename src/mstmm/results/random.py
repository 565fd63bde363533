"""Random response: output PSDs, RMS and the vibration-reduction index verdict."""

from __future__ import annotations

import dataclasses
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
    """Pass/fail of a vibration-reduction index, with the numbers.

    Each criterion is judged only when it is asked for and can be formed: the RMS
    against ``rms_limit`` (None: not asked), the PSD slope above ``band_start_hz``
    against ``required_slope_db_per_octave`` (None: not asked).  The slope cannot
    be formed when the output PSD has fewer than two points in the band or is 0
    there (attenuated below the range of a double); it is then NaN, ``slope_note``
    says why and the verdict rests on the RMS alone.  ``passed`` is None when no
    criterion could be judged.
    """

    passed: bool | None
    rms: float
    rms_limit: float | None
    band_start_hz: float
    slope_db_per_octave: float
    required_slope_db_per_octave: float | None
    units: str
    response: str = ""
    slope_note: str = ""

    @property
    def rms_passed(self) -> bool | None:
        """RMS below the limit (None when no limit was given)."""
        return None if self.rms_limit is None else bool(self.rms < self.rms_limit)

    @property
    def slope_passed(self) -> bool | None:
        """The PSD falls by the required dB/octave (None: not asked, or not formed)."""
        if self.required_slope_db_per_octave is None or not np.isfinite(
                self.slope_db_per_octave):
            return None
        return bool(self.slope_db_per_octave <= -self.required_slope_db_per_octave)

    def to_dict(self) -> dict:
        return dict(self.__dict__, rms_passed=self.rms_passed, slope_passed=self.slope_passed)

    def to_csv(self, path) -> None:
        """One row: the RMS and its limit in ``units``, the slope and the required slope
        (dB/octave), the band start (Hz) and the verdict (1 pass, 0 fail); NaN where a
        criterion is not asked for or cannot be formed."""
        u = unit_suffix(self.units)
        required = (np.nan if self.required_slope_db_per_octave is None
                    else self.required_slope_db_per_octave)
        limit = np.nan if self.rms_limit is None else self.rms_limit
        passed = np.nan if self.passed is None else float(self.passed)  # NaN: not judged
        write_csv(path, [f"rms_{u}", f"rms_limit_{u}", "slope_db_per_octave",
                         "required_slope_db_per_octave", "band_start_hz", "passed"],
                  [[self.rms], [limit], [self.slope_db_per_octave], [required],
                   [self.band_start_hz], [passed]])

    def plot(self, ax=None):
        """The RMS against its limit, verdict in the title; returns the figure."""
        return plot_with("summary.plot_index_verdict", self, ax=ax)

    def __str__(self) -> str:
        lines = []
        if self.rms_limit is not None:
            lines.append(f"RMS {self.rms:.4g} {self.units} "
                         f"{'<' if self.rms < self.rms_limit else '>='} limit "
                         f"{self.rms_limit:g} {self.units}")
        if self.required_slope_db_per_octave is not None:
            where = f"PSD slope above {self.band_start_hz:g} Hz"
            lines.append(f"{where} not judged: {self.slope_note}" if self.slope_note else
                         f"{where} {self.slope_db_per_octave:.2f} dB/oct (required <= "
                         f"{-self.required_slope_db_per_octave:g} dB/oct)")
        who = f" {self.response}" if self.response else ""
        word = {True: "PASS", False: "FAIL", None: "NOT JUDGED"}[self.passed]
        return f"{word}{who}: " + "; ".join(lines)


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

    def check(self, rms_limit: float | None, band_start_hz: float = 200.0,
              min_drop_db_per_octave: float | None = None, response: int = 0) -> IndexVerdict:
        """Vibration-reduction index: RMS below ``rms_limit`` (in this response's
        ``units``; None: not judged) and, optionally, the output PSD falling by at least
        ``min_drop_db_per_octave`` above ``band_start_hz``.

        The slope is the least-squares fit of 10 log10 G against log2 f over the
        band from ``band_start_hz`` to the top of the input spectrum.  Where it
        cannot be formed (fewer than two points in the band, or a PSD of 0 there)
        the verdict says why and rests on the RMS (see :class:`IndexVerdict`).

        Raises
        ------
        SelectionError
            For a limit that is not finite and > 0, a band start that is not finite
            and > 0 Hz, or a required drop that is not finite.
        """
        if rms_limit is not None and not (0 < rms_limit < np.inf):
            raise SelectionError(f"rms_limit {rms_limit!r}: give a finite limit > 0")
        if not (0 < band_start_hz < np.inf):
            raise SelectionError(f"band_start_hz {band_start_hz!r}: give the start of the "
                                 "falling-PSD band as a finite frequency > 0 Hz, e.g. 200")
        if min_drop_db_per_octave is not None and not np.isfinite(min_drop_db_per_octave):
            raise SelectionError(f"min_drop_db_per_octave {min_drop_db_per_octave!r}: give "
                                 "a finite fall in dB/octave, e.g. 6")
        slope, note = self._slope(band_start_hz, response)
        rms = float(self.rms[response])
        verdict = IndexVerdict(None, rms, None if rms_limit is None else float(rms_limit),
                               float(band_start_hz), slope, min_drop_db_per_octave,
                               self.units[response], self.responses[response], note)
        judged = [v for v in (verdict.rms_passed, verdict.slope_passed) if v is not None]
        return dataclasses.replace(verdict, passed=all(judged) if judged else None)

    def _slope(self, band_start_hz: float, response: int) -> tuple[float, str]:
        """Fitted dB/octave above ``band_start_hz``, or NaN and why it cannot be formed."""
        f = self.frequency.hz
        band = f >= band_start_hz
        psd = self.output_psd[band, response]
        if band.sum() < 2:
            return np.nan, (f"the output PSD has {int(band.sum())} point(s) at or above "
                            f"{band_start_hz:g} Hz (the input spectrum ends at "
                            f"{f.max():g} Hz); lower the band start (--band-start)")
        zero = ~(psd > 0)
        if zero.any():
            return np.nan, (f"the output PSD is 0 at {int(zero.sum())} of its {psd.size} "
                            f"points above {band_start_hz:g} Hz (attenuated below the range "
                            "of a double, or not driven), so it has no slope in dB")
        return float(np.polyfit(np.log2(f[band]), 10 * np.log10(psd), 1)[0]), ""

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
