"""Operating temperatures: where the report judges a model with temperature tables.

A model file may declare, at its top level::

    operating_temperatures = ["-40 degC", "20 degC", "70 degC"]    # cold, room, hot

Each temperature carries its unit (a bare ``-40`` could be any scale, so it is refused
with one line saying how to write the list); they must be distinct, and each must lie
inside every temperature table that does not say ``hold = true``.  They are kept in
increasing order (``ModelSpec.operating_temperatures_c``, degC).  ``mstmm report
--temperatures "-40 degC, 20 degC, 70 degC"`` gives them on the command line instead.
"""

from __future__ import annotations

from typing import Any, Sequence

from ..errors import ModelError
from ..units.temperature import temperature_c
from .spec import Joint

__all__ = ["EXAMPLE", "check_operating_range", "parse_operating_temperatures"]

#: How the list is written, quoted in every refusal.
EXAMPLE = 'operating_temperatures = ["-40 degC", "20 degC", "70 degC"]'


def parse_operating_temperatures(value: Any, path: str = "operating_temperatures",
                                 how: str = EXAMPLE) -> tuple[float, ...]:
    """Distinct temperatures with units, in degC, increasing.

    ``how`` is the spelling quoted when an entry is refused (the model-file key, or the
    report's ``--temperatures`` option).

    >>> parse_operating_temperatures(["70 degC", "-40 degC", "293.15 K"])
    (-40.0, 20.0, 70.0)
    """
    if not isinstance(value, list) or not value:
        raise ModelError(f"expected a list of temperatures with their units: {how}", path)
    out = []
    for i, item in enumerate(value):
        where = f"{path}[{i}]"
        if isinstance(item, (int, float)) and not isinstance(item, bool) or (
                isinstance(item, str) and _bare(item)):
            raise ModelError(f"{item!r} has no unit (degC? K? degF?); write each temperature "
                             f"with its unit: {how}", where)
        out.append(temperature_c(item, where))
    for i, t in enumerate(out):
        if t in out[:i]:
            raise ModelError(f"{value[i]!r} is given twice ({t:g} degC); give each operating "
                             f"temperature once: {how}", f"{path}[{i}]")
    return tuple(sorted(out))


def _bare(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def check_operating_range(temperatures: Sequence[float], joints: Sequence[Joint],
                          path: str = "operating_temperatures") -> None:
    """Refuse an operating temperature outside a temperature table without ``hold``."""
    for i, t in enumerate(temperatures):
        for joint in joints:
            for k, mount in enumerate(joint.mounts):
                for key, table in mount.temperature_tables.items():
                    low, high = float(table.temperature_c[0]), float(table.temperature_c[-1])
                    if table.hold or low <= t <= high:
                        continue
                    where = f"joints.{joint.name}" + (
                        f".mounts[{k}]" if len(joint.mounts) > 1 else "") + f".{key}"
                    raise ModelError(f"{t:g} degC is outside the table {where} ({low:g} .. "
                                     f"{high:g} degC); extend the table, add hold = true to "
                                     "it, or give operating temperatures inside it",
                                     f"{path}[{i}]")
