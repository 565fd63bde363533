"""Design parameters on beams: ``beams.NAME.FIELD`` paths (split from `.parameters`).

::

    beams.bracket.E                     (and G, nu, density, area, Iy, Iz, J, loss_factor)
    beams.bracket.section.height        (a size of the shape helper: width, height,
                                         diameter, outer_diameter, inner_diameter)
    beams.bracket.to[2]                 (an end point, like a mount's at; from or to)

A leaf is ``("beam", name, field)``, ``("beam", name, "section", size)`` or
``("beam", name, "from" | "to", i)``.  Moving a size recomputes the section's area, Iy,
Iz and J from the helper (`mstmm.model.beams.section_properties`), except those the file
gives explicitly beside it; where the file gave ``nu``, G = E / (2(1 + ν)) follows E (and
``nu``); where it gave G, G stays unless moved.  Moving an end keeps the section's local
y direction (made normal to the new axis again).
"""

from __future__ import annotations

import dataclasses
from typing import Mapping

import numpy as np

from ..errors import ModelError
from ..model.beams import BeamSpec, beam_axes, cowper_shear_coefficient, section_properties

__all__ = ["BEAM_FIELDS", "apply_beam_values", "beam_base_value", "beam_dimension",
           "beam_leaf_keys", "beam_path", "check_beam_domain", "select"]

#: The scalar fields of a beam a parameter may move, and their dimensions.
BEAM_FIELDS = {"E": "pressure", "G": "pressure", "nu": "dimensionless",
               "density": "density", "area": "area", "Iy": "second_moment",
               "Iz": "second_moment", "J": "second_moment", "loss_factor": "dimensionless",
               "shear_coefficient": "dimensionless"}
_POINTS = ("from", "to")


def select(text: str, size: int, path: str, where: str) -> list[int]:
    """The indices ``[text]`` selects (``*`` or a list) among ``size``."""
    if text.strip() == "*":
        return list(range(size))
    try:
        out = [int(t) for t in text.split(",")]
    except ValueError:
        out = []
    if not out or any(not 0 <= i < size for i in out):
        raise ModelError(f"{path!r}: index [{text}] is not *, or a list of integers in "
                         f"0..{size - 1}", where)
    return out


def _beam(spec, name: str) -> BeamSpec:
    return next(b for b in spec.beams if b.name == name)


def beam_leaf_keys(spec, names, indices, path: str, where: str) -> list[tuple]:
    """The leaf keys a ``beams.NAME...`` path selects (``names``, ``indices``: its
    segments and their brackets)."""
    beams = [b.name for b in spec.beams]
    if names[1] not in beams or indices[1]:
        raise ModelError(f"unknown beam {names[1]!r} in {path!r}; beams: "
                         f"{', '.join(beams) or '(none)'}", where)
    beam = _beam(spec, names[1])
    field = names[2]
    fields = ", ".join([*BEAM_FIELDS, "section.SIZE", "from[i]", "to[i]"])
    if field == "section":
        sizes = dict(beam.section[1]) if beam.section else {}
        if len(names) != 4 or indices[2] or indices[3]:
            raise ModelError(f"{path!r}: write beams.{names[1]}.section.SIZE (a size of "
                             "the shape helper, such as width)", where)
        if names[3] not in sizes:
            have = (f"its {beam.section[0]} has {', '.join(sizes)}" if sizes else
                    "it gives area, Iy, Iz and J without a shape helper (vary those)")
            raise ModelError(f"{path!r}: beam {names[1]!r} has no section size "
                             f"{names[3]!r}; {have}", where)
        return [("beam", names[1], "section", names[3])]
    if len(names) != 3 or (field not in BEAM_FIELDS and field not in _POINTS):
        raise ModelError(f"{path!r}: a beam parameter is one of {fields}", where)
    if field in _POINTS:
        end = _POINTS.index(field)
        if beam.free[end]:
            raise ModelError(f"{path!r}: that end is free (its node's point moves with it); "
                             "move the other end, or vary the length there", where)
        if len(indices[2]) > 1:
            raise ModelError(f"{path!r}: {field} takes one index [0..2]", where)
        return [("beam", names[1], field, i)
                for i in select(indices[2][0] if indices[2] else "*", 3, path, where)]
    if indices[2]:
        raise ModelError(f"{path!r}: {field} takes no index", where)
    if field == "shear_coefficient" and beam.theory != "timoshenko":
        raise ModelError(f"{path!r}: beam {names[1]!r} is Euler–Bernoulli, which has no "
                         "shear coefficient; set its theory = \"timoshenko\"", where)
    if field == "nu" and beam.nu is None:
        raise ModelError(f"{path!r}: beam {names[1]!r} gives G, not nu; vary "
                         f"beams.{names[1]}.G", where)
    if field in ("area", "Iy", "Iz", "J") and beam.section and field not in beam.section[2]:
        raise ModelError(f"{path!r}: beam {names[1]!r} takes {field} from its "
                         f"{beam.section[0]} section; vary a size "
                         f"(beams.{names[1]}.section.{next(iter(dict(beam.section[1])))})",
                         where)
    return [("beam", names[1], field)]


def beam_dimension(key: tuple) -> str:
    if key[2] in _POINTS or key[2] == "section":
        return "length"
    return BEAM_FIELDS[key[2]]


def beam_path(key: tuple) -> str:
    if key[2] == "section":
        return f"beams.{key[1]}.section.{key[3]}"
    if key[2] in _POINTS:
        return f"beams.{key[1]}.{key[2]}[{key[3]}]"
    return f"beams.{key[1]}.{key[2]}"


def beam_base_value(spec, key: tuple) -> float:
    beam = _beam(spec, key[1])
    if key[2] == "section":
        return float(dict(beam.section[1])[key[3]])
    if key[2] in _POINTS:
        return float((beam.start if key[2] == "from" else beam.end)[key[3]])
    return float(getattr(beam, key[2]))


def _moved(spec, key_values: Mapping[tuple, float], name: str) -> BeamSpec:
    """Beam ``name`` with the values ``key_values`` (its leaves' keys to numbers)."""
    beam = _beam(spec, name)
    update: dict = {}
    sizes = dict(beam.section[1]) if beam.section else {}
    points = {"from": np.array(beam.start, dtype=float), "to": np.array(beam.end, dtype=float)}
    for key, value in key_values.items():
        if key[2] == "section":
            sizes[key[3]] = value
        elif key[2] in _POINTS:
            points[key[2]][key[3]] = value
        else:
            update[key[2]] = value
    if beam.section and sizes != dict(beam.section[1]):
        derived = section_properties(beam.section[0], sizes)
        update.update({k: v for k, v in derived.items() if k not in beam.section[2]
                       and k not in update})
        update["section"] = (beam.section[0], tuple(sizes.items()), beam.section[2])
    if beam.nu is not None and ("E" in update or "nu" in update):
        nu = update.get("nu", beam.nu)
        update["G"] = update.get("E", beam.E) / (2 * (1 + nu))
    if beam.cowper and "shear_coefficient" not in update:   # Cowper's κ follows ν and sizes
        g = update.get("G", beam.G)
        update["shear_coefficient"] = cowper_shear_coefficient(
            sizes, beam.section[0], update.get("E", beam.E) / (2 * g) - 1)
    elif "shear_coefficient" in update:
        update["cowper"] = False
    if any(key[2] in _POINTS for key in key_values):
        update["start"], update["end"] = points["from"], points["to"]
        update["axes"] = beam_axes(points["from"], points["to"], list(beam.axes[1]),
                                   f"beams.{name}.y_axis")
    return dataclasses.replace(beam, **update)


def apply_beam_values(spec, values: Mapping[tuple, np.ndarray], point: int) -> tuple:
    """The model's beams at design point ``point`` (``values`` as `resolve_leaves`'s)."""
    by_beam: dict[str, dict[tuple, float]] = {}
    for key, column in values.items():
        if key[0] == "beam":
            by_beam.setdefault(key[1], {})[key] = float(column[point])
    return tuple(_moved(spec, by_beam[b.name], b.name) if b.name in by_beam else b
                 for b in spec.beams)


def check_beam_domain(spec, values: Mapping[tuple, np.ndarray], owner, path) -> None:
    """Impossible beam values at any point, in one line naming the parameter (``owner``
    and ``path`` give the study key and the model path of a leaf key)."""
    for key, column in values.items():
        if key[0] != "beam" or key[2] in _POINTS:
            continue
        field = key[2]
        if field == "loss_factor":
            bad, rule = ~((column >= 0) & (column < 1)), "outside [0, 1)"
        elif field == "nu":
            bad, rule = ~((column > -1) & (column < 0.5)), "outside (-1, 0.5)"
        elif field == "shear_coefficient":
            bad, rule = ~((column > 0) & (column <= 1.5)), "outside (0, 1.5]"
        else:
            bad, rule = ~(column > 0), "non-positive"
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            unit = "" if beam_dimension(key) == "dimensionless" else " SI"
            raise ModelError(f"makes {path(key)} {rule} at {bad.sum()} of {len(column)} "
                             f"points (point {i}: {column[i]:g}{unit}); narrow the "
                             "distribution or set bounds", owner(key))
    for name in {key[1] for key in values if key[0] == "beam"}:
        keys = [key for key in values if key[:2] == ("beam", name)]
        n = len(values[keys[0]])
        beam = _beam(spec, name)
        sizes = [k for k in keys if k[2] == "section"]
        if beam.section and beam.section[0] == "tube" and sizes:
            size = dict(beam.section[1])
            outer = values.get(("beam", name, "section", "outer_diameter"),
                               np.full(n, size["outer_diameter"]))
            inner = values.get(("beam", name, "section", "inner_diameter"),
                               np.full(n, size["inner_diameter"]))
            _refuse(~(inner < outer), "inner_diameter at least outer_diameter", name,
                    owner(sizes[0]))
        ends = [k for k in keys if k[2] in _POINTS]
        if ends:
            start = np.repeat(np.asarray(beam.start, float)[None], n, axis=0)
            end = np.repeat(np.asarray(beam.end, float)[None], n, axis=0)
            for key in ends:
                (start if key[2] == "from" else end)[:, key[3]] = values[key]
            axis = end - start
            length = np.linalg.norm(axis, axis=1)
            along = np.abs(axis @ np.asarray(beam.axes[1], float)) > (1 - 1e-6) * length
            _refuse(~(length > 0) | along, "from and to the same point (or the section's "
                    "y along the beam)", name, owner(ends[0]))


def _refuse(bad: np.ndarray, what: str, name: str, where: str) -> None:
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ModelError(f"makes beam {name!r} impossible ({what}) at {bad.sum()} points "
                         f"(first: point {i}); narrow the distribution or set bounds", where)

