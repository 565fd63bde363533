"""``mstmm shock``, ``srs`` and ``overload``: classical pulses and records, shock response
spectra and sustained acceleration, with every mount's deflection against its travel.

No numerics here: the output axis of a pulse, the solver step, the end time and the SRS
frequencies are the analyses' own choices (:mod:`mstmm.analyses.time.transient`,
:meth:`TransientResponse.srs_frequencies`, :func:`~mstmm.environments.srs.record_frequencies`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import numpy as np
import typer

from ..analyses.selection import names_rotation
from ..errors import InputError, SelectionError
from ._options import (CsvOpt, JsonOpt, ModelArg, PlotOpt, StrictOpt, check_axis, check_quantity,
                       exit_if_failed, number_in, one_excitation)
from ._temperature import TemperatureOpt, load_model
from ._output import check_outputs, emit_json, save_figure, say, user_errors, wrote
from ._shock_output import (print_mounts, print_requirement, print_shock, requirement_verdicts,
                            srs_json, travel_verdicts)

__all__ = ["overload", "shock", "srs"]


def _requirement(path: Optional[Path]):
    if path is None:
        return None
    from ..environments import RequiredSRS
    return RequiredSRS.read(path)


def _time_option(text: Optional[str], option: str) -> Optional[float]:
    """A time option ("0.3", "300 ms", "20us") as seconds, finite and > 0, or None."""
    if text is None:
        return None
    value = number_in(text, "s", "time", option)
    if not (np.isfinite(value) and value > 0):
        raise InputError(f"must be a finite time > 0 s, got {text!r}; e.g. 0.3 or '300 ms'",
                         option)
    return value


def _octave(octave: int, option: str = "--octave"):
    """The analyses bound the frequencies per octave; name the option when they refuse."""
    from ..environments import octave_frequencies
    try:
        octave_frequencies(10.0, 20.0, octave)
    except InputError as exc:
        raise InputError(exc.message, option) from None
    return octave


def _pulse_source(pulse, peak, duration_ms, compensation, excite):
    """The pulse asked for, on its base DOF."""
    from ..environments import pulse_from_name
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
        flag = {"peak": "--peak", "duration": "--duration-ms"}.get(exc.path, f"--{exc.path}")
        raise InputError(exc.message, flag) from None
    axis = one_excitation(excite, "shock --pulse")
    if names_rotation(axis):
        raise SelectionError(f"--excite {axis}: the pulses are translational, their --peak is "
                             "in g; give a rotation as a --history record (rad/s^2)")
    return {axis: source}


def _shock_inputs(pulse, peak, duration_ms, compensation, history, excite, dt):
    """(time_s for Model.transient, inputs, the record's note): a pulse on the analysis'
    own output axis (or --dt), or a record on its own."""
    from ..environments import read_record
    if (pulse is None) == (history is None):
        raise SelectionError("give exactly one of --pulse NAME (with --peak and "
                             "--duration-ms) or --history FILE.csv")
    if pulse is not None:
        return dt, _pulse_source(pulse, peak, duration_ms, compensation, excite), ""
    if any(v is not None for v in (peak, duration_ms, compensation)):
        raise SelectionError("--peak, --duration-ms and --compensation go with --pulse, not "
                             "--history")
    if dt is not None:
        raise SelectionError("--dt goes with --pulse; a record is computed on its own time "
                             "step")
    record = read_record(history)
    return record.time, {e: record[e] for e in (excite or record.excites)}, record.note


def shock(model: Path = ModelArg,
        temperature: Optional[str] = TemperatureOpt,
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
                                             help="BODY\\[.POINT].DOF, a point inside a "
                                             "beam beams.NAME\\[xi].DOF or a free beam end "
                                             "NAME:to.DOF; repeatable."),
          quantity: str = typer.Option("acceleration", "--quantity",
                                       help="acceleration (absolute, g), velocity or "
                                            "displacement."),
          with_srs: bool = typer.Option(False, "--srs", help="Also the SRS of input and "
                                        "responses."),
          q: float = typer.Option(10.0, "--q", help="SRS quality factor."),
          octave: int = typer.Option(12, "--octave", help="SRS frequencies per octave (at "
                                     "most 100)."),
          dt: Optional[str] = typer.Option(None, "--dt", help="Output step: a number of s or a "
                                           "quantity ('50 us'); default: a divisor of the "
                                           "pulse's times, >= 100 per pulse."),
          step: Optional[str] = typer.Option(None, "--step", help="First integration step: a "
                                             "number of s or a quantity ('20us'); default: "
                                             "from the modes below the input's bandwidth."),
          end: Optional[str] = typer.Option(None, "--end", help="End time, s after the start "
                                            "(or '300 ms'; default: until the response has "
                                            "decayed below the tolerance)."),
          tolerance: float = typer.Option(1e-4, "--tolerance",
                                          help="Relative accuracy of the peaks (1e-4 to 1e-7)."),
          method: str = typer.Option("auto", "--method", help="auto, step (time stepping: "
                                     "snubbers) or fft (the frequency-domain route: loss "
                                     "factors, tables, beams; linear)."),
          compensation: Optional[float] = typer.Option(
              None, "--compensation", help="Pre- and post-pulses (MIL-STD-810H 516) of this "
              "fraction of the peak, so that the base ends at rest."),
          required_srs: Optional[Path] = typer.Option(
              None, "--required-srs", help="Required SRS the input is checked against: CSV "
              "frequency_hz,g (tolerance band ±3 dB) or TOML breakpoints = [[f, g], ...] with "
              "tolerance_db = 3 or [below, above]."),
          csv: Optional[Path] = CsvOpt, plot: Optional[Path] = PlotOpt,
          srs_csv: Optional[Path] = typer.Option(None, "--srs-csv", help="Write the SRS as CSV."),
          srs_plot: Optional[Path] = typer.Option(None, "--srs-plot",
                                                  help="Write the SRS figure (log-log)."),
          as_json: bool = JsonOpt, strict: bool = StrictOpt) -> None:
    """Response histories to a classical shock pulse or a measured record, with mount travel."""
    with user_errors():
        check_outputs(csv=csv, plot=plot, srs_csv=srs_csv, srs_plot=srs_plot)
        check_quantity(quantity, relative=True)
        if (srs_csv or srs_plot or required_srs) and not with_srs:
            raise SelectionError("--srs-csv, --srs-plot and --required-srs need --srs")
        if with_srs:
            _octave(octave)
        times = {name: _time_option(text, name) for name, text in
                 (("--dt", dt), ("--step", step), ("--end", end))}
        time_s, inputs, note = _shock_inputs(pulse, peak, duration_ms, compensation, history,
                                             excite, times["--dt"])
        if note and not as_json:
            say(f"note: {note}", style="yellow")
        requirement = _requirement(required_srs) if with_srs else None
        result = load_model(model, temperature).transient(
            time_s, inputs, response, quantity, tolerance, step_s=times["--step"],
            end_s=times["--end"] or "auto", method=method)
        if result.note and not as_json:
            say(f"note: {result.note}", style="yellow")
        spectrum = (result.srs(result.srs_frequencies(octave), q=q, requirement=requirement)
                    if with_srs else None)
        figures = {}                   # the plots extra only when a figure is asked for
        if plot:
            from ..plots.shock import plot_shock_history
            figures[plot] = plot_shock_history(result)
        if srs_plot and spectrum is not None:
            figures[srs_plot] = spectrum.plot()
        if csv:                                 # every figure is drawn before any file is written
            result.to_csv(csv)
        if srs_csv and spectrum is not None:
            spectrum.to_csv(srs_csv)
        for path, figure in figures.items():
            save_figure(figure, path)
    if as_json:
        out = result.to_dict()
        out["note"] = "; ".join(n for n in (note, result.note) if n)
        if spectrum is not None:
            out["srs"] = srs_json(spectrum)
        emit_json(out)
    else:
        print_shock(result, spectrum, quantity, q)
        wrote([csv, plot, srs_csv, srs_plot])
    exit_if_failed(strict, travel_verdicts(result.mounts) + requirement_verdicts(spectrum),
                   " (no mount declares travel, no --required-srs)")


def srs(record_file: Path = typer.Argument(..., help="Record CSV: time_s and base.DOF "
                                           "columns (translations in g).", show_default=False),
        q: float = typer.Option(10.0, "--q", help="Quality factor Q = 1/(2 zeta)."),
        octave: int = typer.Option(12, "--octave", help="Natural frequencies per octave (at "
                                   "most 100)."),
        min_hz: float = typer.Option(10.0, "--min-hz", help="Lowest natural frequency, Hz."),
        max_hz: Optional[float] = typer.Option(
            None, "--max-hz", help="Highest natural frequency, Hz (default: a tenth of the "
            "record's sample rate, the band it holds, at most 10 kHz)."),
        required_srs: Optional[Path] = typer.Option(
            None, "--required-srs", help="Required SRS checked against the first column: "
            "CSV frequency_hz,g (tolerance band ±3 dB) or TOML breakpoints = [[f, g], ...] with "
            "tolerance_db = 3 or [below, above]."),
        csv: Optional[Path] = CsvOpt, plot: Optional[Path] = PlotOpt,
        as_json: bool = JsonOpt, strict: bool = StrictOpt) -> None:
    """Shock response spectrum (maximax absolute acceleration) of a measured record, exact
    for the record linear between its samples."""
    from ..environments import read_record
    from ..environments.srs import record_frequencies
    from ..results import ShockSpectrum
    with user_errors():
        check_outputs(csv=csv, plot=plot)
        _octave(octave)
        record = read_record(record_file)
        requirement = _requirement(required_srs)
        frequency = record_frequencies(record.time.step, octave, min_hz, max_hz)
        spectrum = ShockSpectrum.from_record(record, frequency, q=q, requirement=requirement)
        if csv:
            spectrum.to_csv(csv)
        if plot:
            save_figure(spectrum.plot(), plot)
    if as_json:
        out = spectrum.to_dict()
        out["note"] = record.note
        emit_json(out)
        exit_if_failed(strict, requirement_verdicts(spectrum), " (give --required-srs)")
        return
    if record.note:
        say(f"note: {record.note}", style="yellow")
    for i, name in enumerate(spectrum.names):
        k = int(np.argmax(spectrum.maximax[:, i]))
        say(f"{name}: largest maximax SRS {spectrum.maximax[k, i]:.4g} {spectrum.units[i]} at "
            f"{spectrum.frequency.hz[k]:.4g} Hz (Q = {q:g}, {len(spectrum.frequency.hz)} "
            f"frequencies {spectrum.frequency.hz[0]:.4g}-{spectrum.frequency.hz[-1]:.4g} Hz)")
    print_requirement(spectrum)
    wrote([csv, plot])
    exit_if_failed(strict, requirement_verdicts(spectrum), " (give --required-srs)")


def overload(model: Path = ModelArg,
        temperature: Optional[str] = TemperatureOpt,
             accel: str = typer.Option(..., "--accel", help="Sustained base acceleration: a "
                                       "number of g (15) or a quantity ('15 g'); rad/s^2 for a "
                                       "rotation axis."),
             axis: str = typer.Option("y", "--axis", help="Base axis: x, y, z (or rx, ry, rz)."),
             response: list[str] = typer.Option([], "--response", help="More points: "
                                                "BODY[.POINT].DOF or beams.NAME\\[xi].DOF "
                                                "(inside a beam); repeatable."),
             plot: Optional[Path] = PlotOpt, as_json: bool = JsonOpt,
             strict: bool = StrictOpt) -> None:
    """Static displacement of every body and every mount's sag under sustained acceleration."""
    with user_errors():
        check_outputs(plot=plot)
        check_axis(axis)
        value = (number_in(accel, "rad/s^2", "angular_acceleration", "--accel")
                 if axis in ("rx", "ry", "rz")
                 else number_in(accel, "g", "acceleration", "--accel"))
        if not np.isfinite(value) or value == 0:
            raise InputError(f"must be a finite non-zero number of g, got {value!r}", "--accel")
        m = load_model(model, temperature)
        result = m.overload(value, axis, response)
        if plot:
            from ..plots.mounts import plot_mount_deflections
            unit = "rad/s^2" if result.axis.startswith("r") else "g"
            save_figure(plot_mount_deflections(
                result.mounts, title=f"{value:g} {unit} along +{result.axis}"), plot)
    if as_json:
        emit_json(result.to_dict())
        exit_if_failed(strict, travel_verdicts(result.mounts), " (no mount declares travel)")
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
    for name, value in zip(result.responses, () if result.response_values is None
                           else result.response_values):
        unit = "mrad" if names_rotation(name) else "mm"
        say(f"{name}: {value * 1e3:.6g} {unit}")
    print_mounts(result.mounts, "static deflection")
    if result.contacts is not None:
        table = result.contacts
        for k, name in enumerate(table.axes):
            say(f"{name}: snubber closed on the {'positive' if table.side[k] > 0 else 'negative'}"
                f" side, {table.penetration_m[k] * 1e3:.3g} mm past the travel, force "
                f"{table.force_n[k]:.4g} N")
        if not len(table):
            say(f"snubbers: none closed ({table.snubbers} stop(s) stay open)", style="green")
    wrote([plot])
    exit_if_failed(strict, travel_verdicts(result.mounts), " (no mount declares travel)")
