"""Unit parsing: the only module that talks to pint.

Model files hold SI numbers or strings with units (``"250 N/mm"``).
:func:`to_si` turns either into a float in SI units after checking the
dimension, so that nothing past the model layer ever sees pint.
"""

from __future__ import annotations

import re
from functools import lru_cache

import pint

from .errors import ModelError

__all__ = ["DEG_PER_H", "DIMENSIONS", "STANDARD_GRAVITY", "to_si", "unit_registry"]

#: Standard gravity, m/s² (the "g" of accelerations; CGPM 1901).
STANDARD_GRAVITY = 9.80665
#: Degrees per hour in one rad/s (attitude error rates are reported in °/h).
DEG_PER_H = 180.0 / 3.141592653589793 * 3600.0

# Dimension name -> (pint dimensionality expression, example for messages).
# Radians are dimensionless in pint, so rotational quantities are checked
# as their SI equivalents (N*m/rad == N*m).
DIMENSIONS: dict[str, tuple[str, str]] = {
    "mass": ("[mass]", "12 kg"),
    "length": ("[length]", "25 mm"),
    "inertia": ("[mass] * [length] ** 2", "12 kg*cm^2"),
    "stiffness": ("[mass] / [time] ** 2", "250 N/mm"),
    "rotational_stiffness": ("[mass] * [length] ** 2 / [time] ** 2", "40 N*m/rad"),
    "damping": ("[mass] / [time]", "30 N*s/m"),
    "rotational_damping": ("[mass] * [length] ** 2 / [time]", "0.1 N*m*s/rad"),
    "frequency": ("1 / [time]", "200 Hz"),
    "time": ("[time]", "20 ms"),
    "acceleration": ("[length] / [time] ** 2", "5 g"),
    "velocity": ("[length] / [time]", "0.1 m/s"),
    "angular_velocity": ("1 / [time]", "0.1 rad/s"),
    "angle": ("[]", "0.5 deg"),
    "angular_acceleration": ("1 / [time] ** 2", "10 rad/s^2"),
    "dimensionless": ("[]", "0.1"),
}


@lru_cache(maxsize=1)
def unit_registry() -> pint.UnitRegistry:
    """Return the shared pint registry (``g`` means standard gravity)."""
    return pint.UnitRegistry()


# In vibration work a lone "g" is standard gravity, never gram ("gram" still works).
_LONE_G = re.compile(r"(?<![A-Za-z_])g(?![A-Za-z_0-9])")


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
        The value in SI units (kg, m, s, N, rad).

    Raises
    ------
    ModelError
        If the value is not a number, cannot be parsed, or has the wrong dimension.

    Examples
    --------
    >>> to_si("250 N/mm", "stiffness")
    250000.0
    >>> to_si(3, "mass")
    3.0
    """
    expected, example = DIMENSIONS[dimension]
    if isinstance(value, bool):
        raise ModelError(f"expected a number ({example!r}), got the boolean {value!r}", path)
    if isinstance(value, (int, float)):
        return float(value)
    if not isinstance(value, str):
        raise ModelError(
            f"expected a number or a string with units such as {example!r}, "
            f"got {type(value).__name__} {value!r}", path)
    ureg = unit_registry()
    try:
        quantity = ureg.Quantity(_LONE_G.sub("g_0", value))
    except Exception as exc:  # pint raises many unrelated types on bad text
        raise ModelError(f"cannot read {value!r} as a quantity ({exc}); write it like {example!r}",
                         path) from None
    target = ureg.get_dimensionality(expected)
    if quantity.dimensionality != target:
        got = quantity.dimensionality
        raise ModelError(
            f"{value!r} has dimension {got if got else 'dimensionless'}, but a value of "
            f"{dimension.replace('_', ' ')} needs {target if target else 'no dimension'}; "
            f"write it like {example!r}", path)
    magnitude = quantity.to_base_units().magnitude
    return float(magnitude)


#: Power of d/dt applied to a displacement for each response quantity.
_QUANTITY_SUFFIX = {"displacement": "", "velocity": "/s", "acceleration": "/s^2"}


def quantity_unit(is_rotation: bool, quantity: str, si: bool = False) -> str:
    """Unit of a response quantity as mstmm reports it.

    Translational accelerations are in g (as random and sine inputs are)
    unless ``si``; everything else is SI (m, m/s, rad, rad/s, rad/s^2).

    >>> quantity_unit(False, "acceleration"), quantity_unit(True, "velocity")
    ('g', 'rad/s')
    """
    if quantity not in _QUANTITY_SUFFIX:
        raise ValueError(f"unknown quantity {quantity!r}")
    if quantity == "acceleration" and not is_rotation and not si:
        return "g"
    return ("rad" if is_rotation else "m") + _QUANTITY_SUFFIX[quantity]


def unit_scale(unit: str) -> float:
    """SI value of one ``unit`` as returned by :func:`quantity_unit` (g -> 9.80665)."""
    return STANDARD_GRAVITY if unit == "g" else 1.0


def unit_suffix(unit: str) -> str:
    """A unit as a CSV-header suffix: ``m/s^2`` -> ``m_per_s2``, ``g`` -> ``g``.

    >>> unit_suffix("m/s^2"), unit_suffix("(m/s^2)/m"), unit_suffix("g^2/Hz"), unit_suffix("1")
    ('m_per_s2', 'm_per_s2_per_m', 'g2_per_hz', 'ratio')
    """
    if unit == "1":
        return "ratio"
    text = unit.replace("(", "").replace(")", "").replace("^", "").replace("²", "2")
    return text.replace("/", "_per_").replace("*", "_").replace(" ", "").replace("Hz", "hz")
