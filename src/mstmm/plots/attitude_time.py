"""Figure of the attitude error simulated in time."""

from __future__ import annotations

import numpy as np

from ..units import DEG_PER_H

__all__ = ["plot_attitude_time"]


def plot_attitude_time(result, ax=None):
    """Error magnitude history of each algorithm (deg) and the formula's drift line.

    Parameters
    ----------
    result : AttitudeTimeResult
    ax : matplotlib Axes, optional
    """
    from . import new_figure  # a Figure, no pyplot state
    if ax is None:
        _, ax = new_figure(figsize=(8, 4.5))
    t = result.time.seconds
    for i, name in enumerate(result.algorithms):
        rate = np.linalg.norm(result.mean_error_rate[i]) * DEG_PER_H
        ax.plot(t, np.degrees(np.linalg.norm(result.error[i], axis=-1)), color=f"C{i}",
                label=f"{name}: simulated {rate:.4g} deg/h")
        if result.formula_error_rate is not None:
            formula = np.linalg.norm(result.formula_error_rate[i])
            ax.plot(t, np.degrees(formula * (t - t[0])), "--", color=f"C{i}",
                    label=f"{name}: formula {formula * DEG_PER_H:.4g} deg/h")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("|attitude error| [deg]")
    ax.set_title(f"{result.body or 'platform'}, h = {result.interval * 1e3:g} ms"
                 + (f", {result.realisations} realisations" if result.realisations > 1 else ""),
                 fontsize="small")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax.figure
