"""``mstmm sweep`` and ``mstmm tune``: design studies."""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Optional

import numpy as np
import typer
from rich.table import Table
from rich.text import Text

from .._optional import require
from ..errors import SelectionError
from ._options import JsonOpt
from ._output import (check_outputs, console, emit_json, errors, save_figure, say,
                      user_errors, wrote)

__all__ = ["refuse_inputs", "sweep", "tune"]


def sweep(study: Path = typer.Argument(..., help="Study file (TOML).", show_default=False),
          output: Path = typer.Option(..., "-o", "--output",
                                      help="Result file (netCDF). Run again to resume."),
          scheduler: Optional[str] = typer.Option(
              None, "--scheduler", help="dask.distributed scheduler, tcp://HOST:PORT (default: "
              "$DASK_SCHEDULER_ADDRESS, else a local cluster)."),
          workers: Optional[int] = typer.Option(
              None, "--workers", min=1, help="Local worker processes (default: chosen from "
              "the measured cost of a point and the study's size; 1 stays in this process)."),
          plot: Optional[Path] = typer.Option(None, "--plot", help="Save a figure (PNG/SVG/PDF)."),
          variable: Optional[str] = typer.Option(
              None, "--variable", help="Metric element to plot and rank, NAME or NAME[VALUE], "
              "e.g. natural_frequency_hz[2] or mean_coning_rate_deg_per_h[z] (default: the "
              "first)."),
          sensitivity_plot: Optional[Path] = typer.Option(
              None, "--sensitivity-plot", help="Random or LHS study: save the parameter "
              "ranking of --variable (PNG/SVG/PDF)."),
          as_json: bool = JsonOpt) -> None:
    """Evaluate every point of a design study; results are stored as they finish.

    After a random or LHS study the parameters are ranked, per metric element, by Spearman
    rank correlation and the RBD-FAST first-order index (SALib).
    """
    with user_errors():  # before the imports: a missing extra is one line
        require("studies", feature="mstmm sweep")
    from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                               TimeElapsedColumn)

    from ..studies import SCHEDULER_VARIABLE, read_study, run_study, study_summary
    from ..studies.runner import check_address
    from ..studies.sensitivity import metric_elements, select_element, sensitivity
    with user_errors():
        check_outputs(output=output, plot=plot, sensitivity_plot=sensitivity_plot)
        if scheduler is not None and "://" not in scheduler:
            raise SelectionError(f"--scheduler {scheduler!r}: give a scheduler address such as "
                                 "tcp://127.0.0.1:8786")
        address = scheduler or os.environ.get(SCHEDULER_VARIABLE)
        if address:  # before any work (run_study checks it too)
            check_address(address, "--scheduler" if scheduler else SCHEDULER_VARIABLE)
        spec = read_study(study)
        refuse_inputs({"study file": study, "model file": Path(spec.model.source)},
                      output=output, plot=plot, sensitivity_plot=sensitivity_plot)
        if sensitivity_plot and spec.sampling not in ("random", "lhs"):
            raise SelectionError(f"--sensitivity-plot needs a random or lhs study; this one "
                                 f"samples by {spec.sampling!r} (set [sampling] method)")
        started = time.perf_counter()
        with Progress(TextColumn("sweep"), BarColumn(), MofNCompleteColumn(),
                      TextColumn("points"), TimeElapsedColumn(), console=errors,
                      disable=as_json) as bar:
            task = bar.add_task("sweep", total=len(spec))
            result = run_study(spec, output, scheduler=scheduler, workers=workers,
                               on_batch=lambda done, total: bar.update(task, completed=done))
        elapsed = time.perf_counter() - started
        names = [str(n) for n in result.data_vars if n != "error"]
        chosen = variable or metric_elements(result, names[0])[0][0]
        name, pick = select_element(result, chosen)
        chosen_label = next(lab for lab, p in metric_elements(result, name) if p == pick)
        if plot:
            from ..plots import plot_study
            save_figure(plot_study(result, name, select=pick or None), plot)
        summaries = {n: study_summary(result, n) for n in names}
        ranked = spec.sampling in ("random", "lhs")
        if sensitivity_plot:
            save_figure(sensitivity(result, chosen).plot(), sensitivity_plot)
    failed = int(result.attrs["failed_points"])
    if as_json:
        emit_json({"output": str(output), "points": len(spec), "failed_points": failed,
                   "seconds": elapsed, "summary": summaries})
        return
    table = Table("variable", "units", "min", "mean", "max")
    for key, s in summaries.items():
        table.add_row(Text(key), Text(s["units"]),
                      *(_short(s[k]) for k in ("min", "mean", "max")))
    console.print(table)
    if ranked:
        table = Table("metric element", "parameters, most influential first: S1 (RBD-FAST), "
                      "Spearman rho", title="which parameter drives each metric")
        for s in summaries.values():
            for label, r in s["sensitivity"].items():
                if variable and label != chosen_label:
                    continue
                table.add_row(Text(label), Text("; ".join(
                    f"{e['parameter']} S1 {e['first_order']:.2f}, rho {e['spearman']:+.2f}"
                    for e in r["ranking"])))
        console.print(table)
    say(f"{len(spec)} points ({failed} failed) in {elapsed:.1f} s; wrote {output}")
    wrote([plot, sensitivity_plot])
    if failed:
        first = next(str(e) for e in result["error"].values if e)
        say(f"first failure: {first}", style="yellow")


def refuse_inputs(inputs: dict[str, Path], **outputs: Optional[Path]) -> None:
    """Refuse, before anything is written, an output that is one of the inputs (the same
    path, or a link to it)."""
    for option, path in outputs.items():
        for what, source in inputs.items():
            if path is not None and source and _same_file(path, source):
                raise SelectionError(f"--{option.replace('_', '-')} {path} is the {what} "
                                     f"{source}; writing it would overwrite an input: give "
                                     "another file")


def _same_file(a: Path, b: Path) -> bool:
    if a.resolve() == b.resolve():
        return True
    try:
        return a.exists() and b.exists() and os.path.samefile(a, b)
    except OSError:
        return False


def _short(value) -> str:
    values = np.atleast_1d(value)
    text = ", ".join(f"{v:.4g}" for v in values[:4])
    return text + (" ..." if len(values) > 4 else "")


def tune(study: Path = typer.Argument(..., help="Study file with a \\[tune] table.",
                                      show_default=False),
         output: Path = typer.Option(..., "-o", "--output",
                                     help="Tuned model file (TOML): the study's model file "
                                          "with only the tuned values changed."),
         report_path: Optional[Path] = typer.Option(
             None, "--report", help="Markdown report (default: OUTPUT with .report.md)."),
         as_json: bool = JsonOpt) -> None:
    """Find parameter values that meet the study's \\[tune] targets; write the tuned model.

    The model file is edited, not regenerated: comments, layout and units stay as
    written.  Exit status 2 when a target is not met within its tolerance.
    """
    with user_errors():  # before the imports: a missing extra is one line
        require("studies", feature="mstmm tune")
    from ..io import atomic_write_text
    from ..model.writer import edit_model_text
    from ..studies import read_study, tune as tune_study
    with user_errors():
        report_path = report_path or output.with_suffix(".report.md")
        check_outputs(output=output, report=report_path)
        spec = read_study(study, for_tune=True)
        refuse_inputs({"study file": study, "model file": Path(spec.model.source)},
                      output=output, report=report_path)
        result = tune_study(spec)
        source = spec.model.source
        text = Path(source).read_text(encoding="utf-8")
        notes: list[str] = []
        edited = edit_model_text(text, result.model, result.moved, source, notes)
        report = (result.report() + f"\nTuned by `mstmm tune {study}`; {output} is {source} "
                  "with only the tuned values changed.\n"
                  + "".join(f"\n- {note}" for note in notes) + ("\n" if notes else ""))
        atomic_write_text(output, edited)
        atomic_write_text(report_path, report)
    if as_json:
        emit_json({"output": str(output), "report": str(report_path),
                   "parameters": result.parameters, "success": result.success,
                   "message": result.message, "keep": result.keep,
                   "achieved": result.achieved.tolist(),
                   "targets": [str(t) for t in result.targets],
                   "met": [t.met(a) for t, a in zip(result.targets, result.achieved)],
                   "start": result.start, "evaluations": result.evaluations,
                   "modes": [None if m is None else {"mode": m[0], "share": m[1]}
                             for m in (result.modes or (None,) * len(result.targets))],
                   "notes": notes})
    else:
        console.print(report, markup=False, highlight=False)
        say(f"wrote {output} and {report_path}")
    if not result.success:
        raise typer.Exit(2)
