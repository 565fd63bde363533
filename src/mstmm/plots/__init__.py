"""Matplotlib figures.  Each function takes ``ax=None`` and returns the figure.

New figures are `matplotlib.figure.Figure` objects, not pyplot figures: no
global state is touched, so a notebook's own figures and backend are left
alone (a Figure displays itself in Jupyter and saves with ``savefig``).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..units import DEG_PER_H

__all__ = ["new_figure", "plot_attitude_random", "plot_attitude_sine", "plot_frequency_response",
           "plot_input_spectrum", "plot_metric_vs_parameter", "plot_random_response",
           "plot_sine_response", "plot_study"]


def new_figure(rows: int = 1, cols: int = 1, figsize=(8, 4.5), **subplot_kw):
    """A Figure and its axes, without pyplot (see the module note)."""
    from matplotlib.figure import Figure
    fig = Figure(figsize=figsize, layout="constrained")
    axes = fig.subplots(rows, cols, **subplot_kw)
    return fig, axes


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
    if ax is None:
        fig, ax = new_figure(2, 1, figsize=(8, 6), sharex=True)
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
    if ax is None:
        fig, ax = new_figure(rows, 1, figsize=(8, 3.2 * rows + 0.6), sharex=True)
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
    ax = _axes(ax)
    f = result.frequency.hz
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


def plot_attitude_random(result, ax=None):
    """Spectral density of the attitude error rate under random vibration, per axis."""
    ax = _axes(ax)
    f = result.frequency.hz
    for k, axis in enumerate("xyz"):
        density = result.error_rate_density[:, k] * DEG_PER_H
        ax.semilogx(f, density, label=f"{axis}: mean {result.mean_error_rate[k] * DEG_PER_H:.4g}"
                    " deg/h")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("error-rate density [deg/h/Hz]")
    ax.set_title(f"{result.body}, {result.algorithm}, h = {result.interval * 1e3:g} ms",
                 fontsize="small")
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


def plot_study(dataset, variable: str, ax=None, select: dict | None = None):
    """A study result, drawn the way its sampling suggests.

    * random or Latin-hypercube sampling: a histogram with its summary;
    * a grid (or list) over one parameter: the variable against it, one line
      per entry of its extra dims (e.g. each mode, as in the paper's Fig. 12);
    * a grid over two parameters: a 2-D map.

    Parameters
    ----------
    dataset : xarray.Dataset
        From :func:`mstmm.studies.run_study`.
    variable : str
    select : dict, optional
        One entry of the variable's extra dims for histograms and maps, e.g.
        ``{"mode": 1}`` (default: the first).
    """
    from ..studies.summary import study_summary
    data = dataset[variable].where(dataset["error"] == "")
    units = data.attrs.get("units", "")
    label = f"{variable} [{units}]" if units else variable
    params = [str(p) for p in np.atleast_1d(dataset.attrs["parameters"])]
    shape = tuple(int(n) for n in np.atleast_1d(dataset.attrs.get("grid_shape", [])))
    extra = [d for d in data.dims if d != "point"]
    if ax is None:
        fig, ax = new_figure(figsize=(7, 4.5))
    fig = ax.figure
    sampling = dataset.attrs.get("sampling", "grid")
    if extra and (sampling in ("random", "lhs") or len(params) == 2):
        pick = select or {d: data[d].values[0] for d in extra}
        data = data.sel(pick)
        label += " (" + ", ".join(f"{k}={v}" for k, v in pick.items()) + ")"
    if sampling in ("random", "lhs"):
        values = data.values[np.isfinite(data.values)]
        ax.hist(values, bins=max(10, int(np.sqrt(len(values)))), color="C0", alpha=0.8)
        s = study_summary(dataset.assign({variable: data}), variable, sensitivity=False)
        ax.set_xlabel(label)
        ax.set_ylabel("points")
        ax.set_title(f"mean {s['mean']:.4g}, std {s['std']:.3g}, 5-95% "
                     f"[{s['p5']:.4g}, {s['p95']:.4g}], {s['failed']} failed of "
                     f"{s['points'] + s['failed']}", fontsize=9)
    elif len(params) == 2 and len(shape) == 2:
        x = dataset[params[1]].values.reshape(shape)[0]
        y = dataset[params[0]].values.reshape(shape)[:, 0]
        mesh = ax.pcolormesh(x, y, data.values.reshape(shape), shading="nearest")
        fig.colorbar(mesh, ax=ax, label=label)
        ax.set_xlabel(_axis_label(dataset, params[1]))
        ax.set_ylabel(_axis_label(dataset, params[0]))
        for values, set_scale in ((x, ax.set_xscale), (y, ax.set_yscale)):
            if np.all(values > 0) and values.max() / values.min() > 5:
                set_scale("log")
    else:
        x = dataset[params[0]].values
        order = np.argsort(x, kind="stable")
        lines = data.values.reshape(len(x), -1)
        names = [f"{extra[0]} {v}" for v in data[extra[0]].values] if extra else [None]
        for k in range(lines.shape[1]):
            ax.plot(x[order], lines[order, k], "o-", ms=3, label=names[k])
        if extra:
            ax.legend(fontsize=8, ncol=2)
        ax.set_xlabel(_axis_label(dataset, params[0]))
        ax.set_ylabel(label)
        if np.all(x > 0) and x.max() / x.min() > 5:
            ax.set_xscale("log")
    ax.grid(True, alpha=0.3)
    return fig


def _axis_label(dataset, name: str) -> str:
    attrs = dataset[name].attrs
    unit = attrs.get("units", "")
    kind = " (factor)" if attrs.get("mode") == "scale" else ""
    return f"{name}{kind} [{unit}]" if unit and unit != "1" else f"{name}{kind}"
