"""Design parameters: paths into a model and how sampled values change it.

A path names model values the way the TOML file does::

    bodies.platform.mass
    bodies.platform.centroid[1]
    bodies.platform.inertia[0][0]
    joints.gyro_x_hinge.stiffness[3]               (a single spring-damper)
    joints.platform_isolators.mounts[*].damping[1]
    joints.platform_isolators.mounts[0,3].stiffness[0,2]
    joints.foundation_isolators.mounts[2].at[0]
    joints.cable.damping_ratio[2]                  (a mount declared with damping_ratio)
    joints.platform_isolators.mounts[*].tilt[0]    (an angle: turn each mount about its x)
    beams.bracket.E                                (a beam: `.beam_parameters`)
    beams.bracket.section.height

``tilt[i]`` (an angle, ``"5 deg"``) turns a mount with its coefficients and travel
about its own axis i from the file's orientation (``value`` and ``offset`` alike;
:func:`mstmm.model.orientation.rotate_axes`).

``temperature`` (a temperature, ``"-40 degC"``, or a number of degC) evaluates every
temperature table of the model at each point (:mod:`mstmm.model.temperature`; modes
``value`` and ``offset``), before every other parameter; damping from ``damping_ratio`` is
then derived again at each point.  A coefficient tabulated against temperature or
frequency is changed by ``scale`` only, which scales its table
(:mod:`mstmm.studies.tabulated`).

``[*]`` selects every entry, ``[0,3]`` a list.  One parameter moves every
value it selects together: to an absolute value (``mode = "value"``), by a
factor (``"scale"``) or by a shift (``"offset"``, e.g. a mount position).

Values are resolved for all design points at once, as arrays over points,
so that a million-point tolerance study is checked before anything runs.

A mount declared with ``damping_ratio`` has no damping of its own to vary:
its damping is derived at every point from the moved values
(:mod:`mstmm.studies.derived`), and its ``damping_ratio`` is the parameter
(the damping is proportional to it).
"""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass
from typing import Iterable, Mapping, Sequence

import numpy as np

from ..errors import ModelError
from ..model import ModelSpec
from ..model.damping import damping_from_ratio
from ..model.orientation import rotate_axes
from ..model.temperature import spec_at_temperature
from .beam_parameters import (apply_beam_values, beam_base_value, beam_dimension,
                              beam_leaf_keys, beam_path, select)
from .derived import check_damping_kind
from .parameter_checks import check_bounds as _check_bounds
from .parameter_checks import check_domain as _check_domain
from .tabulated import scaled_tables

__all__ = ["MODES", "Leaf", "Parameter", "apply_values", "resolve_leaves"]

#: How a sampled number changes the values a parameter selects.
MODES = ("value", "scale", "offset")

_MOUNT_FIELDS = ("stiffness", "damping", "damping_ratio", "loss_factor", "at", "tilt")
_BODY_FIELDS = ("mass", "centroid", "inertia")
_SEGMENT = re.compile(r"^([A-Za-z0-9_\-]+)((?:\[[^\]]*\])*)$")


@dataclass(frozen=True)
class Leaf:
    """One scalar of a model: ``("body", name, field, i, j)``,
    ``("mount", joint, mount, field, i)`` or ``("beam", name, field, ...)``."""

    key: tuple

    @property
    def dimension(self) -> str:
        if self.key[0] in ("temperature", "beam"):
            return "temperature" if self.key[0] == "temperature" else beam_dimension(self.key)
        if self.key[0] == "body":  # mass, inertia or centroid
            return "length" if self.key[2] == "centroid" else self.key[2]
        field, index = self.key[3], self.key[4]
        if field == "at":
            return "length"
        if field == "tilt":
            return "angle"
        if field in ("mass", "inertia"):
            return field
        if field in ("loss_factor", "damping_ratio"):
            return "dimensionless"
        return field if index < 3 else f"rotational_{field}"

    def path(self) -> str:
        k = self.key
        if k[0] in ("temperature", "beam"):
            return "temperature" if k[0] == "temperature" else beam_path(k)
        if k[0] == "body":
            index = "".join(f"[{i}]" for i in k[3:])
            return f"bodies.{k[1]}.{k[2]}{index}"
        return f"joints.{k[1]}.mounts[{k[2]}].{k[3]}[{k[4]}]"

    def base_value(self, spec: ModelSpec) -> float:
        k = self.key
        if k[0] == "temperature":  # degC; NaN when the model was read at none
            return float("nan") if spec.temperature_c is None else spec.temperature_c
        if k[0] == "beam":
            return beam_base_value(spec, k)
        if k[0] == "body":
            value = getattr(spec.bodies[k[1]], k[2])
            return float(value if k[2] == "mass" else value[k[3:]])
        if k[3] == "tilt":  # measured from the file's orientation
            return 0.0
        mount = _joint(spec, k[1]).mounts[k[2]]
        return float(getattr(mount, k[3])[k[4]])


@dataclass(frozen=True)
class Parameter:
    """A named design variable.

    Parameters
    ----------
    name : str
        Label in the results (a coordinate).
    path : str
        What it changes (see the module docstring).
    mode : {"value", "scale", "offset"}
    units : str
        Units of the samples, for the results ("" for factors); samples are SI.
    bounds : (float, float), optional
        Allowed range of the samples (SI or factors); a sample outside is an error.
    leaves : tuple of Leaf
        The model scalars it moves, resolved against a model by :meth:`resolve`.
    """

    name: str
    path: str
    mode: str = "value"
    units: str = ""
    bounds: tuple[float, float] | None = None
    leaves: tuple[Leaf, ...] = ()

    def resolve(self, spec: ModelSpec, where: str = "") -> "Parameter":
        """Copy with ``leaves`` found in ``spec``; errors name ``where`` (the study key)."""
        if self.mode not in MODES:
            raise ModelError(f"unknown mode {self.mode!r}; use one of {', '.join(MODES)}",
                             f"{where}.mode")
        leaves = tuple(_leaves(spec, self.path, f"{where}.path"))
        check_damping_kind(spec, self.path, leaves, f"{where}.path")
        dims = {leaf.dimension for leaf in leaves}
        if self.mode != "scale" and len(dims) > 1:
            raise ModelError(f"{self.path!r} selects values of different dimensions "
                             f"({', '.join(sorted(dims))}); select translational [0,1,2] or "
                             "rotational [3,4,5] entries, or use mode = 'scale'",
                             f"{where}.path")
        if self.mode == "scale" and leaves[0].key[0] == "temperature":
            raise ModelError("a temperature cannot be scaled (degC is not a ratio scale); "
                             "use mode = 'value' or 'offset'", f"{where}.mode")
        if self.mode == "scale" and any(leaf.key[-2:-1] == ("tilt",) for leaf in leaves):
            raise ModelError(f"{self.path!r} is an angle from the file's orientation (zero), "
                             "so it cannot be scaled; use mode = 'value' or 'offset'",
                             f"{where}.mode")
        if self.mode != "scale" and any(leaf.key[0] == "mount" and leaf.key[3] in _joint(
                spec, leaf.key[1]).mounts[leaf.key[2]].temperature_tables for leaf in leaves):
            raise ModelError(f"{self.path!r} is tabulated against temperature_c; only mode = "
                             "'scale' can change it (the factor scales the table at every "
                             "temperature)", f"{where}.mode")
        if self.mode != "scale" and any(_tabulated(spec, leaf) for leaf in leaves):
            raise ModelError(f"{self.path!r} has a frequency table; only mode = 'scale' can "
                             "change it", f"{where}.mode")
        return dataclasses.replace(self, leaves=leaves)

    @property
    def dimension(self) -> str:
        """Dimension of the samples (a key of :data:`mstmm.units.DIMENSIONS`)."""
        return "dimensionless" if self.mode == "scale" else self.leaves[0].dimension


def resolve_leaves(spec: ModelSpec, parameters: Sequence[Parameter], samples: np.ndarray,
                   where: Sequence[str] | None = None) -> dict[tuple, np.ndarray]:
    """Values of every moved model scalar at every design point.

    Parameters are applied in order, so a ``scale`` after a ``value`` scales
    the new value.

    Parameters
    ----------
    spec : ModelSpec
    parameters : sequence of Parameter
        Resolved (see :meth:`Parameter.resolve`).
    samples : ndarray, shape (npoints, nparameters)
        SI values or factors.
    where : sequence of str, optional
        Study key of each parameter, for error messages.

    Returns
    -------
    dict
        Leaf key -> ndarray (npoints,).

    Raises
    ------
    ModelError
        If a sample is outside a parameter's bounds or makes a model value
        impossible (mass <= 0, negative stiffness, non-SPD inertia).
    """
    where = list(where or [f"parameters[{i}]" for i in range(len(parameters))])
    samples = np.atleast_2d(np.asarray(samples, dtype=float))
    values: dict[tuple, np.ndarray] = {}
    for k, parameter in enumerate(parameters):
        column = samples[:, k]
        _check_bounds(parameter, column, where[k])
        for leaf in parameter.leaves:
            current = values.get(leaf.key)
            if current is None:
                current = np.full(len(column), leaf.base_value(spec))
            values[leaf.key] = {"value": column, "scale": current * column,
                                "offset": current + column}[parameter.mode]
    _check_domain(spec, values, parameters, where)
    return values


def apply_values(spec: ModelSpec, values: Mapping[tuple, np.ndarray], point: int,
                 derived: Mapping[tuple[str, int], np.ndarray] | None = None) -> ModelSpec:
    """The model at one design point.

    Parameters
    ----------
    spec : ModelSpec
    values : mapping
        From :func:`resolve_leaves`.
    point : int
    derived : mapping, optional
        (joint, mount) -> damping (npoints, 6) of ``damping_ratio`` mounts, from
        :func:`mstmm.studies.derived.ratio_damping`; those mounts keep their ratios.
        A ``damping_ratio`` mount whose stiffness moves without a derived damping keeps
        its damping and loses its ratio (which no longer describes it).
    """
    derived, given = derived or {}, spec
    temperature = values.get(("temperature",))
    if temperature is not None:  # first: the other values are written into the model at T
        spec = spec_at_temperature(spec, float(temperature[point]))
        values = {k: v for k, v in values.items() if k[0] != "temperature"}
    bodies = dict(spec.bodies)
    body_changes: dict[str, dict] = {}
    mount_changes: dict[tuple[str, int], dict] = {}
    for key, column in values.items():
        if key[0] == "beam":
            continue  # below: apply_beam_values
        if key[0] == "body":
            body_changes.setdefault(key[1], {}).setdefault(key[2], []).append(
                (key[3:], column[point]))
        else:
            mount_changes.setdefault((key[1], key[2]), {}).setdefault(key[3], []).append(
                (key[4], column[point]))
    for key in derived:
        mount_changes.setdefault(key, {})
    for name, fields in body_changes.items():
        body = bodies[name]
        update = {}
        for field, items in fields.items():
            if field == "mass":
                update["mass"] = items[0][1]
                continue
            array = np.array(getattr(body, field))
            for index, value in items:
                array[index] = value
                if field == "inertia":
                    array[index[::-1]] = value
            update[field] = array
        bodies[name] = dataclasses.replace(body, **update)
    joints = list(spec.joints)
    for (name, m), fields in mount_changes.items():
        j = next(i for i, joint in enumerate(joints) if joint.name == name)
        mounts = list(joints[j].mounts)
        update = {}
        for field, items in fields.items():
            if field == "tilt":
                update["axes"] = rotate_axes(mounts[m].axes, np.bincount(
                    [i for i, _ in items], [v for _, v in items], minlength=3))
                continue
            array = np.array(getattr(mounts[m], field))
            old = array.copy()
            for index, value in items:
                array[index] = value
            update.update(scaled_tables(  # a table scales with its coefficient
                mounts[m], _joint(given, name).mounts[m], field, array, old,
                [i for i, _ in items], update.get("temperature_tables")))
        if (name, m) in derived:
            update["damping"] = np.array(derived[name, m][point])
        elif mounts[m].damping_ratio is not None and {"damping", "stiffness"} & set(update):
            update["damping_ratio"] = None  # the file's ratio no longer describes this mount
        mounts[m] = dataclasses.replace(mounts[m], **update)
        reference = np.mean([mount.at for mount in mounts], axis=0)
        joints[j] = dataclasses.replace(joints[j], mounts=tuple(mounts), reference=reference)
    beams = apply_beam_values(spec, values, point) if spec.beams else spec.beams
    if temperature is not None:  # ratio damping from the stiffness at this temperature
        joints = list(damping_from_ratio(bodies, tuple(joints), beams))
    return dataclasses.replace(spec, bodies=bodies, joints=tuple(joints), beams=beams)


# -- paths --------------------------------------------------------------------------------

def _leaves(spec: ModelSpec, path: str, where: str) -> Iterable[Leaf]:
    if path == "temperature":
        if not spec.temperature_dependent:
            raise ModelError("the model has no temperature tables (temperature_c), so a "
                             "temperature changes nothing; give a mount's stiffness, damping "
                             "or loss_factor as {temperature_c = [...], values = [...]}", where)
        return [Leaf(("temperature",))]
    parts = path.split(".") if isinstance(path, str) else []
    matched = [_SEGMENT.match(p) for p in parts]
    parsed = [m for m in matched if m is not None]
    if (len(parts) < 3 or len(parsed) < len(parts)
            or parts[0] not in ("bodies", "joints", "beams")):
        raise ModelError(f"cannot read the path {path!r}; write it like "
                         "'bodies.platform.mass', "
                         "'joints.platform_isolators.mounts[*].damping[1]' or "
                         "'beams.bracket.E'", where)
    names = [m.group(1) for m in parsed]
    indices = [re.findall(r"\[([^\]]*)\]", m.group(2)) for m in parsed]
    if parts[0] == "beams":
        return [Leaf(key) for key in beam_leaf_keys(spec, names, indices, path, where)]
    if parts[0] == "bodies":
        return _body_leaves(spec, names, indices, path, where)
    return _joint_leaves(spec, names, indices, path, where)


def _body_leaves(spec, names, indices, path, where):
    body = names[1]
    if body not in spec.bodies or indices[1]:
        raise ModelError(f"unknown body {body!r} in {path!r}; bodies: "
                         f"{', '.join(spec.bodies)}", where)
    if len(names) != 3 or names[2] not in _BODY_FIELDS:
        raise ModelError(f"{path!r}: a body parameter is one of "
                         f"{', '.join(_BODY_FIELDS)}", where)
    field, idx = names[2], indices[2]
    if field == "mass":
        if idx:
            raise ModelError(f"{path!r}: mass takes no index", where)
        return [Leaf(("body", body, "mass"))]
    if field == "centroid":
        if len(idx) > 1:
            raise ModelError(f"{path!r}: centroid takes one index [0..2]", where)
        return [Leaf(("body", body, "centroid", i))
                for i in _select(idx[0] if idx else "*", 3, path, where)]
    if len(idx) == 1 or len(idx) > 2:
        raise ModelError(f"{path!r}: give inertia[i][j] (the tensor entry; [j][i] moves "
                         "with it) or the whole inertia", where)
    rows = _select(idx[0] if idx else "*", 3, path, where)
    cols = _select(idx[1] if idx else "*", 3, path, where)
    pairs = dict.fromkeys((min(i, j), max(i, j)) for i in rows for j in cols)
    return [Leaf(("body", body, "inertia", i, j)) for i, j in pairs]


def _joint_leaves(spec, names, indices, path, where):
    joint_names = [j.name for j in spec.joints]
    if names[1] not in joint_names or indices[1]:
        raise ModelError(f"unknown joint {names[1]!r} in {path!r}; joints: "
                         f"{', '.join(joint_names)}", where)
    joint = _joint(spec, names[1])
    if len(names) == 4 and names[2] == "mounts" and len(indices[2]) == 1:
        mounts = _select(indices[2][0], len(joint.mounts), path, where)
        field, idx = names[3], indices[3]
    elif len(names) == 3 and len(joint.mounts) == 1:
        mounts, field, idx = [0], names[2], indices[2]
    else:
        raise ModelError(f"{path!r}: write joints.{names[1]}.mounts[k].FIELD[i] (k may be * "
                         "or a list); the joint-level form is for single spring-dampers",
                         where)
    if field not in _MOUNT_FIELDS or len(idx) > 1:
        raise ModelError(f"{path!r}: a mount parameter is one of "
                         f"{', '.join(_MOUNT_FIELDS)} with at most one index", where)
    size = 3 if field in ("at", "tilt") else 6
    every = not idx or idx[0].strip() == "*"

    def given(m: int, i: int) -> bool:  # [*] of a ratio: the DOFs the file gives it for
        mount = joint.mounts[m]
        return not (every and field == "damping_ratio" and i >= 3
                    and not mount.stiffness[3:].any() and mount.stiffness_table is None)
    return [Leaf(("mount", names[1], m, field, i)) for m in mounts
            for i in _select(idx[0] if idx else "*", size, path, where) if given(m, i)]


_select = select


def _joint(spec: ModelSpec, name: str):
    return next(j for j in spec.joints if j.name == name)


def _tabulated(spec: ModelSpec, leaf: Leaf) -> bool:
    if leaf.key[0] != "mount":
        return False
    mount = _joint(spec, leaf.key[1]).mounts[leaf.key[2]]
    return ((leaf.key[3] == "stiffness" and mount.stiffness_table is not None)
            or (leaf.key[3] == "loss_factor" and mount.loss_factor_table is not None))
