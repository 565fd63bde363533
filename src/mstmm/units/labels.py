"""Unit labels of responses: the unit of a quantity, its scale to SI, its CSV header form."""

from __future__ import annotations

import re

from ..errors import SelectionError
from .constants import STANDARD_GRAVITY

__all__ = ["quantity_unit", "unit_scale", "unit_suffix"]

#: Power of d/dt applied to a displacement for each response quantity.
_QUANTITY_SUFFIX = {"displacement": "", "velocity": "/s", "acceleration": "/s^2"}


def quantity_unit(is_rotation: bool, quantity: str, si: bool = False) -> str:
    """Unit of a response quantity as mstmm reports it.

    Translational accelerations are in g (as random and sine inputs are)
    unless ``si``; everything else is SI (m, m/s, rad, rad/s, rad/s^2).

    >>> quantity_unit(False, "acceleration"), quantity_unit(True, "velocity")
    ('g', 'rad/s')
    """
    if quantity == "force":
        return "N*m" if is_rotation else "N"
    if quantity not in _QUANTITY_SUFFIX:
        raise SelectionError(f"unknown quantity {quantity!r}; use one of "
                             f"{', '.join(_QUANTITY_SUFFIX)}, force")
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
    text = re.sub(r"[\s()]", "", unit).replace("**", "").replace("^", "").replace("²", "2")
    return re.sub(r"\bHz\b", "hz", text).replace("/", "_per_").replace("*", "_")
