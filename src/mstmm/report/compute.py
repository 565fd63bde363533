"""What the report computes: analyses and studies only, no HTML and no global state.

Each figure of the report is a `Section` (`report.sections`): a title, a
matplotlib `Figure` (made without pyplot), the CSV table of its curves and a
plain-text caption.  The HTML layer (`report.html`) lays them out and escapes.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from ..analyses.attitude.frequency_domain import DEFAULT_INTERVAL, attitude_error_sine
from ..analyses.frequency.compare import max_relative_difference
from ..analyses.limits import parse_limit
from ..analyses.random.response import random_response
from ..analyses.selection import names_rotation, parse_excitation
from ..api import Model
from ..environments import RandomSpectrum, SineInput
from ..errors import SelectionError
from ..frequency import Frequency
from ..model import BASE
from ..model.spec import DOFS
from ..plots import (plot_attitude_sine, plot_frequency_response, plot_input_spectrum,
                     plot_metric_vs_parameter, plot_random_response)
from ..studies import Parameter, evaluate_points
from ..studies.metrics import AttitudeRandom
from ..topology import build_forest
from ..units import DEG_PER_H, unit_suffix
from ..model.operating import EXAMPLE, check_operating_range
from .beam_checks import CountCheck, count_check, modes_note, no_reference
from .envelope import Envelope, compute_envelope
from .sections import Section, emphasis, missing_section
from .shock import shock_sections

__all__ = ["ReportData", "ReportSettings", "Section", "compute_report",
           "default_isolator_joint"]


@dataclass(frozen=True)
class ReportSettings:
    """What the report computes; the defaults are the paper's cases."""

    excite: str = "base.y"
    body: str = "platform"
    response: str = ""                  # default: BODY.<axis of excite>
    frf_range_hz: tuple[float, float, int] = (1.0, 2000.0, 1500)
    sine_range_hz: tuple[float, float, int] = (10.0, 2000.0, 800)
    sine_amplitude: str = "0.2 mm"
    interval_s: float = DEFAULT_INTERVAL
    algorithm: str = "uncompensated"
    rms_limit: str = "2 g"
    band_start_hz: float = 200.0
    min_drop_db_per_octave: float = 6.0
    isolator_joint: str = ""            # default: the body's first joint towards the base
    damping_scales: tuple[float, ...] = (0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0)
    modes_max_hz: float = 2000.0
    shock_peak_g: float = 30.0          # the half-sine shock and the sustained overload
    shock_duration_s: float = 0.011
    overload_g: float = 15.0
    psd_label: str = ""
    notes: tuple[str, ...] = field(default_factory=tuple)
    #: degC; empty: the model's operating_temperatures (report.envelope)
    operating_temperatures_c: tuple[float, ...] = ()

    def response_for(self, spec) -> str:
        """The judged response: as given, else the body's DOF along the excitation."""
        if self.response:
            return self.response
        return f"{self.body}.{DOFS[parse_excitation(self.excite)]}"


@dataclass(frozen=True)
class ReportData:
    """Everything the HTML layer lays out."""

    model: Model
    settings: ReportSettings
    response: str
    joint: str
    modes_table: list[tuple[int, float, float, str]]   # mode, MSTMM Hz, NE Hz, dominant
    modes_header: Sequence[str]
    modes_columns: Sequence[np.ndarray]
    verdict_text: str
    sections: list[Section]
    envelope: Envelope | None = None        # the verdicts at the operating temperatures
    temperature_note: str = ""              # why there is no envelope, when that matters
    #: with beams: why there is no Newton–Euler column, and the check in its place
    modes_note: str = ""
    count_check: CountCheck | None = None   # the Wittrick–Williams count (a model with beams)


def default_isolator_joint(model: Model, body: str) -> str:
    """The isolator group nearest ``body`` on its path to the base: the first joint of that
    path with more than one mount, else the first joint (a body on one spring); "" when the
    path is made of flexible beams alone (no joint to study)."""
    path = _joints_to_base(model, body)
    if not path:
        return ""
    return next((name for name, mounts in path if mounts > 1), path[0][0])


def _joints_to_base(model: Model, body: str) -> list[tuple[str, int]]:
    """(joint, number of mounts) from ``body`` down to the base, in order; a step made by
    flexible beams alone (a bracket) has no joint and is passed over."""
    tree = next(t for t in build_forest(model.spec, root=body) if body in t.order)
    # Rooted at the body, the branch that contains a base joint leads to the base.
    reaches: dict[str, bool] = {}
    for b in tree.order:  # children first
        reaches[b] = bool(tree.base_hinges[b]) or any(reaches[c] for c in tree.children[b])

    def joining(pair: set[str]) -> list[tuple[str, int]]:
        return [(j.name, len(j.mounts)) for j in model.spec.joints if set(j.connects) == pair][:1]

    path: list[tuple[str, int]] = []
    current = body
    while True:
        step = next((c for c in tree.children[current] if reaches[c]), None)
        if step is None:
            return path + joining({current, BASE})
        path += joining({current, step})
        current = step


def compute_report(model: Model, spectrum: RandomSpectrum, settings: ReportSettings,
                   progress: Callable[[str], None] = lambda step: None) -> ReportData:
    """Run the paper's analysis of ``model`` (Figs. 7–12) and return its sections.

    A model with flexible beams has no Newton–Euler column or curve (Newton–Euler takes no
    beams): its natural frequencies are checked by the Wittrick–Williams count instead
    (`report.beam_checks`), and a section that cannot run on it (the shock with an undamped
    beam, the damping study with no joint between the gyros and the base) says why in
    its caption, its verdict not judged.
    """
    body, response, joint = _judged(model, settings)
    limit = parse_limit(settings.rms_limit, "acceleration", names_rotation(response), response)
    progress("natural frequencies and mode shapes")
    modes = model.mode_shapes(settings.modes_max_hz)
    table, ours, theirs = _modes_table(model, modes, settings.modes_max_hz)
    check = count_check(model, ours, settings.modes_max_hz) if model.spec.beams else None
    progress("Fig. 1 (the paper's Figs. 7-8): frequency response, MSTMM"
             + ("" if model.spec.beams else " and Newton–Euler"))
    sections = [_frf_section(model, settings, response)]
    progress("Fig. 2 (the paper's Fig. 9): attitude error rate under sine vibration")
    sections.append(_attitude_sine_section(model, settings, body, modes.frequencies_hz))
    progress("Figs. 3-4 (the paper's Figs. 10-11): random response and the index")
    random_sections, verdict = _random_sections(model, settings, spectrum, response, limit)
    sections += random_sections
    progress("Fig. 5 (the paper's Fig. 12): mean attitude error rate vs isolator damping")
    sections.append(_damping_section(model, settings, spectrum, body, joint) if joint else
                    missing_section(f"Fig. 5: mean attitude error rate of {body} vs isolator "
                                    "damping (cf. the paper's Fig. 12)",
                                    "fig12-error-vs-damping",
                                    f"Not computed: no joint lies between {body} and the base "
                                    "(flexible beams only), so there is no isolator damping "
                                    "to study; give --isolators JOINT to study another joint."))
    progress(f"Shock and overload: {settings.shock_peak_g:g} g half-sine, SRS, mount travel, "
             f"{settings.overload_g:g} g")
    sections += shock_sections(model, settings.excite, response, len(sections) + 1,
                               settings.shock_peak_g, settings.shock_duration_s,
                               settings.overload_g)
    envelope, note = None, ""
    temperatures = settings.operating_temperatures_c or model.spec.operating_temperatures_c
    if model.spec.temperature_dependent and temperatures:
        check_operating_range(temperatures, model.spec.joints, "--temperatures" if
                              settings.operating_temperatures_c else "operating_temperatures")
        progress(f"Fig. {len(sections) + 1}: temperature envelope at "
                 f"{', '.join(f'{t:g}' for t in temperatures)} degC")
        envelope, figure = compute_envelope(model, temperatures, spectrum, settings, response,
                                            limit)
        sections.append(dataclasses.replace(figure,
                                            title=f"Fig. {len(sections) + 1}: {figure.title}"))
    elif model.spec.temperature_dependent:
        note = (f"The mounts are tabulated against temperature, but no operating temperatures "
                f"are declared: the report judges at {model.spec.temperature_c:g} degC only. "
                f"Declare them in the model file ({EXAMPLE}) or give mstmm report "
                "--temperatures \"-40 degC, 20 degC, 70 degC\".")
    elif temperatures:
        note = ("The model has no temperature tables, so its operating temperatures change "
                "nothing: it is judged once.")
    return ReportData(model, settings, response, joint, table,
                      ["mode", "frequency_hz", "newton_euler_hz"],
                      [np.arange(1, len(ours) + 1), ours, theirs], str(verdict), sections,
                      envelope, note, modes_note(model, check) if check else "", check)


def _judged(model: Model, settings: ReportSettings) -> tuple[str, str, str]:
    """The gyros' body, the judged response and the isolator joint of the damping study."""
    body = settings.body
    if body not in model.spec.bodies:
        raise SelectionError(f"no body {body!r} carries the gyros in this model; pass --body "
                             f"with one of {', '.join(model.spec.bodies)}")
    joint = settings.isolator_joint or default_isolator_joint(model, body)
    if joint and joint not in {j.name for j in model.spec.joints}:
        raise SelectionError(f"--isolators {joint!r}: no such joint; joints: "
                             f"{', '.join(j.name for j in model.spec.joints)}")
    return body, settings.response_for(model.spec), joint


def _modes_table(model: Model, modes, max_hz: float):
    """MSTMM beside Newton–Euler natural frequencies; a missing mode shows as a gap.

    With beams Newton–Euler has nothing to say (its column is NaN) and the dominant motion
    may be a beam's (``beams.NAME.FAMILY``), from the modal tables' kinetic energy."""
    reference_hz = (np.zeros(0) if model.spec.beams else
                    model.natural_frequencies(max_hz, method="newton-euler"))
    n = max(len(modes.frequencies_hz), len(reference_hz))
    ours, theirs = np.full(n, np.nan), np.full(n, np.nan)
    ours[:len(modes.frequencies_hz)] = modes.frequencies_hz
    theirs[:len(reference_hz)] = reference_hz
    dominant = [modes.dominant(i) for i in range(len(modes.frequencies_hz))] if not \
        model.spec.beams else _dominant_with_beams(model, modes)
    table = [(i + 1, float(ours[i]), float(theirs[i]),
              dominant[i] if i < len(dominant) else "") for i in range(n)]
    return table, ours, theirs


def _dominant_with_beams(model: Model, modes) -> list[str]:
    """``BODY.DOF`` or ``beams.NAME.FAMILY (NN% of kinetic energy)`` of every mode."""
    if not len(modes.frequencies_hz):
        return []
    from ..analyses.modal.tables import modal_tables
    tables = modal_tables(model.spec, modes)
    return [f"{label} ({100 * share:.0f}% of kinetic energy)"
            for label, share in zip(tables.dominant, tables.decoupling)]


def _frf_section(model: Model, settings: ReportSettings, response: str) -> Section:
    freq = Frequency.from_range(*settings.frf_range_hz, log=True)
    frf = model.frequency_response(freq, settings.excite, response)
    if model.spec.beams:
        return _frf_with_beams(model, settings, response, freq, frf)
    reference = model.frequency_response(freq, settings.excite, response, method="newton-euler")
    difference = max_relative_difference(frf.values, reference.values)
    fig = plot_frequency_response([frf, reference], labels=["MSTMM", "Newton–Euler"])
    fig.suptitle(f"max relative difference {difference:.2e}", fontsize="small")
    h, r = frf.values[:, 0], reference.values[:, 0]
    return Section(
        f"Fig. 1: FRF of {response} per unit {settings.excite}, MSTMM and Newton–Euler "
        "(cf. the paper's Figs. 7–8)", fig, "fig07-08-frf",
        ["frequency_hz", f"mstmm_abs_{_suffix(frf.units[0])}", "mstmm_phase_deg",
         f"newton_euler_abs_{_suffix(frf.units[0])}", "newton_euler_phase_deg"],
        [freq.hz, np.abs(h), np.degrees(np.angle(h)), np.abs(r), np.degrees(np.angle(r))],
        f"Maximum relative difference MSTMM vs Newton–Euler: {emphasis(f'{difference:.2e}')}.")


def _frf_with_beams(model: Model, settings: ReportSettings, response: str, freq: Frequency,
                    frf) -> Section:
    """The FRF alone (Newton–Euler takes no beams); same CSV, without its columns."""
    fig = plot_frequency_response([frf], labels=["MSTMM"])
    h = frf.values[:, 0]
    return Section(
        f"Fig. 1: FRF of {response} per unit {settings.excite}, MSTMM (cf. the paper's "
        "Figs. 7–8)", fig, "fig07-08-frf",
        ["frequency_hz", f"mstmm_abs_{_suffix(frf.units[0])}", "mstmm_phase_deg"],
        [freq.hz, np.abs(h), np.degrees(np.angle(h))],
        f"{no_reference(model)}, so there is no Newton–Euler curve to compare with; the "
        "natural frequencies are checked by the Wittrick–Williams count instead (above).")


def _attitude_sine_section(model: Model, settings: ReportSettings, body: str,
                           natural_hz: np.ndarray) -> Section:
    lo, hi, npts = settings.sine_range_hz
    sine = SineInput.parse(f"{lo}:{hi}:{npts}", settings.sine_amplitude, settings.excite,
                           log=True)
    attitude = attitude_error_sine(model, sine, body, settings.interval_s, settings.algorithm)
    fig = plot_attitude_sine(attitude,
                             natural_frequencies_hz=natural_hz[(natural_hz >= lo)
                                                               & (natural_hz <= hi)])
    magnitude = np.linalg.norm(attitude.error_rate, axis=1) * DEG_PER_H
    peak = int(np.argmax(magnitude))
    return Section(
        f"Fig. 2: attitude error rate of {body} under a {settings.sine_amplitude} sine along "
        f"{settings.excite}, h = {settings.interval_s * 1e3:g} ms, {settings.algorithm} "
        "(cf. the paper's Fig. 9)", fig, "fig09-attitude-sine",
        ["frequency_hz", "error_x_deg_per_h", "error_y_deg_per_h", "error_z_deg_per_h",
         "error_magnitude_deg_per_h"],
        [sine.frequency.hz, attitude.error_rate * DEG_PER_H, magnitude],
        f"Grey lines: natural frequencies. Largest error {magnitude[peak]:.4g} deg/h at the "
        f"grid point {sine.frequency.hz[peak]:.4g} Hz.")


def _random_sections(model: Model, settings: ReportSettings, spectrum: RandomSpectrum,
                     response: str, limit: float):
    """The input PSD and the output PSD with the vibration-reduction index verdict."""
    f10 = np.geomspace(spectrum.frequency_hz[0], spectrum.frequency_hz[-1], 400)
    sections = [Section(
        f"Fig. 3: input PSD along {settings.excite}, {spectrum.grms:.3f} Grms "
        "(cf. the paper's Fig. 10)", plot_input_spectrum(spectrum), "fig10-input-psd",
        ["frequency_hz", "g2_per_hz"], [f10, spectrum(f10)],
        "Log-log interpolation between breakpoints; Grms from the exact segment areas.")]
    rand = random_response(model, {settings.excite: spectrum}, response)
    verdict = rand.check(limit, settings.band_start_hz, settings.min_drop_db_per_octave)
    unit = rand.units[0]
    sections.append(Section(
        f"Fig. 4: output PSD of {response} acceleration, {rand.rms[0]:.3f} {unit} rms "
        "(cf. the paper's Fig. 11)", plot_random_response(rand, verdict=verdict),
        "fig11-output-psd",
        ["frequency_hz", "input_g2_per_hz", f"output_{_suffix(unit)}2_per_hz"],
        [rand.frequency.hz, rand.input_psd[:, 0], rand.output_psd[:, 0]],
        f"Vibration-reduction index on {emphasis(response)} under {settings.excite}: "
        f"{emphasis(str(verdict))}"))
    return sections, verdict


def _damping_section(model: Model, settings: ReportSettings, spectrum: RandomSpectrum,
                     body: str, joint: str) -> Section:
    """Mean attitude error rate against a common scale of the joint's mount damping (a study)."""
    scales = np.array(settings.damping_scales, dtype=float)
    # Mounts declared by their damping ratio are scaled through it (c follows the ratio).
    mounts = next(j for j in model.spec.joints if j.name == joint).mounts
    field = "damping_ratio" if any(m.damping_ratio is not None for m in mounts) else "damping"
    parameter = Parameter("damping", f"joints.{joint}.mounts[*].{field}", "scale").resolve(
        model.spec, "report")
    metric = AttitudeRandom(excite=settings.excite, body=body, psd=spectrum,
                            interval=settings.interval_s, algorithm=settings.algorithm,
                            accelerometer=None, points=None, name="")
    batch = evaluate_points(model.spec, [parameter], scales[:, None], [metric])
    failed = [str(e) for e in batch.error if e]
    if failed:
        raise SelectionError(f"the damping study of {joint} failed: {failed[0]}")
    means = batch.values["mean_attitude_error_magnitude_deg_per_h"]
    axial = max(float(np.max(m.damping)) for j in model.spec.joints if j.name == joint
                for m in j.mounts)
    damping = axial * scales
    fig = plot_metric_vs_parameter(damping, means, f"largest mount damping of {joint} [N s/m]",
                                   "|mean attitude error rate| [deg/h]")
    return Section(
        f"Fig. 5: mean attitude error rate of {body} vs damping of {joint} "
        "(cf. the paper's Fig. 12)", fig, "fig12-error-vs-damping",
        ["damping_scale", "largest_mount_damping_n_s_per_m", "mean_error_rate_deg_per_h"],
        [scales, damping, np.asarray(means)],
        f"All mounts of {joint} scaled together; random input of Fig. 3.")


def _suffix(unit: str) -> str:
    return unit_suffix(unit)
