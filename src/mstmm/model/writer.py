"""Write a model back to TOML: regenerated (SI numbers), or by editing the user's own file.

:func:`edit_model_text` is how a tuned design is written: the user's file with
only the tuned numbers changed, in the units the user wrote them in.
"""

from __future__ import annotations

import re
from typing import Any, Iterable, Mapping

import numpy as np
import tomlkit

from ..errors import ModelError
from ..units import to_si
from .schema import load_toml_text, parse_model
from .spec import ModelSpec, Mount, TemperatureTable

__all__ = ["edit_model_text", "model_to_dict", "model_to_toml"]


def model_to_dict(spec: ModelSpec) -> dict[str, Any]:
    """The model as a dictionary with the model file's structure, SI numbers.

    Temperature tables, ``reference_temperature`` and ``operating_temperatures`` are written as declared: read back
    (at the same temperature) the dictionary gives the same model.

    Examples
    --------
    >>> import mstmm
    >>> from mstmm.model import parse_model
    >>> spec = mstmm.load(mstmm.example_path()).spec
    >>> again = parse_model(model_to_dict(spec))
    >>> bool((again.joints[3].mounts[1].stiffness == spec.joints[3].mounts[1].stiffness).all())
    True
    """
    free_nodes = {end for beam in spec.beams for end, free in zip(beam.connects, beam.free)
                  if free}
    bodies = {}
    for name, body in spec.bodies.items():
        if name in free_nodes:      # written as the beam's "free" end
            continue
        bodies[name] = {"mass": body.mass, "centroid": body.centroid.tolist(),
                        "inertia": body.inertia.tolist()}
        if body.points:
            bodies[name]["points"] = {k: v.tolist() for k, v in body.points.items()}
    joints = {j.name: {"connects": list(j.connects), "mounts": [_mount(m) for m in j.mounts]}
              for j in spec.joints}
    out: dict[str, Any] = {"title": spec.title} if spec.title else {}
    if spec.reference_temperature_c is not None:
        out["reference_temperature"] = f"{spec.reference_temperature_c!r} degC"
    if spec.operating_temperatures_c:
        out["operating_temperatures"] = [f"{t!r} degC" for t in spec.operating_temperatures_c]
    out.update(bodies=bodies, joints=joints)
    if spec.beams:
        out["beams"] = {beam.name: _beam(beam) for beam in spec.beams}
    return out


def _beam(beam: Any) -> dict[str, Any]:
    """A beam's table: its SI values (the section as area, Iy, Iz and J)."""
    table: dict[str, Any] = {
        "connects": ["free" if free else end for end, free in zip(beam.connects, beam.free)],
        "from": np.asarray(beam.start).tolist(), "to": np.asarray(beam.end).tolist(),
        "E": beam.E, "G": beam.G, "density": beam.density, "area": beam.area,
        "Iy": beam.Iy, "Iz": beam.Iz, "J": beam.J,
        "y_axis": np.asarray(beam.axes[1]).tolist(), "theory": beam.theory}
    if beam.theory == "timoshenko":
        table["shear_coefficient"] = beam.shear_coefficient
    if beam.loss_factor:
        table["loss_factor"] = beam.loss_factor
    return table


def model_to_toml(spec: ModelSpec, header: str = "") -> str:
    """TOML text of :func:`model_to_dict`, after ``header`` written as comments."""
    comments = "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines())
    return comments + tomlkit.dumps(model_to_dict(spec))


def _mount(mount: Mount) -> dict[str, Any]:
    """One mount's keys; its temperature tables (1-D or 2-D, ``hold``), frequency tables,
    ``damping_ratio`` (not the damping derived from it, so a re-read at another temperature
    re-derives it), travel and axes are written as declared, so that reading the dict back
    gives the same mount."""
    tables = mount.temperature_tables
    out: dict[str, Any] = {"at": mount.at.tolist(), "stiffness": mount.stiffness.tolist()}
    if "stiffness" in tables:
        out["stiffness"] = _temperature_table(tables["stiffness"])
    elif mount.stiffness_table is not None:
        out["stiffness"] = {"frequency_hz": mount.stiffness_table.frequency_hz.tolist(),
                            "values": mount.stiffness_table.values.tolist()}
    if mount.damping_ratio is not None:
        out["damping_ratio"] = mount.damping_ratio.tolist()
    elif "damping" in tables:
        out["damping"] = _temperature_table(tables["damping"])
    else:
        out["damping"] = mount.damping.tolist()
    if "loss_factor" in tables:
        out["loss_factor"] = _temperature_table(tables["loss_factor"])
    elif mount.loss_factor_table is not None:
        out["loss_factor"] = {"frequency_hz": mount.loss_factor_table.frequency_hz.tolist(),
                              "values": mount.loss_factor_table.values.tolist()}
    elif mount.loss_factor.any():
        out["loss_factor"] = mount.loss_factor.tolist()
    if mount.travel is not None:
        # With its unit: a bare travel above 0.1 m is refused as a likely unit slip.
        out["travel"] = [f"{v!r} m" for v in mount.travel.tolist()]
        if mount.travel_negative is not None:
            out["travel"] = {"positive": out["travel"],
                             "negative": [f"{v!r} m" for v in mount.travel_negative.tolist()]}
    if mount.snubber is not None:
        out["snubber"] = {key: getattr(mount.snubber, key).tolist()
                          for key in ("stiffness", "damping", "hardening")}
    if mount.axes is not None:
        out["axes"] = mount.axes.tolist()
    return out


def _temperature_table(table: TemperatureTable) -> dict[str, Any]:
    out: dict[str, Any] = {"temperature_c": table.temperature_c.tolist()}
    if table.frequency_hz is not None:
        out["frequency_hz"] = table.frequency_hz.tolist()
    out["values"] = table.values.tolist()
    if table.hold:
        out["hold"] = True
    return out


# -- editing the user's own file -----------------------------------------------------------

_NUMBER_AND_UNIT = re.compile(r"^\s*[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?(\s*)(.*?)\s*$")
_DIGITS = 12  # significant digits written: far below the 1e-9 check after the edit


def edit_model_text(text: str, tuned: ModelSpec, keys: Iterable[tuple], source: str = "",
                    notes: list[str] | None = None) -> str:
    """The model file ``text`` with the values at ``keys`` set to those of ``tuned``.

    Only those numbers change: comments, layout, key order and every other
    value stay byte for byte.  A value the file wrote with a unit
    (``"250 N/mm"``) is written in the same unit (``"312.5 N/mm"``); a plain
    number stays a plain (SI) number.  A scaled stiffness or loss-factor
    table has every row of the column rewritten.  A mount that gave
    ``damping_ratio`` keeps it when re-reading the file reproduces the tuned
    damping; otherwise the ratio is replaced by the tuned ``damping``
    (N*s/m, N*m*s/rad), since the ratio no longer describes that mount.

    Parameters
    ----------
    text : str
        The TOML text of the model that ``tuned`` was derived from.
    tuned : ModelSpec
        The model with the new values.
    keys : iterable of tuple
        Model scalars that changed, as :class:`mstmm.studies.parameters.Leaf` keys:
        ``("body", name, "mass")``, ``("body", name, "centroid", i)``,
        ``("body", name, "inertia", i, j)``, ``("mount", joint, k, field, i)``.
    source : str
        The file's name, for error messages.
    notes : list of str, optional
        Receives one line per ``damping_ratio`` that was replaced by ``damping``.

    Returns
    -------
    str
        The edited text.  It is read back and checked against ``tuned`` (every
        value to 1e-9 relative) before it is returned.

    Raises
    ------
    ModelError
        If a value cannot be written where the file has it (an off-diagonal
        inertia in a list of principal moments, a rotational entry the file
        does not give), or the edited file does not read back as ``tuned``.

    Examples
    --------
    >>> import dataclasses
    >>> from mstmm.model import parse_model
    >>> text = ('[bodies.box]  # the payload\\nmass = "2 kg"\\ncentroid = [0, 0, 0]\\n'
    ...         'inertia = [1, 1, 1]\\n[joints.spring]\\nconnects = ["base", "box"]\\n'
    ...         'at = [0, 0, 0]\\nstiffness = ["250 N/mm", "250 N/mm", 2.5e5]\\n')
    >>> spec = parse_model(load_toml_text(text, "box.toml"))
    >>> joint = spec.joints[0]
    >>> mount = dataclasses.replace(joint.mounts[0], stiffness=[3.125e5, 2.5e5, 2.5e5, 0, 0, 0])
    >>> tuned = dataclasses.replace(spec, joints=(dataclasses.replace(joint, mounts=(mount,)),))
    >>> print(edit_model_text(text, tuned, [("mount", "spring", 0, "stiffness", 0)]), end="")
    [bodies.box]  # the payload
    mass = "2 kg"
    centroid = [0, 0, 0]
    inertia = [1, 1, 1]
    [joints.spring]
    connects = ["base", "box"]
    at = [0, 0, 0]
    stiffness = ["312.5 N/mm", "250 N/mm", 2.5e5]
    """
    doc = tomlkit.parse(text)
    keys = list(dict.fromkeys(tuple(k) for k in keys))
    for key in keys:
        _write_leaf(doc, tuned, key, source)
    out = tomlkit.dumps(doc)
    again = parse_model(load_toml_text(out, source), source=source)
    stale = [(j.name, k) for j, t in zip(again.joints, tuned.joints)
             for k, (a, b) in enumerate(zip(j.mounts, t.mounts))
             if a.damping_ratio is not None and not _close(a.damping, b.damping)]
    if stale:
        for joint, k in stale:
            _explicit_damping(doc, tuned, joint, k, source)
            if notes is not None:
                where = f"joints.{joint}" + (
                    f".mounts[{k}]" if "mounts" in doc["joints"][joint] else "")
                notes.append(f"{where}: damping_ratio replaced by the tuned damping (the ratio "
                             "would now give a different damping than the one tuned)")
        out = tomlkit.dumps(doc)
        again = parse_model(load_toml_text(out, source), source=source)
    problem = _difference(again, tuned)
    if problem:
        raise ModelError(f"the edited file does not read back as the tuned model ({problem}); "
                         "please report this", source=source)
    return out


def _dimension(field: str, index: int) -> str:
    if field in ("centroid", "at"):
        return "length"
    if field in ("mass", "inertia"):
        return field
    if field in ("loss_factor", "damping_ratio"):
        return "dimensionless"
    return field if index < 3 else f"rotational_{field}"


def _formatted(old: Any, value: float, dimension: str, where: str, source: str) -> Any:
    """``value`` (SI) in the form of ``old``: a number, or a string in ``old``'s unit."""
    if isinstance(old, str):
        match = _NUMBER_AND_UNIT.match(str(old))
        if match is None:
            raise ModelError(f"cannot write the tuned value {value:.{_DIGITS}g} (SI) in the form "
                             f"of {str(old)!r}; write it as 'NUMBER UNIT'", where, source)
        space, unit = match.groups()
        factor = to_si(f"1 {unit}", dimension, where) if unit else 1.0
        return f"{value / factor:.{_DIGITS}g}{space}{unit}"
    if isinstance(old, bool) or not isinstance(old, (int, float)):
        raise ModelError(f"cannot write the tuned value over {old!r}", where, source)
    number = float(f"{value:.{_DIGITS}g}")
    return int(number) if isinstance(old, int) and number.is_integer() and \
        abs(number) < 2**53 else number


def _set(container: Any, index: Any, value: float, dimension: str, where: str,
         source: str) -> None:
    container[index] = _formatted(container[index], value, dimension, where, source)


def _mount_table(doc: Any, joint: str, k: int) -> Any:
    table = doc["joints"][joint]
    return table["mounts"][k] if "mounts" in table else table


def _write_leaf(doc: Any, tuned: ModelSpec, key: tuple, source: str) -> None:
    if key[0] == "body":
        body, field = tuned.bodies[key[1]], key[2]
        table = doc["bodies"][key[1]]
        where = f"bodies.{key[1]}.{field}"
        if field == "mass":
            _set(table, "mass", body.mass, "mass", where, source)
        elif field == "centroid":
            _set(table["centroid"], key[3], body.centroid[key[3]], "length",
                 f"{where}[{key[3]}]", source)
        else:
            i, j = key[3:]
            rows = table["inertia"]
            if len(rows) and isinstance(rows[0], list):
                for a, b in {(i, j), (j, i)}:
                    _set(rows[a], b, body.inertia[a, b], "inertia", f"{where}[{a}][{b}]",
                         source)
            elif i == j:
                _set(rows, i, body.inertia[i, i], "inertia", f"{where}[{i}]", source)
            else:
                raise ModelError(f"the file gives principal moments; the tuned off-diagonal "
                                 f"entry [{i}][{j}] needs the 3x3 tensor there", where, source)
        return
    _, joint, k, field, i = key
    mount = next(j for j in tuned.joints if j.name == joint).mounts[k]
    table = _mount_table(doc, joint, k)
    where = f"joints.{joint}" + (f".mounts[{k}]" if "mounts" in doc["joints"][joint] else "")
    where += f".{field}"
    if field == "tilt":  # a turned mount: its axes whole, or an axisymmetric one's axis
        rows = [[float(v) for v in row] for row in mount.local_map[:3, :3]]
        if "axis" in table:
            table["axis"] = rows[2]
        else:
            table["axes"] = rows
        return
    dimension = _dimension(field, i)
    tabulated = {"stiffness": mount.stiffness_table,
                 "loss_factor": mount.loss_factor_table}.get(field)
    if field not in table:
        if float(getattr(mount, field)[i]) == 0.0:
            return  # absent and still zero
        raise ModelError(f"the file has no {field} here to write the tuned value into",
                         where, source)
    values = table[field]
    if field == "damping_ratio" and not isinstance(values, list):
        _write_one_ratio(table, mount, where, source)
        return
    if isinstance(values, Mapping) and "temperature_c" in values:
        _write_temperature_rows(values, mount, field, i, dimension, where, source)
        return
    if tabulated is not None and isinstance(values, Mapping):
        for r, row in enumerate(values["values"]):
            if i < len(row):
                _set(row, i, tabulated.values[r, i], dimension, f"{where}.values[{r}][{i}]",
                     source)
        return
    if i >= len(values):
        if float(getattr(mount, field)[i]) == 0.0:
            return
        raise ModelError(f"the file gives {len(values)} values; the tuned entry [{i}] needs "
                         "all 6", where, source)
    _set(values, i, float(getattr(mount, field)[i]), dimension, f"{where}[{i}]", source)


def _write_temperature_rows(values: Any, mount: Mount, field: str, i: int, dimension: str,
                            where: str, source: str) -> None:
    """Every row of a table against temperature (and frequency): a study scales it whole."""
    table = mount.temperature_tables[field].values
    for r, row in enumerate(values["values"]):
        blocks = row if isinstance(row[0], list) else [row]      # 2-D: one row per frequency
        for f, block in enumerate(blocks):
            if i < len(block):
                value = table[r, f, i] if table.ndim == 3 else table[r, i]
                at = f"{where}.values[{r}]" + (f"[{f}]" if table.ndim == 3 else "") + f"[{i}]"
                _set(block, i, value, dimension, at, source)


def _write_one_ratio(table: Any, mount: Mount, where: str, source: str) -> None:
    """``damping_ratio = 0.05`` (one for every DOF): one number while the tuned ratios
    stay equal, else one per stiffness value."""
    stiffness = table["stiffness"]
    n = len(stiffness["values"][0]) if isinstance(stiffness, Mapping) else len(stiffness)
    assert mount.damping_ratio is not None   # only mounts declared with a ratio come here
    ratios = [float(r) for r in mount.damping_ratio[:n]]
    if all(r == ratios[0] for r in ratios):
        _set(table, "damping_ratio", ratios[0], "dimensionless", where, source)
        return
    old = table["damping_ratio"]
    table["damping_ratio"] = [_formatted(old, r, "dimensionless", f"{where}[{d}]", source)
                              for d, r in enumerate(ratios)]


def _explicit_damping(doc: Any, tuned: ModelSpec, joint: str, k: int, source: str) -> None:
    mount = next(j for j in tuned.joints if j.name == joint).mounts[k]
    table = _mount_table(doc, joint, k)
    n = len(table["stiffness"]["values"][0]) if isinstance(table["stiffness"], Mapping) \
        else len(table["stiffness"])
    del table["damping_ratio"]
    table["damping"] = [f"{c:.{_DIGITS}g} {'N*s/m' if d < 3 else 'N*m*s/rad'}"
                        for d, c in enumerate(mount.damping[:n])]


def _close(a: np.ndarray, b: np.ndarray) -> bool:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return bool(np.all(np.abs(a - b) <= 1e-9 * np.maximum(np.abs(b), 1e-300)))


def _difference(a: ModelSpec, b: ModelSpec) -> str:
    for name, body in b.bodies.items():
        other = a.bodies[name]
        for field in ("mass", "centroid", "inertia"):
            if not _close(getattr(other, field), getattr(body, field)):
                return f"bodies.{name}.{field}"
    for ja, jb in zip(a.joints, b.joints):
        for k, (ma, mb) in enumerate(zip(ja.mounts, jb.mounts)):
            for field in ("at", "stiffness", "damping", "loss_factor"):
                if not _close(getattr(ma, field), getattr(mb, field)):
                    return f"joints.{ja.name}.mounts[{k}].{field}"
            if not np.allclose(ma.local_map, mb.local_map, rtol=0, atol=1e-9):
                return f"joints.{ja.name}.mounts[{k}].axes"
            for key, tb in mb.temperature_tables.items():
                ta = ma.temperature_tables.get(key)
                if ta is None or not _close(ta.values, tb.values):
                    return f"joints.{ja.name}.mounts[{k}].{key}"
            for field in ("stiffness_table", "loss_factor_table"):
                ta, tb = getattr(ma, field), getattr(mb, field)
                if (ta is None) != (tb is None) or (ta is not None and not _close(
                        ta.values, tb.values)):
                    return f"joints.{ja.name}.mounts[{k}].{field}"
    return ""
