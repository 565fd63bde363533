"""Steady-state response to sinusoidal base motion: amplitude and phase."""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..environments import SineInput
from ..io import write_csv
from .random import STANDARD_GRAVITY, SupportsFrf

__all__ = ["SineResponse", "sine_response"]


@dataclass(frozen=True)
class SineResponse:
    """Response amplitudes and phases to a sine input.

    For w(t) = W sin(Ωt + α) the response is y(t) = Y sin(Ωt + α + φ).
    ``phase_deg`` φ is measured from the input as it was given (displacement
    or acceleration).  ``amplitude`` is in SI units; translational
    accelerations are also given in g by :meth:`to_dict`.
    """

    sine: SineInput
    amplitude: np.ndarray   # (nf, nresp)
    phase_deg: np.ndarray   # (nf, nresp)
    responses: tuple[str, ...]
    quantity: str
    units: tuple[str, ...]

    @property
    def frequency(self):
        return self.sine.frequency

    def to_dict(self) -> dict:
        out = {"frequency_hz": self.frequency.hz.tolist(), "excite": self.sine.excite,
               "input_amplitude": self.sine.amplitude, "input_kind": self.sine.kind,
               "quantity": self.quantity, "responses": {}}
        for i, (name, unit) in enumerate(zip(self.responses, self.units)):
            entry = {"units": unit, "amplitude": self.amplitude[:, i].tolist(),
                     "phase_deg": self.phase_deg[:, i].tolist()}
            if unit == "m/s^2":
                entry["amplitude_g"] = (self.amplitude[:, i] / STANDARD_GRAVITY).tolist()
            out["responses"][name] = entry
        return out

    def to_json(self) -> str:
        return json.dumps(self.to_dict())

    def to_csv(self, path) -> None:
        header = ["frequency_hz"]
        for n in self.responses:
            header += [f"{n}_amplitude", f"{n}_phase_deg"]
        cols = [self.frequency.hz]
        for i in range(len(self.responses)):
            cols += [self.amplitude[:, i], self.phase_deg[:, i]]
        write_csv(path, header, cols)

    def plot(self, ax=None):
        from ..plots import plot_sine_response
        return plot_sine_response(self, ax=ax)


def sine_response(model: SupportsFrf, sine: SineInput, responses: str | Sequence[str],
                  quantity: str = "acceleration", method: str = "mstmm") -> SineResponse:
    """Amplitude and phase of each response to a sine input (single frequency or sweep).

    Examples
    --------
    >>> import mstmm
    >>> from mstmm.environments import SineInput
    >>> model = mstmm.load(mstmm.example_path())
    >>> result = sine_response(model, SineInput.parse("1", "1 mm"), "platform.y", "displacement")
    >>> round(float(result.amplitude[0, 0]) * 1e3, 2)   # follows the base at 1 Hz
    1.0
    """
    names = [responses] if isinstance(responses, str) else list(responses)
    omega = sine.frequency.omega
    h = model.frf(sine.frequency, sine.excite, names, method=method, quantity=quantity)
    ratio = h if sine.kind == "displacement" else h / (-omega**2)[:, None]
    amplitude = np.abs(ratio) * sine.amplitude
    units = []
    for name in names:
        rot = name.split(".")[-1].startswith("r")
        units.append(("rad" if rot else "m") + {"displacement": "", "velocity": "/s",
                                                "acceleration": "/s^2"}[quantity])
    return SineResponse(sine, amplitude, np.degrees(np.angle(ratio)), tuple(names), quantity,
                        tuple(units))
