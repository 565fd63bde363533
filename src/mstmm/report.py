"""``mstmm report``: one standalone HTML file reproducing the paper's analysis.

Figures are PNGs embedded as base64, so the file opens offline in any
browser; every curve is also written as CSV next to the report.
"""

from __future__ import annotations

import base64
import html
import io
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from .analyses.attitude import DEG_PER_H, attitude_error_random, attitude_error_sine
from .analyses.random import random_response
from .api import Model
from .environments import RandomSpectrum, SineInput
from .errors import SelectionError
from .frequency import Frequency
from .io import atomic_write_text, write_csv
from .model import BASE, scale_joint
from .topology import build_forest

__all__ = ["ReportSettings", "default_isolator_joint", "model_notes", "write_report"]


@dataclass(frozen=True)
class ReportSettings:
    """What the report computes; the defaults are the paper's cases."""

    excite: str = "base.y"
    body: str = "platform"
    response: str = ""                  # default: BODY.y
    frf_range_hz: tuple[float, float, int] = (1.0, 2000.0, 1500)
    sine_range_hz: tuple[float, float, int] = (10.0, 2000.0, 800)
    sine_amplitude: str = "0.2 mm"
    interval_s: float = 0.02
    algorithm: str = "uncompensated"
    rms_limit_g: float = 2.0
    band_start_hz: float = 200.0
    min_drop_db_per_octave: float = 6.0
    isolator_joint: str = ""            # default: the body's first joint towards the base
    damping_scales: tuple[float, ...] = (0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0)
    modes_max_hz: float = 2000.0
    notes: tuple[str, ...] = field(default_factory=tuple)


def default_isolator_joint(model: Model, body: str) -> str:
    """The joint joining ``body`` to its neighbour on the path to the base."""
    tree = next(t for t in build_forest(model.spec, root=body) if body in t.order)
    # Rooted at the body, the branch that contains a base joint leads to the base.
    def reaches_base(b: str) -> bool:
        return bool(tree.base_hinges[b]) or any(reaches_base(c) for c in tree.children[b])
    for child in tree.children[body]:
        if reaches_base(child):
            pair = {body, child}
            return next(j.name for j in model.spec.joints if set(j.connects) == pair)
    return next(j.name for j in model.spec.joints if set(j.connects) == {body, BASE})


def _png(fig) -> str:
    import matplotlib.pyplot as plt
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def _dominant_motion(shape: np.ndarray, bodies, mass) -> str:
    energy = np.einsum("bi,bij,bj->bi", shape, mass, shape)
    b, d = np.unravel_index(np.argmax(energy), energy.shape)
    share = energy[b].sum() / energy.sum()
    return f"{bodies[b]} {('x', 'y', 'z', 'rx', 'ry', 'rz')[d]} ({100 * share:.0f}% of energy)"


def write_report(model: Model, spectrum: RandomSpectrum, output: str | Path,
                 settings: ReportSettings = ReportSettings(),
                 progress: Callable[[str], None] = lambda step: None) -> list[Path]:
    """Compute the paper's analysis and write ``output`` (HTML) plus one CSV per figure.

    Returns the paths written.  ``progress`` is called before each step.
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plots import (plot_attitude_sine, plot_frequency_response, plot_input_spectrum,
                        plot_metric_vs_parameter, plot_random_response)

    output = Path(output)
    stem = output.with_suffix("")
    body = settings.body
    if body not in model.spec.bodies:
        raise SelectionError(f"no body {body!r} carries the gyros in this model; pass --body "
                             f"with one of {', '.join(model.spec.bodies)}")
    response = settings.response or f"{body}.y"
    joint = settings.isolator_joint or default_isolator_joint(model, body)
    written: list[Path] = []
    sections: list[str] = []

    def figure(title: str, fig, csv_name: str, header, columns, caption: str = "") -> None:
        path = Path(f"{stem}-{csv_name}.csv")
        write_csv(path, header, columns)
        written.append(path)
        sections.append(f"<h2>{html.escape(title)}</h2><img src='data:image/png;base64,"
                        f"{_png(fig)}' alt='{html.escape(title)}'><p class='caption'>"
                        f"{caption} Data: <code>{html.escape(path.name)}</code></p>")

    progress("natural frequencies and mode shapes")
    modes = model.mode_shapes(settings.modes_max_hz)
    reference_hz = model.natural_frequencies(settings.modes_max_hz, method="newton-euler")
    mass = np.array([b.mass_matrix for b in model.spec.bodies.values()])
    bodies = list(model.spec.bodies)
    rows = "".join(
        f"<tr><td>{i + 1}</td><td>{f:.4f}</td><td>{abs(f - r) / r:.1e}</td>"
        f"<td>{html.escape(_dominant_motion(s, bodies, mass))}</td></tr>"
        for i, (f, r, s) in enumerate(zip(modes.frequencies_hz, reference_hz, modes.shapes)))
    path = Path(f"{stem}-modes.csv")
    write_csv(path, ["mode", "frequency_hz", "newton_euler_hz"],
         [np.arange(1, len(modes.frequencies_hz) + 1), modes.frequencies_hz, reference_hz])
    written.append(path)
    mode_table = (f"<h2>Natural frequencies below {settings.modes_max_hz:g} Hz (base fixed, "
                  "undamped)</h2><table><tr><th>mode</th><th>MSTMM [Hz]</th><th>relative "
                  "difference to Newton–Euler</th><th>dominant motion</th></tr>"
                  f"{rows}</table><p class='caption'>Data: <code>{path.name}</code></p>")

    progress("Fig. 7-8: frequency response, MSTMM and Newton–Euler")
    freq = Frequency.from_range(*settings.frf_range_hz, log=True)
    ours = model.frequency_response(freq, settings.excite, response)
    reference = model.frequency_response(freq, settings.excite, response, method="newton-euler")
    difference = float(np.max(np.abs(ours.values - reference.values) / np.abs(reference.values)))
    fig = plot_frequency_response([ours, reference], labels=["MSTMM", "Newton–Euler"])
    fig.suptitle(f"max relative difference {difference:.2e}", fontsize="small")
    h, r = ours.values[:, 0], reference.values[:, 0]
    figure(f"Fig. 7–8: FRF of {response} per unit {settings.excite} (amplitude and phase)", fig,
           "fig07-08-frf",
           ["frequency_hz", "mstmm_abs", "mstmm_phase_deg", "newton_euler_abs",
            "newton_euler_phase_deg"],
           [freq.hz, np.abs(h), np.degrees(np.angle(h)), np.abs(r), np.degrees(np.angle(r))],
           f"Maximum relative difference MSTMM vs Newton–Euler: <b>{difference:.2e}</b>.")

    progress("Fig. 9: attitude error rate under sine vibration")
    sine = SineInput.parse(f"{settings.sine_range_hz[0]}:{settings.sine_range_hz[1]}:"
                           f"{settings.sine_range_hz[2]}", settings.sine_amplitude,
                           settings.excite, log=True)
    attitude = attitude_error_sine(model, sine, body, settings.interval_s, settings.algorithm)
    in_band = modes.frequencies_hz[(modes.frequencies_hz >= settings.sine_range_hz[0])
                                   & (modes.frequencies_hz <= settings.sine_range_hz[1])]
    fig = plot_attitude_sine(attitude, natural_frequencies_hz=in_band)
    magnitude = np.linalg.norm(attitude.error_rate, axis=1) * DEG_PER_H
    peak = int(np.argmax(magnitude))
    figure(f"Fig. 9: attitude error rate of {body}, sine {settings.sine_amplitude}, "
           f"h = {settings.interval_s * 1e3:g} ms ({settings.algorithm})", fig, "fig09-attitude-sine",
           ["frequency_hz", "error_x_deg_per_h", "error_y_deg_per_h", "error_z_deg_per_h",
            "error_magnitude_deg_per_h"],
           [sine.frequency.hz, attitude.error_rate * DEG_PER_H, magnitude],
           f"Grey lines: natural frequencies. Largest error {magnitude[peak]:.4g} deg/h at "
           f"{sine.frequency.hz[peak]:.4g} Hz.")

    progress("Fig. 10-11: random response and vibration-reduction index")
    fig = plot_input_spectrum(spectrum)
    f10 = np.geomspace(spectrum.frequency_hz[0], spectrum.frequency_hz[-1], 400)
    figure(f"Fig. 10: input PSD ({settings.excite}), {spectrum.grms:.3f} Grms", fig,
           "fig10-input-psd", ["frequency_hz", "g2_per_hz"], [f10, spectrum(f10)],
           "Log-log interpolation between breakpoints; Grms from the exact segment areas.")
    rand = random_response(model, {settings.excite: spectrum}, response)
    verdict = rand.check(settings.rms_limit_g, settings.band_start_hz,
                         settings.min_drop_db_per_octave)
    fig = plot_random_response(rand, verdict=verdict)
    figure(f"Fig. 11: output PSD of {response} acceleration, {rand.rms[0]:.3f} Grms", fig,
           "fig11-output-psd", ["frequency_hz", "input_g2_per_hz", "output_g2_per_hz"],
           [rand.frequency.hz, rand.input_psd[:, 0], rand.output_psd[:, 0]],
           f"Vibration-reduction index: <b>{html.escape(str(verdict))}</b>")

    progress("Fig. 12: mean attitude error rate vs isolator damping")
    axial = max(float(np.max(m.damping)) for j in model.spec.joints if j.name == joint
                for m in j.mounts)
    means = []
    for scale in settings.damping_scales:
        variant = Model(scale_joint(model.spec, joint, damping=scale))
        result = attitude_error_random(variant, {settings.excite: spectrum}, body,
                                       settings.interval_s, settings.algorithm)
        means.append(np.linalg.norm(result.mean_error_rate) * DEG_PER_H)
    damping = axial * np.array(settings.damping_scales)
    fig = plot_metric_vs_parameter(damping, means, f"largest mount damping of {joint} [N s/m]",
                                   "|mean attitude error rate| [deg/h]")
    figure(f"Fig. 12: mean attitude error rate vs damping of {joint}", fig,
           "fig12-error-vs-damping", ["damping_scale", "largest_mount_damping_n_s_per_m",
                                      "mean_error_rate_deg_per_h"],
           [np.array(settings.damping_scales), damping, np.array(means)],
           f"All mounts of {html.escape(joint)} scaled together; random input of Fig. 10.")
    plt.close("all")

    notes = "".join(f"<li>{html.escape(n)}</li>" for n in settings.notes)
    title = html.escape(model.spec.title or str(model.spec.source))
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>mstmm report: {title}</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em;color:#222}}
img{{max-width:100%}} table{{border-collapse:collapse}} td,th{{border:1px solid #ccc;
padding:2px 8px;text-align:right}} .caption{{color:#555;font-size:90%}}
.assumptions{{background:#fff6dd;border:1px solid #e0c060;padding:0.5em 1em}}</style></head>
<body><h1>mstmm report: {title}</h1>
<p>Model file <code>{html.escape(str(model.spec.source))}</code>; {len(model.spec.bodies)}
bodies, {len(model.spec.joints)} joints. Excitation {settings.excite}, gyros on
<b>{html.escape(body)}</b>, response {html.escape(response)}. Error convention: computed minus
true drift, body = global axes.</p>
<div class="assumptions"><h3>Assumptions and illustrative parameters</h3><ul>{notes}</ul></div>
{mode_table}
{''.join(sections)}
<p class="caption">Generated by mstmm. MSTMM results use the Riccati (impedance) form;
Newton–Euler is the independent reference.</p></body></html>
"""
    atomic_write_text(output, page)
    return [output, *written]


def model_notes(source: str | Path) -> list[str]:
    """Paragraphs of the leading comment block of a model file (its stated assumptions)."""
    try:
        lines = Path(source).read_text(encoding="utf-8").splitlines()
    except OSError:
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
