"""Reading one mount (or single spring-damper) of a model file into a :class:`Mount`.

Keys of a mount::

    at = [x, y, z]
    stiffness = [kx, ky, kz(, krx, kry, krz)]     # or {frequency_hz = [...], values = [[...]]}
    damping = [...]                               # N*s/m (N*m*s/rad), same count, optional
    damping_ratio = 0.03                          # or one per stiffness value; not with damping
    loss_factor = [...]                           # hysteretic, or a table like stiffness
    travel = "4 mm"                               # or ["4 mm", "3 mm", "4 mm"] along x, y, z,
                                                  # or {positive = ..., negative = ...}
    snubber = {stiffness = ..., damping = ...}    # the stop beyond the travel (optional
                                                  # hardening = "... N/m^3"; mstmm.model.snubbers)
    axes = [[...], [...], [...]]                  # optional: local x, y, z rows (global axes)
    axis = [ax, ay, az]                           # or: local z of an axisymmetric mount, with
    stiffness = {axial = ..., radial = ...}       #   this form for any coefficient or travel

With ``axes`` or ``axis`` every coefficient, table and ``travel`` acts along the
mount's local axes (:mod:`mstmm.model.orientation`); without them, along the
global axes.

A damping ratio above 1 is refused (8 is probably 8 %: write 0.08 or "8 %"), and so
is a travel above 0.1 m given as a bare number of metres (write its unit).

``damping_ratio`` is stored on the mount and converted to ``damping`` once
the whole model is known (:func:`mstmm.model.damping.damping_from_ratio`).
"""

from __future__ import annotations

import numbers
from typing import Any, Mapping

import numpy as np

from ..errors import ModelError
from ..units import to_si
from ..units.constants import SI_UNITS
from ._checks import check_keys, describe, vector
from .orientation import (axisymmetric_form, check_axisymmetric, parse_axes, parse_axis)
from .snubbers import parse_snubber, parse_travel
from .spec import Mount, Table
from .temperature import is_temperature_table, parse_temperature_table

__all__ = ["MOUNT_KEYS", "parse_mount"]

#: Keys of a mount; a single spring-damper joint adds ``connects``.
MOUNT_KEYS = {"at", "stiffness", "damping", "damping_ratio", "loss_factor", "travel", "axes",
              "axis", "snubber"}
_AXIAL_FORM_KEYS = ("stiffness", "damping", "damping_ratio", "loss_factor", "travel")
_TABLE_KEYS = {"frequency_hz", "values"}
#: Largest damping ratio accepted: above critical damping (1) a value is far more often a
#: percentage (8 for 8 %) than an overdamped mount.
MAX_DAMPING_RATIO = 1.0
#: Largest travel accepted as a bare number (metres): 0.1 m; above it the unit must be
#: written ("3 mm", or "0.3 m" if metres are meant), since "travel = 3" is a unit slip.
MAX_BARE_TRAVEL = 0.1


def parse_mount(data: Mapping[str, Any], path: str) -> Mount:
    """A mount from its table (keys :data:`MOUNT_KEYS`); errors name ``path``."""
    if "axes" in data and "axis" in data:
        raise ModelError("give either axes = [[...], [...], [...]] (local x, y, z) or axis = "
                         "[...] (an axisymmetric mount's local z), not both", f"{path}.axis")
    axes = (parse_axes(data["axes"], f"{path}.axes") if "axes" in data else
            parse_axis(data["axis"], f"{path}.axis") if "axis" in data else None)
    data = {key: axisymmetric_form(value, f"{path}.{key}", "axis" in data)
            if key in _AXIAL_FORM_KEYS else value for key, value in data.items()}
    mount = _parse_mount(data, path, axes)
    if "axis" in data:
        for key, values in (("stiffness", mount.stiffness), ("damping", mount.damping),
                            ("loss_factor", mount.loss_factor),
                            ("damping_ratio", mount.damping_ratio), ("travel", mount.travel),
                            ("travel", mount.travel_negative),
                            *((f"snubber.{key}", getattr(mount.snubber, key, None))
                              for key in ("stiffness", "damping", "hardening")),
                            ("stiffness", getattr(mount.stiffness_table, "values", None)),
                            ("loss_factor", getattr(mount.loss_factor_table, "values", None)),
                            *((key, table.values.reshape(-1, table.values.shape[-1]))
                              for key, table in mount.temperature_tables.items())):
            if values is not None:
                check_axisymmetric(values, f"{path}.{key}", key)
    return mount


def _parse_mount(data: Mapping[str, Any], path: str, axes: np.ndarray | None) -> Mount:
    at = vector(data["at"], f"{path}.at", "length")
    temperature: dict = {}
    stiffness, stiffness_table, n = _maybe_table(data["stiffness"], f"{path}.stiffness",
                                                 ("stiffness", "rotational_stiffness"),
                                                 temperature, "stiffness")
    if "damping" in data and "damping_ratio" in data:
        raise ModelError("give either damping (N*s/m) or damping_ratio (dimensionless), not "
                         "both", f"{path}.damping_ratio")
    coefficients = {"damping": np.zeros(6), "loss_factor": np.zeros(6)}
    tables = {}
    for key, dims in (("damping", ("damping", "rotational_damping")),
                      ("loss_factor", ("dimensionless", "dimensionless"))):
        if key not in data:
            continue
        if key == "damping" and not is_temperature_table(data[key]):
            values, table = _coefficients(data[key], f"{path}.{key}", dims), None
            count = len(data[key])
        else:
            values, table, count = _maybe_table(data[key], f"{path}.{key}", dims,
                                                temperature, key)
        if count != n:
            raise ModelError(f"{key} has {count} values but stiffness has {n}; give the same "
                             "number (3 or 6)", f"{path}.{key}")
        coefficients[key], tables[key] = values, table
    ratio = _damping_ratio(data["damping_ratio"], f"{path}.damping_ratio", n) if (
        "damping_ratio" in data) else None
    has_axis = "axis" in data
    travel, negative = parse_travel(data["travel"], f"{path}.travel", has_axis, _travel) if (
        "travel" in data) else (None, None)
    snubber = parse_snubber(data["snubber"], f"{path}.snubber", has_axis, travel is not None
                            ) if "snubber" in data else None
    return Mount(at=at, stiffness=stiffness, damping=coefficients["damping"],
                 loss_factor=coefficients["loss_factor"], stiffness_table=stiffness_table,
                 loss_factor_table=tables.get("loss_factor"), travel=travel,
                 damping_ratio=ratio, axes=axes, temperature_tables=temperature,
                 travel_negative=negative, snubber=snubber)


def _maybe_table(value: Any, path: str, dimensions: tuple[str, str],
                 temperature: dict | None = None, key: str = ""):
    """A coefficient list, or a table against frequency.  Returns (first row, Table or
    None, number of values per row).  A table against temperature goes into
    ``temperature[key]`` and its first entry stands in until the model's temperature
    is applied (:mod:`mstmm.model.temperature`)."""
    if is_temperature_table(value) and temperature is not None:
        check = _check_positive_columns if dimensions[0] == "stiffness" else None
        t_table, count = parse_temperature_table(value, path, dimensions, _coefficients,
                                                 check, frequency=key != "damping")
        temperature[key] = t_table
        first = t_table.values[0]
        if t_table.frequency_hz is None:
            return first, None, count
        return first[0], Table(t_table.frequency_hz, first), count
    if not isinstance(value, Mapping):
        return _coefficients(value, path, dimensions), None, len(value) if isinstance(
            value, list) else 0
    check_keys(value, path, _TABLE_KEYS, required=tuple(sorted(_TABLE_KEYS)))
    freq, rows = value["frequency_hz"], value["values"]
    if not isinstance(freq, list) or not isinstance(rows, list) or len(freq) != len(rows) \
            or len(freq) < 1:
        raise ModelError("a table needs frequency_hz = [f1, ...] and values = [[...], ...] "
                         "with one row per frequency", path)
    hz = np.array([to_si(f, "frequency", f"{path}.frequency_hz[{i}]") for i, f in
                   enumerate(freq)])
    if np.any(hz <= 0) or np.any(np.diff(hz) <= 0):
        raise ModelError(f"table frequencies must be positive and increasing, got {hz.tolist()}",
                         f"{path}.frequency_hz")
    table = np.array([_coefficients(row, f"{path}.values[{i}]", dimensions)
                      for i, row in enumerate(rows)])
    counts = {len(row) for row in rows}
    if len(counts) != 1:
        raise ModelError("every row of the table needs the same number of values (3 or 6)",
                         f"{path}.values")
    count = counts.pop()
    if dimensions[0] == "stiffness":
        _check_positive_columns(table[:, :count], f"{path}.values")
    return table[0], Table(hz, table), count


def _check_positive_columns(table: np.ndarray, path: str) -> None:
    """Log-log interpolation needs each stiffness column > 0 in every row (or 0 in all)."""
    given = np.any(table > 0, axis=0)
    bad = (table <= 0) & given[None, :]
    if np.any(bad):
        i, d = (int(v[0]) for v in np.nonzero(bad))
        raise ModelError(f"stiffness {table[i, d]:g} is not positive while other rows of this "
                         "column are; a stiffness table is interpolated log-log, so every row "
                         "needs a value > 0 (or give 0 in every row for a DOF without "
                         "stiffness)", f"{path}[{i}][{d}]")


def _coefficients(value: Any, path: str, dimensions: tuple[str, str]) -> np.ndarray:
    """3 translational or 6 (translational then rotational) non-negative coefficients."""
    if not isinstance(value, list) or len(value) not in (3, 6):
        raise ModelError("expected 3 values [x, y, z] or 6 values [x, y, z, rx, ry, rz], "
                         f"got {describe(value)}", path)
    out = np.zeros(6)
    for i, v in enumerate(value):
        out[i] = to_si(v, dimensions[i // 3], f"{path}[{i}]")
        if not out[i] >= 0:
            unit = SI_UNITS[dimensions[i // 3]]
            raise ModelError(f"must be non-negative, got {out[i]:g} {unit}; a mount without "
                             f"{dimensions[i // 3].replace('_', ' ')} on this axis takes 0",
                             f"{path}[{i}]")
    return out


def _damping_ratio(value: Any, path: str, n: int) -> np.ndarray:
    """One ratio for every stiffness value, or one per value (3 or 6, as the stiffness)."""
    if isinstance(value, (numbers.Real, str)) and not isinstance(value, bool):
        values = [value] * n
    elif isinstance(value, list) and len(value) == n:
        values = value
    else:
        raise ModelError(f"expected one damping ratio (e.g. 0.03) or {n} values, one per "
                         f"stiffness value, got {describe(value)}", path)
    out = np.zeros(6)
    for i, v in enumerate(values):
        where = path if not isinstance(value, list) else f"{path}[{i}]"
        out[i] = to_si(v, "dimensionless", where)
        if not out[i] >= 0:
            raise ModelError(f"a damping ratio must be >= 0, got {out[i]:g}", where)
        if out[i] > MAX_DAMPING_RATIO:
            # A percentage written as a fraction is the likely slip: 8 meant as 8 %.
            raise ModelError(f"damping ratio {v!r} is above 1 (critical damping); it is a "
                             f"fraction of critical: write {out[i] / 100:g} (or "
                             f"\"{out[i]:g} %\") for {out[i]:g} %", where)
    return out


def _travel(value: Any, path: str) -> np.ndarray:
    """Free travel along x, y, z: one length for all three axes, or three lengths."""
    values = value if isinstance(value, list) else [value] * 3
    if len(values) != 3:
        raise ModelError(f'expected one length ("4 mm") or three [x, y, z], got '
                         f"{describe(value)}", path)
    out = np.zeros(3)
    for i, v in enumerate(values):
        where = f"{path}[{i}]" if isinstance(value, list) else path
        out[i] = to_si(v, "length", where)
        if not out[i] > 0:
            raise ModelError(f"travel must be a positive length, got {out[i]:g} m", where)
        if out[i] > MAX_BARE_TRAVEL and not isinstance(v, str):
            # A bare number is metres; an isolator's sway space is millimetres.
            raise ModelError(f"travel {v!r} without a unit is read as {out[i]:g} m, more than "
                             f"an isolator's sway space; write the unit: \"{v!r} mm\" (or "
                             f"\"{v!r} m\" if metres are meant)", where)
    return out
