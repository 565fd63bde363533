"""Shock response spectrum figure: log-log, with the required band when there is one."""

from __future__ import annotations

from typing import Sequence

import numpy as np

__all__ = ["plot_shock_spectrum"]


def plot_shock_spectrum(result, ax=None, which: Sequence[str] = ("maximax",)):
    """Draw a :class:`~mstmm.results.srs.ShockSpectrum` and return the figure.

    Parameters
    ----------
    result : ShockSpectrum
    ax : matplotlib Axes, optional
    which : sequence of {"maximax", "positive", "negative"}
    """
    from . import new_figure  # a Figure, no pyplot state
    if ax is None:
        _, ax = new_figure(figsize=(8, 5))
    f = result.frequency.hz
    styles = {"maximax": "-", "positive": "--", "negative": ":"}
    for i, (name, unit) in enumerate(zip(result.names, result.units)):
        for kind in which:
            ax.loglog(f, getattr(result, kind)[:, i], styles[kind], color=f"C{i}",
                      label=f"{name} {kind} [{unit}]")
    requirement = result.requirement
    if requirement is not None:
        grid = np.geomspace(requirement.frequency_hz[0], requirement.frequency_hz[-1], 200)
        lower, upper = requirement.band(grid)
        ax.fill_between(grid, lower, upper, color="grey", alpha=0.25,
                        label=f"required -{requirement.tolerance_db[0]:g}/"
                              f"+{requirement.tolerance_db[1]:g} dB")
        ax.loglog(grid, requirement(grid), "k-", lw=0.8, label=requirement.name or "required")
        verdict = result.check(0)
        ax.set_title(f"{result.names[0]}: {'passed' if verdict.all_passed else 'FAILED'}, "
                     f"worst margin {verdict.worst_margin_db:.2f} dB at "
                     f"{verdict.worst_frequency_hz:.4g} Hz", fontsize="small")
    ax.set_xlabel("natural frequency [Hz]")
    ax.set_ylabel(f"maximax absolute acceleration SRS, Q = {result.q:g} [g]")
    from matplotlib.ticker import LogLocator, ScalarFormatter
    for axis in (ax.xaxis, ax.yaxis):  # plain numbers (20, 50, 100), not 2x10^1
        axis.set_major_formatter(ScalarFormatter())
        axis.set_minor_formatter(ScalarFormatter() if axis is ax.yaxis else "")
    ax.yaxis.set_minor_locator(LogLocator(subs=(2, 3, 5)))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    return ax.figure
