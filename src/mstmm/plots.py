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


def _axes(ax, rows=1):
    import matplotlib.pyplot as plt
    if ax is None:
        fig, ax = plt.subplots(rows, 1, sharex=True, figsize=(8, 3.2 * rows + 0.6))
    return ax


def plot_random_response(result, ax=None, verdict=None):
    """Input and output PSDs on log-log axes, with their RMS in the legend."""
    ax = _axes(ax)
    f = result.frequency.hz
    for i, name in enumerate(result.inputs):
        ax.loglog(f, result.input_psd[:, i], "--", label=f"input {name}: "
                  f"{result.input_rms[i]:.3g} g rms")
    for i, name in enumerate(result.responses):
        unit = result.units[i]
        ax.loglog(f, result.output_psd[:, i], label=f"{name}: {result.rms[i]:.3g} {unit} rms")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(f"PSD [{result.units[0]}²/Hz]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    if verdict is not None:
        ax.set_title(str(verdict), fontsize="small")
    return ax.figure


def plot_input_spectrum(spectrum, ax=None):
    """A breakpoint PSD with its exact Grms."""
    ax = _axes(ax)
    f = np.geomspace(spectrum.frequency_hz[0], spectrum.frequency_hz[-1], 400)
    ax.loglog(f, spectrum(f), label=f"{spectrum.name or 'input'}: {spectrum.grms:.3g} Grms")
    ax.loglog(spectrum.frequency_hz, spectrum.level, "o", ms=4)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("PSD [g²/Hz]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    return ax.figure


def plot_sine_response(result, ax=None):
    """Amplitude of each response across a sine sweep."""
    ax = _axes(ax)
    for i, name in enumerate(result.responses):
        ax.loglog(result.frequency.hz, result.amplitude[:, i], label=f"{name} [{result.units[i]}]")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(f"{result.quantity} amplitude")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    return ax.figure


def plot_attitude_sine(result, ax=None, natural_frequencies_hz=None):
    """Attitude error rate magnitude vs sine frequency, natural frequencies marked."""
    from .analyses.attitude import DEG_PER_H
    ax = _axes(ax)
    f = result.frequency_hz
    ax.loglog(f, np.linalg.norm(result.error_rate, axis=1) * DEG_PER_H,
              label=f"|error rate|, {result.algorithm}, h = {result.interval * 1e3:g} ms")
    ax.loglog(f, np.linalg.norm(result.coning_rate, axis=1) * DEG_PER_H, ":",
              label="|true coning rate|")
    for fn in natural_frequencies_hz if natural_frequencies_hz is not None else []:
        ax.axvline(fn, color="grey", lw=0.6, alpha=0.6)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("rate [deg/h]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    return ax.figure


def plot_metric_vs_parameter(x, y, xlabel: str, ylabel: str, ax=None):
    """A metric against one parameter (the paper's Fig. 12)."""
    ax = _axes(ax)
    ax.plot(x, y, "o-")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    return ax.figure
