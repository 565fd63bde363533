"""``mstmm shock``, ``srs`` and ``overload``: classical pulses and records, shock response
spectra and sustained acceleration, with every mount's deflection against its travel."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import numpy as np
import typer

from ..analyses.selection import names_rotation
from ..errors import InputError, SelectionError
from ..time_axis import Time
from ._options import CsvOpt, JsonOpt, ModelArg, PlotOpt, number_in, one_excitation
from ._output import check_outputs, emit_json, save_figure, say, user_errors, wrote

__all__ = ["overload", "pulse_input", "pulse_step", "shock", "srs"]

#: Smallest and largest number of output steps per pulse duration tried for the default --dt.
STEPS_PER_PULSE = (100, 4000)


#: Output steps per pulse duration when a pulse must be sampled (no step fits its times).
SAMPLED_STEPS_PER_PULSE = 2000


def pulse_step(pulse, dt: Optional[float]) -> Optional[float]:
    """The output step: ``dt`` as given, else the coarsest T/N (N ≥ 100) on which every
    breakpoint of the pulse (compensation included) falls on a sample; None if there is
    none (a compensated sawtooth's pre-pulse lasts an irrational multiple of T)."""
    if dt is not None:
        if not (np.isfinite(dt) and dt > 0):
            raise InputError(f"must be a finite time step > 0 s, got {dt!r}", "--dt")
        return float(dt)
    n = np.arange(*STEPS_PER_PULSE)
    steps = pulse.duration / n
    ratio = pulse.breakpoints[None, :] / steps[:, None]
    on_grid = np.all(np.abs(ratio - np.round(ratio)) < 1e-6, axis=1)
    return float(steps[np.argmax(on_grid)]) if np.any(on_grid) else None


def pulse_input(pulse, dt: Optional[float]) -> tuple[Time, object, str]:
    """Output axis, input and a note: the exact pulse on a step that fits its times, or,
    when no step does, its samples at T/2000, linear between them (said in the note)."""
    from ..environments import RecordChannel
    step = pulse_step(pulse, dt)
    if step is not None:
        return Time(step, int(round(pulse.end / step)) + 1), pulse, ""
    step = pulse.duration / SAMPLED_STEPS_PER_PULSE
    time = Time(step, int(np.ceil(pulse.end / step)) + 2)
    note = (f"no output step fits all of the pulse's times {pulse.breakpoints.round(9)} s, so "
            f"it is sampled at T/{SAMPLED_STEPS_PER_PULSE} = {step:.3g} s and taken as linear "
            "between samples (an error of about one step's share of the pulse at each jump)")
    return time, RecordChannel(time, pulse(time.seconds)), note


def _requirement(path: Optional[Path]):
    if path is None:
        return None
    from ..environments import RequiredSRS
    return RequiredSRS.read(path)


def _mm(values) -> str:
    return "[" + ", ".join(f"{v:.4g}" for v in values) + "]"


def _print_mounts(table, what: str = "peak deflection") -> None:
    """Each mount's deflection (peak, or static), margin and verdict, then the first to
    bottom out."""
    if not table.names:
        return
    # Rounding noise (1e-18 m on an axis the load does not drive) prints as 0.
    noise = 1e-12 * max(float(np.max(table.peak_deflection)), 1e-300)
    for k, name in enumerate(table.names):
        peak = np.where(table.peak_deflection[k] > noise, table.peak_deflection[k], 0.0) * 1e3
        axes = "local x, y, z" if table.oriented and table.oriented[k] else "x, y, z"
        text = f"{name}: {what} {axes} = {_mm(peak)} mm"
        margin = table.margin(k)
        if margin is None:
            say(text + " (no travel declared)")
            continue
        verdict = "PASS" if table.passed(k) else "FAIL"
        say(f"{text}, margin {_mm(margin * 1e3)} mm: {verdict}",
            style="green" if table.passed(k) else "red")
    first = table.first_to_bottom_out
    if first is not None:
        verdicts = [table.passed(k) for k in range(len(table.names))]
        judged = [v for v in verdicts if v is not None]
        say(f"first to bottom out: {first}; travel "
            f"{'PASS' if all(judged) else 'FAIL'} ({sum(judged)}/{len(judged)} mounts pass)",
            style="green" if all(judged) else "red")


def _srs_json(spectrum) -> dict:
    """The contract's ``srs`` object: frequencies, Q, the maximax per signal, units."""
    out = {"frequency_hz": spectrum.frequency.hz.tolist(), "q": spectrum.q}
    for i, name in enumerate(spectrum.names):
        out[name] = spectrum.maximax[:, i].tolist()
    out["units"] = dict(zip(spectrum.names, spectrum.units))
    if spectrum.requirement is not None:
        out["requirement"] = spectrum.to_dict()["requirement"]
    return out


def _print_requirement(spectrum) -> None:
    if spectrum.requirement is None:
        return
    check = spectrum.check(0)
    say(f"{spectrum.names[0]} against the required SRS: "
        f"{'PASS' if check.all_passed else 'FAIL'}, worst margin {check.worst_margin_db:.2f} dB "
        f"at {check.worst_frequency_hz:.4g} Hz", style="green" if check.all_passed else "red")


def _frequencies(octave: int, step: float, min_hz: float, max_hz: Optional[float]):
    from ..environments import octave_frequencies
    top = max_hz if max_hz is not None else min(10_000.0, 0.5 / step)
    return octave_frequencies(min_hz, top, octave)


def shock(model: Path = ModelArg,
          pulse: Optional[str] = typer.Option(
              None, "--pulse", help="half-sine, haversine, terminal-peak-sawtooth, "
              "initial-peak-sawtooth, trapezoid or square."),
          peak: Optional[str] = typer.Option(None, "--peak", help="Pulse peak: a number of g "
                                             "(30) or a quantity ('30 g', '294 m/s^2')."),
          duration_ms: Optional[str] = typer.Option(None, "--duration-ms",
                                                    help="Pulse duration: a number of ms (11) "
                                                         "or a quantity ('11 ms')."),
          history: Optional[Path] = typer.Option(
              None, "--history", help="Measured record instead of --pulse: CSV with time_s "
              "and one column per base DOF (base.y in g)."),
          excite: list[str] = typer.Option([], "--excite", help="Base DOF of the pulse "
                                           "(default base.y); with --history, the columns used."),
          response: list[str] = typer.Option(..., "--response",
                                             help="BODY[.POINT].DOF; repeatable."),
          quantity: str = typer.Option("acceleration", "--quantity",
                                       help="acceleration (absolute, g), velocity or "
                                            "displacement."),
          with_srs: bool = typer.Option(False, "--srs", help="Also the SRS of input and "
                                        "responses."),
          q: float = typer.Option(10.0, "--q", help="SRS quality factor."),
          octave: int = typer.Option(12, "--octave", help="SRS frequencies per octave."),
          dt: Optional[float] = typer.Option(None, "--dt", help="Output step, s (default: a "
                                             "divisor of the pulse's times, >= 100 per pulse)."),
          end: Optional[float] = typer.Option(None, "--end", help="End time, s (default: until "
                                              "the response has decayed below the tolerance)."),
          tolerance: float = typer.Option(1e-4, "--tolerance",
                                          help="Relative accuracy of the peaks (1e-4 to 1e-7)."),
          compensation: Optional[float] = typer.Option(
              None, "--compensation", help="Pre- and post-pulses (MIL-STD-810H 516) of this "
              "fraction of the peak, so that the base ends at rest."),
          required_srs: Optional[Path] = typer.Option(
              None, "--required-srs", help="Required SRS (CSV frequency_hz,g or TOML) the "
              "input is checked against."),
          csv: Optional[Path] = CsvOpt, plot: Optional[Path] = PlotOpt,
          srs_csv: Optional[Path] = typer.Option(None, "--srs-csv", help="Write the SRS as CSV."),
          srs_plot: Optional[Path] = typer.Option(None, "--srs-plot",
                                                  help="Write the SRS figure (log-log)."),
          as_json: bool = JsonOpt) -> None:
    """Response histories to a classical shock pulse or a measured record, with mount travel."""
    from ..api import load
    from ..environments import pulse_from_name, read_record
    with user_errors():
        check_outputs(csv=csv, plot=plot, srs_csv=srs_csv, srs_plot=srs_plot)
        if (srs_csv or srs_plot or required_srs) and not with_srs:
            raise SelectionError("--srs-csv, --srs-plot and --required-srs need --srs")
        if (pulse is None) == (history is None):
            raise SelectionError("give exactly one of --pulse NAME (with --peak and "
                                 "--duration-ms) or --history FILE.csv")
        if pulse is not None:
            if peak is None or duration_ms is None:
                raise SelectionError("--pulse needs --peak (g) and --duration-ms")
            options = {} if compensation is None else {"compensation": compensation}
            peak_g = number_in(peak, "g", "acceleration", "--peak")
            duration = number_in(duration_ms, "ms", "time", "--duration-ms")
            if not (np.isfinite(duration) and duration > 0):
                raise InputError(f"must be a finite number > 0 ms, got {duration_ms!r}; e.g. 11",
                                 "--duration-ms")
            try:
                source = pulse_from_name(pulse, peak_g, duration * 1e-3, **options)
            except InputError as exc:
                flag = {"peak": "--peak", "duration": "--duration-ms"}.get(exc.path,
                                                                           f"--{exc.path}")
                raise InputError(exc.message, flag) from None
            axis = one_excitation(excite, "shock --pulse")
            if names_rotation(axis):
                raise SelectionError(f"--excite {axis}: the pulses are translational, their "
                                     "--peak is in g; give a rotation as a --history record "
                                     "(rad/s^2)")
            time, source, note = pulse_input(source, dt)
            if note and not as_json:
                say(f"note: {note}", style="yellow")
            inputs = {axis: source}
        else:
            if any(v is not None for v in (peak, duration_ms, compensation)):
                raise SelectionError("--peak, --duration-ms and --compensation go with "
                                     "--pulse, not --history")
            record = read_record(history)
            note = record.note
            if note and not as_json:
                say(f"note: {note}", style="yellow")
            if dt is not None:
                raise SelectionError("--dt goes with --pulse; a record is computed on its own "
                                     "time step")
            inputs = {e: record[e] for e in (excite or record.excites)}
            time = record.time
        requirement = _requirement(required_srs) if with_srs else None
        m = load(model)
        result = m.transient(time, inputs, response, quantity, tolerance, end_s=end)
        spectrum = None
        if with_srs:
            spectrum = result.srs(_frequencies(octave, result.time.step, 10.0, None), q=q,
                                  requirement=requirement)
        figures = {}                            # every figure is drawn before any file is written
        if plot:  # the plots extra only when a figure is asked for
            from ..plots.shock import plot_shock_history
            figures[plot] = plot_shock_history(result)
        if srs_plot and spectrum is not None:   # --srs-plot needs --srs (checked above)
            figures[srs_plot] = spectrum.plot()
        if csv:
            result.to_csv(csv)
        if srs_csv and spectrum is not None:
            spectrum.to_csv(srs_csv)
        for path, figure in figures.items():
            save_figure(figure, path)
    if as_json:
        out = result.to_dict()
        out["note"] = note
        if spectrum is not None:
            out["srs"] = _srs_json(spectrum)
        emit_json(out)
        return
    say(f"{result.method} solution to {result.time.duration:.6g} s, finest step "
        f"{result.step_s:.3g} s, output step {result.time.step:.3g} s")
    for i, (name, unit) in enumerate(zip(result.responses, result.units)):
        say(f"{name}: peak {quantity} {result.peak[i]:.6g} {unit} at "
            f"{result.peak_time_s[i]:.6g} s (error estimate {result.error_estimate[i]:.2g} "
            f"{unit})")
    _print_mounts(result.mounts)
    if spectrum is not None:
        for i, name in enumerate(spectrum.names):
            k = int(np.argmax(spectrum.maximax[:, i]))
            say(f"SRS {name} (Q = {q:g}): largest {spectrum.maximax[k, i]:.4g} "
                f"{spectrum.units[i]} at {spectrum.frequency.hz[k]:.4g} Hz")
        _print_requirement(spectrum)
    wrote([csv, plot, srs_csv, srs_plot])


def srs(record_file: Path = typer.Argument(..., help="Record CSV: time_s and base.DOF "
                                           "columns (translations in g).", show_default=False),
        q: float = typer.Option(10.0, "--q", help="Quality factor Q = 1/(2 zeta)."),
        octave: int = typer.Option(12, "--octave", help="Natural frequencies per octave."),
        min_hz: float = typer.Option(10.0, "--min-hz", help="Lowest natural frequency, Hz."),
        max_hz: Optional[float] = typer.Option(
            None, "--max-hz", help="Highest natural frequency, Hz (default: the record's "
            "Nyquist frequency, at most 10 kHz)."),
        required_srs: Optional[Path] = typer.Option(
            None, "--required-srs", help="Required SRS checked against the first column."),
        csv: Optional[Path] = CsvOpt, plot: Optional[Path] = PlotOpt,
        as_json: bool = JsonOpt) -> None:
    """Shock response spectrum (maximax absolute acceleration) of a measured record."""
    from ..environments import read_record
    from ..results import ShockSpectrum
    with user_errors():
        check_outputs(csv=csv, plot=plot)
        record = read_record(record_file)
        requirement = _requirement(required_srs)
        frequency = _frequencies(octave, record.time.step, min_hz, max_hz)
        spectrum = ShockSpectrum.from_record(record, frequency, q=q, requirement=requirement)
        if csv:
            spectrum.to_csv(csv)
        if plot:
            save_figure(spectrum.plot(), plot)
    if as_json:
        out = spectrum.to_dict()
        out["note"] = record.note
        emit_json(out)
        return
    if record.note:
        say(f"note: {record.note}", style="yellow")
    for i, name in enumerate(spectrum.names):
        k = int(np.argmax(spectrum.maximax[:, i]))
        say(f"{name}: largest maximax SRS {spectrum.maximax[k, i]:.4g} {spectrum.units[i]} at "
            f"{spectrum.frequency.hz[k]:.4g} Hz (Q = {q:g}, {len(spectrum.frequency.hz)} "
            f"frequencies {spectrum.frequency.hz[0]:.4g}-{spectrum.frequency.hz[-1]:.4g} Hz)")
    _print_requirement(spectrum)
    wrote([csv, plot])


def overload(model: Path = ModelArg,
             accel: str = typer.Option(..., "--accel", help="Sustained base acceleration: a "
                                       "number of g (15) or a quantity ('15 g'); rad/s^2 for a "
                                       "rotation axis."),
             axis: str = typer.Option("y", "--axis", help="Base axis: x, y, z (or rx, ry, rz)."),
             plot: Optional[Path] = PlotOpt, as_json: bool = JsonOpt) -> None:
    """Static displacement of every body and every mount's sag under sustained acceleration."""
    from ..api import load
    with user_errors():
        check_outputs(plot=plot)
        value = (number_in(accel, "rad/s^2", "angular_acceleration", "--accel")
                 if axis in ("rx", "ry", "rz")
                 else number_in(accel, "g", "acceleration", "--accel"))
        if not np.isfinite(value) or value == 0:
            raise InputError(f"must be a finite non-zero number of g, got {value!r}", "--accel")
        m = load(model)
        result = m.overload(value, axis)
        if plot:
            from ..plots.mounts import plot_mount_deflections
            unit = "rad/s^2" if result.axis.startswith("r") else "g"
            save_figure(plot_mount_deflections(
                result.mounts, title=f"{value:g} {unit} along +{result.axis}"), plot)
    if as_json:
        emit_json(result.to_dict())
        return
    say(f"base accelerating at {value:g} {'rad/s^2' if result.axis.startswith('r') else 'g'} "
        f"along +{result.axis}: displacement relative to the base (mm, mrad)")
    shown = result.displacement * 1e3
    # Rounding noise (1e-17 mrad on a rotation the load does not drive) prints as 0.
    shown = np.where(np.abs(shown) > 1e-12 * max(float(np.abs(shown).max()), 1e-300), shown, 0.0)
    width = max(len(name) for name in result.bodies)
    say(f"{'':{width}}  " + " ".join(f"{axis:>9}" for axis in
                                     ("x mm", "y mm", "z mm", "rx mrad", "ry mrad", "rz mrad")))
    for i, name in enumerate(result.bodies):
        say(f"{name:{width}}  " + " ".join(f"{v:9.4g}" for v in shown[i]))
    _print_mounts(result.mounts, "static deflection")
    wrote([plot])
