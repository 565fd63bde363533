"""Lay out a computed report as one standalone HTML file (figures embedded), with CSVs.

No numerics here: `compute_report` did them.  By default the page is
interactive: the sections' curves as plotly figures (`report.interactive`),
the 3D model and the mode animation, with plotly.js embedded once so the
file opens offline.  ``static=True`` lays out the sections' matplotlib
figures as PNG images instead, for print; they are rendered by their own Agg
canvas (no pyplot), so a notebook's figures and backend are left alone.  Nothing is written until everything is computed; if writing fails
part-way, what was written is removed.
"""

from __future__ import annotations

import base64
import html
import io
from pathlib import Path
from typing import Callable

import numpy as np

from ..api import Model
from ..environments import RandomSpectrum
from ..io import atomic_write_text, write_csv
from .beam_checks import free_ends
from .compute import ReportData, ReportSettings, compute_report
from .envelope_html import envelope_html
from .sections import caption_html

__all__ = ["model_notes", "render_html", "write_report"]


def _png(fig) -> str:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    FigureCanvasAgg(fig)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, bbox_inches="tight")
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def _figure_html(section, interactive: bool) -> str:
    if not interactive:
        return (f"<img src='data:image/png;base64,{_png(section.figure)}' "
                f"alt='{html.escape(section.title)}'>")
    from .interactive import section_figure
    return section_figure(section, title=False).to_html(full_html=False, include_plotlyjs=False,
                                           config={"displaylogo": False})


def render_html(data: ReportData, csv_names: list[str], static: bool = False,
                views: tuple[str, str] = ("", "")) -> str:
    """The report page; ``csv_names`` are the file names of the sections' CSVs ("" for a
    section that could not run, which has none).

    ``static``: matplotlib PNGs instead of plotly figures.  ``views``: the HTML
    ``<div>`` elements of the 3D model and of the mode animation (interactive page only,
    from :func:`mstmm.report.interactive.model_divs`).
    """
    model, settings = data.model, data.settings
    interactive = not static
    sections = []
    for section, name in zip(data.sections, csv_names[1:]):
        if data.envelope is not None and section.csv_name == "envelope-transmissibility":
            sections.append(envelope_html(data.envelope, csv_names[-1]))
        if section.missing:   # could not run: its title and the one line saying why
            sections.append(f"<h2>{html.escape(section.title, quote=False)}</h2><p "
                            f"class='missing'>{caption_html(section.caption)}</p>")
            continue
        sections.append(f"<h2>{html.escape(section.title, quote=False)}</h2>"
                        f"{_figure_html(section, interactive)}<p "
                        f"class='caption'>{caption_html(section.caption)} Data: <code>{html.escape(name)}"
                        "</code></p>")
    model_view, modes_view = views if interactive else ("", "")
    shown = []
    if model_view:
        shown.append("<h2>The model in 3D</h2><p class='caption'>Every body is the box with "
                     "its mass and principal moments of inertia, at its centroid; markers are "
                     "joints and mounts (stiffness in the hover), lines the springs"
                     + (", thick lines the flexible beams" if model.spec.beams else "")
                     + ".</p>"
                     f"<div class='view'>{model_view}</div>")
    if modes_view:
        shown.append("<h2>Mode shapes (animated)</h2><p class='caption'>Pick a mode with the "
                     "slider, press play; the hover gives the frequency, the dominant DOF and "
                     "the energy shares. Shapes: body centroid motions in global axes"
                     + (" and the beams' deflected axes" if model.spec.beams else "")
                     + f", scaled to be visible.</p><div class='view'>{modes_view}</div>")
    views_html = "".join(shown)
    plotly_js = ""
    if interactive:
        from plotly.offline import get_plotlyjs
        plotly_js = f'<script type="text/javascript">{get_plotlyjs()}</script>'
    mode_table = _modes_html(data, csv_names[0])
    notes = "".join(f"<li>{html.escape(n)}</li>" for n in settings.notes)
    assumptions = (f'<div class="assumptions"><h3>Assumptions and illustrative parameters</h3>'
                   f"<ul>{notes}</ul></div>") if notes else ""
    title = html.escape(model.spec.title or str(model.spec.source))
    judged = (f"<table class='settings'><tr><th>judged response</th><td>"
              f"{html.escape(data.response)}</td></tr><tr><th>input (every analysis)</th><td>"
              f"{html.escape(settings.excite)}</td></tr>{_temperature_rows(data)}<tr><th>input PSD</th><td>"
              f"{html.escape(settings.psd_label or 'given by the caller')}</td></tr><tr><th>index "
              f"criterion</th><td>{html.escape(criterion(settings))}</td></tr>{_summary_row(data)}"
              f"<tr><th>{'index verdict at the model temperature' if data.envelope else 'verdict'}"
              "</th><td>"
              f"<b>{html.escape(data.verdict_text)}</b></td></tr><tr><th>sine amplitude</th><td>"
              f"{html.escape(settings.sine_amplitude)}</td></tr><tr><th>attitude update "
              f"interval</th><td>{settings.interval_s * 1e3:g} ms ({html.escape(settings.algorithm)}"
              f")</td></tr><tr><th>gyros on</th><td>{html.escape(settings.body)}</td></tr><tr><th>"
              f"damping study joint</th><td>{html.escape(data.joint)}</td></tr><tr><th>shock"
              f"</th><td>{settings.shock_peak_g:g} g, {settings.shock_duration_s * 1e3:g} ms "
              f"half-sine</td></tr><tr><th>overload</th><td>{settings.overload_g:g} g "
              f"sustained</td></tr></table>")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>mstmm report: {title}</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em;color:#222}}
img{{max-width:100%}} table{{border-collapse:collapse}} td,th{{border:1px solid #ccc;
padding:2px 8px;text-align:right}} .settings th{{text-align:left}} .caption{{color:#555;
font-size:90%}} .assumptions{{background:#fff6dd;border:1px solid #e0c060;padding:0.5em 1em}}
.plotly-graph-div{{margin:0.5em 0}} tr.governs td{{background:#fde8e8}} .missing{{
background:#fff6dd;border:1px solid #e0c060;padding:0.5em 1em}}</style>{plotly_js}</head>
<body><h1>mstmm report: {title}</h1>
<p>Model file <code>{html.escape(str(model.spec.source))}</code>; {_counts(model)}. Error
convention: computed minus true drift, body = global axes.</p>
{judged}
{assumptions}
{mode_table}
{_stiffness_html(model)}
{_temperature_note(data)}
{views_html}
{''.join(sections)}
<p class="caption">Generated by mstmm. MSTMM results use the Riccati (impedance) form;
{_reference_line(data)}</p></body></html>
"""


def _counts(model) -> str:
    """"2 bodies, 1 joint, 2 flexible beams": a beam's free end is no body."""
    bodies = len(model.spec.bodies) - len(free_ends(model))
    joints, beams = len(model.spec.joints), len(model.spec.beams)
    return (f"{bodies} {'body' if bodies == 1 else 'bodies'}, {joints} "
            f"joint{'' if joints == 1 else 's'}"
            + (f", {beams} flexible beam{'' if beams == 1 else 's'} (exact dynamic stiffness)"
               if beams else ""))


def _reference_line(data: ReportData) -> str:
    if not data.modes_note:
        return "Newton–Euler is the independent reference."
    return ("Newton–Euler, the independent reference, takes no flexible beams: the "
            "Wittrick–Williams count checks the natural frequencies instead.")


def _modes_html(data: ReportData, csv_name: str) -> str:
    """The natural frequencies: beside Newton–Euler's, or (beams) with the count's check."""
    heading = (f"<h2>Natural frequencies below {data.settings.modes_max_hz:g} Hz (base fixed, "
               "undamped)</h2>")
    data_line = f"Data: <code>{html.escape(csv_name)}</code>"
    if data.modes_note:
        rows = "".join(f"<tr><td>{i}</td><td>{_hz(f)}</td><td>{html.escape(d)}</td></tr>"
                       for i, f, _, d in data.modes_table)
        return (f"{heading}<table><tr><th>mode</th><th>MSTMM [Hz]</th><th>dominant motion"
                f"</th></tr>{rows}</table><p class='caption'>"
                f"{html.escape(data.modes_note)} {data_line}</p>")
    rows = "".join(
        f"<tr><td>{i}</td><td>{_hz(f)}</td><td>{_hz(r)}</td><td>{_rel(f, r)}</td>"
        f"<td>{html.escape(d)}</td></tr>" for i, f, r, d in data.modes_table)
    return (f"{heading}<table><tr><th>mode</th><th>MSTMM [Hz]</th><th>Newton–Euler "
            "[Hz]</th><th>relative difference</th><th>dominant motion</th></tr>"
            f"{rows}</table><p class='caption'>{data_line}</p>")


def _temperature_rows(data: ReportData) -> str:
    """The temperature the figures are at (a model with temperature tables)."""
    spec = data.model.spec
    if not spec.temperature_dependent:
        return ""
    source = (" (the model's reference_temperature)" if spec.temperature_c ==
              spec.reference_temperature_c else " (given)")
    return (f"<tr><th>temperature of the figures</th><td>{spec.temperature_c:g} degC{source}"
            "</td></tr>")


def _summary_row(data: ReportData) -> str:
    """The summary verdict: the worst over the operating temperatures."""
    if data.envelope is None:
        return ""
    return (f"<tr><th>verdict (worst over the operating temperatures)</th><td><b>"
            f"{html.escape(data.envelope.summary)}</b> (see the temperature envelope below)"
            "</td></tr>")


def _temperature_note(data: ReportData) -> str:
    if not data.temperature_note:
        return ""
    return f"<p class='caption'>{html.escape(data.temperature_note)}</p>"


def _stiffness_html(model) -> str:
    """Isolator groups: stiffness about the carried centre of mass, elastic centre, offset."""
    def vector(v) -> str:
        return "–" if v is None else ", ".join(f"{1e3 * x:.1f}" for x in v)
    if not model.spec.joints:   # (beams alone: no isolator group)
        return ""
    rows = []
    for name, g in model.isolator_stiffness().items():
        if len(next(j for j in model.spec.joints if j.name == name).mounts) < 2:
            continue
        k = np.diag(g.stiffness)
        rows.append(f"<tr><td>{html.escape(name)}</td><td>"
                    f"{'–' if g.carried_mass_kg is None else f'{g.carried_mass_kg:.4g}'}</td>"
                    f"<td>{vector(g.centre_of_mass_m)}</td><td>{vector(g.elastic_centre_m)}"
                    f"</td><td>{vector(g.offset_m)}</td><td>{g.coupling_at_centre_of_mass:.3g}"
                    f"</td><td>{'yes' if g.decoupled else 'no'}</td><td>"
                    f"{', '.join(f'{v:.3g}' for v in k)}</td></tr>")
    if not rows:
        return ""
    return ("<h2>Isolator groups: stiffness about the carried centre of mass</h2><table><tr>"
            "<th>group</th><th>carried [kg]</th><th>centre of mass [mm]</th><th>elastic "
            "centre [mm]</th><th>offset [mm]</th><th>coupling at CoM</th><th>decoupled</th>"
            "<th>diagonal of K [N/m, N m/rad]</th></tr>" + "".join(rows) + "</table><p "
            "class='caption'>Static stiffness (the first row of a table). Elastic centre: "
            "where the translation–rotation coupling block K<sub>tr</sub> is symmetric; "
            "decoupled when it vanishes there. Coupling = ‖K<sub>tr</sub>‖ / "
            "√(‖K<sub>tt</sub>‖ ‖K<sub>rr</sub>‖) about the centre of mass; the full 6x6 "
            "is in <code>mstmm check --json</code>.</p>")


def _hz(value: float) -> str:
    return "—" if value != value else f"{value:.4f}"


def _rel(ours: float, reference: float) -> str:
    if ours != ours or reference != reference:
        return "missing"
    return f"{abs(ours - reference) / reference:.1e}"


def criterion(settings: ReportSettings) -> str:
    """The vibration-reduction index the report judges, named as the paper's when it is."""
    defaults = ReportSettings()
    paper = (settings.rms_limit.replace(" ", "") == defaults.rms_limit.replace(" ", "")
             and settings.band_start_hz == defaults.band_start_hz
             and settings.min_drop_db_per_octave == defaults.min_drop_db_per_octave)
    return (f"RMS below {settings.rms_limit} and output PSD falling by at least "
            f"{settings.min_drop_db_per_octave:g} dB/oct above {settings.band_start_hz:g} Hz ("
            + ("the paper's criterion, applied by default" if paper else "as given") + ")")


def write_report(model: Model, spectrum: RandomSpectrum, output: str | Path,
                 settings: ReportSettings = ReportSettings(),
                 progress: Callable[[str], None] = lambda step: None,
                 static: bool = False) -> list[Path]:
    """Compute the paper's analysis and write ``output`` (HTML) plus one CSV per figure.

    Returns the paths written (the HTML first).  ``progress`` is called before each step.
    ``static``: a matplotlib-only page (PNG images, for print) instead of the
    interactive one (plotly figures, 3D model, mode animation).
    """
    output = Path(output)
    data = compute_report(model, spectrum, settings, progress)
    views = ("", "")
    if not static:
        from .interactive import model_divs
        progress("3D model and mode animation")
        views = model_divs(data)
    stem = output.with_suffix("")
    tables = [("modes", data.modes_header, data.modes_columns)] + [
        (s.csv_name, s.header, s.columns) for s in data.sections]
    if data.envelope is not None:   # last: render_html names it csv_names[-1]
        tables.append(("envelope", *data.envelope.table()))
    # A section that could not run has no CSV (its name is "" for render_html).
    paths = [None if not header else Path(f"{stem}-{name}.csv")
             for name, header, _ in tables]
    page = render_html(data, [p.name if p else "" for p in paths], static=static, views=views)
    written: list[Path] = []
    try:
        for path, (_, header, columns) in zip(paths, tables):
            if path is None:
                continue
            write_csv(path, list(header), list(columns))
            written.append(path)
        atomic_write_text(output, page)
    except BaseException:
        for path in written:
            path.unlink(missing_ok=True)
        raise
    return [output, *written]


def model_notes(source: str | Path) -> list[str]:
    """Paragraphs of the leading comment block of a model file (its stated assumptions)."""
    try:
        lines = Path(source).read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError):
        return []
    paragraphs, current = [], []
    for line in lines:
        if not line.startswith("#"):
            break
        text = line.lstrip("#").strip()
        if text:
            current.append(text)
        elif current:
            paragraphs.append(" ".join(current))
            current = []
    return paragraphs + ([" ".join(current)] if current else [])
