"""Mount coefficients against temperature (rubber stiffens and damps more when cold).

Forms of ``stiffness``, ``damping`` and ``loss_factor`` in a mount::

    stiffness = {temperature_c = [-40, 20, 70], values = [[...], [...], [...]]}
    stiffness = {temperature_c = [-40, 20, 70], frequency_hz = [10, 100, 1000],
                 values = [[[...], [...], [...]], ...]}     # [temperature][frequency][dof]
    loss_factor = {temperature_c = [...], values = [...], hold = true}

``temperature_c`` is in degrees Celsius (plain numbers, or strings with a unit:
``"233.15 K"``), increasing.  A row has 3 or 6 values, as a plain coefficient list.
``damping`` (N*s/m) takes the 1-D form only (it has no frequency table).

Rules
-----
- A model is evaluated at one temperature: every table is interpolated linearly in
  temperature, and its values are written into the mount (``stiffness``, ``damping``,
  ``loss_factor``; a 2-D table becomes the frequency table at that temperature, then
  interpolated log-log in frequency for stiffness and linearly in log f for the loss
  factor, as a frequency table is).  So every analysis, the time domain included, sees
  the model at that temperature; damping from ``damping_ratio`` is re-derived from the
  stiffness at that temperature.
- A temperature outside a table is refused unless the table says ``hold = true`` (the
  end values hold).
- A model with temperature tables needs a temperature: ``mstmm.load(path,
  temperature="-40 degC")``, ``--temperature "-40 degC"``, or a top-level
  ``reference_temperature = "20 degC"`` used when none is given.
- A temperature given to a model without temperature tables changes nothing (it is
  accepted; the CLI says so in one line).
"""

from __future__ import annotations

import dataclasses
from typing import Any, Callable, Mapping

import numpy as np

from ..errors import ModelError
from ..units import to_si
from ..units.temperature import temperature_c
from ._checks import check_keys, describe
from .spec import Joint, ModelSpec, Mount, Table, TemperatureTable

__all__ = ["TEMPERATURE_KEYS", "is_temperature_table", "joints_at_temperature",
           "parse_temperature_table", "spec_at_temperature"]

TEMPERATURE_KEYS = {"temperature_c", "frequency_hz", "values", "hold"}


def is_temperature_table(value: Any) -> bool:
    """Whether a coefficient value is a table against temperature."""
    return isinstance(value, Mapping) and "temperature_c" in value


def parse_temperature_table(value: Mapping[str, Any], path: str, dimensions: tuple[str, str],
                            coefficients: Callable[..., np.ndarray],
                            check_row: Callable[[np.ndarray, str], None] | None = None,
                            frequency: bool = True) -> tuple[TemperatureTable, int]:
    """A :class:`TemperatureTable` and its number of values per row (3 or 6).

    ``coefficients(row, path, dimensions)`` reads one row; ``check_row(table, path)`` checks
    a frequency table (stiffness: log-log needs positive columns); ``frequency`` says
    whether the 2-D form is allowed.
    """
    check_keys(value, path, TEMPERATURE_KEYS, required=("temperature_c", "values"))
    temps, rows = value["temperature_c"], value["values"]
    if not isinstance(temps, list) or not temps or not isinstance(rows, list) \
            or len(rows) != len(temps):
        raise ModelError("a temperature table needs temperature_c = [t1, ...] (degC) and "
                         "values with one entry per temperature", path)
    t = np.array([temperature_c(v, f"{path}.temperature_c[{i}]", bare="degC")
                  for i, v in enumerate(temps)])
    if np.any(np.diff(t) <= 0):
        raise ModelError(f"table temperatures must increase, got {t.tolist()} degC",
                         f"{path}.temperature_c")
    hold = value.get("hold", False)
    if not isinstance(hold, bool):
        raise ModelError(f"expected true or false, got {describe(hold)}", f"{path}.hold")
    hz = None
    if "frequency_hz" in value:
        if not frequency:
            raise ModelError("damping takes a table against temperature_c only (no "
                             "frequency_hz); use loss_factor for damping that changes with "
                             "frequency", f"{path}.frequency_hz")
        freq = value["frequency_hz"]
        if not isinstance(freq, list) or not freq:
            raise ModelError(f"expected a list of frequencies, got {describe(freq)}",
                             f"{path}.frequency_hz")
        hz = np.array([to_si(f, "frequency", f"{path}.frequency_hz[{i}]")
                       for i, f in enumerate(freq)])
        if np.any(hz <= 0) or np.any(np.diff(hz) <= 0):
            raise ModelError(f"table frequencies must be positive and increasing, got "
                             f"{hz.tolist()}", f"{path}.frequency_hz")
    counts, parsed = set(), []
    for i, row in enumerate(rows):
        where = f"{path}.values[{i}]"
        if hz is None:
            parsed.append(coefficients(row, where, dimensions))
            counts.add(len(row))
            continue
        if not isinstance(row, list) or len(row) != len(hz):
            raise ModelError(f"expected {len(hz)} rows (one per frequency_hz) of 3 or 6 "
                             f"values at this temperature, got {describe(row)}", where)
        block = np.array([coefficients(r, f"{where}[{k}]", dimensions)
                          for k, r in enumerate(row)])
        counts.update(len(r) for r in row)
        if check_row is not None:
            check_row(block, where)
        parsed.append(block)
    if len(counts) != 1:
        raise ModelError("every row of the table needs the same number of values (3 or 6)",
                         f"{path}.values")
    return TemperatureTable(t, np.array(parsed), hz, hold), counts.pop()


def mount_at_temperature(mount: Mount, t_c: float, path: str) -> Mount:
    """The mount with its temperature tables' values at ``t_c`` (degC) written in."""
    update: dict[str, Any] = {}
    for key, table in mount.temperature_tables.items():
        low, high = float(table.temperature_c[0]), float(table.temperature_c[-1])
        if not table.hold and not low <= t_c <= high:
            raise ModelError(
                f"temperature {t_c:g} degC is outside this table's {low:g} .. {high:g} degC; "
                "give a temperature in that range, or add hold = true to the table to hold "
                "its end values beyond it", f"{path}.{key}")
        values = table.at(t_c)
        if table.frequency_hz is None:
            update[key] = values
            if key != "damping":
                update[f"{key}_table"] = None
        else:
            update[key] = values[0]
            update[f"{key}_table"] = Table(table.frequency_hz, values)
    return dataclasses.replace(mount, **update) if update else mount


def joints_at_temperature(joints: tuple[Joint, ...], t_c: float) -> tuple[Joint, ...]:
    """Every mount of ``joints`` at ``t_c`` (degC); errors name the mount's key path."""
    out = []
    for joint in joints:
        mounts = tuple(mount_at_temperature(
            m, t_c, f"joints.{joint.name}" + (f".mounts[{i}]" if len(joint.mounts) > 1
                                              else "")) for i, m in enumerate(joint.mounts))
        out.append(dataclasses.replace(joint, mounts=mounts) if any(
            a is not b for a, b in zip(mounts, joint.mounts)) else joint)
    return tuple(out)


def first_table_path(joints: tuple[Joint, ...]) -> str:
    """Key path of the first temperature table ("" if none)."""
    for joint in joints:
        for i, mount in enumerate(joint.mounts):
            for key in mount.temperature_tables:
                return (f"joints.{joint.name}" + (f".mounts[{i}]" if len(joint.mounts) > 1
                                                  else "") + f".{key}")
    return ""


def spec_at_temperature(spec: ModelSpec, t_c: float) -> ModelSpec:
    """The model at ``t_c`` degC: tables interpolated, ratio damping re-derived.

    A model without temperature tables is returned with ``temperature_c`` set and its
    values unchanged.
    """
    from .conditioning import check_conditioning
    from .damping import damping_from_ratio
    if not spec.temperature_dependent:
        return dataclasses.replace(spec, temperature_c=float(t_c))
    joints = joints_at_temperature(spec.joints, float(t_c))
    joints = damping_from_ratio(spec.bodies, joints, spec.beams)
    check_conditioning(spec.bodies, joints)
    return dataclasses.replace(spec, joints=joints, temperature_c=float(t_c))


def needs_temperature(joints: tuple[Joint, ...]) -> ModelError:
    """The refusal of a model with temperature tables and no temperature."""
    return ModelError(
        "this mount is tabulated against temperature_c, so the model needs a temperature: "
        "give one (--temperature \"-40 degC\", or temperature=\"-40 degC\" in the API), or "
        "declare reference_temperature = \"20 degC\" at the top of the model file",
        first_table_path(joints))
