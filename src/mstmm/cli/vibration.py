"""``mstmm frf``, ``sine``, ``random`` and ``attitude``: vibration in the frequency domain."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import numpy as np
import typer

from ..analyses.frequency.compare import max_relative_difference
from ..analyses.selection import names_rotation
from ..errors import FrequencyError, SelectionError
from ..frequency import Frequency
from ..units import DEG_PER_H
from ._options import (CsvOpt, JsonOpt, MethodOpt, ModelArg, MountsOpt, PlotOpt, StrictOpt,
                       check_method, check_quantity, distinct, exit_if_failed,
                       one_excitation, parse_count, parse_interval)
from ._mounts import frf_mounts, print_mounts, random_mounts, sine_mounts
from ._peaks import say_peak
from ._attitude_time import MAX_REALISATIONS
from ._random import (check_index_options, cross_psd_paths, cross_spectra, index_verdicts,
                      input_spectra, print_verdicts, verdicts_json)
from ._temperature import TemperatureOpt, load_model
from ._output import (check_outputs, emit_json, save_figure, say, user_errors, warn_coarse_grid,
                      write_outputs, wrote, xyz_text)

__all__ = ["attitude", "frf", "random_", "sine"]

FreqHelp = ("START:STOP:N in Hz (log-spaced when it spans more than a decade, unless "
            "--linear), or one frequency F.")


def _frequency(freq: str, log: bool, linear: bool) -> Frequency:
    if log and linear:
        raise SelectionError("give at most one of --log and --linear")
    try:
        return Frequency.parse(freq, log=True if log else (False if linear else None))
    except FrequencyError as exc:
        raise FrequencyError(f"--freq: {exc}") from None


def frf(model: Path = ModelArg,
        temperature: Optional[str] = TemperatureOpt,
        excite: str = typer.Option("base.y", "--excite", help="Base DOF, e.g. base.y."),
        response: list[str] = typer.Option(
            ..., "--response", help="BODY.DOF, BODY.POINT.DOF, a mount deflection "
            "joints.J.mounts\\[i].DOF (joints.J.DOF for a single spring-damper), a point inside "
            "a beam beams.NAME\\[xi].DOF or a free beam end NAME:to.DOF; repeatable."),
        freq: str = typer.Option("1:1000:1000", "--freq", help=FreqHelp),
        log: bool = typer.Option(False, "--log", help="Log-spaced frequencies."),
        linear: bool = typer.Option(False, "--linear", help="Linearly spaced frequencies."),
        method: str = MethodOpt,
        quantity: str = typer.Option(
            "displacement", "--quantity", help="displacement, velocity, acceleration, or "
            "force (mount responses only: dynamic stiffness times deflection, N or N*m)."),
        per: Optional[str] = typer.Option(
            None, "--per", help="Per unit base 'displacement' or 'acceleration' (default: "
            "acceleration for --quantity acceleration, i.e. the transmissibility; "
            "displacement otherwise)."),
        db: bool = typer.Option(False, "--db", help="Magnitudes in dB (20 log10 |H|), printed "
                                "and plotted."),
        phase: bool = typer.Option(False, "--phase", help="Also plot the phase (±180°)."),
        compare: bool = typer.Option(
            False, "--compare", help="Also solve by dense Newton–Euler (memory grows as "
            "bodies² x frequencies) and report the largest relative difference."),
        csv: Optional[Path] = typer.Option(None, "--csv", help="Write the FRF as CSV."),
        plot: Optional[Path] = PlotOpt,
        mounts: bool = MountsOpt,
        as_json: bool = JsonOpt) -> None:
    """Frequency response per unit base motion (or transmissibility), with its true peaks."""
    with user_errors():
        check_outputs(inputs=[model], csv=csv, plot=plot)
        check_method(method), check_quantity(quantity)
        response = distinct(response, "--response")
        m = load_model(model, temperature, linear=True, kernels="auto")
        frequency = _frequency(freq, log, linear)
        result = m.frequency_response(frequency, excite, response, method, quantity, per)
        reference = difference = None
        if compare:
            reference = m.frequency_response(frequency, excite, response, "newton-euler",
                                             quantity, per)
            difference = max_relative_difference(result.values, reference.values)
        peaks = result.peaks()
        if csv:
            result.to_csv(csv)
        if plot:
            if reference is None:
                fig = result.plot(phase=phase, db=db)
            else:  # --compare: the independent solution drawn over ours
                from ..plots import plot_frequency_response
                fig = plot_frequency_response([result, reference], phase=phase, db=db,
                                              labels=[result.method, "newton-euler"])
                fig.suptitle(f"max relative difference {difference:.2e}", fontsize="small")
            save_figure(fig, plot)
        table = frf_mounts(m, frequency, excite, method, result.per) if mounts else None
    if as_json:
        out = result.to_dict()
        out["peaks"] = {name: [{"frequency_hz": p.frequency_hz, "magnitude": p.magnitude,
                                "half_power_bandwidth_hz": p.half_power_bandwidth_hz,
                                "at_range_end": p.at_range_end}
                               for p in ps] for name, ps in zip(result.responses, peaks)}
        # The key stays (null unless --compare): the dense reference is opt-in.
        out["max_relative_difference_vs_newton_euler"] = difference
        if table is not None:
            out["mounts"] = table
        emit_json(out)
        return
    for i, (name, unit, ps) in enumerate(zip(result.responses, result.units, peaks)):
        warn_coarse_grid(name, ps)
        shown = "" if unit == "1" else f" {unit}"   # a transmissibility has no unit

        def value(magnitude: float, shown: str = shown) -> str:
            return (f"{20 * np.log10(magnitude):.4g} dB" + (f" re 1{shown}" if shown else "")
                    if db else f"{magnitude:.6g}{shown}")
        say_peak(name, ps, result.values[:, i], excite, "|H|", value, frequency.hz)
    if compare:
        say(f"max relative difference {method} vs newton-euler: {difference:.3g}")
    if table is not None:
        print_mounts(table, "peak |H| (grid maximum, per unit input)")
    wrote([csv, plot])


def sine(model: Path = ModelArg,
        temperature: Optional[str] = TemperatureOpt,
         excite: list[str] = typer.Option(["base.y"], "--excite", help="Base DOF (one)."),
         response: list[str] = typer.Option(
            ..., "--response", help="BODY.DOF, BODY.POINT.DOF, a mount deflection "
            "joints.J.mounts\\[i].DOF (joints.J.DOF for a single spring-damper), a point inside "
            "a beam beams.NAME\\[xi].DOF or a free beam end NAME:to.DOF; repeatable."),
         freq: str = typer.Option(..., "--freq", help=FreqHelp),
         log: bool = typer.Option(False, "--log", help="Log-spaced sweep."),
         linear: bool = typer.Option(False, "--linear", help="Linearly spaced sweep."),
         amplitude: str = typer.Option(
             "0.2 mm", "--amplitude", help="Input amplitude with its unit: displacement ('0.2 mm') "
             "or acceleration ('5 g'); for a rotational DOF '0.5 deg' or '10 rad/s^2'."),
         quantity: str = typer.Option("acceleration", "--quantity",
                                      help="Response: displacement, velocity, acceleration, "
                                           "or force (mount responses only: N or N*m); "
                                           "translational accelerations in g."),
         method: str = MethodOpt, csv: Optional[Path] = CsvOpt, plot: Optional[Path] = PlotOpt,
         mounts: bool = MountsOpt,
         as_json: bool = JsonOpt) -> None:
    """Steady-state amplitude and phase under sinusoidal base motion."""
    from ..analyses.frequency.sine import sine_response
    from ..environments import SineInput
    with user_errors():
        check_outputs(inputs=[model], csv=csv, plot=plot)
        check_method(method), check_quantity(quantity)
        response = distinct(response, "--response")
        axis = one_excitation(excite, "sine")
        m = load_model(model, temperature, linear=True, kernels="auto")
        sine_input = SineInput(_frequency(freq, log, linear), *_amplitude(amplitude, axis), axis)
        result = sine_response(m, sine_input, response, quantity, method)
        peaks = result.peaks()
        write_outputs(result, csv, plot)
        table = sine_mounts(m, sine_input, method) if mounts else None
    if as_json:
        out = result.to_dict()
        out["peaks"] = {name: [{"frequency_hz": p.frequency_hz, "amplitude": p.magnitude,
                                "at_range_end": p.at_range_end}
                               for p in ps] for name, ps in zip(result.responses, peaks)}
        if table is not None:
            out["mounts"] = table
        emit_json(out)
        return
    for i, (name, unit, ps) in enumerate(zip(result.responses, result.units, peaks)):
        warn_coarse_grid(name, ps)
        say_peak(name, ps, result.amplitude[:, i], axis, f"{quantity} amplitude",
                  lambda v, unit=unit: f"{v:.6g} {unit}", result.frequency.hz)
    if table is not None:
        print_mounts(table, "amplitude (grid maximum)")
    wrote([csv, plot])


def _with_body(m, body: str):
    """The model, if it has the gyro body named by --body (whose default is 'platform')."""
    if body not in m.spec.bodies:
        raise SelectionError(f"--body {body!r}: the model has no such body (the default is "
                             f"'platform'); give the body carrying the gyros, one of "
                             f"{', '.join(m.spec.bodies)}")
    return m


def _amplitude(text: str, excite: str) -> tuple[float, str]:
    from ..environments.sine import parse_amplitude
    return parse_amplitude(text, names_rotation(excite), "--amplitude")


def random_(model: Path = ModelArg,
        temperature: Optional[str] = TemperatureOpt,
            psd: list[str] = typer.Option(..., "--psd", help="Preset name or PSD file (CSV "
                                          "frequency_hz,g2_per_hz, or TOML); one per --excite."),
            excite: list[str] = typer.Option(["base.y"], "--excite",
                                             help="Base DOF driven by each --psd (several "
                                                  "inputs are taken as uncorrelated)."),
            response: list[str] = typer.Option(
            ..., "--response", help="BODY.DOF, BODY.POINT.DOF, a mount deflection "
            "joints.J.mounts\\[i].DOF (joints.J.DOF for a single spring-damper), a point inside "
            "a beam beams.NAME\\[xi].DOF or a free beam end NAME:to.DOF; repeatable."),
            quantity: str = typer.Option(
                "acceleration", "--quantity", help="displacement, velocity, acceleration, or "
                "force (mount responses only: dynamic stiffness times deflection, N or N*m)."),
            limit: Optional[str] = typer.Option(
                None, "--limit", help="Judge the vibration-reduction index: RMS limit with its "
                "unit ('2 g', the paper's criterion; '1 mm', '10 rad/s^2'), and the PSD fall "
                "of --min-drop above --band-start. No verdict without it."),
            band_start: Optional[float] = typer.Option(
                None, "--band-start", help="Start of the falling-PSD band of the index, Hz "
                "(default 200)."),
            min_drop: Optional[float] = typer.Option(
                None, "--min-drop", help="Required PSD fall above --band-start, dB/oct "
                "(default 6)."),
            cross_psd: list[str] = typer.Option(
                [], "--cross-psd", help="Correlate two inputs: 'base.y,base.z=FILE', FILE a CSV "
                "frequency_hz,coherence,phase_deg (coherence amplitude 0..1, phase of the second "
                "relative to the first); repeatable. Inputs are uncorrelated otherwise."),
            points: Optional[str] = typer.Option(
                None, "--points", help="Expert override: size of a fixed log integration grid "
                "(100 to 1,000,000)."),
            method: str = MethodOpt, csv: Optional[Path] = CsvOpt,
            plot: Optional[Path] = PlotOpt,
            mounts: bool = MountsOpt,
            as_json: bool = JsonOpt, strict: bool = StrictOpt) -> None:
    """Output PSD, RMS and 3-sigma under random base vibration; the index verdict with --limit."""
    from ..analyses.random.response import MAX_POINTS, MIN_POINTS, random_response
    with user_errors():
        check_outputs(inputs=[model, *psd, *cross_psd_paths(cross_psd)], csv=csv, plot=plot)
        check_method(method), check_quantity(quantity)
        grid = parse_count(points, "--points", MIN_POINTS, MAX_POINTS, "a fixed grid needs "
                           "100 points to integrate between breakpoints, and memory grows with "
                           "the points")
        judged = check_index_options(limit, band_start, min_drop, quantity)
        if strict and not judged:
            raise SelectionError("--strict needs a verdict to judge: give --limit (e.g. "
                                 "--limit '2 g')")
        names = distinct(response, "--response")
        inputs = input_spectra(psd, excite)
        m = load_model(model, temperature, linear=True, kernels="auto")
        result = random_response(m, inputs, names, quantity, method, grid,
                                 cross_spectra(cross_psd, inputs))
        verdicts = index_verdicts(result, limit, band_start, min_drop) if judged else {}
        write_outputs(result, csv, plot, verdict=list(verdicts.values()) or None)
        table = random_mounts(m, inputs, method, grid) if mounts else None
    if as_json:
        out = result.to_dict()
        first = out["responses"][result.responses[0]]
        out.update(input_rms_g=float(result.input_rms[0]), output_rms_g=first["rms"],
                   output_three_sigma_g=first["three_sigma"], output_units=first["units"],
                   output_psd_g2_per_hz=first["output_psd"], **verdicts_json(verdicts))
        if table is not None:
            out["mounts"] = table
        emit_json(out)
        exit_if_failed(strict, [v.passed for v in verdicts.values()])
        return
    for name, unit, r in zip(result.inputs, result.input_units, result.input_rms):
        say(f"input {name}: {r:.4g} {'Grms' if unit == 'g' else unit + ' rms'}")
    for i, name in enumerate(result.responses):
        say(f"{name}: {result.rms[i]:.4g} {result.units[i]} rms, "
            f"3σ {result.three_sigma[i]:.4g} {result.units[i]}")
    if result.rms_method and "dense Newton–Euler" not in result.rms_method:
        say(f"RMS by {result.rms_method}")   # the method changed with the model's size
    print_verdicts(verdicts)
    if table is not None:
        print_mounts(table, "RMS")
    wrote([csv, plot])
    exit_if_failed(strict, [v.passed for v in verdicts.values()])


def attitude(model: Path = ModelArg,
        temperature: Optional[str] = TemperatureOpt,
             excite: list[str] = typer.Option(["base.y"], "--excite",
                                              help="Base DOF; with --psd, repeat with one "
                                                   "--psd each (uncorrelated inputs)."),
             body: str = typer.Option("platform", "--body", help="Body carrying the gyros."),
             sine_freq: Optional[str] = typer.Option(None, "--sine", help="START:STOP:N Hz."),
             psd: list[str] = typer.Option([], "--psd", help="Preset or PSD file."),
             amplitude: str = typer.Option("0.2 mm", "--amplitude",
                                           help="Sine amplitude with its unit ('0.2 mm' or "
                                                "'5 g')."),
             log: bool = typer.Option(False, "--log", help="Log-spaced sine sweep."),
             linear: bool = typer.Option(False, "--linear", help="Linearly spaced sweep."),
             interval: str = typer.Option("20 ms", "--interval", help="Update interval h."),
             algorithm: str = typer.Option("uncompensated", "--algorithm",
                                           help="uncompensated or two-sample."),
             accelerometer: Optional[str] = typer.Option(
                 None, "--accelerometer", help="BODY.POINT for the sculling (velocity) error."),
             time_domain: bool = typer.Option(
                 False, "--time-domain", help="Also simulate the algorithm in time (exact "
                 "quaternion beside it) and print the simulated error rate beside the formula."),
             realisations: str = typer.Option(
                 "8", "--realisations", help="Random records simulated with --time-domain "
                 f"--psd (2 to {MAX_REALISATIONS:,})."),
             duration: float = typer.Option(1.0, "--duration", help="Length of each random "
                                            "record with --time-domain --psd, s."),
             method: str = MethodOpt, csv: Optional[Path] = CsvOpt,
             plot: Optional[Path] = PlotOpt, as_json: bool = JsonOpt) -> None:
    """Savage coning and attitude-algorithm error rates (deg/h) under sine or random vibration."""
    from ..analyses.attitude.frequency_domain import attitude_error_random, attitude_error_sine
    from ..environments import SineInput
    from ..results.attitude import AttitudeRandomResult, AttitudeSineResult
    result: AttitudeSineResult | AttitudeRandomResult
    with user_errors():
        check_outputs(inputs=[model, *psd], csv=csv, plot=plot)
        check_method(method)
        if (sine_freq is None) == (not psd):
            raise SelectionError("give exactly one of --sine START:STOP:N or --psd PRESET|FILE")
        h = parse_interval(interval)
        records = parse_count(realisations, "--realisations", 2, MAX_REALISATIONS,
                              "each is a simulated record; the standard error falls only as "
                              "1/sqrt(records)")
        if sine_freq is not None:
            axis = one_excitation(excite, "attitude --sine")
            m = _with_body(load_model(model, temperature, linear=True, kernels="auto"), body)
            sine_input = SineInput(_frequency(sine_freq, log, linear),
                                   *_amplitude(amplitude, axis), axis)
            result = attitude_error_sine(m, sine_input, body, h, algorithm, accelerometer,
                                         method)
            natural = m.natural_frequencies(float(result.frequency.hz.max()))
            write_outputs(result, csv, plot, natural_frequencies_hz=natural)
        else:
            inputs = input_spectra(psd, excite)
            m = _with_body(load_model(model, temperature, linear=True, kernels="auto"), body)
            result = attitude_error_random(m, inputs, body, h, algorithm, accelerometer, method)
            write_outputs(result, csv, plot)
        simulated = None
        if time_domain:
            from ._attitude_time import attitude_random_time, attitude_sine_time
            simulated = (attitude_sine_time(m, sine_input, body, h, algorithm, result, method)
                         if sine_freq is not None else
                         attitude_random_time(m, inputs, body, h, algorithm, duration,
                                               records, method))
    if as_json:
        out = result.to_dict()
        if simulated is not None:
            out["time_domain"] = simulated
        emit_json(out)
        return
    if isinstance(result, AttitudeSineResult):
        magnitude = np.linalg.norm(result.error_rate, axis=1) * DEG_PER_H
        k = int(np.argmax(magnitude))
        say(f"largest |error rate| {magnitude[k]:.4g} deg/h at {result.frequency.hz[k]:.4g} Hz "
            f"(grid point; {algorithm}, h = {h * 1e3:g} ms)")
        if result.velocity_error_rate is not None:  # with --accelerometer
            v = np.linalg.norm(result.velocity_error_rate, axis=1)
            j = int(np.argmax(v))
            say(f"largest |velocity error rate| at {accelerometer} {v[j]:.4g} m/s^2 at "
                f"{result.frequency.hz[j]:.4g} Hz (sculling)")
    else:
        # Significant digits, not fixed decimals: small rates must not print as "-0.".
        say(f"mean coning rate {xyz_text(result.mean_coning_rate * DEG_PER_H)} deg/h")
        say(f"mean error rate {xyz_text(result.mean_error_rate * DEG_PER_H)} deg/h "
            f"({algorithm}, h = {h * 1e3:g} ms)")
        if accelerometer:
            say(f"mean sculling rate {xyz_text(result.mean_sculling_rate)} m/s^2, velocity "
                f"error rate {xyz_text(result.mean_velocity_error_rate)} m/s^2 at "
                f"{accelerometer}")
    if simulated is not None:
        from ._attitude_time import print_time_domain
        print_time_domain(simulated, sine_freq is not None)
    wrote([csv, plot])



# -- mount tables (--mounts) --------------------------------------------------------------
