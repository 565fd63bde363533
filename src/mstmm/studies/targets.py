"""Tuning targets: ``variable[select] (equals | at_most | at_least) value``.

A target reads one element of a metric variable.  ``select`` gives a
position along each of the variable's extra dimensions::

    select = {mode = 3}            # the third natural frequency, by index
    select = {mode = "sensor.z"}   # the mode with the largest kinetic-energy share in
                                   # the z translation of body sensor
    mode = "sensor.z"              # the same, for a variable whose one dimension is a mode

A mode chosen by its dominant DOF is chosen again at every evaluation
(every trial point and every finite-difference perturbation), among the
modes the metric gives: it follows that mode when two modes swap order
during the tuning, where an index would jump to the other one.  The share
of body b, DOF i in mode φ is φ_bi (M_b φ_b)_i / φᵀMφ, with M_b the body's
6x6 mass matrix at its centroid (as in ``mstmm modes``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from ..analyses.modal.modes import mode_shapes_by_inverse_iteration
from ..errors import ModelError
from ..model import DOFS, ModelSpec
from ..solvers import RiccatiSolver
from .derived import ratio_damping
from .parameters import Parameter, apply_values, resolve_leaves

__all__ = ["KINDS", "TOLERANCE", "Target", "dominant_modes", "parse_target", "pick"]

#: How a target compares.
KINDS = ("equals", "at_most", "at_least")
#: Default relative tolerance of a target.
TOLERANCE = 1e-3


@dataclass(frozen=True)
class Target:
    """``variable[select] (equals | at_most | at_least) value``.

    ``select`` maps each extra dimension to a coordinate, or a mode dimension to
    ``"BODY.DOF"`` (the mode with the largest kinetic-energy share there).
    """

    variable: str
    kind: str
    value: float
    select: Mapping[str, Any]
    tolerance: float = TOLERANCE

    def met(self, achieved: float) -> bool:
        """Whether ``achieved`` meets the target within its relative tolerance."""
        if not np.isfinite(achieved):
            return False
        slack = self.tolerance * abs(self.value)
        if self.kind == "equals":
            return abs(achieved - self.value) <= slack
        if self.kind == "at_most":
            return achieved <= self.value + slack
        return achieved >= self.value - slack

    @property
    def dominant(self) -> tuple[str, str, int] | None:
        """(mode dimension, body, DOF index) when a mode is chosen by its dominant DOF."""
        for dim, value in self.select.items():
            if isinstance(value, str):
                body, dof = value.rsplit(".", 1)
                return dim, body, DOFS.index(dof)
        return None

    def __str__(self) -> str:
        where = ", ".join(f"{k}={v}" for k, v in self.select.items())
        sign = {"equals": "=", "at_most": "<=", "at_least": ">="}[self.kind]
        return f"{self.variable}[{where}] {sign} {self.value:g}" if where else \
            f"{self.variable} {sign} {self.value:g}"


def parse_target(data: Any, i: int, variables: Mapping[str, Any], modal: set[str],
                 spec: ModelSpec) -> Target:
    """Target ``i`` of ``[[tune.targets]]``; ``modal`` names the variables whose dimension
    is a mode (natural frequencies), which may be selected by ``"BODY.DOF"``."""
    where = f"tune.targets[{i}]"
    if not isinstance(data, Mapping) or "variable" not in data:
        raise ModelError("a target is a table with variable = NAME and equals, at_most or "
                         "at_least = VALUE", where)
    kinds = [k for k in KINDS if k in data]
    extra = set(data) - {"variable", "select", "mode", "tolerance", *KINDS}
    if len(kinds) != 1 or extra:
        raise ModelError("give exactly one of equals, at_most, at_least (and optionally "
                         "select or mode, tolerance)", where)
    name = data["variable"]
    if not isinstance(name, str) or name not in variables:
        raise ModelError(f"unknown variable {name!r}; the metrics give {', '.join(variables)}",
                         f"{where}.variable")
    var = variables[name]
    if not isinstance(data.get("select", {}), Mapping):
        raise ModelError("select is a table, e.g. select = {mode = 3}", f"{where}.select")
    select = dict(data.get("select", {}))
    if "mode" in data:  # shorthand for a variable whose one dimension is a mode
        if name not in modal or "select" in data:
            raise ModelError(f"mode = .. picks a mode of a natural-frequency variable, without "
                             f"select; {name} has dims {list(var.dims) or 'none'}",
                             f"{where}.mode")
        select = {var.dims[0]: data["mode"]}
    if set(select) != set(var.dims):
        raise ModelError(f"{name} has dims {list(var.dims) or 'none'}; select = "
                         f"{{{', '.join(f'{d} = ..' for d in var.dims)}}} picks one value",
                         f"{where}.select")
    for dim, value in select.items():
        key = f"{where}.mode" if "mode" in data else f"{where}.select.{dim}"
        if isinstance(value, str) and name in modal:
            _check_dof(value, spec, key)
        elif isinstance(value, bool) or value not in list(var.coords[dim]):
            hint = (' or "BODY.DOF" (the mode with the largest kinetic-energy share there, '
                    'e.g. "sensor.z")') if name in modal else ""
            raise ModelError(f"{dim} = {value!r} is not one of {list(var.coords[dim])}{hint}",
                             key)
    value = data[kinds[0]]
    if not isinstance(value, (int, float)) or isinstance(value, bool) or value == 0 \
            or not np.isfinite(float(value)):
        raise ModelError(f"{kinds[0]} must be a finite, non-zero number in the variable's "
                         f"units ({var.units}), got {value!r}", f"{where}.{kinds[0]}")
    tolerance = data.get("tolerance", TOLERANCE)
    if not isinstance(tolerance, (int, float)) or isinstance(tolerance, bool) \
            or not 0 < float(tolerance) < 1:
        raise ModelError(f"tolerance is a relative tolerance between 0 and 1 (e.g. 1e-3), got "
                         f"{tolerance!r}", f"{where}.tolerance")
    return Target(name, kinds[0], float(value), select, float(tolerance))


def _check_dof(value: str, spec: ModelSpec, where: str) -> None:
    body, _, dof = value.rpartition(".")
    if body not in spec.bodies or dof not in DOFS:
        raise ModelError(f"{value!r} is not BODY.DOF: give a body ({', '.join(spec.bodies)}) "
                         f"and one of {', '.join(DOFS)}, e.g. \"{next(iter(spec.bodies))}.z\"",
                         where)


def pick(values: np.ndarray, target: Target, var, chosen: np.ndarray | None = None
         ) -> np.ndarray:
    """The target's element at every point: ``values`` (npoints, *dims) -> (npoints,).

    ``chosen`` gives, for a mode chosen by its dominant DOF, the index of that mode at
    every point (from :func:`dominant_modes`)."""
    index: list[Any] = []
    for d in var.dims:
        if isinstance(target.select[d], str):
            index.append(chosen)
        else:
            index.append(list(var.coords[d]).index(target.select[d]))
    if chosen is not None:
        return values[(np.arange(len(values)), *index)]
    return values[(slice(None), *index)]


def dominant_modes(spec: ModelSpec, parameters: Sequence[Parameter], samples: np.ndarray,
                   hz: np.ndarray, wanted: Sequence[tuple[str, int]],
                   derive_damping: bool = True
                   ) -> dict[tuple[str, int], tuple[np.ndarray, np.ndarray]]:
    """Index of the mode with the largest kinetic-energy share in each wanted DOF.

    Parameters
    ----------
    spec : ModelSpec
        The base model.
    parameters, samples
        The design points, as for :func:`mstmm.studies.evaluate_points`.
    hz : ndarray, shape (npoints, nmodes)
        The natural frequencies at the points (NaN where a mode is absent).
    wanted : sequence of (body, DOF index)
    derive_damping : bool
        As for :func:`mstmm.studies.evaluate_points` (the shapes are undamped; the
        models are built the same way).

    Returns
    -------
    dict
        (body, DOF index) -> (index, share): ndarray of int (npoints,), the mode, and
        ndarray (npoints,), the share of its kinetic energy in that DOF.
    """
    leaves = resolve_leaves(spec, parameters, samples)
    derived = ratio_damping(spec, leaves) if derive_damping else {}
    base = RiccatiSolver(spec)
    names = list(spec.bodies)
    out = {key: (np.zeros(len(hz), dtype=int), np.zeros(len(hz))) for key in wanted}
    for p in range(len(hz)):
        model = apply_values(spec, leaves, p, derived)
        mass = np.array([b.mass_matrix for b in model.bodies.values()])
        found = np.isfinite(hz[p])
        shapes = mode_shapes_by_inverse_iteration(base.variant(model),
                                                  2 * np.pi * hz[p][found], mass)
        energy = shapes * np.einsum("bij,mbj->mbi", mass, shapes)
        energy /= energy.sum(axis=(1, 2))[:, None, None]
        for body, dof in wanted:
            share = np.full(hz.shape[1], -np.inf)
            share[found] = energy[:, names.index(body), dof]
            out[body, dof][0][p] = int(np.argmax(share))
            out[body, dof][1][p] = share.max()
    return out
