"""Command-line interface.  It parses arguments and prints; all numerics live in the package."""

from __future__ import annotations

import contextlib
import json
import sys
from pathlib import Path
from typing import Iterator, Optional

import numpy as np
import typer
from rich.console import Console
from rich.table import Table
from rich.text import Text

from . import METHODS, load
from .errors import MstmmError, SelectionError
from .frequency import Frequency

app = typer.Typer(add_completion=False, pretty_exceptions_enable=False, no_args_is_help=True,
                  help="Linear vibration of multibody trees by the transfer matrix method.")
console = Console()
errors = Console(stderr=True)

ModelArg = typer.Argument(..., help="Model file (TOML).", show_default=False)
MethodOpt = typer.Option("mstmm", "--method", help=f"One of: {', '.join(METHODS)}.")
JsonOpt = typer.Option(False, "--json", help="Print one JSON object on stdout.")


@contextlib.contextmanager
def _user_errors() -> Iterator[None]:
    """Turn every error a user can cause into one clear line and exit status 1."""
    try:
        yield
    except MstmmError as exc:
        _print_error(str(exc))
    except OSError as exc:
        _print_error(f"{exc.filename or ''}: {exc.strerror or exc}")


def _print_error(message: str) -> None:
    errors.print(Text("error: ", style="bold red") + Text(message), soft_wrap=True)
    raise typer.Exit(1)


def _emit_json(data: dict) -> None:
    sys.stdout.write(json.dumps(data) + "\n")


@app.command()
def check(model: Path = ModelArg, as_json: bool = JsonOpt) -> None:
    """Validate a model and summarise its bodies, joints and deduced trees."""
    with _user_errors():
        summary = load(model).summary()
    if as_json:
        _emit_json(summary)
        return
    console.print(f"[bold]{summary['title'] or model}[/]: valid")
    table = Table("body", "mass [kg]", "centroid [m]", "points")
    for name, body in summary["bodies"].items():
        table.add_row(name, f"{body['mass_kg']:.4g}", str(np.round(body["centroid_m"], 4).tolist()),
                      ", ".join(body["points"]))
    console.print(table)
    table = Table("joint", "connects", "mounts")
    for name, joint in summary["joints"].items():
        table.add_row(name, " - ".join(joint["connects"]), str(joint["mounts"]))
    console.print(table)
    for i, tree in enumerate(summary["trees"], 1):
        console.print(f"tree {i}: root [bold]{tree['root']}[/], bodies {', '.join(tree['bodies'])}")
        for body, kids in tree["branches"].items():
            console.print(f"  {body} <- {', '.join(kids)}")
        console.print(f"  boundary ends: free {tree['free_ends'] or '-'}, base {tree['base_ends']}")
        console.print(f"  overall transfer equation order {tree['transfer_equation_order']} vs "
                      f"{tree['newton_euler_dof']} Newton–Euler DOF")


@app.command()
def modes(model: Path = ModelArg,
          max_hz: float = typer.Option(..., "--max-hz", help="Upper frequency limit, Hz."),
          method: str = MethodOpt,
          shapes: bool = typer.Option(False, "--shapes", help="Include mode shapes in --json."),
          as_json: bool = JsonOpt) -> None:
    """Undamped natural frequencies with the base fixed, with multiplicity."""
    with _user_errors():
        m = load(model)
        if shapes:
            result = m.mode_shapes(max_hz, method=method)
            frequencies = result.frequencies_hz
        else:
            frequencies = m.natural_frequencies(max_hz, method=method)
    if as_json:
        out = {"frequencies_hz": frequencies.tolist(), "count": len(frequencies),
               "max_hz": max_hz, "method": method}
        if shapes:
            out["shapes"] = result.to_dict()["shapes"]
        _emit_json(out)
        return
    table = Table("mode", "frequency [Hz]", title=f"natural frequencies below {max_hz:g} Hz "
                  f"({method})")
    for i, f in enumerate(frequencies, 1):
        table.add_row(str(i), f"{f:.6f}")
    console.print(table)


@app.command()
def frf(model: Path = ModelArg,
        excite: str = typer.Option("base.y", "--excite", help="Base DOF, e.g. base.y."),
        response: list[str] = typer.Option(..., "--response",
                                           help="BODY.DOF or BODY.POINT.DOF; repeatable."),
        freq: str = typer.Option("1:1000:1000", "--freq", help="START:STOP:N in Hz."),
        log: bool = typer.Option(False, "--log", help="Log-spaced frequencies."),
        method: str = MethodOpt,
        quantity: str = typer.Option("displacement", "--quantity",
                                     help="displacement, velocity or acceleration."),
        csv: Optional[Path] = typer.Option(None, "--csv", help="Write the FRF as CSV."),
        plot: Optional[Path] = typer.Option(None, "--plot",
                                            help="Draw MSTMM and Newton–Euler on one figure."),
        as_json: bool = JsonOpt) -> None:
    """Frequency response per unit base motion."""
    with _user_errors():
        m = load(model)
        frequency = Frequency.parse(freq, log=log)
        result = m.frequency_response(frequency, excite, response, method, quantity)
        reference = m.frequency_response(frequency, excite, response, "newton-euler", quantity)
        difference = _max_relative_difference(result.values, reference.values)
        if csv:
            result.to_csv(csv)
        if plot:
            _save_frf_plot(result, reference, plot, difference)
    if as_json:
        out = result.to_dict()
        out["max_relative_difference_vs_newton_euler"] = difference
        _emit_json(out)
        return
    for i, name in enumerate(result.responses):
        magnitude = np.abs(result.values[:, i])
        k = int(np.argmax(magnitude))
        console.print(f"{name}: peak |H| = {magnitude[k]:.6g} {result.units[i]} at "
                      f"{frequency.hz[k]:.6g} Hz")
    console.print(f"max relative difference {method} vs newton-euler: {difference:.3g}")
    for path in (csv, plot):
        if path:
            console.print(f"wrote {path}")


def _max_relative_difference(values: np.ndarray, reference: np.ndarray) -> float:
    scale = np.abs(reference).max(axis=0, keepdims=True)
    return float(np.max(np.abs(values - reference) / np.maximum(np.abs(reference), 1e-12 * scale)))


def _save_frf_plot(result, reference, path: Path, difference: float) -> None:
    from .plots import plot_frequency_response
    fig = plot_frequency_response([result, reference], labels=[result.method, "newton-euler"])
    fig.suptitle(f"max relative difference {difference:.2e}", fontsize="small")
    _save_figure(fig, path)


# -- vibration environments --------------------------------------------------------

def _interval(text: str) -> float:
    from .units import to_si
    return to_si(text, "time", "--interval")


def _write_outputs(result, csv: Optional[Path], plot: Optional[Path], **plot_options) -> None:
    if csv:
        result.to_csv(csv)
    if plot:
        _save_figure(result.plot(**plot_options), plot)


def _save_figure(fig, path: Path) -> None:
    import io

    import matplotlib.pyplot as plt

    from .io import atomic_write_bytes
    buffer = io.BytesIO()
    fig.savefig(buffer, format=path.suffix.lstrip(".") or "png", dpi=120, bbox_inches="tight")
    plt.close(fig)
    atomic_write_bytes(path, buffer.getvalue())


CsvOpt = typer.Option(None, "--csv", help="Write the curves as CSV.")
PlotOpt = typer.Option(None, "--plot", help="Write a figure (PNG, SVG or PDF).")


@app.command()
def sine(model: Path = ModelArg,
         excite: str = typer.Option("base.y", "--excite", help="Base DOF."),
         response: list[str] = typer.Option(..., "--response", help="BODY[.POINT].DOF; repeatable."),
         freq: str = typer.Option(..., "--freq", help="F or START:STOP:N in Hz."),
         log: bool = typer.Option(False, "--log", help="Log-spaced sweep."),
         amplitude: str = typer.Option("0.2 mm", "--amplitude",
                                       help="Input amplitude: displacement ('0.2 mm') or "
                                            "acceleration ('5 g')."),
         quantity: str = typer.Option("acceleration", "--quantity",
                                      help="Response: displacement, velocity or acceleration."),
         method: str = MethodOpt, csv: Optional[Path] = CsvOpt, plot: Optional[Path] = PlotOpt,
         as_json: bool = JsonOpt) -> None:
    """Steady-state amplitude and phase under sinusoidal base motion."""
    from .analyses.sine import sine_response
    from .environments import SineInput
    with _user_errors():
        m = load(model)
        result = sine_response(m, SineInput.parse(freq, amplitude, excite, log), response,
                               quantity, method)
        _write_outputs(result, csv, plot)
    if as_json:
        _emit_json(result.to_dict())
        return
    for i, name in enumerate(result.responses):
        k = int(np.argmax(result.amplitude[:, i]))
        console.print(f"{name}: peak {quantity} amplitude {result.amplitude[k, i]:.6g} "
                      f"{result.units[i]} at {result.frequency.hz[k]:.6g} Hz")


@app.command("random")
def random_(model: Path = ModelArg,
            psd: list[str] = typer.Option(..., "--psd", help="Preset name or PSD file (CSV "
                                          "frequency_hz,g2_per_hz, or TOML); one per --excite."),
            excite: list[str] = typer.Option(["base.y"], "--excite",
                                             help="Base DOF driven by each --psd."),
            response: list[str] = typer.Option(..., "--response", help="BODY[.POINT].DOF."),
            quantity: str = typer.Option("acceleration", "--quantity"),
            limit: float = typer.Option(2.0, "--limit", help="RMS limit of the index (g)."),
            band_start: float = typer.Option(200.0, "--band-start",
                                             help="Start of the falling-PSD band, Hz."),
            min_drop: float = typer.Option(6.0, "--min-drop",
                                           help="Required PSD fall above --band-start, dB/oct."),
            points: int = typer.Option(4000, "--points", help="Integration grid size."),
            method: str = MethodOpt, csv: Optional[Path] = CsvOpt,
            plot: Optional[Path] = PlotOpt, as_json: bool = JsonOpt) -> None:
    """Output PSD, RMS and 3-sigma under random base vibration, and the index verdict."""
    from .analyses.random import random_response
    from .environments import spectrum_from
    with _user_errors():
        if len(psd) != len(excite):
            raise MstmmError(f"give one --excite per --psd (got {len(excite)} and {len(psd)})")
        m = load(model)
        inputs = {e: spectrum_from(p) for e, p in zip(excite, psd)}
        result = random_response(m, inputs, response, quantity, method, points)
        verdict = result.check(limit, band_start, min_drop)
        _write_outputs(result, csv, plot)
    if as_json:
        out = result.to_dict()
        first = out["responses"][result.responses[0]]
        out.update(input_rms_g=float(result.input_rms[0]), output_rms_g=first["rms"],
                   output_three_sigma_g=first["three_sigma"], output_units=first["units"],
                   output_psd_g2_per_hz=first["output_psd"], index=verdict.to_dict())
        _emit_json(out)
        return
    for name, r in zip(result.inputs, result.input_rms):
        console.print(f"input {name}: {r:.4g} Grms")
    for i, name in enumerate(result.responses):
        console.print(f"{name}: {result.rms[i]:.4g} {result.units[i]} rms, "
                      f"3σ {result.three_sigma[i]:.4g} {result.units[i]}")
    console.print(Text(str(verdict), style="green" if verdict.passed else "red"))


@app.command()
def attitude(model: Path = ModelArg,
             excite: str = typer.Option("base.y", "--excite", help="Base DOF."),
             body: str = typer.Option("platform", "--body", help="Body carrying the gyros."),
             sine_freq: Optional[str] = typer.Option(None, "--sine", help="START:STOP:N Hz."),
             psd: Optional[str] = typer.Option(None, "--psd", help="Preset or PSD file."),
             amplitude: str = typer.Option("0.2 mm", "--amplitude",
                                           help="Sine amplitude ('0.2 mm' or '5 g')."),
             log: bool = typer.Option(False, "--log", help="Log-spaced sine sweep."),
             interval: str = typer.Option("20 ms", "--interval", help="Update interval h."),
             algorithm: str = typer.Option("uncompensated", "--algorithm",
                                           help="uncompensated or two-sample."),
             accelerometer: Optional[str] = typer.Option(
                 None, "--accelerometer", help="BODY.POINT for the sculling (velocity) error."),
             method: str = MethodOpt, csv: Optional[Path] = CsvOpt,
             plot: Optional[Path] = PlotOpt, as_json: bool = JsonOpt) -> None:
    """Savage coning and attitude-algorithm error rates (deg/h) under sine or random vibration."""
    from .analyses.attitude import DEG_PER_H, attitude_error_random, attitude_error_sine
    from .environments import SineInput, spectrum_from
    with _user_errors():
        if (sine_freq is None) == (psd is None):
            raise MstmmError("give exactly one of --sine START:STOP:N or --psd PRESET|FILE")
        m = load(model)
        h = _interval(interval)
        if sine_freq is not None:
            result = attitude_error_sine(m, SineInput.parse(sine_freq, amplitude, excite, log),
                                         body, h, algorithm, accelerometer, method)
            natural = m.natural_frequencies(float(result.frequency_hz.max()))
            _write_outputs(result, csv, plot, natural_frequencies_hz=natural)
        else:
            result = attitude_error_random(m, {excite: spectrum_from(psd)}, body, h, algorithm,
                                           accelerometer, method)
            if plot:
                raise MstmmError("--plot draws sine sweeps; use --csv for the random densities")
            _write_outputs(result, csv, None)
    if as_json:
        _emit_json(result.to_dict())
        return
    if sine_freq is not None:
        magnitude = np.linalg.norm(result.error_rate, axis=1) * DEG_PER_H
        k = int(np.argmax(magnitude))
        console.print(f"largest |error rate| {magnitude[k]:.4g} deg/h at "
                      f"{result.frequency_hz[k]:.4g} Hz ({algorithm}, h = {h * 1e3:g} ms)")
    else:
        console.print(f"mean coning rate {np.round(result.mean_coning_rate * DEG_PER_H, 4)} deg/h")
        console.print(f"mean error rate {np.round(result.mean_error_rate * DEG_PER_H, 4)} deg/h "
                      f"({algorithm}, h = {h * 1e3:g} ms)")


@app.command()
def report(model: Path = typer.Argument(None, help="Model file (default: bundled LGSIMU)."),
           output: Path = typer.Option(Path("report.html"), "-o", "--output",
                                       help="HTML file to write; CSVs go next to it."),
           psd: Optional[str] = typer.Option(None, "--psd", help="Input PSD (default: the "
                                             "bundled examples/lgsimu-psd.csv)."),
           body: str = typer.Option("platform", "--body", help="Body carrying the gyros."),
           response: Optional[str] = typer.Option(None, "--response",
                                                  help="Response (default BODY.y)."),
           excite: str = typer.Option("base.y", "--excite"),
           isolators: Optional[str] = typer.Option(None, "--isolators",
                                                   help="Joint whose damping Fig. 12 varies.")
           ) -> None:
    """Write a standalone HTML report reproducing the paper's Figs. 7-12, with CSVs."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from . import example_path
    from .environments import spectrum_from
    from .report import ReportSettings, model_notes, write_report
    with _user_errors():
        model = model or example_path()
        bundled_psd = psd is None
        spectrum = spectrum_from(str(example_path("lgsimu-psd.csv")) if bundled_psd else psd)
        m = load(model)
        notes = model_notes(model)
        if bundled_psd:
            notes.append("Input PSD (ASSUMED): the paper's Fig. 10 is lost; the NAVMAT P-9492 "
                         "screening shape scaled to the paper's 6.03 Grms is used instead.")
        settings = ReportSettings(excite=excite, body=body, response=response or "",
                                  isolator_joint=isolators or "", notes=tuple(notes))
        steps = 6
        with Progress(TextColumn("{task.description}"), BarColumn(), TimeElapsedColumn(),
                      console=errors, transient=False) as bar:
            task = bar.add_task("report", total=steps)

            def advance(step: str) -> None:
                bar.update(task, description=step)
                if bar.tasks[0].completed < steps:
                    bar.advance(task)
            written = write_report(m, spectrum, output, settings, progress=advance)
            bar.update(task, completed=steps, description="done")
    console.print(f"wrote {written[0]} and {len(written) - 1} CSV files next to it")


@app.command()
def sweep(study: Path = typer.Argument(..., help="Study file (TOML).", show_default=False),
          output: Path = typer.Option(..., "-o", "--output",
                                      help="Result file (netCDF). Run again to resume."),
          scheduler: Optional[str] = typer.Option(
              None, "--scheduler", help="dask.distributed scheduler, tcp://HOST:PORT (default: "
              "$DASK_SCHEDULER_ADDRESS, else a local cluster)."),
          workers: Optional[int] = typer.Option(
              None, "--workers", min=1, help="Local worker processes (default: all cores; 1 "
              "runs in this process)."),
          plot: Optional[Path] = typer.Option(None, "--plot", help="Save a figure (PNG/SVG/PDF)."),
          variable: Optional[str] = typer.Option(None, "--variable",
                                                 help="Variable to plot (default: the first)."),
          as_json: bool = JsonOpt) -> None:
    """Evaluate every point of a design study; results are stored as they finish."""
    import time

    from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                               TimeElapsedColumn)

    from .studies import read_study, run_study, study_summary
    with _user_errors():
        spec = read_study(study)
        started = time.perf_counter()
        with Progress(TextColumn("sweep"), BarColumn(), MofNCompleteColumn(),
                      TextColumn("points"), TimeElapsedColumn(), console=errors,
                      disable=as_json) as bar:
            task = bar.add_task("sweep", total=len(spec))
            result = run_study(spec, output, scheduler=scheduler, workers=workers,
                               on_batch=lambda done, total: bar.update(task, completed=done))
        elapsed = time.perf_counter() - started
        names = [n for n in result.data_vars if n != "error"]
        if plot:
            from .plots import plot_study
            if variable and variable not in names:
                raise SelectionError(f"unknown variable {variable!r}; the study has "
                                     f"{', '.join(names)}")
            _save_figure(plot_study(result, variable or names[0]), plot)
        summaries = {n: study_summary(result, n) for n in names}
    failed = int(result.attrs["failed_points"])
    if as_json:
        _emit_json({"output": str(output), "points": len(spec), "failed_points": failed,
                    "seconds": elapsed, "summary": summaries})
        return
    table = Table("variable", "units", "min", "mean", "max")
    for name, s in summaries.items():
        table.add_row(name, s["units"], *(_short(s[k]) for k in ("min", "mean", "max")))
    console.print(table)
    console.print(f"{len(spec)} points ({failed} failed) in {elapsed:.1f} s; wrote {output}")
    if failed:
        first = next(str(e) for e in result["error"].values if e)
        console.print(f"[yellow]first failure:[/] {first}")


def _short(value) -> str:
    values = np.atleast_1d(value)
    text = ", ".join(f"{v:.4g}" for v in values[:4])
    return text + (" ..." if len(values) > 4 else "")


@app.command()
def tune(study: Path = typer.Argument(..., help="Study file with a [tune] table.",
                                      show_default=False),
         output: Path = typer.Option(..., "-o", "--output", help="Tuned model file (TOML)."),
         report_path: Optional[Path] = typer.Option(
             None, "--report", help="Markdown report (default: OUTPUT with .report.md)."),
         as_json: bool = JsonOpt) -> None:
    """Find parameter values that meet the study's targets; write the tuned model."""
    from .io import atomic_write_text
    from .model.writer import model_to_toml
    from .studies import read_study, tune as tune_study
    with _user_errors():
        spec = read_study(study)
        result = tune_study(spec)
        header = (f"Tuned by `mstmm tune {study}` from {spec.model.source}.\n"
                  + "".join(f"{k} = {v:.10g}\n" for k, v in result.parameters.items())
                  + "Values are SI. The base model's assumptions apply unchanged.")
        atomic_write_text(output, model_to_toml(result.model, header))
        report_path = report_path or output.with_suffix(".report.md")
        atomic_write_text(report_path, result.report())
    if as_json:
        _emit_json({"output": str(output), "report": str(report_path),
                    "parameters": result.parameters, "success": result.success,
                    "achieved": result.achieved.tolist(),
                    "targets": [str(t) for t in result.targets]})
    else:
        console.print(result.report(), markup=False, highlight=False)
        console.print(f"wrote {output} and {report_path}")
    if not result.success:
        raise typer.Exit(2)


def main() -> None:
    """Entry point of the ``mstmm`` command."""
    import matplotlib
    matplotlib.use("Agg")  # the CLI only writes files; never open a window
    app()


if __name__ == "__main__":
    main()
