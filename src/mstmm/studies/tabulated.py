"""A study that scales a tabulated coefficient scales its table.

A stiffness or loss factor given as a table against frequency, and a stiffness, damping
or loss factor given as a table against temperature (:mod:`mstmm.model.temperature`),
is changed by a study only by ``mode = "scale"``: the factor multiplies every row of the
table (so the coefficient at every frequency and at every temperature), which is what
a stiffer compound or a larger mount does.  A study that also varies ``temperature``
evaluates the tables at the point's temperature first; the factor, measured against the
model as it was read, then applies to those values.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Mapping, Sequence

import numpy as np

from ..model import Mount, TemperatureTable

__all__ = ["scaled_tables"]


def scaled_tables(mount: Mount, given: Mount, field: str, array: np.ndarray,
                  old: np.ndarray, changed: Sequence[int],
                  tables: Mapping[str, TemperatureTable] | None = None) -> dict[str, Any]:
    """The mount fields to replace after ``field`` was set to ``array`` (6 values).

    ``mount`` is the mount at the point's temperature (its ``field`` was ``old``),
    ``given`` the same mount as the model was read, against which the study's values
    (the entries ``changed`` of ``array``) are factors; ``tables`` the mount's temperature tables as other fields of this point
    already scaled them (default: the mount's).  Without a table of ``field``,
    ``{field: array}``.
    """
    tables = mount.temperature_tables if tables is None else tables
    table_of = {"stiffness": "stiffness_table", "loss_factor": "loss_factor_table"}.get(field)
    if field not in mount.temperature_tables and table_of is None:
        return {field: array}              # a position, a damping without a table, ...
    if field in mount.temperature_tables:
        base, factor = np.asarray(getattr(given, field)), np.ones(6)
        for i in changed:    # the others keep their values at this temperature
            factor[i] = array[i] / base[i] if base[i] != 0 else 1.0
        update: dict[str, Any] = {field: old * factor, "temperature_tables": {
            **tables, field: dataclasses.replace(tables[field],
                                                 values=tables[field].values * factor)}}
    else:
        factor = np.divide(array, old, out=np.ones_like(array), where=old != 0)
        update = {field: array}
    table = getattr(mount, table_of) if table_of else None
    if table_of and table is not None:   # a scaled frequency table keeps its shape
        update[table_of] = dataclasses.replace(table, values=table.values * factor)
    return update
