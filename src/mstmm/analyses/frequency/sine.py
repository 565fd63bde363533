"""Steady-state response to sinusoidal base motion: amplitude and phase."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ...environments import SineInput
from ...frequency import Frequency
from ...results.sine import SineResponse
from ...units import quantity_unit, unit_scale
from ..protocols import SupportsFrf
from .peaks import attach_peak_finder
from ..selection import names_rotation, parse_response

__all__ = ["SineResponse", "sine_response"]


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
    spec = getattr(model, "spec", None)
    units = [quantity_unit(parse_response(n, spec).is_rotation if spec is not None
                           else names_rotation(n), quantity) for n in names]
    scale = np.array([unit_scale(u) for u in units])

    def ratio_at(frequency: Frequency, chosen: list[str] = names) -> np.ndarray:
        h = model.frf(frequency, sine.excite, chosen, method=method, quantity=quantity,
                      per="displacement", squeeze=False)
        return h if sine.kind == "displacement" else h / (-frequency.omega**2)[:, None]

    ratio = ratio_at(sine.frequency)
    amplitude = np.abs(ratio) * sine.amplitude / scale
    result = SineResponse(sine, amplitude, np.degrees(np.angle(ratio)), tuple(names), quantity,
                          tuple(units))
    if not hasattr(model, "mode_count"):
        return result
    return attach_peak_finder(  # each refinement evaluates its own response only
        result, model, lambda f, i: np.abs(ratio_at(Frequency(f), [names[i]]))[:, 0]
        * sine.amplitude / scale[i], amplitude)
