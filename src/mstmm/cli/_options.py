"""Typer options shared by several commands, and the parsing of option values."""

from __future__ import annotations

import math

import typer

from ..api import METHODS
from ..errors import ModelError, SelectionError
from ..analyses.limits import parse_limit
from ..units import MAX_MAGNITUDE, to_si

__all__ = ["CsvOpt", "JsonOpt", "MethodOpt", "ModelArg", "MountsOpt", "PlotOpt", "StrictOpt",
           "FAILED_VERDICT_STATUS", "check_axis", "check_method", "check_quantity", "distinct",
           "exit_if_failed",
           "number_in", "one_excitation", "parse_count", "parse_interval", "parse_limit"]

ModelArg = typer.Argument(..., help="Model file (TOML).", show_default=False)
MethodOpt = typer.Option("mstmm", "--method", help=f"One of: {', '.join(METHODS)}.")
JsonOpt = typer.Option(False, "--json", help="Print one JSON object on stdout.")
CsvOpt = typer.Option(None, "--csv", help="Write the curves as CSV (units in the header).")
PlotOpt = typer.Option(None, "--plot", help="Write a figure (.png, .svg, .pdf, or another "
                       "matplotlib format: .eps, .jpg, .tif, .webp).")
MountsOpt = typer.Option(False, "--mounts", help="Add a table of every mount: deflection "
                         "(first body of connects relative to the second, at the mount, global "
                         "axes) and force; JSON key 'mounts'.")

#: Exit status of ``--strict`` when a verdict is FAIL (1: bad input, 2: a command line that
#: cannot be parsed, or `tune` not meeting its targets).
FAILED_VERDICT_STATUS = 3
StrictOpt = typer.Option(False, "--strict", help="Exit with status 3 when a verdict is FAIL "
                         "(for scripts and CI gates); every output is written first.")


def exit_if_failed(strict: bool, verdicts, nothing_judged: str = "") -> None:
    """End with `FAILED_VERDICT_STATUS` when ``strict`` and any verdict is False (None:
    not judged, which does not fail); say so on stderr when nothing was judged."""
    if not strict:
        return
    verdicts = list(verdicts)
    if any(v is False for v in verdicts):
        raise typer.Exit(FAILED_VERDICT_STATUS)
    if all(v is None for v in verdicts):
        from ._output import errors
        errors.print(f"note: --strict: nothing was judged{nothing_judged}", soft_wrap=True)


def check_method(method: str) -> str:
    """``--method`` checked before any work, the option named in the refusal."""
    if method not in METHODS:
        raise SelectionError(f"--method {method!r}: unknown; use one of {', '.join(METHODS)}")
    return method


def check_quantity(quantity: str, relative: bool = False) -> str:
    """``--quantity`` checked before any work (``relative``: ``relative_...`` allowed too)."""
    from ..units.labels import quantity_unit
    try:
        quantity_unit(False, quantity.removeprefix("relative_") if relative else quantity)
    except SelectionError as exc:
        raise SelectionError(f"--quantity: {exc}") from None
    return quantity


def check_axis(axis: str) -> str:
    """A base axis option (``--axis``): x, y, z, rx, ry or rz."""
    if axis not in ("x", "y", "z", "rx", "ry", "rz"):
        raise SelectionError(f"--axis {axis!r}: give one of x, y, z, rx, ry, rz")
    return axis


def parse_interval(text: str) -> float:
    """The attitude update interval, s (finite, > 0)."""
    value = to_si(text, "time", "--interval")
    if not (0 < value < float("inf")):
        raise SelectionError(f"--interval {text!r}: the update interval must be > 0, e.g. "
                             "'20 ms'")
    return value


def number_in(text: str, unit: str, dimension: str, option: str) -> float:
    """An option whose documented default unit is ``unit``: ``"30"`` or ``"30 g"`` (any unit
    of ``dimension``, e.g. ``"294 m/s^2"``), returned as a number of ``unit``.

    A plain number is in range when its SI value is (at most ``MAX_MAGNITUDE``, as for
    a value with a unit): ``--accel 1e308`` is refused, not turned into infinity."""
    text = str(text).strip()
    try:
        value = float(text)
    except ValueError:
        pass
    else:
        # (pint loads only for a number that may be out of range: g, ms are within 1e3 of SI)
        if math.isfinite(value) and abs(value) > 1e9 and abs(
                value * (per := to_si(f"1 {unit}", dimension, option))) > MAX_MAGNITUDE:
            raise SelectionError(f"{option} {text!r}: out of range: at most "
                                 f"{MAX_MAGNITUDE / per:.3g} {unit} ({MAX_MAGNITUDE:g} in SI "
                                 "units); check the exponent")
        return value
    try:
        si = to_si(text, dimension, option)
    except ModelError as exc:
        raise SelectionError(f"{option} {text!r}: {exc.message} (or a plain number of {unit}, "
                             "e.g. 30)") from None
    return si / to_si(f"1 {unit}", dimension, option)


def parse_count(text: str | int | None, option: str, low: int, high: int,
                why: str) -> int | None:
    """A whole-number option (``4000``, ``1e5``) between ``low`` and ``high``; ``why`` says
    what the upper bound protects.  None stays None."""
    if text is None:
        return None
    shown = str(text).strip()
    try:
        value = float(shown)
    except ValueError:
        raise SelectionError(f"{option} {shown!r}: give a whole number, e.g. {low}") from None
    if not (math.isfinite(value) and value == int(value)):
        raise SelectionError(f"{option} {shown!r}: give a whole number, e.g. {low}")
    if not low <= value <= high:
        raise SelectionError(f"{option} {shown}: give at least {low:,} and at most "
                             f"{high:,} ({why})")
    return int(value)


def distinct(values: list[str], option: str) -> list[str]:
    """A repeatable option's values, refusing one given twice (it would be computed twice)."""
    seen: set[str] = set()
    for value in values:
        if value in seen:
            raise SelectionError(f"{option} {value} is given twice; give each once")
        seen.add(value)
    return list(values)


def one_excitation(excite: list[str], command: str) -> str:
    """The single --excite of a command that takes one (repeats are refused, not dropped)."""
    if len(excite) > 1:
        raise SelectionError(
            f"{command} takes one --excite (got {', '.join(excite)}): a coherent multi-axis "
            f"sine needs the phase between axes, which mstmm does not take yet; run {command} "
            "once per axis")
    return excite[0] if excite else "base.y"
