"""Command-line interface.  It parses arguments and prints; all numerics live in the package.

One module per group of commands: `model` (check, modes), `vibration` (frf,
sine, random, attitude), `shock` (shock, srs, overload), `studies` (sweep, tune), `report`; `_output` and
`_options` hold what they share.
"""

from __future__ import annotations

import sys
from typing import Any, Sequence

import typer
from typer.core import TyperGroup

from . import model, report, shock, studies, vibration

__all__ = ["app", "main"]

# click's exceptions, from wherever this typer takes click (recent typers vendor it)
_click_exceptions = sys.modules[typer.BadParameter.__module__]
_ClickException = _click_exceptions.ClickException
_NoArgsIsHelp = getattr(_click_exceptions, "NoArgsIsHelpError", ())


class _OneLineUsageErrors(TyperGroup):
    """The command group, with click's usage errors (an unknown option, a missing
    argument, a value of the wrong type) printed as one line, as mstmm's own errors are,
    instead of typer's usage-and-box block.  Exit status 2, as click's."""

    def main(self, args: Sequence[str] | None = None, prog_name: str | None = None,
             complete_var: str | None = None, standalone_mode: bool = True,
             windows_expand_args: bool = True, **extra: Any) -> Any:
        if not standalone_mode:
            return super().main(args, prog_name, complete_var, False, windows_expand_args,
                                **extra)
        try:
            status = super().main(args, prog_name, complete_var, False, windows_expand_args,
                                  **extra)
        except _NoArgsIsHelp as exc:
            exc.show()                                  # `mstmm` alone: the help
            sys.exit(exc.exit_code)
        except _ClickException as exc:
            from ._output import errors, usage_error_line
            errors.print(usage_error_line(exc), soft_wrap=True)
            sys.exit(exc.exit_code)
        except typer.Abort:
            from ._output import errors
            errors.print("error: aborted", soft_wrap=True)
            sys.exit(1)
        sys.exit(status if isinstance(status, int) else 0)


app = typer.Typer(cls=_OneLineUsageErrors, add_completion=False, pretty_exceptions_enable=False,
                  no_args_is_help=True,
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
