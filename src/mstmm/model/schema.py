"""Reading model files and dictionaries into a validated :class:`ModelSpec`.

The file format (a contract; extend, never rename)::

    title = "optional"

    [bodies.platform]
    mass = 1.2                        # or "1.2 kg"
    centroid = [0.0, 0.01, 0.0]       # global frame, m
    inertia = [2e-3, 3e-3, 2.5e-3]    # principal moments, or a 3x3 tensor
    [bodies.platform.points]
    accelerometer = [0.02, 0.0, 0.01]

    [joints.upper]                    # one zero-length spring-damper
    connects = ["gyro_x", "platform"]
    at = [0.0, 0.0, 0.0]
    stiffness = ["2e5 N/m", 2e5, 2e5, 50, 50, 50]
    damping = [20, 20, 20, 0.01, 0.01, 0.01]   # optional

    [joints.isolators]                # a group of point isolators
    connects = ["platform", "base"]
    mounts = [{at = [...], stiffness = [...], damping = [...]}, ...]
    # a mount may give damping_ratio = 0.03 instead of damping (see
    # mstmm.model.damping) and its free travel, travel = "4 mm" or [x, y, z]
    # stiffness, damping and loss_factor may be tables against temperature_c
    # (mstmm.model.temperature); the model then needs a temperature, or a top-level
    # reference_temperature = "20 degC"

Every number may be a string with units (:func:`mstmm.units.to_si`: a lone ``g``
is the gram for a mass, standard gravity for an acceleration).  Errors name
the key path (``joints.isolators.mounts[2].stiffness``), what is wrong and
how to fix it.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ..errors import ModelError
from ..io import MAX_TOML_BYTES, read_input_text
from ..units import to_si
from ._checks import check_keys as _check_keys
from ._checks import check_name as _check_name
from ._checks import describe as _describe
from ._checks import expect_table as _expect_table
from ._checks import fmt as _fmt
from ._checks import suggest as _suggest
from ._checks import vector as _vector
from .beams import parse_beams
from .conditioning import check_conditioning
from .damping import damping_from_ratio
from .mounts import MOUNT_KEYS, parse_mount
from .spec import BASE, Body, Joint, ModelSpec
from .operating import check_operating_range, parse_operating_temperatures
from .temperature import joints_at_temperature, needs_temperature
from ..units.temperature import temperature_c as _temperature_c

__all__ = ["parse_model", "read_model_file"]

_TOP_KEYS = {"title", "bodies", "joints", "reference_temperature", "beams",
             "operating_temperatures"}
_BODY_KEYS = {"mass", "centroid", "inertia", "points"}
_REQUIRED_BODY_KEYS = ("mass", "centroid", "inertia")
_SPRING_KEYS = {"connects"} | MOUNT_KEYS
_GROUP_KEYS = {"connects", "mounts"}
_MOUNT_KEYS = MOUNT_KEYS


def read_model_file(path: str | Path, temperature: Any = None) -> ModelSpec:
    """Read and validate a TOML model file.

    The file is read through :func:`mstmm.io.read_input_text`: a regular file of at
    most :data:`mstmm.io.MAX_TOML_BYTES`, UTF-8 (a byte-order mark is accepted).

    Raises
    ------
    ModelError
        Naming the file for a missing file, a FIFO or device, a file too large, a
        TOML syntax error or any invalid content.

    ``temperature`` is as in :func:`parse_model`.
    """
    text = read_input_text(path, "model file", MAX_TOML_BYTES, form="TOML text")
    data = load_toml_text(text, str(path))
    return parse_model(data, source=str(path), temperature=temperature)


#: Most parts of a dotted key read (``bodies.platform.points.sensor`` has 4).  Python's
#: TOML parser takes memory quadratic in the parts of one key (20,000 parts: 2.4 GB).
MAX_KEY_PARTS = 32


def load_toml_text(text: str, source: str) -> dict[str, Any]:
    """Parse TOML text, turning syntax errors, integers of more than 4300 digits, keys of
    more than :data:`MAX_KEY_PARTS` parts and nesting too deep for the parser into
    one-line :class:`ModelError` messages.  A leading byte-order mark is ignored."""
    text = text[1:] if text.startswith("\ufeff") else text
    _check_key_parts(text, source)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ModelError(f"TOML syntax error: {exc}; see https://toml.io for the syntax",
                         source=source) from None
    except RecursionError:
        raise ModelError("arrays or tables are nested too deeply to read; a model file needs "
                         "at most a few levels", source=source) from None
    except ValueError as exc:  # e.g. an integer too long to convert
        raise ModelError(f"cannot read a value ({exc})", source=source) from None


def _check_key_parts(text: str, source: str) -> None:
    """Refuse a dotted key of more than MAX_KEY_PARTS parts, in time linear in the text."""
    if text.count(".") < MAX_KEY_PARTS:
        return
    for number, line in enumerate(text.split("\n"), 1):
        if line.count(".") < MAX_KEY_PARTS:  # a key of more parts has this many dots
            continue
        parts = _longest_dotted_key(line)
        if parts > MAX_KEY_PARTS:
            raise ModelError(f"line {number}: a dotted key of {parts:,} parts; mstmm reads "
                             f"keys of at most {MAX_KEY_PARTS} parts (its own have a few, "
                             "e.g. bodies.platform.points.sensor); shorten the key",
                             source=source)


def _longest_dotted_key(line: str) -> int:
    """Parts of the longest chain KEY.KEY... on one line outside strings (one pass)."""
    best = run = 0
    after_key = False
    i, n = 0, len(line)
    while i < n:
        c = line[i]
        if c in "\"'":
            if line.startswith(c * 3, i):
                break  # a multi-line string: the rest of the line is a value
            end = i + 1
            while end < n and line[end] != c:
                end += 2 if c == '"' and line[end] == "\\" else 1
            i, after_key = end + 1, True  # (a quoted key part, or a value: "=" resets)
            continue
        if c == "#":
            break
        if c == ".":
            run = run + 1 if after_key else 0
            best = max(best, run)
            after_key = False
        elif c.isalnum() or c in "_-":
            while i + 1 < n and (line[i + 1].isalnum() or line[i + 1] in "_-"):
                i += 1
            after_key = True
        elif c not in " \t":
            run, after_key = 0, False
        i += 1
    return best + 1


def parse_model(data: Mapping[str, Any], source: str = "",
                temperature: Any = None) -> ModelSpec:
    """Validate a model given as a dictionary (the parsed TOML structure).

    Parameters
    ----------
    data : mapping
        Same structure as the TOML file: ``title``, ``bodies``, ``joints``.
    source : str
        Name used in error messages (the file path, if any).
    temperature : str or float, optional
        The temperature to evaluate the mounts' temperature tables at: ``"-40 degC"``,
        ``"233.15 K"``, ``"-40 degF"`` (a number without a unit is refused); by default the file's
        ``reference_temperature`` (:mod:`mstmm.model.temperature`).

    Returns
    -------
    ModelSpec

    Raises
    ------
    ModelError

    Examples
    --------
    >>> spec = parse_model({
    ...     "bodies": {"mass": {"mass": 1.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
    ...     "joints": {"spring": {"connects": ["base", "mass"], "at": [0, 0, 0],
    ...                           "stiffness": [1e4] * 6}}})
    >>> list(spec.bodies)
    ['mass']
    """
    try:
        return _parse(data, source, temperature)
    except ModelError as exc:
        raise exc.with_source(source) if source and not exc.source else exc from None


def _parse(data: Mapping[str, Any], source: str, temperature: Any = None) -> ModelSpec:
    _expect_table(data, "", "the model")
    # a model of beams may have no joints and no bodies ([beams.NAME]: mstmm.model.beams)
    _check_keys(data, "", _TOP_KEYS, required=() if "beams" in data else ("bodies", "joints"))
    title = data.get("title", "")
    if not isinstance(title, str):
        raise ModelError(f"expected a string, got {type(title).__name__}", "title")
    bodies_data = data.get("bodies", {})
    _expect_table(bodies_data, "bodies", "a table of bodies, [bodies.NAME]")
    if not bodies_data and "beams" not in data:
        raise ModelError("no bodies are defined; add at least one [bodies.NAME] table", "bodies")
    bodies = {name: _parse_body(name, body) for name, body in bodies_data.items()}
    joints_data = data.get("joints", {})
    _expect_table(joints_data, "joints", "a table of joints, [joints.NAME]")
    joints = tuple(_parse_joint(name, joint, bodies) for name, joint in joints_data.items())
    reference = (_temperature_c(data["reference_temperature"], "reference_temperature")
                 if "reference_temperature" in data else None)
    t_c = reference if temperature is None else _temperature_c(temperature, "temperature")
    if any(m.temperature_tables for j in joints for m in j.mounts):
        if t_c is None:
            raise needs_temperature(joints)
        joints = joints_at_temperature(joints, t_c)
    operating: tuple[float, ...] = ()
    if "operating_temperatures" in data:  # where the report judges (model.operating)
        operating = parse_operating_temperatures(data["operating_temperatures"])
        check_operating_range(operating, joints)
    beams, nodes = parse_beams(data["beams"], bodies) if "beams" in data else ((), {})
    joints = damping_from_ratio({**bodies, **nodes}, joints, beams)
    check_conditioning(bodies, joints)
    return ModelSpec(bodies={**bodies, **nodes}, joints=joints, title=title, source=source,
                     temperature_c=t_c, reference_temperature_c=reference, beams=beams,
                     operating_temperatures_c=operating)


# -- bodies -------------------------------------------------------------------

def _parse_body(name: str, data: Any) -> Body:
    path = f"bodies.{name}"
    if name == BASE:
        raise ModelError(f"'{BASE}' is reserved for the vehicle, whose motion is the input; "
                         "rename this body", path)
    _check_name(name, path)
    _expect_table(data, path, "a table with mass, centroid and inertia")
    _check_keys(data, path, _BODY_KEYS, required=_REQUIRED_BODY_KEYS)
    mass = to_si(data["mass"], "mass", f"{path}.mass")
    if not mass > 0:
        raise ModelError(f"mass must be positive, got {mass:g} kg", f"{path}.mass")
    centroid = _vector(data["centroid"], f"{path}.centroid", "length")
    inertia = _inertia(data["inertia"], f"{path}.inertia")
    points: dict[str, np.ndarray] = {}
    if "points" in data:
        _expect_table(data["points"], f"{path}.points", "a table of NAME = [x, y, z]")
        for pname, value in data["points"].items():
            _check_name(pname, f"{path}.points.{pname}")
            points[pname] = _vector(value, f"{path}.points.{pname}", "length")
    return Body(name=name, mass=mass, centroid=centroid, inertia=inertia, points=points)


def _inertia(value: Any, path: str) -> np.ndarray:
    if not isinstance(value, list) or len(value) != 3:
        raise ModelError("expected 3 principal moments [Ixx, Iyy, Izz] or a 3x3 tensor, "
                         f"got {_describe(value)}", path)
    if all(isinstance(row, list) for row in value):
        for i, row in enumerate(value):
            if len(row) != 3:
                raise ModelError(f"each row of the 3x3 inertia tensor needs 3 values, "
                                 f"got {len(row)}", f"{path}[{i}]")
        tensor = np.array([[to_si(v, "inertia", f"{path}[{i}][{j}]") for j, v in enumerate(row)]
                           for i, row in enumerate(value)])
        scale = np.max(np.abs(tensor))
        if not np.allclose(tensor, tensor.T, rtol=0, atol=1e-9 * scale):
            raise ModelError("the inertia tensor is not symmetric; off-diagonal entries "
                             "[i][j] and [j][i] must be equal (tensor entries, -∫xy dm)", path)
        tensor = 0.5 * (tensor + tensor.T)
    elif any(isinstance(row, list) for row in value):
        raise ModelError("mixes numbers and rows; give 3 numbers or a 3x3 tensor", path)
    else:
        tensor = np.diag([to_si(v, "inertia", f"{path}[{i}]") for i, v in enumerate(value)])
    problem = inertia_problems(tensor[None])[0]
    if problem:
        raise ModelError(problem, path)
    return tensor


def inertia_problems(tensors: np.ndarray) -> list[str]:
    """What is physically wrong with each symmetric inertia tensor (n, 3, 3); "" if nothing."""
    moments = np.linalg.eigvalsh(tensors)
    out = []
    for m in moments:
        if not m[0] > 0:
            out.append(f"the inertia is not positive definite (principal moments {_fmt(m)} "
                       "kg m^2); every principal moment must be positive")
        # A real mass distribution has each principal moment at most the sum of the other two.
        elif m[2] > (m[0] + m[1]) * (1 + 1e-9):
            out.append(f"principal moments {_fmt(m)} kg m^2 violate the triangle inequality "
                       "I3 <= I1 + I2, so no real body has them; check the values")
        else:
            out.append("")
    return out


# -- joints -------------------------------------------------------------------

def _parse_joint(name: str, data: Any, bodies: Mapping[str, Body]) -> Joint:
    path = f"joints.{name}"
    _check_name(name, path)
    _expect_table(data, path, "a table with connects and either at/stiffness or mounts")
    if "connects" not in data:
        raise ModelError('missing key "connects"; add connects = ["BODY_A", "BODY_B"]', path)
    connects = _connects(data["connects"], f"{path}.connects", bodies)
    if "mounts" in data:
        if MOUNT_KEYS & set(data):
            raise ModelError("give either mounts = [...] (an isolator group) or at/stiffness/"
                             "damping (a single spring-damper), not both", path)
        _check_keys(data, path, _GROUP_KEYS, required=("mounts",))
        mounts_data = data["mounts"]
        if not isinstance(mounts_data, list) or not mounts_data:
            raise ModelError("expected a non-empty list of {at = [...], stiffness = [...]} "
                             f"tables, got {_describe(mounts_data)}", f"{path}.mounts")
        mounts = []
        for i, mount in enumerate(mounts_data):
            mpath = f"{path}.mounts[{i}]"
            _expect_table(mount, mpath, "a table {at = [...], stiffness = [...], damping = [...]}")
            _check_keys(mount, mpath, _MOUNT_KEYS, required=("at", "stiffness"))
            mounts.append(parse_mount(mount, mpath))
        reference = np.mean([m.at for m in mounts], axis=0)
    else:
        _check_keys(data, path, _SPRING_KEYS, required=("connects", "at", "stiffness"))
        mount = parse_mount(data, path)
        mounts = [mount]
        reference = mount.at
    return Joint(name=name, connects=connects, mounts=tuple(mounts), reference=reference)


def _connects(value: Any, path: str, bodies: Mapping[str, Body]) -> tuple[str, str]:
    if (not isinstance(value, list) or len(value) != 2
            or not all(isinstance(v, str) for v in value)):
        raise ModelError(f'expected two body names such as ["platform", "base"], '
                         f"got {_describe(value)}", path)
    for i, name in enumerate(value):
        if name != BASE and name not in bodies:
            raise ModelError(f"unknown body {name!r}{_suggest(name, [*bodies, BASE])}; "
                             f"known bodies: {', '.join(sorted(bodies))} and '{BASE}'",
                             f"{path}[{i}]")
    if value[0] == value[1]:
        raise ModelError(f"the joint connects {value[0]!r} to itself; it must join two "
                         "different bodies", path)
    return value[0], value[1]


# -- helpers ------------------------------------------------------------------
