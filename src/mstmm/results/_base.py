"""What every result shares: JSON without bare NaN, CSV headers with units."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

__all__ = ["ResultMixin", "finite_or_none", "plot_with"]


def plot_with(function: str, *args, **kwargs):
    """Call ``mstmm.plots.<function>`` (or ``mstmm.plots.<module>.<function>`` for a dotted
    name): results draw themselves through this one door.

    The plots package sits above results (it takes results); importing it by
    name here, at call time, keeps the import graph one-way and keeps
    matplotlib out of ``import mstmm``.
    """
    import importlib
    module, _, name = function.rpartition(".")
    target = importlib.import_module("mstmm.plots" + (f".{module}" if module else ""))
    return getattr(target, name)(*args, **kwargs)


def finite_or_none(value: Any) -> Any:
    """``value`` with every non-finite float replaced by None (JSON has no NaN)."""
    if isinstance(value, dict):
        return {k: finite_or_none(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite_or_none(v) for v in value]
    if isinstance(value, np.ndarray):
        return finite_or_none(value.tolist())
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


class ResultMixin:
    """``to_json`` from ``to_dict``: strict JSON (non-finite numbers become null)."""

    def to_dict(self) -> dict:  # pragma: no cover - every result defines it
        raise NotImplementedError

    def to_json(self) -> str:
        """The result as one strict JSON object (see ``to_dict`` for the keys)."""
        return json.dumps(finite_or_none(self.to_dict()), allow_nan=False)
