"""Plots of transient results: response histories with the base input overlaid."""

from __future__ import annotations

import numpy as np

from ..analyses.selection import names_rotation

from ..units import STANDARD_GRAVITY

__all__ = ["plot_transient_response"]


def plot_transient_response(result, ax=None):
    """Histories of a :class:`~mstmm.results.transient.TransientResponse`.

    The base acceleration (translations in g) is drawn dashed on a twin axis,
    each response's peak is marked.  ``ax`` is a matplotlib Axes (a new
    figure if omitted); returns the figure.
    """
    from . import new_figure  # a Figure, no pyplot state
    if ax is None:
        _, ax = new_figure(figsize=(8, 4))
    t = result.time.seconds
    for i, (name, unit) in enumerate(zip(result.responses, result.units)):
        (line,) = ax.plot(t, result.history[:, i], label=f"{name} [{unit}]")
        ax.plot([result.peak_time_s[i]], [result.peak[i]], "o", color=line.get_color(),
                ms=4)
    ax.set_xlabel("time [s]")
    units = sorted(set(result.units))
    ax.set_ylabel(f"{result.quantity.replace('_', ' ')} [{', '.join(units)}]")
    ax.grid(True, alpha=0.3)
    twin = ax.twinx()
    for j, name in enumerate(result.inputs):
        rotation = names_rotation(name)
        scale, unit = (1.0, "rad/s^2") if rotation else (STANDARD_GRAVITY, "g")
        twin.plot(t, np.asarray(result.input_history)[:, j] / scale, "--", color="0.5",
                  label=f"input {name} [{unit}]")
    twin.set_ylabel("base acceleration [" + ", ".join(sorted(
        {"rad/s^2" if names_rotation(n) else "g" for n in result.inputs})) + "]")
    lines = ax.get_legend_handles_labels()
    more = twin.get_legend_handles_labels()
    ax.legend(lines[0] + more[0], lines[1] + more[1], fontsize="small", framealpha=0.9)
    ax.set_title(f"{', '.join(result.responses)}: {result.quantity.replace('_', ' ')} under "
                 f"{', '.join(result.inputs)} ({result.method} route)", fontsize="medium")
    return ax.figure
