"""The report's "Shock and overload" part: a classical shock and a sustained acceleration.

The isolated IMU under a 30 g, 11 ms half-sine along the report's excitation
axis (history of the judged response with the pulse, SRS of the input and of
the response, every mount's peak deflection against its travel, and, for a model with snubbers,
when each stop closes and the force it takes), then the static deflections under
15 g along the same axis (with the stops that close).  Numbers come from
:meth:`Model.transient` (with its own output axis, step and end, as ``mstmm
shock``) and :meth:`Model.overload`; this module only builds `Section` objects.
"""

from __future__ import annotations

import numpy as np

from ..analyses.selection import names_rotation
from ..api import Model
from ..environments import HalfSine
from ..errors import TransientError
from ..plots.mounts import plot_mount_deflections
from ..plots.shock import plot_shock_history
from ..units import STANDARD_GRAVITY
from .beam_checks import body_label, undamped_beams
from .sections import Section, emphasis, missing_section

__all__ = ["OVERLOAD_G", "SHOCK_DURATION_S", "SHOCK_PEAK_G", "shock_sections"]

#: The classical shock of the report (MIL-STD-810H Method 516 functional shock).
SHOCK_PEAK_G = 30.0
SHOCK_DURATION_S = 0.011
#: The sustained acceleration of the report (Method 513).
OVERLOAD_G = 15.0


def _mount_columns(table) -> tuple[list[str], list[np.ndarray]]:
    travel = np.array([np.full(3, np.nan) if t is None else t for t in table.travel])
    travel = travel.reshape(len(table.names), 3)
    # each side against its own travel (two-sided travel), the smaller margin per axis
    margin = np.array([np.full(3, np.nan) if table.margin(k) is None else table.margin(k)
                       for k in range(len(table.names))]).reshape(len(table.names), 3)
    header = (["mount"] + [f"peak_deflection_{a}_mm" for a in "xyz"]
              + [f"travel_{a}_mm" for a in "xyz"] + [f"margin_{a}_mm" for a in "xyz"])
    return header, [np.arange(1, len(table.names) + 1), table.peak_deflection * 1e3,
                    travel * 1e3, margin * 1e3]


def _contact_section(shock, number: int, load: str) -> Section:
    """The snubber engagements of the shock: a timeline and one CSV row per engagement."""
    table = shock.contacts
    header = ["mount", "side_1", "time_in_ms", "time_out_ms", "penetration_mm", "force_n"]
    columns = [np.arange(1, len(table) + 1), table.side, table.time_in_s * 1e3,
               table.time_out_s * 1e3, table.penetration_m * 1e3, table.force_n]
    if len(table):
        names = ", ".join(sorted(set(table.axes)))
        caption = (f"{emphasis(shock.sway_summary())}. {len(table)} engagement(s) of the stops "
                   f"on {names}; each bar from the stop's closing to its opening, labelled with "
                   "its peak contact force. The histories, peaks and SRS above include the "
                   "contact (Newmark with the contact events located inside the steps).")
    else:
        caption = (f"No snubber is reached: the {table.snubbers} stop axes stay open, and the "
                   "response is the linear one.")
    return Section(f"Fig. {number}: snubber contacts under {load}",
                   table.plot(), "shock-contacts", header, columns, caption, table.axes)


def _mount_caption(table) -> str:
    if not len(table.names):
        return "The model has no mounts (flexible beams alone): no travel to judge."
    names = ", ".join(f"{k + 1}: {n}" for k, n in enumerate(table.names))
    first = table.first_to_bottom_out
    if first is None:
        return f"Mounts ({names}). No mount declares a travel, so none is judged."
    verdicts = [table.passed(k) for k in range(len(table.names))]
    judged = [v for v in verdicts if v is not None]
    worst = table.names.index(first)
    margin = table.margin(worst)
    passed = all(judged)
    return (f"Mounts ({names}). Travel as declared in the model file. "
            f"{emphasis('PASS' if passed else 'FAIL')}: {sum(judged)} of {len(judged)} mounts "
            f"within travel; smallest margin {np.min(margin) * 1e3:.3g} mm at "
            f"{emphasis(first)}"
            + (" (the least margin)." if passed else " (the first to bottom out)."))


def shock_sections(model: Model, excite: str, response: str, first_number: int = 1,
                   peak_g: float = SHOCK_PEAK_G, duration_s: float = SHOCK_DURATION_S,
                   overload_g: float = OVERLOAD_G) -> list:
    """The "Shock and overload" sections of the report.

    Parameters
    ----------
    model : Model
    excite : str
        Base DOF of the shock and of the overload; a rotation is replaced by ``base.y``
        (the pulses are translational).
    response : str
        The judged response (its absolute acceleration is drawn).
    first_number : int
        Number of the first figure (the report numbers its figures in order).
    peak_g, duration_s : float
        The half-sine shock (default 30 g, 11 ms).
    overload_g : float
        The sustained acceleration (default 15 g).

    Returns
    -------
    list of Section

    Examples
    --------
    >>> import mstmm
    >>> sections = shock_sections(mstmm.load(mstmm.example_path()), "base.y", "platform.y")
    >>> [s.csv_name for s in sections]   # doctest: +NORMALIZE_WHITESPACE
    ['shock-history', 'shock-srs', 'shock-mounts', 'shock-contacts', 'overload-mounts']
    """
    if names_rotation(excite):
        excite = "base.y"
    axis = excite.split(".")[-1]
    pulse = HalfSine.from_g(peak_g, duration_s)
    load = f"a {peak_g:g} g, {duration_s * 1e3:g} ms half-sine along {excite}"
    shock, why = beam_shock(model, {excite: pulse}, response)
    if shock is None:
        return [missing_section(f"Fig. {first_number}: shock and overload: {response} under "
                                f"{load}", "shock-history", why),
                _overload_section(model, axis, overload_g, first_number + 1)]
    name = response
    sections = []
    unit = shock.units[0]
    fig = plot_shock_history(shock)
    sections.append(Section(
        f"Fig. {first_number}: shock and overload: absolute acceleration of {response} under "
        f"{load}", fig,
        "shock-history", ["time_s", "input_g", f"{response}_acceleration_{unit}"],
        [shock.time.seconds, np.asarray(shock.input_history)[:, 0] / STANDARD_GRAVITY,
         shock.history[:, 0]],
        f"Peak {emphasis(f'{shock.peak[0]:.4g} {unit}')} at {shock.peak_time_s[0] * 1e3:.4g} ms "
        f"(estimated error {shock.error_estimate[0]:.2g} {unit}; {_route(shock)}). Dashed: "
        "the pulse."
        + (f" With the snubbers: {shock.contacts.summary()}." if shock.contacts is not None
           and len(shock.contacts) else "")))
    spectrum = shock.srs(shock.srs_frequencies(12))
    fig = spectrum.plot()
    k = int(np.argmax(spectrum.maximax[:, 1]))
    sections.append(Section(
        f"Fig. {first_number + 1}: shock response spectrum (maximax, Q = 10) of the input and "
        f"of {response}", fig, "shock-srs",
        ["frequency_hz", "input_maximax_g", f"{response}_maximax_{unit}"],
        [spectrum.frequency.hz, spectrum.maximax[:, 0], spectrum.maximax[:, 1]],
        f"1/12 octave. The response's SRS peaks at {spectrum.maximax[k, 1]:.4g} {unit} at "
        f"{spectrum.frequency.hz[k]:.4g} Hz; {name} sees the isolators' amplification "
        "at their modes and their attenuation above."))
    header, columns = _mount_columns(shock.mounts)
    sections.append(Section(
        f"Fig. {first_number + 2}: peak mount deflections under {load}, against travel",
        plot_mount_deflections(shock.mounts, title=load), "shock-mounts", header, columns,
        _mount_caption(shock.mounts)))
    number = first_number + 3
    if shock.contacts is not None:
        sections.append(_contact_section(shock, number, load))
        number += 1
    sections.append(_overload_section(model, axis, overload_g, number))
    return sections


def _route(shock) -> str:
    """How the shock was computed, as the caption says it."""
    if shock.method == "fft":   # a model with beams: exact FRFs, the stops kept open
        return (f"by the FFT route on the exact frequency responses, sample step "
                f"{shock.step_s:.2g} s")
    return f"Newmark on the tree, Richardson-extrapolated, finest step {shock.step_s:.2g} s"


def beam_shock(model: Model, pulse: dict, response: str):
    """(the shock, "") or, for a model with beams whose shock cannot run, (None, why).

    The shock of a model with beams goes by the FFT route, which needs the response to
    decay within its window.  A beam without a loss factor has modes that only the
    joints' coupling damps, if anything: the route either refuses or, when a weak
    coupling leaves a slow decay, needs a window of minutes of samples; so the report
    does not try, and says which beams to damp.  A damped model the route still refuses
    (a window too long) says so too.  A model without beams raises as before.
    """
    undamped = undamped_beams(model)
    fix = (f"give the beam{'s' if len(undamped) > 1 else ''} {', '.join(undamped)} a "
           "loss_factor (metals: 1e-4 to 1e-3) in the model file")
    if undamped:
        return None, (f"Not computed: the shock of a model with beams goes by the FFT route, "
                      f"which needs every beam damped; {fix}. Mount travel under the shock: "
                      "not judged.")
    try:
        return model.transient(None, pulse, [response], "acceleration"), ""
    except TransientError as error:
        if not model.spec.beams:
            raise
        return None, (f"Not computed: the FFT route refused the shock ({error}); give the "
                      "beams a larger loss_factor. Mount travel under the shock: not judged.")


def _overload_section(model: Model, axis: str, overload_g: float, number: int) -> Section:
    static = model.overload(overload_g, axis)
    header, columns = _mount_columns(static.mounts)
    moved = np.linalg.norm(static.displacement[:, :3], axis=1)
    worst = int(np.argmax(moved))
    return Section(
        f"Fig. {number}: static mount deflections under a sustained {overload_g:g} g "
        f"along +{axis}", plot_mount_deflections(static.mounts,
                                                 title=f"{overload_g:g} g along +{axis}"),
        "overload-mounts", header, columns,
        f"The bodies lag behind the base (displacement along −{axis}); the largest is "
        f"{body_label(model, static.bodies[worst])}, {moved[worst] * 1e3:.3g} mm. "
        + _mount_caption(static.mounts)
        + (f" Snubbers at equilibrium: {static.contacts.summary()}." if static.contacts
           is not None and len(static.contacts) else ""))
