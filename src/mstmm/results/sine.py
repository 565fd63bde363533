"""Steady-state sine response: amplitude and phase of each response."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..environments import SineInput
from ..frequency import Frequency
from ..io import write_csv
from ..units import unit_suffix
from .._optional import optional_import
from ._base import Result, plot_with
from .peaks import Peak, RefinablePeaks

__all__ = ["SineResponse"]


@dataclass(frozen=True)
class SineResponse(RefinablePeaks, Result):
    """Response amplitudes and phases to a sine input.

    For w(t) = W sin(Ωt + α) the response is y(t) = Y sin(Ωt + α + φ).
    ``phase_deg`` φ is measured from the input as it was given (displacement
    or acceleration).  ``amplitude`` is in ``units`` (g for translational
    accelerations, SI otherwise).
    """

    sine: SineInput
    amplitude: np.ndarray   # (nf, nresp)
    phase_deg: np.ndarray   # (nf, nresp)
    responses: tuple[str, ...]
    quantity: str
    units: tuple[str, ...]
    #: Set by the analysis that computed the result: refines the peaks on the model.
    peak_finder: Callable[[], list[list[Peak]]] | None = field(default=None, repr=False,
                                                               compare=False)

    @property
    def frequency(self) -> Frequency:
        return self.sine.frequency

    def to_dict(self) -> dict:
        out = {"frequency_hz": self.frequency.hz.tolist(), "excite": self.sine.excite,
               "input_amplitude": self.sine.amplitude, "input_kind": self.sine.kind,
               "quantity": self.quantity, "responses": {}}
        for i, (name, unit) in enumerate(zip(self.responses, self.units)):
            entry = {"units": unit, "amplitude": self.amplitude[:, i].tolist(),
                     "phase_deg": self.phase_deg[:, i].tolist()}
            if unit == "g":  # kept from when amplitudes were SI: the same numbers, in g
                entry["amplitude_g"] = entry["amplitude"]
            out["responses"][name] = entry
        return out

    def to_csv(self, path) -> None:
        header = ["frequency_hz"]
        for n, unit in zip(self.responses, self.units):
            header += [f"{n}_amplitude_{unit_suffix(unit)}", f"{n}_phase_deg"]
        cols = [self.frequency.hz]
        for i in range(len(self.responses)):
            cols += [self.amplitude[:, i], self.phase_deg[:, i]]
        write_csv(path, header, cols)

    def to_xarray(self):
        """Amplitude and phase as an ``xarray.Dataset`` (frequency_hz x response)."""
        xr = optional_import("xarray", "studies", feature="to_xarray()")
        coords = {"frequency_hz": self.frequency.hz, "response": list(self.responses)}
        return xr.Dataset(
            {"amplitude": (("frequency_hz", "response"), self.amplitude),
             "phase_deg": (("frequency_hz", "response"), self.phase_deg),
             "units": ("response", list(self.units))},
            coords=coords, attrs={"excite": self.sine.excite, "quantity": self.quantity})

    def plot(self, ax=None):
        return plot_with("plot_sine_response", self, ax=ax)
