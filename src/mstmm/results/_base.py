"""What every result shares: the contract of `Result`.

Every result class of :mod:`mstmm.results` subclasses `Result` and has

- ``to_dict()``: JSON-ready, plain Python types;
- ``to_json()``: one strict JSON object (non-finite numbers become null: JSON has no NaN);
- ``to_csv(path)``: written atomically, a unit in every numeric column's header;
- ``plot(ax=None)``: draws itself (matplotlib) and returns the figure;
- ``to_xarray()`` where it has a frequency or time axis (labelled, units in coordinates/attrs).

``tests/results/test_contract.py`` checks all of it for every name in ``mstmm.results.__all__``.
"""

from __future__ import annotations

import json
import math
from typing import Any, Mapping

import numpy as np

__all__ = ["Result", "dataset", "finite_or_none", "plot_with"]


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


class Result:
    """Base of every result: ``to_json`` from ``to_dict``, strict (non-finite numbers become
    null); subclasses define ``to_dict``, ``to_csv`` and ``plot``."""

    def to_dict(self) -> dict:  # pragma: no cover - every result defines it
        raise NotImplementedError(f"{type(self).__name__} must define to_dict")

    def to_json(self) -> str:
        """The result as one strict JSON object (see ``to_dict`` for the keys)."""
        return json.dumps(finite_or_none(self.to_dict()), allow_nan=False)

    def to_csv(self, path: Any) -> None:  # pragma: no cover - every result defines it
        raise NotImplementedError(f"{type(self).__name__} must define to_csv")

    def plot(self, ax: Any = None) -> Any:  # pragma: no cover - every result defines it
        raise NotImplementedError(f"{type(self).__name__} must define plot")



def dataset(variables: Mapping[str, tuple[tuple[str, ...], Any, str]], coords: Mapping[str, Any],
            attrs: dict[str, Any] | None = None):
    """An ``xarray.Dataset`` of ``{name: (dims, values, unit)}`` with a ``units`` attribute on
    every variable (xarray loads only here: it is an optional dependency of the results)."""
    from .._optional import optional_import
    xr = optional_import("xarray", "studies", feature="to_xarray()")
    data = {name: xr.Variable(dims, np.asarray(values), attrs={"units": unit})
            for name, (dims, values, unit) in variables.items()}
    return xr.Dataset(data, coords=coords, attrs={k: v for k, v in (attrs or {}).items()
                                                  if v is not None})
