"""Result objects: small frozen dataclasses that carry their frequency axis."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from ..frequency import Frequency
from ..io import write_csv
from ..units import unit_suffix
from .._optional import optional_import
from ._base import Result, plot_with
from .peaks import Peak, RefinablePeaks

__all__ = ["FrequencyResponse"]


@dataclass(frozen=True)
class FrequencyResponse(RefinablePeaks, Result):
    """Complex FRFs of several responses to one base excitation.

    Attributes
    ----------
    frequency : Frequency
    values : ndarray, shape (nf, nresp), complex
    responses : tuple of str
    excite : str
    quantity : str
    units : tuple of str
    method : str
    """

    frequency: Frequency
    values: np.ndarray
    responses: tuple[str, ...]
    excite: str
    quantity: str
    units: tuple[str, ...]
    method: str
    per: str = "displacement"
    #: Set by the analysis that computed the result: refines the peaks on the model.
    peak_finder: Callable[[], list[list[Peak]]] | None = field(default=None, repr=False,
                                                               compare=False)


    def to_dict(self) -> dict:
        """JSON-ready dictionary; the first response also fills ``re``/``im`` at top level."""
        out = {"frequency_hz": self.frequency.hz.tolist(), "excite": self.excite,
               "quantity": self.quantity, "per": self.per, "method": self.method,
               "responses": {name: {"units": unit, "re": self.values[:, i].real.tolist(),
                                    "im": self.values[:, i].imag.tolist()}
                             for i, (name, unit) in enumerate(zip(self.responses, self.units))}}
        first = out["responses"][self.responses[0]]
        out.update(response=self.responses[0], units=first["units"], re=first["re"],
                   im=first["im"])
        return out

    def to_csv(self, path: str | Path) -> None:
        """Write frequency, then re, im, magnitude and phase (deg) of each response."""
        header = ["frequency_hz"]
        columns = [self.frequency.hz]
        db = self.magnitude_db()
        for i, (name, unit, v) in enumerate(zip(self.responses, self.units, self.values.T)):
            u = unit_suffix(unit)
            header += [f"{name}.re_{u}", f"{name}.im_{u}", f"{name}.abs_{u}",
                       f"{name}.abs_db", f"{name}.phase_deg"]
            columns += [v.real, v.imag, np.abs(v), db[:, i], np.degrees(np.angle(v))]
        write_csv(path, header, columns)

    def magnitude_db(self) -> np.ndarray:
        """20 log10 |H| (dB re 1 of the FRF's unit), shape (nf, nresp); -inf where H = 0."""
        with np.errstate(divide="ignore"):
            return 20 * np.log10(np.abs(self.values))

    def to_xarray(self):
        """The FRFs as an ``xarray.DataArray`` (frequency_hz x response), units in attrs."""
        xr = optional_import("xarray", "studies", feature="to_xarray()")
        return xr.DataArray(self.values, dims=("frequency_hz", "response"),
                            coords={"frequency_hz": self.frequency.hz,
                                    "response": list(self.responses),
                                    "units": ("response", list(self.units))},
                            attrs={"excite": self.excite, "quantity": self.quantity,
                                   "method": self.method})

    def plot(self, ax=None, label: str | None = None, phase: bool = False, db: bool = False):
        """Magnitude (log axes, or dB) and, with ``phase``, the phase wrapped to ±180° on a
        second axis; returns the figure."""
        return plot_with("plot_frequency_response", [self], ax=ax,
                         labels=[label] if label else None, phase=phase, db=db)
