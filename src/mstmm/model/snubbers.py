"""Reading a mount's two-sided travel and its snubber.

Keys (see :mod:`mstmm.model.mounts`)::

    travel = "4 mm"                                  # both sides of x, y, z
    travel = {positive = "4 mm", negative = ["3 mm", "2 mm", "3 mm"]}
    snubber = {stiffness = "2e6 N/m", damping = "50 N*s/m", hardening = "1e12 N/m^3"}

Each value is one number for the three local axes, three values ``[x, y, z]`` or,
with ``axis``, ``{axial = ..., radial = ...}``.  An axis given a zero ``stiffness`` has no
stop (its hardening and damping are ignored); a pure cubic stop gives ``hardening`` and
no ``stiffness``.  A snubber needs the mount's ``travel``: the stop
acts beyond it.
"""

from __future__ import annotations

from typing import Any, Callable, Mapping

import numpy as np

from ..errors import ModelError
from ..units import to_si
from ._checks import check_keys, describe
from .orientation import axisymmetric_form
from .spec import Snubber

__all__ = ["SIDE_KEYS", "SNUBBER_KEYS", "parse_snubber", "parse_travel"]

#: Keys of a two-sided travel.
SIDE_KEYS = ("positive", "negative")
#: Keys of a snubber and their dimensions.
SNUBBER_KEYS = {"stiffness": "stiffness", "damping": "damping", "hardening": "cubic_stiffness"}


def parse_travel(value: Any, path: str, has_axis: bool,
                 one_side: Callable[[Any, str], np.ndarray]
                 ) -> tuple[np.ndarray, np.ndarray | None]:
    """(positive, negative or None) travel per local axis; ``one_side`` reads one side."""
    if not (isinstance(value, Mapping) and set(SIDE_KEYS) & set(value)):
        return one_side(axisymmetric_form(value, path, has_axis), path), None
    check_keys(value, path, set(SIDE_KEYS), required=SIDE_KEYS)
    positive, negative = (one_side(axisymmetric_form(value[k], f"{path}.{k}", has_axis),
                                   f"{path}.{k}") for k in SIDE_KEYS)
    return positive, negative


def parse_snubber(value: Any, path: str, has_axis: bool, has_travel: bool) -> Snubber:
    """A snubber table ``{stiffness, damping, hardening}`` (stiffness or hardening given)."""
    if not isinstance(value, Mapping):
        raise ModelError('expected a table: snubber = {stiffness = "2e6 N/m", damping = '
                         f'"50 N*s/m"}} (hardening = "... N/m^3" optional), got '
                         f"{describe(value)}", path)
    check_keys(value, path, set(SNUBBER_KEYS))
    if not ("stiffness" in value or "hardening" in value):
        raise ModelError("a snubber needs a stiffness (N/m) or a hardening (N/m^3): add "
                         'stiffness = "..."', path)
    if not has_travel:
        raise ModelError("a snubber acts beyond the mount's travel, which is not given: add "
                         'travel = "4 mm" (or {positive = ..., negative = ...}) to the mount',
                         path)
    values = {key: _per_axis(axisymmetric_form(value[key], f"{path}.{key}", has_axis),
                             f"{path}.{key}", dim) if key in value else np.zeros(3)
              for key, dim in SNUBBER_KEYS.items()}
    if "stiffness" in value:
        # An axis given zero stiffness has no stop, whatever one hardening value says
        # ({axial = ..., radial = 0} stops only the axial motion).
        open_axes = values["stiffness"] == 0
        values["hardening"] = np.where(open_axes, 0.0, values["hardening"])
        values["damping"] = np.where(open_axes, 0.0, values["damping"])
    snubber = Snubber(**values)
    if not np.any(snubber.axes):
        raise ModelError("every axis has zero snubber stiffness and hardening, so there is "
                         "no stop; give a positive stiffness, or remove the snubber", path)
    return snubber


def _per_axis(value: Any, path: str, dimension: str) -> np.ndarray:
    values = value if isinstance(value, list) else [value] * 3
    if len(values) != 3:
        raise ModelError(f"expected one value for the three axes or three [x, y, z], got "
                         f"{describe(value)}", path)
    out = np.zeros(3)
    for i, v in enumerate(values):
        where = f"{path}[{i}]" if isinstance(value, list) else path
        out[i] = to_si(v, dimension, where)
        if not (np.isfinite(out[i]) and out[i] >= 0):
            raise ModelError(f"must be a non-negative finite value, got {out[i]:g}", where)
    return out
