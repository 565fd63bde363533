"""Temperatures: ``"-40 degC"``, ``"233.15 K"``, ``"-40 degF"`` to degrees Celsius.

A temperature is an offset scale, so it is not an SI factor as every other quantity
(:func:`mstmm.units.to_si`): it is read here, to degrees Celsius, the unit of the
model file's ``temperature_c`` tables.  The common spellings are converted by their
exact formulas; any other single unit name goes to pint, which must find it a
temperature.  A string without a unit is refused (a bare -40 could be any scale).
"""

from __future__ import annotations

import math
import re

from ..errors import ModelError

__all__ = ["ABSOLUTE_ZERO_C", "temperature_c"]

#: Absolute zero, degC.
ABSOLUTE_ZERO_C = -273.15
_FORM = re.compile(r"^\s*([+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)\s*([^\W\d][\w°]*|°[CFK])?"
                   r"\s*$")
# Exact conversions of the spellings people write (degC, °C, K, degF ...) to degC.
_EXACT = {**dict.fromkeys(("degc", "°c", "celsius", "degree_celsius", "c"), lambda t: t),
          **dict.fromkeys(("k", "kelvin"), lambda t: t + ABSOLUTE_ZERO_C),
          **dict.fromkeys(("degf", "°f", "fahrenheit", "degree_fahrenheit", "f"),
                          lambda t: (t - 32.0) * 5.0 / 9.0)}
_EXAMPLE = '"-40 degC" (or "233.15 K", "-40 degF")'


def temperature_c(value: object, path: str, bare: str = "") -> float:
    """A temperature in degrees Celsius.

    Parameters
    ----------
    value : str or float
        ``"-40 degC"``, ``"233.15 K"``, ``"-40 degF"``; a plain number only when ``bare``
        says what it means.
    path : str
        Key path or option named in errors.
    bare : {"", "degC"}
        ``"degC"``: a plain number (or a string without a unit) is degrees Celsius (the
        ``temperature_c`` table key says so); ``""``: it is refused.

    Raises
    ------
    ModelError
        For a missing unit, a unit that is not a temperature, a value that is not finite
        or one below absolute zero.

    Examples
    --------
    >>> temperature_c("-40 degC", "--temperature"), round(temperature_c("233.15 K", "x"), 9)
    (-40.0, -40.0)
    >>> round(temperature_c("-40 degF", "x"), 12)
    -40.0
    >>> temperature_c(20, "temperature_c[0]", bare="degC")
    20.0
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise ModelError(f"expected a temperature such as {_EXAMPLE}, got "
                         f"{type(value).__name__} {value!r}", path)
    if isinstance(value, str):
        match = _FORM.match(value) if len(value) <= 100 else None
        if match is None:
            raise ModelError(f"cannot read {value!r} as a temperature; write a number and a "
                             f"unit such as {_EXAMPLE}", path)
        number, unit = float(match.group(1)), match.group(2)
    else:
        try:
            number, unit = float(value), None
        except OverflowError:   # an integer beyond any float
            raise ModelError(f"temperature {value!r} is not finite", path) from None
    if unit is None:
        if not bare:
            raise ModelError(f"{value!r} has no unit; write the temperature with its unit, "
                             f"e.g. {_EXAMPLE}", path)
        out = number
    else:
        out = _convert(number, unit, value, path)
    if not math.isfinite(out):
        raise ModelError(f"temperature {value!r} is not finite", path)
    if out < ABSOLUTE_ZERO_C - 1e-9:
        raise ModelError(f"temperature {value!r} is below absolute zero (-273.15 degC)", path)
    return out


def _convert(number: float, unit: str, value: object, path: str) -> float:
    exact = _EXACT.get(unit.lower())
    if exact is not None:
        return float(exact(number))
    from .pint_cache import unit_registry  # only for a rarer spelling (degR, ...)
    ureg = unit_registry()
    try:
        quantity = ureg.Quantity(number, ureg.parse_units(unit))
        if quantity.dimensionality != ureg.get_dimensionality("[temperature]"):
            raise ValueError
        return float(quantity.to("degC").magnitude)
    except Exception:  # pint raises several kinds for unknown or wrong units
        raise ModelError(f"{value!r} is not a temperature; write one such as {_EXAMPLE}",
                         path) from None
