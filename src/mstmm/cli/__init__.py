"""Command-line interface.  It parses arguments and prints; all numerics live in the package.

One module per group of commands: `model` (check, modes), `vibration` (frf,
sine, random, attitude), `shock` (shock, srs, overload), `studies` (sweep, tune), `report`; `_output` and
`_options` hold what they share.
"""

from __future__ import annotations

import typer

from . import model, report, shock, studies, vibration

__all__ = ["app", "main"]

app = typer.Typer(add_completion=False, pretty_exceptions_enable=False, no_args_is_help=True,
                  help="Linear vibration of multibody trees by the transfer matrix method.")
app.command()(model.check)
app.command()(model.modes)
app.command()(vibration.frf)
app.command()(vibration.sine)
app.command("random")(vibration.random_)
app.command()(vibration.attitude)
app.command()(shock.shock)
app.command()(shock.srs)
app.command()(shock.overload)
app.command()(report.report)
app.command()(studies.sweep)
app.command()(studies.tune)


def main() -> None:
    """Entry point of the ``mstmm`` command."""
    import warnings

    from ._output import errors

    def show(message, category, filename, lineno, file=None, line=None):
        # One line per warning, without the source line numpy's default shows.
        errors.print(f"warning: {message}", soft_wrap=True)
    warnings.showwarning = show
    app()


if __name__ == "__main__":
    main()
