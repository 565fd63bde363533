"""Figures of the results that have no frequency or time axis to draw against: RMS
integrals, verdicts and the energy shares of mode shapes (mount tables: `.mounts`)."""

from __future__ import annotations

import numpy as np

from . import _legend, new_figure, readable_log_axis

__all__ = ["plot_index_verdict", "plot_mode_energy", "plot_rms"]


def _axes(ax, figsize=(8, 4.5)):
    if ax is None:
        _, ax = new_figure(figsize=figsize)
    return ax


def plot_rms(result, ax=None):
    """Output PSDs on the adaptive integral's nodes, RMS and error bound in the legend."""
    ax = _axes(ax)
    for i, name in enumerate(result.responses):
        positive = result.output_psd[:, i] > 0
        ax.loglog(result.frequency_hz[positive], result.output_psd[positive, i], ".-", ms=2,
                  label=f"{name}: {result.rms[i]:.4g} {result.units[i]} rms "
                        f"(± {result.rms_error_estimate[i]:.1g})")
    ax.set_xlabel("frequency [Hz]")
    readable_log_axis(ax.xaxis, result.frequency_hz)
    ax.set_ylabel(f"PSD [({result.units[0]})²/Hz]")
    ax.set_title(f"{result.evaluations} evaluations", fontsize="small")
    ax.grid(True, which="both", alpha=0.3)
    _legend(ax)
    return ax.figure


def plot_index_verdict(verdict, ax=None):
    """The RMS as a bar against its limit (dashed), the verdict as the title."""
    ax = _axes(ax, figsize=(5, 3.5))
    ax.bar([verdict.response or "response"], [verdict.rms],
           color={True: "tab:green", False: "tab:red"}.get(verdict.passed, "tab:gray"))
    if verdict.rms_limit is not None:  # (None: the RMS was not judged)
        ax.axhline(verdict.rms_limit, ls="--", color="k", label=f"limit {verdict.rms_limit:g}")
    ax.set_ylabel(f"RMS [{verdict.units}]")
    ax.set_title(str(verdict), fontsize="small", wrap=True)
    _legend(ax)
    return ax.figure


def plot_mode_energy(modes, ax=None):
    """Kinetic-energy share of each body in each mode, stacked to 1."""
    ax = _axes(ax, figsize=(max(6.0, 0.45 * len(modes.frequencies_hz) + 2), 4.5))
    shares = np.array([modes.kinetic_energy_shares(k).sum(axis=1)
                       for k in range(len(modes.frequencies_hz))]).reshape(
                           len(modes.frequencies_hz), len(modes.bodies))
    x = np.arange(len(modes.frequencies_hz))
    bottom = np.zeros(len(x))
    for b, name in enumerate(modes.bodies):
        ax.bar(x, shares[:, b], bottom=bottom, label=name)
        bottom += shares[:, b]
    ax.set_xticks(x, [f"{f:.4g}" for f in modes.frequencies_hz], rotation=60, fontsize="small")
    ax.set_xlabel("natural frequency [Hz]")
    ax.set_ylabel("kinetic energy share [1]")
    ax.set_ylim(0, 1)
    _legend(ax)
    return ax.figure
