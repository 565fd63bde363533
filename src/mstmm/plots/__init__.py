"""Matplotlib figures.  Each function takes ``ax=None`` and returns the figure.

New figures are `matplotlib.figure.Figure` objects, not pyplot figures: no
global state is touched, so a notebook's own figures and backend are left
alone (a Figure displays itself in Jupyter and saves with ``savefig``).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from .._optional import require
from ..units import DEG_PER_H

# Every figure, and so every result's plot(), comes through this package: one clear
# error, naming the extra, when matplotlib or plotly is missing.
require("plots", feature="figures (mstmm.plots)")

__all__ = ["PSD_FLOOR_DECADES", "new_figure", "plot_attitude_random", "plot_attitude_sine",
           "plot_frequency_response", "plot_input_spectrum", "plot_metric_vs_parameter",
           "plot_random_response", "plot_sine_response", "plot_study", "readable_log_axis",
           "wrap_phase"]


def new_figure(rows: int = 1, cols: int = 1, figsize=(8, 4.5), **subplot_kw):
    """A Figure and its axes, without pyplot (see the module note)."""
    from matplotlib.figure import Figure
    fig = Figure(figsize=figsize, layout="constrained")
    axes = fig.subplots(rows, cols, **subplot_kw)
    return fig, axes


#: Decades a PSD axis shows below its peak.
PSD_FLOOR_DECADES = 8.0


def _plain(value, _pos=None) -> str:
    """A log tick label as a plain number where that reads better (0.01 ... 10000)."""
    if value <= 0:
        return ""
    if 1e-3 <= value < 1e5:
        return f"{value:g}"
    exponent = int(np.floor(np.log10(value) + 1e-9))
    mantissa = value / 10.0**exponent
    head = "" if abs(mantissa - 1) < 1e-9 else f"{mantissa:g}×"
    return f"${head}10^{{{exponent}}}$"


def readable_log_axis(axis, values=None) -> None:
    """Tick labels of a log axis: every decade as a plain number, and 2 and 5 of each
    decade on a span shorter than 2.5 decades (matplotlib alone labels nothing there, or
    labels in exponents)."""
    from matplotlib import ticker
    low, high = axis.get_view_interval()
    if values is not None:
        positive = np.asarray(values)[np.asarray(values) > 0]
        if positive.size:
            low, high = positive.min(), positive.max()
    axis.set_major_locator(ticker.LogLocator(base=10, numticks=12))
    axis.set_major_formatter(ticker.FuncFormatter(_plain))
    short = high > 0 and low > 0 and np.log10(high / low) < 2.5
    axis.set_minor_locator(ticker.LogLocator(base=10, subs=range(2, 10), numticks=12))
    axis.set_minor_formatter(ticker.FuncFormatter(
        lambda v, pos: _plain(v) if short and round(v / 10 ** np.floor(np.log10(v) + 1e-9))
        in (2, 5) else ""))


def _legend(ax) -> None:
    """A legend that does not cover the curves: outside, below the plot, on a figure with
    constrained layout (those this module makes); else ``loc="best"`` with a light frame."""
    handles, labels = ax.get_legend_handles_labels()
    if not handles:
        return
    fig = ax.figure
    from matplotlib.layout_engine import ConstrainedLayoutEngine
    if isinstance(fig.get_layout_engine(), ConstrainedLayoutEngine):
        fig.legend(handles, labels, loc="outside lower center", ncol=min(len(labels), 2),
                   fontsize="small", frameon=False)
    else:
        ax.legend(loc="best", framealpha=0.85, fontsize="small")


def _psd_limits(ax, curves) -> None:
    """A PSD axis from a floor ``PSD_FLOOR_DECADES`` below the peak (or the data's lowest
    value if higher) to a little above the peak."""
    values = np.concatenate([np.ravel(c) for c in curves])
    values = values[np.isfinite(values) & (values > 0)]
    if values.size:
        top = values.max()
        ax.set_ylim(max(values.min(), top * 10**-PSD_FLOOR_DECADES) / 1.5, top * 1.5)


def _frequency_axis(ax, f) -> None:
    ax.set_xlim(np.min(f), np.max(f))
    if ax.get_xscale() == "log":
        readable_log_axis(ax.xaxis, f)
    ax.set_xlabel("frequency [Hz]")


def wrap_phase(degrees: np.ndarray) -> np.ndarray:
    """Phase wrapped to [-180, 180) deg, with NaN where it jumps by a full turn (so a drawn
    line breaks there instead of crossing the axis).

    Examples
    --------
    >>> wrap_phase(np.array([170.0, 190.0, 200.0])).tolist()
    [170.0, nan, -160.0]
    """
    wrapped = (np.asarray(degrees, dtype=float) + 180.0) % 360.0 - 180.0
    jump = np.abs(np.diff(wrapped)) > 180.0
    out = wrapped.copy()
    out[1:][jump] = np.nan
    return out


def plot_frequency_response(results: Sequence, ax=None, labels: Sequence[str] | None = None,
                            phase: bool = False, db: bool = False):
    """Overlay the FRF magnitude (and, on request, the phase) of several results.

    Only the results given are drawn: pass a Newton–Euler result to overlay it.

    Parameters
    ----------
    results : sequence of FrequencyResponse
    ax : matplotlib Axes, or a pair of them with ``phase=True``, optional
        (magnitude axis, phase axis); new ones are made if omitted.
    labels : sequence of str, optional
        One per result; defaults to the method and response names.
    phase : bool
        Also draw the phase, wrapped to ±180° (lines broken at the wrap).
    db : bool
        Magnitude in dB (20 log10 |H|) on a linear axis instead of a log axis.

    Examples
    --------
    >>> import mstmm
    >>> model = mstmm.load(mstmm.example_path())
    >>> frf = model.frequency_response(mstmm.Frequency.from_range(1, 1000, 200, log=True),
    ...                                "base.y", "platform.y")
    >>> fig = plot_frequency_response([frf], db=True, phase=True)
    >>> [a.get_ylabel() for a in fig.axes]
    ['|H| [dB]', 'phase [deg]']
    """
    if ax is None:
        fig, ax = new_figure(2 if phase else 1, 1, figsize=(8, 6 if phase else 4.2),
                             sharex=True)
    mag_ax, phase_ax = (ax if phase else (ax, None))
    styles = ["-", "--", ":", "-."]
    for k, result in enumerate(results):
        for i, name in enumerate(result.responses):
            label = labels[k] if labels else f"{result.method}: {name}"
            if labels and len(result.responses) > 1:
                label = f"{label}: {name}"
            style = styles[k % len(styles)]
            f, h = result.frequency.hz, result.values[:, i]
            if db:
                with np.errstate(divide="ignore"):
                    mag_ax.semilogx(f, 20 * np.log10(np.abs(h)), style, label=label)
            else:
                mag_ax.loglog(f, np.abs(h), style, label=label)
            if phase_ax is not None:
                phase_ax.semilogx(f, wrap_phase(np.degrees(np.angle(h))), style, label=label)
    unit = results[0].units[0]
    db_unit = "dB" if unit == "1" else f"dB re 1 {unit}"
    plain = "|H| (ratio)" if unit == "1" else f"|H| [{unit}]"
    mag_ax.set_ylabel(f"|H| [{db_unit}]" if db else plain)
    if not db:
        readable_log_axis(mag_ax.yaxis, np.abs(results[0].values))
    mag_ax.grid(True, which="both", alpha=0.3)
    last = phase_ax if phase_ax is not None else mag_ax
    if phase_ax is not None:
        phase_ax.set_ylabel("phase [deg]")
        phase_ax.set_ylim(-185, 185)
        phase_ax.set_yticks([-180, -90, 0, 90, 180])
        phase_ax.grid(True, which="both", alpha=0.3)
        mag_ax.set_xlabel("")
    _frequency_axis(last, results[0].frequency.hz)
    if phase:
        mag_ax.set_xlabel("")
    mag_ax.set_title(f"{results[0].quantity} response to {results[0].excite}", fontsize=10)
    _legend(mag_ax)
    return mag_ax.figure


def _axes(ax, rows=1):
    if ax is None:
        fig, ax = new_figure(rows, 1, figsize=(8, 3.2 * rows + 1.0), sharex=True)
    return ax


def plot_random_response(result, ax=None, verdict=None):
    """Input and output PSDs on log-log axes, with their RMS in the legend; the PSD axis
    spans the data down to 8 decades below the peak."""
    ax = _axes(ax)
    f = result.frequency.hz
    for i, name in enumerate(result.inputs):
        ax.loglog(f, result.input_psd[:, i], "--", label=f"input {name}: "
                  f"{result.input_rms[i]:.3g} g rms")
    for i, name in enumerate(result.responses):
        unit = result.units[i]
        ax.loglog(f, result.output_psd[:, i], label=f"{name}: {result.rms[i]:.3g} {unit} rms")
    _psd_limits(ax, [result.input_psd, result.output_psd])
    _frequency_axis(ax, f)
    ax.set_ylabel(f"PSD [{result.units[0]}²/Hz]")
    ax.grid(True, which="both", alpha=0.3)
    _legend(ax)
    if verdict is not None:  # one verdict, or one per judged response
        verdicts = verdict if isinstance(verdict, (list, tuple)) else [verdict]
        ax.set_title("\n".join(str(v) for v in verdicts), fontsize="small")
    return ax.figure


def plot_input_spectrum(spectrum, ax=None):
    """A breakpoint PSD with its exact Grms."""
    ax = _axes(ax)
    f = np.geomspace(spectrum.frequency_hz[0], spectrum.frequency_hz[-1], 400)
    ax.loglog(f, spectrum(f), label=f"{spectrum.name or 'input'}: {spectrum.grms:.3g} Grms")
    ax.loglog(spectrum.frequency_hz, spectrum.level, "o", ms=4, label="breakpoints")
    _psd_limits(ax, [spectrum(f)])
    _frequency_axis(ax, f)
    readable_log_axis(ax.yaxis, spectrum(f))
    ax.set_ylabel("PSD [g²/Hz]")
    ax.grid(True, which="both", alpha=0.3)
    _legend(ax)
    return ax.figure


def plot_sine_response(result, ax=None):
    """Amplitude of each response across a sine sweep."""
    ax = _axes(ax)
    for i, name in enumerate(result.responses):
        ax.loglog(result.frequency.hz, result.amplitude[:, i], label=f"{name} [{result.units[i]}]")
    _frequency_axis(ax, result.frequency.hz)
    units = sorted(set(result.units))
    ax.set_ylabel(f"{result.quantity} amplitude [{', '.join(units)}]")
    ax.grid(True, which="both", alpha=0.3)
    _legend(ax)
    return ax.figure


def plot_attitude_sine(result, ax=None, natural_frequencies_hz=None):
    """Attitude error rate magnitude vs sine frequency, natural frequencies marked."""
    ax = _axes(ax)
    f = result.frequency.hz
    error = np.linalg.norm(result.error_rate, axis=1) * DEG_PER_H
    coning = np.linalg.norm(result.coning_rate, axis=1) * DEG_PER_H
    # A model with no coning (symmetric about the input) has a zero error: linear axis.
    plot = ax.loglog if np.any(error > 0) or np.any(coning > 0) else ax.semilogx
    plot(f, error, label=f"|error rate|, {result.algorithm}, h = {result.interval * 1e3:g} ms")
    plot(f, coning, ":", label="|true coning rate|")
    marked = False
    for fn in natural_frequencies_hz if natural_frequencies_hz is not None else []:
        ax.axvline(fn, color="grey", lw=0.6, alpha=0.6,
                   label=None if marked else "natural frequencies")
        marked = True
    _frequency_axis(ax, f)
    ax.set_ylabel("rate [deg/h]")
    ax.grid(True, which="both", alpha=0.3)
    _legend(ax)
    return ax.figure


def plot_attitude_random(result, ax=None):
    """Spectral density of the attitude error rate under random vibration, per axis."""
    ax = _axes(ax)
    f = result.frequency.hz
    for k, axis in enumerate("xyz"):
        density = result.error_rate_density[:, k] * DEG_PER_H
        ax.semilogx(f, density, label=f"{axis}: mean {result.mean_error_rate[k] * DEG_PER_H:.4g}"
                    " deg/h")
    _frequency_axis(ax, f)
    ax.set_ylabel("error-rate density [deg/h/Hz]")
    ax.set_title(f"{result.body}, {result.algorithm}, h = {result.interval * 1e3:g} ms",
                 fontsize="small")
    ax.grid(True, which="both", alpha=0.3)
    _legend(ax)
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
