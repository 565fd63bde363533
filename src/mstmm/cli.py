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

from . import METHODS, Model, load
from .errors import MstmmError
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
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .io import atomic_write_bytes
    from .plots import plot_frequency_response
    fig = plot_frequency_response([result, reference], labels=[result.method, "newton-euler"])
    fig.suptitle(f"max relative difference {difference:.2e}", fontsize="small")
    import io
    buffer = io.BytesIO()
    fig.savefig(buffer, format=path.suffix.lstrip(".") or "png", dpi=120)
    plt.close(fig)
    atomic_write_bytes(path, buffer.getvalue())


def main() -> None:
    """Entry point of the ``mstmm`` command."""
    app()


if __name__ == "__main__":
    main()
