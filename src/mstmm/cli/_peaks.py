"""What ``mstmm frf`` and ``sine`` say about a response's peak: the largest interior peak,
a range end that is higher (never called a peak), one frequency's value, or why there is
none."""

from __future__ import annotations

import numpy as np

from ._output import say

__all__ = ["no_peak", "say_peak"]


def no_peak(name: str, values, excite: str) -> None:
    """Say why a response has no peak: no response at all, or a curve flat to rounding."""
    from ..analyses.frequency.peaks import flat_to_rounding
    magnitude = np.abs(values)
    if not magnitude.any():
        say(f"{name}: no response to {excite} (|H| = 0 at every frequency: this input "
            "does not drive this DOF)")
    elif flat_to_rounding(magnitude):
        say(f"{name}: no peak: |H| is flat to rounding over the range (it varies by "
            f"{np.ptp(magnitude) / magnitude.max():.1e} of its value)")
    else:
        say(f"{name}: no peak in the range")


def say_peak(name: str, peaks, sampled, excite: str, label: str, text, grid_hz) -> None:
    """The response's largest interior peak (``label``, e.g. "|H|"; ``text(value)`` its
    value with the unit), never a range end or a grid point passed off as a peak."""
    if len(grid_hz) == 1:
        say(f"{name}: {label} = {text(abs(sampled[0]))} at {grid_hz[0]:.6g} Hz (one "
            "frequency: no peak is sought)")
        return
    interior = [p for p in peaks if not p.at_range_end]
    ends = [p for p in peaks if p.at_range_end]
    if interior:
        line = f"{name}: peak {label} = {text(interior[0].magnitude)} at " \
               f"{interior[0].frequency_hz:.6g} Hz"
        if ends and ends[0].magnitude > interior[0].magnitude:
            line += (f"; larger at the end of the range ({text(ends[0].magnitude)} at "
                     f"{ends[0].frequency_hz:.6g} Hz): widen --freq to see what lies beyond")
        say(line)
    elif ends:
        say(f"{name}: no peak inside the range: {label} is largest at its end, "
            f"{text(ends[0].magnitude)} at {ends[0].frequency_hz:.6g} Hz (it grows beyond "
            "the range); widen --freq to find the resonance")
    else:
        no_peak(name, sampled, excite)
