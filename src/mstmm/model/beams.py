"""Flexible beams in a model file: ``[beams.NAME]`` (a contract; extend, never rename).

::

    [beams.bracket]
    connects = ["base", "imu"]      # each end: a body, "base" or "free"
    from = [0, 0, 0]                # end points, global frame
    to = ["80 mm", 0, 0]
    E = "70 GPa"
    G = "26 GPa"                    # or nu = 0.33
    density = "2700 kg/m^3"
    area = "60 mm^2"                # section: area, Iy, Iz and J ...
    Iy = "45 mm^4"
    Iz = "720 mm^4"
    J = "160 mm^4"
    # ... or a shape helper: section = {shape = "rectangle", width = "12 mm",
    #     height = "5 mm"}, {shape = "circle", diameter = ...},
    #     {shape = "tube", outer_diameter = ..., inner_diameter = ...}
    y_axis = [0, 1, 0]              # the section's local y (projected normal to the axis)
    theory = "euler-bernoulli"      # the default; or "timoshenko" (shear, rotary inertia)
    shear_coefficient = 0.85        # Timoshenko's κ (a shape helper gives Cowper's)
    loss_factor = 0.002             # optional: E(1 + iη), G(1 + iη) in damped solves

Each end is welded (all 6 DOFs) to its body, to the base, or ``"free"``: a free end is a
massless node named ``NAME:from`` or ``NAME:to`` (a body of zero mass in
`ModelSpec.bodies`, so responses such as ``bracket:to.z`` name it); other beams may weld
to that node by its name (``connects = ["bracket:to", "base"]``), which builds frames.  Local axes: x from
``from`` to ``to``; y = ``y_axis`` made normal to x (default: global z × x, or global y
for a beam along z); z = x × y.  ``Iy`` and ``Iz`` are the second moments about the
local y and z axes (``Iz`` resists bending in the local xy plane), ``J`` the torsion
constant; the torsional inertia is ρ(Iy + Iz).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from ..errors import ModelError
from ..units import to_si
from ._checks import check_keys, check_name, describe, expect_table, suggest, vector
from .spec import BASE, Body, _frozen

__all__ = ["BEAM_KEYS", "FREE", "SHAPES", "BeamSpec", "beam_axes", "cowper_shear_coefficient",
           "free_node_name", "parse_beams", "refuse_beams", "section_properties",
           "undamped_beam_error"]

#: The end of a beam that is not welded to anything.
FREE = "free"
BEAM_KEYS = {"connects", "from", "to", "E", "G", "nu", "density", "area", "Iy", "Iz", "J",
             "section", "y_axis", "theory", "shear_coefficient", "loss_factor"}
_THEORIES = ("euler-bernoulli", "timoshenko")
_EXAMPLE = {"rectangle": ("12 mm", "5 mm"), "circle": ("6 mm",), "tube": ("10 mm", "8 mm")}
SHAPES = _SHAPES = {"rectangle": ("width", "height"), "circle": ("diameter",),
           "tube": ("outer_diameter", "inner_diameter")}


@dataclass(frozen=True)
class BeamSpec:
    """A uniform straight beam between two end points, in SI units.

    ``connects`` holds body names (a free end's massless node already substituted) or
    ``base``; ``axes`` has the local x, y, z as rows; ``free`` says which ends are free.
    ``nu``: Poisson's ratio where the file gave it (G follows E then); ``section``: the
    shape helper, ``(shape, ((size, SI value), ...), explicit)`` with ``explicit`` the
    properties the file gave beside it (empty without a helper).
    """

    name: str
    connects: tuple[str, str]
    start: np.ndarray
    end: np.ndarray
    E: float
    G: float
    density: float
    area: float
    Iy: float
    Iz: float
    J: float
    axes: np.ndarray
    theory: str = "euler-bernoulli"
    shear_coefficient: float | None = None
    free: tuple[bool, bool] = (False, False)
    loss_factor: float = 0.0
    nu: float | None = None
    section: tuple = ()
    cowper: bool = False        # shear_coefficient is Cowper's for the shape helper

    def __post_init__(self) -> None:
        for name in ("start", "end", "axes"):
            object.__setattr__(self, name, _frozen(getattr(self, name)))

    @property
    def length(self) -> float:
        return float(np.linalg.norm(self.end - self.start))

    @property
    def mass(self) -> float:
        return self.density * self.area * self.length


def refuse_beams(spec: Any, what: str,
                 advice: str = "use method='mstmm', which solves beams exactly") -> None:
    """Raise the one-line error of a solver or analysis that does not take beams."""
    if getattr(spec, "beams", ()):
        names = ", ".join(b.name for b in spec.beams)
        raise ModelError(f"{what} does not take flexible beams ({names}); {advice}", "beams")


def undamped_beam_error(spec: Any, consequence: str) -> ModelError | None:
    """The one-line error of an analysis that an undamped beam defeats (None if every beam
    has a loss factor): it names ``beams.NAME.loss_factor`` and says ``consequence``."""
    undamped = [b.name for b in getattr(spec, "beams", ()) if not b.loss_factor]
    if not undamped:
        return None
    return ModelError(f"missing: {consequence}; give loss_factor (metals: 1e-4 to 1e-3, "
                      "bolted joints more)", f"beams.{undamped[0]}.loss_factor",
                      getattr(spec, "source", ""))


def free_node_name(beam: str, end: int) -> str:
    """Name of the massless node at a free end: ``NAME:from`` or ``NAME:to``."""
    return f"{beam}:{'from' if end == 0 else 'to'}"


def parse_beams(data: Any, bodies: Mapping[str, Body]
                ) -> tuple[tuple[BeamSpec, ...], dict[str, Body]]:
    """The ``[beams]`` table: the beams and the massless nodes of their free ends."""
    expect_table(data, "beams", "a table of beams, [beams.NAME]")
    beams, nodes = [], {}
    # Another beam may weld to a free end's node ("arm:to"): frames of beams.
    free_nodes = {free_node_name(name, i) for name, beam in data.items()
                  if isinstance(beam, Mapping) and isinstance(beam.get("connects"), list)
                  for i, end in enumerate(beam["connects"][:2]) if end == FREE}
    ends = {**bodies, **{node: None for node in free_nodes}}
    for name, beam in data.items():
        spec = _parse_beam(name, beam, ends)
        for end in (0, 1):
            if spec.free[end]:
                node = spec.connects[end]
                if node in bodies:  # (a body named like "NAME:to")
                    raise ModelError(f"the free end's node {node!r} has the name of a body; "
                                     "rename that body", f"beams.{name}.connects[{end}]")
                point = spec.start if end == 0 else spec.end
                nodes[node] = Body(node, 0.0, point, np.zeros((3, 3)))
        beams.append(spec)
    return tuple(beams), nodes


def _positive(data: Mapping[str, Any], key: str, path: str, dimension: str) -> float:
    value = to_si(data[key], dimension, f"{path}.{key}")
    if not value > 0:
        raise ModelError(f"{key} must be positive, got {value:g} (SI)", f"{path}.{key}")
    return value


def _parse_beam(name: str, data: Any, bodies: Mapping[str, Any]) -> BeamSpec:
    path = f"beams.{name}"
    check_name(name, path)
    expect_table(data, path, "a table with connects, from, to, material and section")
    check_keys(data, path, BEAM_KEYS, required=("connects", "from", "to", "E", "density"))
    connects, free = _beam_connects(data["connects"], f"{path}.connects", name, bodies)
    start = vector(data["from"], f"{path}.from", "length")
    end = vector(data["to"], f"{path}.to", "length")
    length = float(np.linalg.norm(end - start))
    if not length > 0:
        raise ModelError("from and to are the same point; a beam needs a positive length",
                         f"{path}.to")
    E = _positive(data, "E", path, "pressure")
    if ("G" in data) == ("nu" in data):
        raise ModelError("give the shear modulus G or Poisson's ratio nu, not both" if "G" in data
                         else "give the shear modulus G or Poisson's ratio nu (one of them)",
                         path)
    nu = None
    if "G" in data:
        G = _positive(data, "G", path, "pressure")
    else:
        nu = to_si(data["nu"], "dimensionless", f"{path}.nu")
        if not -1 < nu < 0.5:
            raise ModelError(f"Poisson's ratio must lie in (-1, 0.5), got {nu:g}",
                             f"{path}.nu")
        G = E / (2 * (1 + nu))
    density = _positive(data, "density", path, "density")
    section, helper = _section(data, path)
    theory = data.get("theory", "euler-bernoulli")
    if theory not in _THEORIES:
        raise ModelError(f"unknown theory {theory!r}{suggest(str(theory), _THEORIES)}; "
                         f"choose {' or '.join(map(repr, _THEORIES))}", f"{path}.theory")
    shear = _shear_coefficient(data, path, theory, G / E)
    axes = _axes(start, end, data.get("y_axis"), f"{path}.y_axis")
    eta = to_si(data.get("loss_factor", 0.0), "dimensionless", f"{path}.loss_factor")
    if not 0 <= eta < 1:
        raise ModelError(f"loss_factor must lie in [0, 1), got {eta:g} (metals: 1e-4 to 1e-3)",
                         f"{path}.loss_factor")
    return BeamSpec(name, connects, start, end, E, G, density, *section, axes=axes,
                    theory=theory, shear_coefficient=shear, free=free, loss_factor=eta,
                    nu=nu, section=helper, cowper=shear is not None
                    and "shear_coefficient" not in data)


def cowper_shear_coefficient(section: Mapping[str, float], shape: str, nu: float) -> float:
    """Cowper's (1966) shear coefficient κ of a shape helper's section.

    Rectangle 10(1 + ν)/(12 + 11ν); circle 6(1 + ν)/(7 + 6ν); tube, m = inner/outer
    diameter, 6(1 + ν)(1 + m²)² / ((7 + 6ν)(1 + m²)² + (20 + 12ν) m²).

    Examples
    --------
    >>> round(cowper_shear_coefficient({}, "rectangle", 0.3), 6)
    0.849673
    """
    if shape == "rectangle":
        return 10 * (1 + nu) / (12 + 11 * nu)
    if shape == "circle":
        return 6 * (1 + nu) / (7 + 6 * nu)
    m2 = (section["inner_diameter"] / section["outer_diameter"]) ** 2
    return 6 * (1 + nu) * (1 + m2) ** 2 / ((7 + 6 * nu) * (1 + m2) ** 2 + (20 + 12 * nu) * m2)


def _shear_coefficient(data: Mapping[str, Any], path: str, theory: str,
                       g_over_e: float) -> float | None:
    """κ of a Timoshenko beam: given, or Cowper's for a shape helper; None otherwise."""
    key = f"{path}.shear_coefficient"
    if theory != "timoshenko":
        if "shear_coefficient" in data:
            raise ModelError('shear_coefficient applies to theory = "timoshenko" only; '
                             "remove it (or set the theory)", key)
        return None
    if "shear_coefficient" in data:
        value = to_si(data["shear_coefficient"], "dimensionless", key)
        if not 0 < value <= 1.5:
            raise ModelError(f"shear_coefficient must lie in (0, 1.5], got {value:g} "
                             "(5/6 for a rectangle, 0.9 for a circle)", key)
        return value
    section = data.get("section")
    if isinstance(section, Mapping) and section.get("shape") in _SHAPES:
        sizes = {k: to_si(section[k], "length", f"{path}.section.{k}")
                 for k in _SHAPES[section["shape"]]}
        return cowper_shear_coefficient(sizes, section["shape"], 1 / (2 * g_over_e) - 1)
    raise ModelError('theory = "timoshenko" needs the section\'s shear_coefficient κ '
                     "(e.g. shear_coefficient = 0.85 for a rectangle), or a shape helper "
                     "section = {shape = ...}, whose Cowper value is used", path)


def _beam_connects(value: Any, path: str, name: str, bodies: Mapping[str, Any]
                   ) -> tuple[tuple[str, str], tuple[bool, bool]]:
    if (not isinstance(value, list) or len(value) != 2
            or not all(isinstance(v, str) for v in value)):
        raise ModelError('expected two ends such as ["base", "imu"] (a body, "base" or '
                         f'"free"), got {describe(value)}', path)
    for i, end in enumerate(value):
        if end not in (BASE, FREE) and end not in bodies:
            raise ModelError(f"unknown body {end!r}{suggest(end, [*bodies, BASE, FREE])}; "
                             f"an end is a body ({', '.join(sorted(bodies))}), '{BASE}' or "
                             f"'{FREE}'", f"{path}[{i}]")
    if value[0] == value[1]:
        what = {BASE: "both ends on the base carry nothing",
                FREE: "a beam with two free ends is not attached to anything"}.get(
                    value[0], f"it welds {value[0]!r} to itself")
        raise ModelError(f"{what}; connect the ends to two different bodies (or the base)",
                         path)
    free = (value[0] == FREE, value[1] == FREE)
    ends = tuple(free_node_name(name, i) if f else v for i, (v, f) in
                 enumerate(zip(value, free)))
    return (ends[0], ends[1]), free


def _section(data: Mapping[str, Any], path: str
             ) -> tuple[tuple[float, float, float, float], tuple]:
    values: dict[str, float] = {}
    helper: tuple = ()
    if "section" in data:
        values, helper = _shape(data["section"], f"{path}.section")
    for key, dim in (("area", "area"), ("Iy", "second_moment"), ("Iz", "second_moment"),
                     ("J", "second_moment")):
        if key in data:  # an explicit value replaces the shape helper's
            values[key] = _positive(data, key, path, dim)
    if helper:
        helper = (*helper, tuple(k for k in ("area", "Iy", "Iz", "J") if k in data))
    missing = [k for k in ("area", "Iy", "Iz", "J") if k not in values]
    if missing:
        raise ModelError(f"missing section propert{'y' if len(missing) == 1 else 'ies'} "
                         f"{', '.join(missing)}; give area, Iy, Iz and J, or a shape helper "
                         'section = {shape = "rectangle", width = ..., height = ...}', path)
    return (values["area"], values["Iy"], values["Iz"], values["J"]), helper


def _shape(value: Any, path: str) -> tuple[dict[str, float], tuple]:
    expect_table(value, path, 'a table such as {shape = "circle", diameter = "6 mm"}')
    shape = value.get("shape")
    if shape not in _SHAPES:
        raise ModelError(f"shape must be one of {', '.join(_SHAPES)}, got {shape!r}",
                         f"{path}.shape")
    missing = [k for k in _SHAPES[shape] if k not in value]
    if missing:   # (a new-user trial: the generic "required here" gave no example)
        example = ", ".join(f'{k} = "{v}"' for k, v in zip(_SHAPES[shape], _EXAMPLE[shape]))
        raise ModelError(f"a {shape} needs {' and '.join(_SHAPES[shape])}: section = "
                         f'{{shape = "{shape}", {example}}}', f"{path}.{missing[0]}")
    check_keys(value, path, {"shape", *_SHAPES[shape]}, required=_SHAPES[shape])
    size = {k: _positive(value, k, path, "length") for k in _SHAPES[shape]}
    if shape == "tube" and not size["inner_diameter"] < size["outer_diameter"]:
        raise ModelError("inner_diameter must be smaller than outer_diameter",
                         f"{path}.inner_diameter")
    return section_properties(shape, size), (shape, tuple(size.items()))


def section_properties(shape: str, size: Mapping[str, float]) -> dict[str, float]:
    """area, Iy, Iz and J of a shape helper's section from its sizes (SI)."""
    if shape == "rectangle":
        b, h = size["width"], size["height"]   # along local y and local z
        a, c = max(b, h), min(b, h)
        # Saint-Venant torsion constant of a rectangle (Roark's series, within 0.5%).
        j = a * c**3 * (1 / 3 - 0.21 * (c / a) * (1 - c**4 / (12 * a**4)))
        return {"area": b * h, "Iy": b * h**3 / 12, "Iz": h * b**3 / 12, "J": j}
    if shape == "circle":
        d = size["diameter"]
        i = np.pi * d**4 / 64
        return {"area": np.pi * d**2 / 4, "Iy": i, "Iz": i, "J": 2 * i}
    outer, inner = size["outer_diameter"], size["inner_diameter"]
    i = np.pi * (outer**4 - inner**4) / 64
    return {"area": np.pi * (outer**2 - inner**2) / 4, "Iy": i, "Iz": i, "J": 2 * i}


def beam_axes(start: np.ndarray, end: np.ndarray, y_axis: Any, path: str) -> np.ndarray:
    """Local x, y, z (rows) of a beam from ``start`` to ``end``, y = ``y_axis`` made normal
    to x (None: the default); ModelError naming ``path`` if y is along the beam."""
    return _axes(start, end, y_axis, path)


def _axes(start: np.ndarray, end: np.ndarray, y_axis: Any, path: str) -> np.ndarray:
    x = (end - start) / np.linalg.norm(end - start)
    if y_axis is None:
        y = np.cross([0.0, 0.0, 1.0], x)
        if np.linalg.norm(y) < 1e-9:
            y = np.array([0.0, 1.0, 0.0])
    else:
        if not isinstance(y_axis, list) or len(y_axis) != 3:
            raise ModelError(f"expected a direction [x, y, z], got {describe(y_axis)}", path)
        y = np.array([to_si(v, "dimensionless", f"{path}[{i}]") for i, v in enumerate(y_axis)])
        if not np.linalg.norm(y) > 0:
            raise ModelError("y_axis is the zero vector; give the section's local y direction",
                             path)
        y = y / np.linalg.norm(y)
    y = y - (y @ x) * x
    if np.linalg.norm(y) < 1e-6:
        raise ModelError("y_axis is parallel to the beam (from -> to); give a direction "
                         "across it", path)
    y = y / np.linalg.norm(y)
    return np.array([x, y, np.cross(x, y)])
