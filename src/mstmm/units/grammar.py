"""The strict grammar of quantity strings: one number, then a bounded unit expression.

Strings are read by meaning, never evaluated as arithmetic: a string is one
decimal number followed by a unit expression made of unit names, ``*``,
``/``, whitespace, parentheses and small integer powers (``^2``, ``**-1``).
Only that unit expression reaches pint (through `.pint_cache`), so a data file
cannot make pint evaluate ``10**10**10``.  The symbol ``g`` is resolved by the
dimension that is expected (`.constants.G_RULE`).
"""

from __future__ import annotations

import math
import numbers
import re
from typing import Sequence

from ..errors import ModelError
from .constants import DIMENSIONS, G_RULE, MAX_MAGNITUDE
from .pint_cache import target_dimensionality as _target
from .pint_cache import unit_answer as _unit

__all__ = ["parse_quantity", "to_si"]

_MAX_TEXT = 100          # characters in one quantity string
_MAX_POWER = 9           # |n| in unit^n
_MAX_DEPTH = 3           # nested parentheses in a unit expression
_NUMBER = re.compile(r"\s*([+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)")
_TOKEN = re.compile(r"\s*(?:(?P<name>[^\W\d]\w*|°)|(?P<pow>\*\*|\^)|(?P<op>[*/])"
                    r"|(?P<paren>[()])|(?P<int>-?\d+)|(?P<percent>%)|(?P<dot>·))")


def to_si(value: object, dimension: str, path: str = "") -> float:
    """Convert a number or a string with units to a float in SI units.

    Parameters
    ----------
    value : float or str
        A plain number (taken as SI) or a string such as ``"250 N/mm"``.
    dimension : str
        A key of :data:`DIMENSIONS`.
    path : str
        Key path used in error messages.

    Returns
    -------
    float
        The value in SI units (kg, m, s, N, rad), finite and at most
        :data:`MAX_MAGNITUDE` in magnitude.

    Raises
    ------
    ModelError
        If the value is not a number, cannot be parsed, has the wrong dimension,
        is not finite or is out of range.

    Notes
    -----
    A lone ``g`` is read by :data:`G_RULE`: ``"3012.5 g"`` as a mass is 3.0125 kg,
    ``"5 g"`` as an acceleration is 49.03325 m/s².

    Examples
    --------
    >>> to_si("250 N/mm", "stiffness")
    250000.0
    >>> to_si(3, "mass")
    3.0
    >>> to_si("3012.5 g", "mass")
    3.0125
    >>> to_si("2 g", "acceleration")
    19.6133
    """
    expected, example = DIMENSIONS[dimension]
    if isinstance(value, bool):
        raise ModelError(f"expected a number ({example!r}), got the boolean {value!r}", path)
    if isinstance(value, numbers.Real):
        return _checked(_as_float(value, path), path, example)
    if not isinstance(value, str):
        raise ModelError(
            f"expected a number or a string with units such as {example!r}, "
            f"got {type(value).__name__} {value!r}", path)
    number, units = _split(value, path, example)
    if units is None:
        if dimension != "dimensionless":
            raise ModelError(f"{value!r} has no units; write them, e.g. {example!r} (in a "
                             "model file a bare number, not a string, is read in SI units)",
                             path)
        return _checked(number, path, example)
    (matched, factor), = _match(value, units, (dimension,), path).items()
    return _checked(number * factor, path, example, value)


def parse_quantity(text: str, dimensions: Sequence[str], option: str) -> tuple[float, str]:
    """Read a command-line quantity that must carry its units.

    Parameters
    ----------
    text : str
        For example ``"5 g"`` or ``"0.2 mm"``.
    dimensions : sequence of str
        Keys of :data:`DIMENSIONS` that the option accepts, e.g.
        ``("acceleration", "length")``.
    option : str
        Option name for messages, e.g. ``"--amplitude"``.

    Returns
    -------
    si_value : float
        Non-negative, finite value in SI units.
    dimension : str
        The entry of ``dimensions`` that matched.

    Raises
    ------
    ModelError
        For a bare number, text that is not a quantity, a dimension not in
        ``dimensions``, a negative or non-finite value, or a ``g`` that could
        be both a mass and an acceleration here.

    Examples
    --------
    >>> parse_quantity("5 g", ("length", "acceleration"), "--amplitude")
    (49.033249999999995, 'acceleration')
    >>> parse_quantity("0.2 mm", ("length", "acceleration"), "--amplitude")
    (0.0002, 'length')
    """
    forms = " or ".join(repr(DIMENSIONS[d][1]) for d in dimensions)
    if not isinstance(text, str):
        raise ModelError(f"expected a quantity with units such as {forms}, got "
                         f"{type(text).__name__} {text!r}", option)
    number, units = _split(text, option, DIMENSIONS[dimensions[0]][1])
    if units is None:
        raise ModelError(f"{text!r} has no units; write the units, e.g. {forms}", option)
    matches = _match(text, units, tuple(dimensions), option)
    (dimension, factor), = matches.items()
    value = _checked(number * factor, option, DIMENSIONS[dimension][1], text)
    if value < 0:
        raise ModelError(f"{text!r} is negative; give a magnitude >= 0 such as {forms}", option)
    return value, dimension


def _as_float(value: numbers.Real, path: str) -> float:
    try:
        return float(value)
    except OverflowError:
        raise ModelError(f"the number {str(value)[:12]}... ({len(str(value))} digits) is far "
                         f"out of range; values must be at most {MAX_MAGNITUDE:g} in SI units",
                         path) from None


def _checked(value: float, path: str, example: str, text: object = None) -> float:
    shown = repr(text) if text is not None else repr(value)
    if math.isinf(value) and text is not None and not re.search(r"(?i)inf", str(text)):
        value = math.copysign(MAX_MAGNITUDE * 2, value)  # finite digits times a unit: range
    if not math.isfinite(value):
        raise ModelError(f"{shown} is not a finite number; write a value such as {example!r}",
                         path)
    if abs(value) > MAX_MAGNITUDE:
        raise ModelError(f"{shown} is out of range: values must be at most {MAX_MAGNITUDE:g} "
                         "in SI units; check the exponent", path)
    return value


def _split(text: str, path: str, example: str) -> tuple[float, tuple[tuple[str, str], ...] | None]:
    """Number and unit tokens ``(kind, text)`` of a quantity string (None: no units)."""
    hint = f"write it like {example!r}"
    if len(text) > _MAX_TEXT:
        raise ModelError(f"a quantity of {len(text)} characters is too long (at most "
                         f"{_MAX_TEXT}); {hint}", path)
    match = _NUMBER.match(text)
    if match is None and re.match(r"\s*[+-]?(inf|nan)", text, re.IGNORECASE):
        raise ModelError(f"{text!r} is not a finite number; {hint}", path)
    if match is None:
        raise ModelError(f"cannot read {text!r} as a quantity: it must start with a number; "
                         f"{hint}", path)
    number = float(match.group(1))
    rest, tokens, position = text[match.end():], [], 0
    while position < len(rest):
        if rest[position:].isspace():
            break
        token = _TOKEN.match(rest, position)
        if token is None:
            raise ModelError(f"cannot read {text!r} as a quantity: unexpected "
                             f"{rest[position:].strip()[:10]!r} (a number, then units made of "
                             f"names, '*', '/', '^' and parentheses); {hint}", path)
        kind = token.lastgroup
        assert kind is not None  # every alternative of _TOKEN is a named group
        tokens.append((kind, token.group(kind)))
        position = token.end()
    if not tokens:
        return number, None
    _check_unit_grammar(text, tokens, path, hint)
    return number, tuple(tokens)


def _check_unit_grammar(text: str, tokens, path: str, hint: str) -> None:
    depth = 0
    for i, (kind, value) in enumerate(tokens):
        previous = tokens[i - 1][0] if i else None
        if kind == "int":
            if previous == "pow":
                if abs(int(value)) > _MAX_POWER:
                    raise ModelError(f"cannot read {text!r}: the power {value} is too large "
                                     f"(at most {_MAX_POWER}); {hint}", path)
                if i + 1 < len(tokens) and tokens[i + 1][0] == "pow":
                    raise ModelError(f"cannot read {text!r}: a power of a power is not a unit; "
                                     f"{hint}", path)
            elif value != "1":
                raise ModelError(f"cannot read {text!r}: a unit expression holds no numbers "
                                 f"other than powers and '1/...' (got {value}); {hint}", path)
        elif kind == "pow" and (i + 1 == len(tokens) or tokens[i + 1][0] != "int"):
            raise ModelError(f"cannot read {text!r}: '^' must be followed by an integer power; "
                             f"{hint}", path)
        elif kind in ("op", "dot") and (previous in (None, "op", "dot", "pow") or
                                        tokens[i - 1][1] == "(" or i + 1 == len(tokens)):
            raise ModelError(f"cannot read {text!r}: {value!r} needs a unit on each side; "
                             f"{hint}", path)
        elif kind == "paren":
            if value == ")" and (previous in ("op", "dot", "pow") or tokens[i - 1][1] == "("):
                raise ModelError(f"cannot read {text!r}: empty or unfinished parentheses; "
                                 f"{hint}", path)
            depth += 1 if value == "(" else -1
            if depth < 0 or depth > _MAX_DEPTH:
                raise ModelError(f"cannot read {text!r}: unbalanced or too deeply nested "
                                 f"parentheses; {hint}", path)
    if depth:
        raise ModelError(f"cannot read {text!r}: unbalanced parentheses; {hint}", path)


def _expression(tokens, g_means: str) -> str:
    """The unit expression in pint syntax with ``g`` replaced by ``g_means``."""
    out, operand_ended = [], False
    for i, (kind, value) in enumerate(tokens):
        power = kind == "int" and i > 0 and tokens[i - 1][0] == "pow"
        if kind == "name":
            value = {"g": g_means, "°": "degree"}.get(value, value)
        elif kind == "pow":
            value = "**"
        elif kind == "percent":
            value = "percent"
        elif kind == "dot":
            kind, value = "op", "*"
        starts = (kind in ("name", "percent") or (kind == "int" and not power)
                  or value == "(")
        if starts and operand_ended:
            out.append("*")  # juxtaposition multiplies ("N s/m")
        out.append(value)
        operand_ended = kind in ("name", "percent", "int") or value == ")"
    return " ".join(out)


def _fits(dimension: str, dimensionality: str, radians: float) -> bool:
    """Whether a unit of this dimensionality (and power of radian) is a ``dimension``.

    Radians are dimensionless, so an angle must name an angle unit, and a frequency (Hz)
    must not: ``rad/s`` or ``rpm`` as a frequency would be off by 2π.
    """
    if dimensionality != _target(dimension):
        return False
    if dimension == "angle":
        return radians == 1
    if dimension == "frequency":
        return radians == 0
    return True


def _match(text: str, tokens, dimensions: tuple[str, ...], path: str) -> dict[str, float]:
    """The one dimension of ``dimensions`` that ``tokens`` has, with its SI factor."""
    has_g = ("name", "g") in tokens
    readings: dict[str, tuple[float, str, float]] = {}
    for meaning in ("gram", "g0") if has_g else ("gram",):
        try:
            readings[meaning] = _unit(_expression(tokens, meaning))
        except (ValueError, TypeError, SyntaxError, AttributeError,
                AssertionError) as exc:  # pint asserts on some malformed expressions
            example = DIMENSIONS[dimensions[0]][1]
            raise ModelError(f"cannot read {text!r} as a quantity ({exc}); write it like "
                             f"{example!r}", path) from None
    matches = {d: (m, f) for d in dimensions for m, (f, dim, rad) in readings.items()
               if _fits(d, dim, rad)}
    if len(matches) == 1:
        (dimension, (_, factor)), = matches.items()
        return {dimension: factor}
    wanted = " or ".join(d.replace("_", " ") for d in dimensions)
    if "frequency" in dimensions and any(
            dim == _target("frequency") and rad for _, dim, rad in readings.values()):
        raise ModelError(f"{text!r} is an angular frequency; give a frequency in Hz "
                         "(divide rad/s by 2π), e.g. '200 Hz'", path)
    if "angle" in dimensions and any(dim == "dimensionless" for _, dim, _ in readings.values()):
        raise ModelError(f"{text!r} is not an angle; write an angle unit such as '0.01 rad' "
                         "or '0.5 deg'", path)
    if len(matches) > 1:
        kinds = " or ".join(f"{'an' if d[0] in 'aeiou' else 'a'} {d.replace('_', ' ')} "
                            f"(g read as {m})" for d, (m, _) in matches.items())
        raise ModelError(f"{text!r} is ambiguous here, {kinds}: {G_RULE}", path)
    if has_g:
        got = (f"{readings['gram'][1]} reading g as gram and {readings['g0'][1]} reading it "
               "as standard gravity")
    else:
        got = readings["gram"][1]
    needs = " or ".join(_target(d) for d in dimensions)
    forms = " or ".join(repr(DIMENSIONS[d][1]) for d in dimensions)
    rule = f" ({G_RULE})" if has_g else ""
    raise ModelError(f"{text!r} has dimension {got}, but a value of {wanted} needs {needs}; "
                     f"write it like {forms}{rule}", path)
