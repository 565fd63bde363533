"""Checks of sampled parameter values, before anything runs (bounds, impossible values).

Split from :mod:`mstmm.studies.parameters` (its leaves and paths) to keep both short.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import ModelError
from ..model.schema import inertia_problems
from .beam_parameters import check_beam_domain

__all__ = ["check_bounds", "check_domain"]


def check_bounds(parameter: Any, column: np.ndarray, where: str) -> None:
    """Samples of ``parameter`` (a :class:`mstmm.studies.parameters.Parameter`) outside
    its bounds, or not finite, are an error naming ``where``."""
    bad = ~np.isfinite(column)
    if parameter.bounds is not None:
        lo, hi = parameter.bounds
        bad |= (column < lo) | (column > hi)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        rule = (f"outside bounds [{parameter.bounds[0]:g}, {parameter.bounds[1]:g}]"
                if parameter.bounds is not None else "not finite")
        raise ModelError(f"{bad.sum()} of {len(column)} samples are {rule} (point {i}: "
                         f"{column[i]:g}); narrow the distribution or widen the bounds", where)


def check_domain(spec, values, parameters, where) -> None:
    """Impossible model values, found before anything runs."""
    def path(key) -> str:  # the leaf's model path, from the parameter that moves it
        return next(leaf for p in parameters for leaf in p.leaves if leaf.key == key).path()

    def owner(key):
        return next(where[k] for k, p in enumerate(parameters)
                    if any(leaf.key == key for leaf in p.leaves))

    check_beam_domain(spec, values, owner, path)
    for key, column in values.items():
        if key[0] == "beam":
            continue  # checked above
        if key[0] == "temperature":
            _check_temperatures(spec, column, owner(key))
            continue
        field = key[2] if key[0] == "body" else key[3]
        positive = field == "mass"
        if not np.isfinite(column).all():
            i = int(np.flatnonzero(~np.isfinite(column))[0])
            raise ModelError(f"makes {path(key)} {column[i]:g} at point {i}; every "
                             "model value must be finite: narrow the values or set bounds",
                             owner(key))
        if field in ("mass", "stiffness", "damping", "damping_ratio", "loss_factor"):
            bad = ~(column > 0) if positive else ~(column >= 0)
            if bad.any():
                i = int(np.flatnonzero(bad)[0])
                raise ModelError(
                    f"makes {path(key)} {'non-positive' if positive else 'negative'} at "
                    f"{bad.sum()} of {len(column)} points (point {i}: {column[i]:g} SI); "
                    "narrow the distribution or set bounds", owner(key))
    for body in {key[1] for key in values if key[:3][0] == "body" and key[2] == "inertia"}:
        keys = [key for key in values if key[:3] == ("body", body, "inertia")]
        n = len(values[keys[0]])
        tensors = np.repeat(spec.bodies[body].inertia[None], n, axis=0)
        for key in keys:
            tensors[:, key[3], key[4]] = tensors[:, key[4], key[3]] = values[key]
        problems = inertia_problems(tensors)
        bad = [i for i, p in enumerate(problems) if p]
        if bad:
            raise ModelError(f"at {len(bad)} of {n} points (first: point {bad[0]}) "
                             f"bodies.{body}.inertia is impossible: {problems[bad[0]]}; narrow "
                             "the distribution or set bounds", owner(keys[0]))


def _check_temperatures(spec, column: np.ndarray, where: str) -> None:
    """Temperatures outside a table (without ``hold``) are refused before anything runs:
    the tables are piecewise linear, so the extreme samples decide."""
    from ..model.temperature import spec_at_temperature
    from ..units.temperature import ABSOLUTE_ZERO_C
    if not np.isfinite(column).all() or column.min() < ABSOLUTE_ZERO_C:
        raise ModelError("every temperature must be finite and above absolute zero "
                         "(-273.15 degC); check the values", where)
    for t in (float(column.min()), float(column.max())):
        try:
            spec_at_temperature(spec, t)
        except ModelError as exc:
            raise ModelError(f"{exc.path}: {exc.message}" if exc.path else exc.message,
                             where) from None

