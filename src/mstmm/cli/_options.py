"""Typer options shared by several commands, and the parsing of option values."""

from __future__ import annotations

import typer

from ..api import METHODS
from ..errors import ModelError, SelectionError
from ..analyses.limits import parse_limit
from ..units import to_si

__all__ = ["CsvOpt", "JsonOpt", "MethodOpt", "ModelArg", "MountsOpt", "PlotOpt", "one_excitation",
           "number_in", "parse_interval", "parse_limit"]

ModelArg = typer.Argument(..., help="Model file (TOML).", show_default=False)
MethodOpt = typer.Option("mstmm", "--method", help=f"One of: {', '.join(METHODS)}.")
JsonOpt = typer.Option(False, "--json", help="Print one JSON object on stdout.")
CsvOpt = typer.Option(None, "--csv", help="Write the curves as CSV (units in the header).")
PlotOpt = typer.Option(None, "--plot", help="Write a figure (.png, .svg, .pdf, or another "
                       "matplotlib format: .eps, .jpg, .tif, .webp).")
MountsOpt = typer.Option(False, "--mounts", help="Add a table of every mount: deflection "
                         "(first body of connects relative to the second, at the mount, global "
                         "axes) and force; JSON key 'mounts'.")

def parse_interval(text: str) -> float:
    """The attitude update interval, s (finite, > 0)."""
    value = to_si(text, "time", "--interval")
    if not (0 < value < float("inf")):
        raise SelectionError(f"--interval {text!r}: the update interval must be > 0, e.g. "
                             "'20 ms'")
    return value


def number_in(text: str, unit: str, dimension: str, option: str) -> float:
    """An option whose documented default unit is ``unit``: ``"30"`` or ``"30 g"`` (any unit
    of ``dimension``, e.g. ``"294 m/s^2"``), returned as a number of ``unit``."""
    text = str(text).strip()
    try:
        return float(text)
    except ValueError:
        pass
    try:
        si = to_si(text, dimension, option)
        per = to_si(f"1 {unit}", dimension, option)
    except ModelError as exc:
        raise SelectionError(f"{option} {text!r}: {exc.message} (or a plain number of {unit}, "
                             "e.g. 30)") from None
    return si / per


def one_excitation(excite: list[str], command: str) -> str:
    """The single --excite of a command that takes one (repeats are refused, not dropped)."""
    if len(excite) > 1:
        raise SelectionError(
            f"{command} takes one --excite (got {', '.join(excite)}): a coherent multi-axis "
            f"sine needs the phase between axes, which mstmm does not take yet; run {command} "
            "once per axis")
    return excite[0] if excite else "base.y"
