"""The temperature envelope as HTML: one row per operating temperature (no numerics)."""

from __future__ import annotations

import html

from .envelope import CHECKS, MODES_SHOWN, Envelope

__all__ = ["envelope_html"]


def _word(passed: bool | None) -> str:
    return {True: "PASS", False: "<b>FAIL</b>", None: "–"}[passed]


def _ratio(value: float) -> str:
    return "–" if value != value else f"{value:.3g}"


def _peak(value: float, unit: str) -> str:
    return "not computed" if value != value else f"{value:.3g} {html.escape(unit)}"


def envelope_html(envelope: Envelope, csv_name: str) -> str:
    """The envelope table, its summary and the CSV it is in."""
    rows = []
    for i, q in enumerate(envelope.points):
        modes = ", ".join(f"{f:.2f}" for f in q.frequencies_hz[:MODES_SHOWN])
        mark = " class='governs'" if i == envelope.governing else ""
        rows.append(
            f"<tr{mark}><td>{html.escape(q.name)}</td><td>{modes}</td>"
            f"<td>{q.peak_transmissibility:.3g} at {q.peak_hz:.3g} Hz</td>"
            f"<td>{q.index.rms:.3g} {html.escape(q.index.units)}</td>"
            f"<td>{_word(q.passed('index'))}</td>"
            f"<td>{_peak(q.shock_peak, q.shock_unit)}</td>"
            f"<td>{_word(q.passed('shock'))} ({_ratio(q.ratios['shock'])})</td>"
            f"<td>{_word(q.passed('overload'))} ({_ratio(q.ratios['overload'])})</td>"
            f"<td>{_word(q.overall)}</td></tr>")
    governs = envelope.points[envelope.governing].name if envelope.governing_check else "–"
    return (
        "<h2>Temperature envelope: the verdicts at the operating "
        "temperatures</h2>"
        f"<p><b>{html.escape(envelope.summary)}</b></p>"
        f"<table><tr><th>temperature</th><th>lowest {MODES_SHOWN} natural frequencies [Hz]"
        f"</th><th>peak transmissibility [{html.escape(envelope.unit)}]</th><th>rms</th>"
        "<th>index</th><th>shock peak</th><th>shock travel (peak / travel)</th><th>overload "
        "travel (deflection / travel)</th><th>all checks</th></tr>" + "".join(rows)
        + "</table><p class='caption'>Each row is the model at that temperature, its mounts' "
        "temperature tables interpolated (the figures above are at the model's own "
        f"temperature). The summary is the worst over the temperatures; {html.escape(governs)} "
        f"governs ({html.escape(CHECKS.get(envelope.governing_check, 'nothing judged'))}, "
        "marked), the check with the largest demand over capacity (RMS / limit, required / "
        "found PSD slope, deflection / travel; 1 or more fails). Data: "
        f"<code>{html.escape(csv_name)}</code></p>")
