"""Interactive (plotly) figures of a computed report: zoom, hover, log axes.

Built only from what `compute_report` stored: each `Section`'s CSV header and
columns (so every curve shown is a curve the CSV holds), the model (3D view)
and its mode shapes (animation).  No plotly.js here: `report.html` embeds it
once for the whole page.

Axis labels come from the CSV column names (``frequency_hz`` ->
"frequency [Hz]", ``error_x_deg_per_h`` -> "error x [deg/h]"); an axis is
logarithmic when its data are positive and span more than a decade, and a
log PSD axis stops 8 decades below its peak.
"""

from __future__ import annotations

import re
from typing import Sequence

import numpy as np

from .compute import ReportData
from .sections import Section

__all__ = ["column_label", "model_divs", "section_figure", "report_figures"]

#: CSV-name unit suffixes and how an axis label writes them, longest first.
_UNITS = (("_n_s_per_m", "N s/m"), ("_deg_per_h", "deg/h"), ("_g2_per_hz", "g²/Hz"),
          ("_m_per_s22_per_hz", "(m/s²)²/Hz"), ("_m_per_s2", "m/s²"), ("_per_hz", "1/Hz"),
          ("_hz", "Hz"), ("_deg", "deg"), ("_ratio", "1"), ("_g", "g"), ("_mm", "mm"), ("_m", "m"),
          ("_s", "s"), ("_rad", "rad"))
#: Decades shown below the peak of a logarithmic density axis.
FLOOR_DECADES = 8.0


def column_label(name: str) -> tuple[str, str]:
    """(words, unit) of a CSV column name.

    Examples
    --------
    >>> column_label("error_x_deg_per_h"), column_label("mstmm_abs_ratio")
    (('error x', 'deg/h'), ('mstmm abs', '1'))
    >>> column_label("damping_scale")
    ('damping scale', '1')
    """
    if name.endswith("_scale"):
        return name.replace("_", " "), "1"
    if name == "g2_per_hz":
        return "PSD", "g²/Hz"
    for suffix, unit in _UNITS:
        if name.endswith(suffix):
            return name[: -len(suffix)].replace("_", " "), unit
    return name.replace("_", " "), ""


def _axis(words: str, unit: str) -> str:
    return f"{words} [{unit}]" if unit else words


def _columns(section: Section) -> tuple[list[str], list[np.ndarray]]:
    """The section's columns split into 1-D arrays, one per header name."""
    arrays = []
    for column in section.columns:
        column = np.asarray(column, dtype=float)
        # (explicit widths: a table with no rows, a model without mounts, has shape (0, 3))
        arrays += [column] if column.ndim == 1 else list(
            column.reshape(column.shape[0], int(np.prod(column.shape[1:]))).T)
    header = list(section.header)
    if len(header) != len(arrays):
        raise ValueError(f"section {section.csv_name!r}: {len(header)} names for "
                         f"{len(arrays)} columns")
    return header, arrays


def _log_range(values: Sequence[np.ndarray], density: bool):
    """Log-axis range (log10 units) for positive data spanning > 1 decade (a density:
    any positive data), else None."""
    finite = np.concatenate([v[np.isfinite(v)] for v in values])
    if finite.size == 0 or np.any(finite <= 0) or (finite.max() / finite.min() < 10
                                                    and not density):
        return None
    top, bottom = np.log10(finite.max()), np.log10(finite.min())
    if density:
        bottom = max(bottom, top - FLOOR_DECADES)
    pad = 0.03 * (top - bottom)
    return [bottom - pad, top + pad]


def _style_axis(fig, values, which: str, density: bool = False, **where) -> None:
    span = _log_range(values, density)
    update = fig.update_xaxes if which == "x" else fig.update_yaxes
    if span is not None:
        # Labels at every decade, or at 1, 2 and 5 of each decade on a short span.
        update(type="log", range=span, exponentformat="power",
               dtick=1 if span[1] - span[0] > 3 else "D2", **where)
    update(showgrid=True, gridcolor="#e5e5e5", minor={"showgrid": True,
                                                      "gridcolor": "#f4f4f4"}, **where)


def section_figure(section: Section, number: int | None = None, title: bool = True):
    """A plotly figure of one report section, from its CSV columns.

    The first column is the x axis (for the damping study, the damping, with
    the scale factor in the hover); the others are curves.  Columns named
    ``*_phase_deg`` go to a second panel wrapped to ±180°.  ``number``
    renumbers the "Fig. N" of the title; ``title=False`` leaves it out (the
    report prints it as a heading).

    Examples
    --------
    >>> from mstmm.report.sections import Section
    >>> s = Section("Fig. 1: a PSD", None, "psd", ["frequency_hz", "g2_per_hz"],
    ...             [np.geomspace(10, 1000, 50), np.geomspace(1e-3, 1e-1, 50)])
    >>> fig = section_figure(s)
    >>> fig.layout.xaxis.type, fig.layout.yaxis.type, fig.layout.yaxis.title.text
    ('log', 'log', 'PSD [g²/Hz]')
    """
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots
    if section.csv_name == "shock-contacts":
        return _contact_timeline(section, number, title)
    header, arrays = _columns(section)
    xi = 1 if header[0].endswith("_scale") and len(header) > 2 else 0
    x = arrays[xi]
    curves = [i for i in range(len(header)) if i not in (0, xi)]
    phases = [i for i in curves if header[i].endswith("phase_deg")]
    levels = [i for i in curves if i not in phases]
    rows = 2 if phases else 1
    fig = make_subplots(rows=rows, cols=1, shared_xaxes=True, vertical_spacing=0.06,
                        row_heights=[0.65, 0.35] if phases else [1.0])
    hover = None
    if xi:
        hover = arrays[0]
    xwords, xunit = column_label(header[xi])
    categorical = header[xi] == "mount"
    labels = [f"mount {int(v)}" for v in x] if categorical else None
    for i in levels + phases:
        words, unit = column_label(header[i])
        y = arrays[i]
        if i in phases:
            y = (y + 180.0) % 360.0 - 180.0
        template = (f"{xwords} %{{x:.4g}} {xunit}<br>{words} %{{y:.4g}} {unit}"
                    + ("<br>scale %{customdata:.3g}" if hover is not None else "")
                    + "<extra></extra>")
        reference = "newton" in header[i]     # the independent method: dashed, on top
        if categorical:  # one bar per mount: mounts are not points on a continuous axis
            fig.add_trace(go.Bar(x=labels, y=y, name=_axis(words, unit),
                                 hovertemplate=f"%{{x}}<br>{words} %{{y:.4g}} {unit}"
                                 "<extra></extra>"), row=1, col=1)
            continue
        fig.add_trace(go.Scatter(x=x, y=y, name=_axis(words, unit),
                                 mode="lines+markers" if len(x) < 40 else "lines",
                                 line={"dash": "dash"} if reference else None,
                                 customdata=hover, hovertemplate=template,
                                 legendgroup=words.split(" ")[0]),
                      row=2 if i in phases else 1, col=1)
    density = any(header[i].endswith("_per_hz") for i in levels)
    if categorical:
        fig.update_layout(barmode="group")
    else:
        _style_axis(fig, [x], "x")
    _style_axis(fig, [arrays[i] for i in levels], "y", density, row=1, col=1)
    units = {column_label(header[i])[1] for i in levels}
    unit = next(iter(units)) if len(units) == 1 else ""
    if len(levels) == 1 and "_abs_" in header[levels[0]]:   # an FRF alone (beams: no NE)
        ylabel = _axis("|H|", unit)
    elif len(levels) == 1:
        ylabel = _axis(*column_label(header[levels[0]]))
    elif all("_abs_" in header[i] for i in levels):
        ylabel = _axis("|H|", unit)
    else:  # the words the curves share ("peak deflection" of x, y, z), not "value"
        names = [column_label(header[i])[0].split() for i in levels]
        common = []
        for shared in zip(*names):
            if len(set(shared)) > 1:
                break
            common.append(shared[0])
        ylabel = _axis("PSD" if density else (" ".join(common) or "response"), unit)
    fig.update_yaxes(title_text=ylabel, row=1, col=1)
    if phases:
        fig.update_yaxes(title_text="phase [deg]", range=[-185, 185], dtick=90, row=2, col=1)
    fig.update_xaxes(title_text=_axis(xwords, xunit), row=rows, col=1)
    heading = ""
    if title:
        heading = section.title if number is None else re.sub(r"^Fig\. \d+", f"Fig. {number}",
                                                               section.title)
    fig.update_layout(title={"text": heading, "font": {"size": 14}},
                      template="plotly_white",
                      height=560 if phases else 430, hovermode="x unified",
                      legend={"orientation": "h", "yanchor": "top", "y": -0.18 if not phases
                              else -0.12, "x": 0},
                      margin={"l": 70, "r": 20, "t": 60 if title else 20, "b": 40})
    return fig


def _contact_timeline(section: Section, number: int | None, title: bool):
    """The snubber contacts as a timeline: a bar per engagement on its mount axis's row,
    from closing to opening (ms), red beyond the positive travel and blue the negative,
    its peak force in the hover and as its label."""
    import plotly.graph_objects as go
    side, start, stop, depth, force = (np.asarray(c, float) for c in section.columns[1:6])
    names = [name.replace("joints.", "") for name in section.labels]
    end = float(np.nanmax(np.r_[stop, start, 0.0]))
    stop = np.where(np.isfinite(stop), stop, end)
    fig = go.Figure()
    for value, colour, word in ((1, "#d62728", "positive side"), (-1, "#1f77b4",
                                                                   "negative side")):
        rows = np.flatnonzero(side == value)
        fig.add_trace(go.Bar(
            y=[names[k] for k in rows], x=(stop - start)[rows], base=start[rows],
            orientation="h", name=word, marker_color=colour,
            text=[f"{force[k]:.3g} N" for k in rows], textposition="outside",
            customdata=np.stack([depth[rows], force[rows]], axis=1) if len(rows) else None,
            hovertemplate="%{y}<br>from %{base:.4g} ms, %{x:.3g} ms long<br>%{customdata[0]:.3g} mm "
                          "past the travel<br>peak force %{customdata[1]:.4g} N"
                          "<extra></extra>"))
    heading = ""
    if title:
        heading = section.title if number is None else re.sub(r"^Fig\. \d+", f"Fig. {number}",
                                                               section.title)
    fig.update_layout(title={"text": heading, "font": {"size": 14}}, template="plotly_white",
                      barmode="overlay", height=160 + 28 * max(len(set(names)), 1),
                      xaxis={"title": {"text": "time [ms]"}, "rangemode": "tozero"},
                      legend={"orientation": "h", "yanchor": "top", "y": -0.25, "x": 0},
                      margin={"l": 70, "r": 20, "t": 60 if title else 20, "b": 40})
    return fig


def report_figures(data: ReportData) -> list:
    """One plotly figure per section of ``data``, in order (none for a section that could
    not run)."""
    return [section_figure(s) for s in data.sections if not s.missing]


def model_divs(data: ReportData) -> tuple[str, str]:
    """HTML ``<div>``s (no plotly.js) of the 3D model and of the animated mode shapes.

    The modes are those of the report's table (below ``settings.modes_max_hz``);
    their hover gives the frequency, the dominant DOF and the energy shares.
    """
    from ..analyses.modal.tables import modal_tables
    from ..plots.model3d import model_html
    from ..plots.modes3d import modes_html
    spec = data.model.spec
    modes = data.model.mode_shapes(data.settings.modes_max_hz)
    model_div = model_html(spec, full_html=False, include_plotlyjs=False)
    if not len(modes.frequencies_hz):
        return model_div, ""
    return model_div, modes_html(spec, modes, modal_tables(spec, modes), full_html=False,
                                 include_plotlyjs=False)
