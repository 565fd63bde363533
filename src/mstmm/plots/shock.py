"""The shock history figure, zoomed on the part of the record where something happens."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_shock_history", "active_window"]


def active_window(result, fraction: float = 0.01) -> float:
    """End of the time window worth drawing, s: the last sample where any response still
    exceeds ``fraction`` of its peak, and at least twice the input's end.

    The automatic end time runs until the slowest mode has decayed below the
    tolerance, which can be hundreds of pulse durations; drawn in full, the pulse
    is a line at t = 0.

    Examples
    --------
    >>> import numpy as np, mstmm
    >>> from mstmm.environments import HalfSine
    >>> model = mstmm.Model.from_dict({
    ...     "bodies": {"m": {"mass": 1.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
    ...     "joints": {"k": {"connects": ["base", "m"], "at": [0, 0, 0],
    ...                      "stiffness": [4e4] * 6, "damping": [20] * 6}}})
    >>> result = model.transient(np.arange(0, 0.011, 1e-4), {"base.y": HalfSine.from_g(30, 0.01)},
    ...                          ["m.y"], end_s=2.0)
    >>> bool(0.02 <= active_window(result) < 1.0)      # decays at 10 /s: 1 % after ~0.46 s
    True
    """
    t = result.time.seconds
    size = np.abs(result.history)
    above = np.flatnonzero(np.any(size > fraction * size.max(axis=0, initial=0.0), axis=1))
    last = t[above[-1]] if above.size else t[-1]
    inputs = np.flatnonzero(np.any(np.asarray(result.input_history) != 0, axis=1))
    input_end = t[inputs[-1]] if inputs.size else t[0]
    return float(min(t[-1], max(last, t[0] + 2 * (input_end - t[0]))))


def plot_shock_history(result, ax=None):
    """:func:`~mstmm.plots.transient.plot_transient_response` on the :func:`active_window`,
    with the response and input axes sharing their zero; returns the figure."""
    from . import new_figure
    from .transient import plot_transient_response
    if ax is None:
        _, ax = new_figure(figsize=(8, 4))
    fig = plot_transient_response(result, ax=ax)
    end = active_window(result)
    ax.set_xlim(result.time.start, end)
    for axes in [a for a in fig.axes if a.bbox.bounds == ax.bbox.bounds]:
        low, high = axes.get_ylim()          # symmetric limits: the two zeros line up
        size = max(abs(low), abs(high))
        axes.set_ylim(-size, size)
    if end < result.time.seconds[-1]:
        ax.set_xlabel(f"time [s] (shown to {end:.3g} s of {result.time.seconds[-1]:.3g} s)")
    return fig
