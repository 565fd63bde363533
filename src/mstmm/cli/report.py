"""``mstmm report``: the standalone HTML report."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Optional

import typer

from ._options import number_in, parse_interval
from .._optional import require
from ..errors import SelectionError
from ._temperature import TemperatureOpt, load_model
from ._output import check_outputs, errors, say, user_errors

__all__ = ["report"]


def report(model: Path = typer.Argument(None, help="Model file (default: bundled LGSIMU)."),
           temperature: Optional[str] = TemperatureOpt,
           temperatures: Optional[str] = typer.Option(
               None, "--temperatures", help="Operating temperatures the report judges at, "
               "each with its unit: \"-40 degC, 20 degC, 70 degC\" (default: the model's "
               "operating_temperatures). Needs temperature tables (temperature_c)."),
           output: Path = typer.Option(Path("report.html"), "-o", "--output",
                                       help="HTML file to write; CSVs go next to it."),
           psd: Optional[str] = typer.Option(None, "--psd", help="Input PSD, preset or file "
                                             "(default: the bundled examples/lgsimu-psd.csv)."),
           body: str = typer.Option("platform", "--body", help="Body carrying the gyros."),
           response: Optional[str] = typer.Option(
               None, "--response", help="Judged response (default: BODY along the --excite "
               "axis, e.g. platform.z for base.z)."),
           excite: str = typer.Option("base.y", "--excite", help="Base DOF of every input."),
           amplitude: str = typer.Option("0.2 mm", "--amplitude",
                                         help="Sine amplitude of the attitude sweep."),
           interval: str = typer.Option("20 ms", "--interval", help="Attitude update interval."),
           limit: str = typer.Option("2 g", "--limit", help="RMS limit of the index (the "
                                     "paper's criterion by default; named so in the report)."),
           isolators: Optional[str] = typer.Option(None, "--isolators",
                                                   help="Joint whose damping Fig. 5 varies."),
           shock_peak: str = typer.Option("30 g", "--shock-peak",
                                          help="Peak of the half-sine shock: '30 g' or a "
                                               "number of g."),
           shock_duration: str = typer.Option("11 ms", "--shock-duration",
                                              help="Duration of the half-sine shock: '11 ms' "
                                                   "or a number of ms."),
           overload: str = typer.Option("15 g", "--overload",
                                        help="Sustained acceleration of the overload check: "
                                             "'15 g' or a number of g."),
           static: bool = typer.Option(False, "--static", help="Matplotlib PNG figures only "
                                       "(for print), no interactive plotly figures.")
           ) -> None:
    """Write a standalone HTML report reproducing the paper's Figs. 7-12, with CSVs.

    By default the figures are interactive (zoom, hover, log axes), with the 3D model and
    the animated mode shapes; plotly.js is embedded once, so the file opens offline.
    """
    with user_errors():  # before the imports: a missing extra is one line
        require("plots", "studies", feature="mstmm report")
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from .. import example_path
    from ..environments import spectrum_from
    from ..report import ReportSettings, model_notes, write_report
    with user_errors():
        model = model or example_path()
        inputs = [model, *([psd] if psd else [])]
        check_outputs(inputs=inputs, output=output)
        _check_csv_names(output, inputs)
        bundled_psd = psd is None
        spectrum = spectrum_from(str(example_path("lgsimu-psd.csv")) if bundled_psd else psd)
        m = load_model(model, temperature)
        operating = _operating(temperatures, m, model)
        notes = model_notes(model)
        if bundled_psd:
            notes.append("Input PSD (ASSUMED): the paper's Fig. 10 is lost; the NAVMAT P-9492 "
                         "screening shape scaled to the paper's 6.03 Grms is used instead.")
        shock: dict[str, Any] = {
            "shock_peak_g": number_in(shock_peak, "g", "acceleration", "--shock-peak"),
            "shock_duration_s": number_in(shock_duration, "ms", "time", "--shock-duration") / 1e3,
            "overload_g": number_in(overload, "g", "acceleration", "--overload")}
        for option, value in zip(("--shock-peak", "--shock-duration", "--overload"),
                                 shock.values()):
            if not (0 < value < float("inf")):
                raise SelectionError(f"{option}: must be finite and > 0, e.g. "
                                     f"{'11 ms' if option == '--shock-duration' else '30 g'}")
        settings = ReportSettings(excite=excite, body=body, response=response or "", **shock,
                                  isolator_joint=isolators or "", sine_amplitude=amplitude,
                                  interval_s=parse_interval(interval), rms_limit=limit,
                                  psd_label=psd or "bundled examples/lgsimu-psd.csv",
                                  notes=tuple(notes), operating_temperatures_c=operating)
        steps = 8 if m.spec.temperature_dependent and (
            operating or m.spec.operating_temperatures_c) else 7
        with Progress(TextColumn("{task.description}"), BarColumn(), TimeElapsedColumn(),
                      console=errors, transient=False) as bar:
            task = bar.add_task("report", total=steps)

            def advance(step: str) -> None:
                bar.update(task, description=step)
                if bar.tasks[0].completed < steps:
                    bar.advance(task)
            written = write_report(m, spectrum, output, settings, progress=advance,
                                   static=static)
            bar.update(task, completed=steps, description="done")
    say(f"wrote {written[0]} and {len(written) - 1} CSV files next to it")


def _operating(option: Optional[str], model: Any, path: Path) -> tuple[float, ...]:
    """``--temperatures "-40 degC, 20 degC, 70 degC"`` in degC (each item with its unit)."""
    if option is None:
        return ()
    from ..model.operating import check_operating_range, parse_operating_temperatures
    items = [item.strip() for item in option.split(",")]
    temperatures = parse_operating_temperatures(
        items, "--temperatures", how='--temperatures "-40 degC, 20 degC, 70 degC"')
    check_operating_range(temperatures, model.spec.joints, "--temperatures")
    if not model.spec.temperature_dependent:
        errors.print(f"note: --temperatures {option} has no effect: {path} has no temperature "
                     "tables (temperature_c)", soft_wrap=True)
    return temperatures


def _check_csv_names(output: Path, inputs: list) -> None:
    """The report writes OUTPUT-STEM-*.csv next to OUTPUT: none of them may be an input."""
    stem = output.with_suffix("")
    for source in inputs:
        path = Path(source)
        if (path.is_file() and path.suffix.lower() == ".csv"
                and path.resolve().parent == stem.resolve().parent
                and path.name.startswith(f"{stem.name}-")):
            raise SelectionError(f"-o {output}: the report writes its CSVs as {stem.name}-*.csv "
                                 f"next to it, which would replace the input {source}; give "
                                 "another output name")
