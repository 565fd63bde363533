"""Matplotlib figures.  Each function takes ``ax=None`` and returns the figure."""

from __future__ import annotations

from typing import Sequence

import numpy as np

__all__ = ["plot_frequency_response"]


def plot_frequency_response(results: Sequence, ax=None, labels: Sequence[str] | None = None):
    """Overlay FRF magnitude and phase of several :class:`FrequencyResponse` results.

    Parameters
    ----------
    results : sequence of FrequencyResponse
    ax : pair of matplotlib Axes, optional
        (magnitude axis, phase axis); new ones are made if omitted.
    labels : sequence of str, optional
        One per result; defaults to the method and response names.
    """
    import matplotlib.pyplot as plt
    if ax is None:
        fig, ax = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    mag_ax, phase_ax = ax
    styles = ["-", "--", ":", "-."]
    for k, result in enumerate(results):
        for i, name in enumerate(result.responses):
            label = labels[k] if labels else f"{result.method}: {name}"
            if labels and len(result.responses) > 1:
                label = f"{label}: {name}"
            style = styles[k % len(styles)]
            mag_ax.loglog(result.frequency.hz, np.abs(result.values[:, i]), style, label=label)
            phase_ax.semilogx(result.frequency.hz, np.degrees(np.angle(result.values[:, i])),
                              style, label=label)
    unit = results[0].units[0]
    mag_ax.set_ylabel(f"|H| [{unit}]")
    phase_ax.set_ylabel("phase [deg]")
    phase_ax.set_xlabel("frequency [Hz]")
    mag_ax.grid(True, which="both", alpha=0.3)
    phase_ax.grid(True, which="both", alpha=0.3)
    mag_ax.legend(fontsize="small")
    mag_ax.set_title(f"{results[0].quantity} response to {results[0].excite}")
    return mag_ax.figure
