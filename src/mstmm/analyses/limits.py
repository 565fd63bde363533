"""Limits with units, checked against the quantity they limit (a g limit is never a length)."""

from __future__ import annotations

from ..errors import ModelError, SelectionError
from ..units import STANDARD_GRAVITY, to_si

__all__ = ["parse_limit"]

#: Dimension of a limit on each response quantity, by (quantity, is_rotation).
_LIMIT_DIMENSIONS = {("acceleration", False): ("acceleration", "2 g", "g", STANDARD_GRAVITY),
                     ("velocity", False): ("velocity", "0.1 m/s", "m/s", 1.0),
                     ("displacement", False): ("length", "1 mm", "m", 1.0),
                     ("acceleration", True): ("angular_acceleration", "10 rad/s^2",
                                              "rad/s^2", 1.0),
                     ("velocity", True): ("angular_velocity", "0.1 rad/s", "rad/s", 1.0),
                     ("displacement", True): ("angle", "0.5 deg", "rad", 1.0)}


def parse_limit(text: str, quantity: str, rotation: bool, response: str) -> float:
    """A limit on one response, in that response's reported unit (g for translational
    accelerations); its dimension must match the quantity."""
    dimension, example, unit, scale = _LIMIT_DIMENSIONS[(quantity, rotation)]
    if not any(c.isalpha() for c in str(text)):
        raise SelectionError(f"--limit {text!r} has no unit; write it like {example!r}")
    try:
        value = to_si(text, dimension, "--limit")
    except ModelError as exc:
        article = "an" if quantity[0] in "aeiou" else "a"
        raise SelectionError(f"--limit {text!r} is not {article} {quantity} limit for "
                             f"{response}; write it like {example!r}") from exc
    if not (value > 0 and value < float("inf")):
        raise SelectionError(f"--limit {text!r} must be finite and > 0")
    return value / scale
