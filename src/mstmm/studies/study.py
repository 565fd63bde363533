"""The study file: a base model, parameters, a sampling plan and metrics.

Example (``examples/lgsimu-damping-study.toml``)::

    title = "Platform isolator damping"
    model = "lgsimu.toml"               # relative to this file

    [sampling]
    method = "grid"                     # grid, list, random or lhs

    [[parameters]]
    name = "platform_damping"
    path = "joints.platform_isolators.mounts[*].damping"
    mode = "scale"                      # value, scale or offset
    values = [0.25, 0.5, 1, 2, 4]       # or range = {start, stop, num, spacing}

    [[metrics]]
    kind = "natural_frequencies"
    first = 6

Random and Latin-hypercube sampling take ``samples`` and ``seed`` and a
``distribution = {kind = "normal", mean = .., std = ..}`` (or ``uniform``
with ``low``/``high``) per parameter.  Values may be numbers (SI, or
factors for ``scale``) or strings with units (``"2 mm"``).

A mount declared with ``damping_ratio`` keeps that ratio at every point: its
damping is derived again from the point's stiffness, masses and positions,
as reading the model file with the point's values written in would, and
``path = "joints.J.mounts[*].damping_ratio"`` varies the ratio itself.  A
``[tune]`` table (see :mod:`mstmm.studies.tune`) makes it a tuning study.

Limits: a study file of at most :data:`~mstmm.studies.files.MAX_STUDY_BYTES`, at most
:data:`~mstmm.studies.sampling.MAX_POINTS` points, batches of at most
:data:`MAX_BATCH` points.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from ..errors import ModelError
from ..model import ModelSpec, read_model_file
from ..solvers import RiccatiSolver
from ..units import to_si
from ..units.temperature import temperature_c
from .metrics import Metric, parse_metric
from .parameters import Parameter, resolve_leaves
from .files import read_text, too_long
from .runner import run_study
from .sampling import (DISTRIBUTIONS, MAX_POINTS, METHODS, Distribution, full_grid,
                       list_of_cases, random_design)

__all__ = ["MAX_BATCH", "SI_UNITS", "Study", "read_study"]

#: Largest ``batch_size``: the points of a batch are solved together, in memory.
MAX_BATCH = 1024

#: SI unit label of each parameter dimension, stored with the results.
SI_UNITS = {"mass": "kg", "length": "m", "inertia": "kg*m^2", "stiffness": "N/m",
            "rotational_stiffness": "N*m/rad", "damping": "N*s/m",
            "rotational_damping": "N*m*s/rad", "dimensionless": "1", "temperature": "degC",
            "pressure": "Pa", "density": "kg/m^3", "area": "m^2", "second_moment": "m^4"}

_STUDY_KEYS = {"title", "model", "sampling", "parameters", "metrics", "batch_size", "tune",
               "temperature"}
_PARAMETER_KEYS = {"name", "path", "mode", "values", "range", "distribution", "bounds"}


@dataclass(frozen=True)
class Study:
    """A design study, ready to run.

    Attributes
    ----------
    model : ModelSpec
        The base model.
    parameters : tuple of Parameter
    design : ndarray, shape (npoints, nparameters)
        Parameter values at every point (SI, or factors for ``scale``).
    metrics : tuple of Metric
    sampling : str
        How ``design`` was made (grid, list, random, lhs).
    batch_size : int
        Points per task: one batched solve each.
    grid_shape : tuple of int
        Values per parameter for a full grid, else ().
    tune : dict
        The ``[tune]`` table, for :func:`mstmm.studies.tune`.

    Examples
    --------
    >>> import mstmm
    >>> study = Study.from_dict({
    ...     "model": str(mstmm.example_path()),
    ...     "parameters": [{"path": "bodies.platform.mass", "mode": "scale",
    ...                     "values": [0.9, 1.1]}],
    ...     "metrics": [{"kind": "natural_frequencies", "first": 3}]})
    >>> study.design.tolist()
    [[0.9], [1.1]]
    """

    model: ModelSpec
    parameters: tuple[Parameter, ...]
    design: np.ndarray
    metrics: tuple[Metric, ...]
    sampling: str = "grid"
    title: str = ""
    batch_size: int = 16
    grid_shape: tuple[int, ...] = ()
    tune: Mapping[str, Any] = field(default_factory=dict)
    source: str = ""

    def __post_init__(self) -> None:
        design = np.asarray(self.design, dtype=float).reshape(-1, len(self.parameters))
        object.__setattr__(self, "design", design)
        names = [p.name for p in self.parameters]
        if len(set(names)) != len(names):
            raise ModelError(f"parameter names must be unique, got {names}", "parameters")
        resolve_leaves(self.model, self.parameters, design,
                       [f"parameters[{i}]" for i in range(len(self.parameters))])

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], base_dir: str | Path = ".",
                  source: str = "") -> "Study":
        """Build a study from a dictionary with the study file's structure."""
        try:
            return _parse(data, Path(base_dir), source)
        except ModelError as exc:
            raise (exc.with_source(source) if source and not exc.source else exc) from None

    def __len__(self) -> int:
        return len(self.design)

    def batches(self) -> list[slice]:
        """The fixed partition of points into tasks (resuming relies on it)."""
        n, size = len(self), self.batch_size
        return [slice(i, min(i + size, n)) for i in range(0, n, size)]

    def fingerprint(self) -> str:
        """Hash of everything that determines the results (canonical JSON, not pickle,
        whose bytes depend on object identity)."""
        from ..model.writer import model_to_dict
        payload = json.dumps({
            "model": model_to_dict(self.model),
            "parameters": [[p.name, p.path, p.mode, p.units, p.bounds]
                           for p in self.parameters],
            "design": self.design.tolist(), "batch_size": self.batch_size,
            "metrics": [[m.kind, m.settings] for m in self.metrics],
            # results of damping_ratio mounts made before their damping was derived per
            # point (it was held as loaded) are not resumed into
            **({"temperature_tables": [[j.name, i, key, t.temperature_c.tolist(),
                                        t.values.tolist(), None if t.frequency_hz is None
                                        else t.frequency_hz.tolist(), t.hold]
                                       for j in self.model.joints
                                       for i, m in enumerate(j.mounts)
                                       for key, t in sorted(m.temperature_tables.items())],
                "temperature_c": self.model.temperature_c}
               if self.model.temperature_dependent else {}),
            **({"damping_ratio": "derived at every point"} if any(
                m.damping_ratio is not None for j in self.model.joints for m in j.mounts)
               else {})}, sort_keys=True)
        return hashlib.sha256(payload.encode()).hexdigest()[:16]

    def run(self, output: str | Path | None = None, **options):
        """Evaluate every point; see :func:`mstmm.studies.run_study`."""
        return run_study(self, output, **options)


def read_study(path: str | Path, for_tune: bool = False) -> Study:
    """Read a TOML study file (paths inside it are relative to it).

    Parameters
    ----------
    path : path
    for_tune : bool
        The study is read to be tuned: without a ``[tune]`` table that is the error.

    Raises
    ------
    ModelError
        Naming the file and the key for anything it cannot use.
    """
    path = Path(path)
    text = read_text(path)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ModelError(f"TOML syntax error: {exc}", source=str(path)) from None
    except RecursionError:
        raise ModelError("arrays or tables are nested too deeply to read; a study file needs "
                         "at most a few levels", source=str(path)) from None
    except ValueError:  # an integer of more than 4300 digits
        raise ModelError(too_long(text), source=str(path)) from None
    if for_tune and "tune" not in data:
        raise ModelError(_NO_TUNE, "tune", str(path))
    return Study.from_dict(data, path.parent, str(path))


#: What ``tune`` says about a study without a ``[tune]`` table.
_NO_TUNE = ("the study has no [tune] table to tune by; add one, e.g. [tune] then "
            "[[tune.targets]] with variable = \"natural_frequency_hz\", select = {mode = 1}, "
            "equals = 25.0, and give every parameter bounds = [LOW, HIGH]")


# -- parsing ------------------------------------------------------------------------------

def _parse(data: Mapping[str, Any], base_dir: Path, source: str) -> Study:
    _keys(data, "", _STUDY_KEYS, required=("model", "parameters", "metrics"))
    if not isinstance(data["model"], str) or not data["model"]:
        raise ModelError(f"model is the model file's path, a string such as \"imu.toml\"; got "
                         f"{_describe(data['model'])}", "model")
    for key, example in (("sampling", '[sampling] then method = "grid" under it'),
                         ("tune", "[tune] then [[tune.targets]] tables under it")):
        if key in data and not isinstance(data[key], Mapping):
            raise ModelError(f"{key} must be a table, written {example}; got "
                             f"{_describe(data[key])}", key)
    model_path = base_dir / data["model"]
    if model_path.exists() and not model_path.is_file():
        raise ModelError(f"{model_path} is not a regular file (a directory, device or FIFO); "
                         "give the model file (TOML)", "model")
    # the base point's temperature, for a model with temperature tables and no
    # reference_temperature (a temperature parameter then moves it)
    spec = read_model_file(model_path, temperature=data.get("temperature"))
    try:
        RiccatiSolver(spec)  # validates the topology and static restraint now
    except ModelError as exc:
        raise (exc.with_source(spec.source) if spec.source and not exc.source else exc) from None
    model = spec
    sampling = dict(data.get("sampling", {}))
    _keys(sampling, "sampling", {"method", "samples", "seed"})
    method = sampling.get("method", "grid")
    if method not in METHODS:
        raise ModelError(f"unknown sampling method {method!r}; use one of {', '.join(METHODS)}",
                         "sampling.method")
    items = data["parameters"]
    if not isinstance(items, list) or not items:
        raise ModelError("expected a list of [[parameters]] tables", "parameters")
    parameters, columns = [], []
    for i, item in enumerate(items):
        where = f"parameters[{i}]"
        _keys(item, where, _PARAMETER_KEYS, required=("path",))
        parameter = Parameter(str(item.get("name", item["path"])), item["path"],
                              item.get("mode", "value")).resolve(spec, where)
        dim = parameter.dimension
        bounds = None
        if "bounds" in item:
            given = tuple(_numbers(item["bounds"], dim, f"{where}.bounds"))
            if len(given) != 2 or not given[0] <= given[1]:
                raise ModelError("bounds must be [LOW, HIGH] with LOW <= HIGH", f"{where}.bounds")
            bounds = (given[0], given[1])
        parameter = dataclasses.replace(parameter, units=SI_UNITS[dim], bounds=bounds)
        parameters.append(parameter)
        if "tune" in data and not {"values", "range", "distribution"} & set(item):
            # A tuning-only parameter: the sweep evaluates the base model (within the
            # bounds, where tune starts).
            base = {"scale": 1.0, "offset": 0.0}.get(parameter.mode)
            base = parameter.leaves[0].base_value(spec) if base is None else base
            columns.append(np.array([base if bounds is None else min(max(base, bounds[0]),
                                                                     bounds[1])]))
            continue
        columns.append(_column(item, method, dim, where))
    design, shape = _design(method, columns, sampling)
    metrics = [parse_metric(m, f"metrics[{i}]", model, base_dir)
               for i, m in enumerate(_list(data["metrics"], "metrics"))]
    if not metrics:
        raise ModelError("give at least one [[metrics]] table", "metrics")
    seen: dict[str, int] = {}
    for i, metric in enumerate(metrics):
        for var in metric.variables():
            for name in (var.name, *var.dims):
                if seen.setdefault(name, i) != i and name not in ("axis",):
                    raise ModelError(f"metrics[{seen[name]}] and metrics[{i}] both give "
                                     f"{name!r}; set name = '...' on one of them to tell "
                                     "them apart", f"metrics[{i}].name")
    taken = {"point", "error", *seen}
    for i, parameter in enumerate(parameters):
        if parameter.name in taken:
            raise ModelError(f"the parameter name {parameter.name!r} is also a result variable "
                             "or dimension; choose another name", f"parameters[{i}].name")
    batch_size = data.get("batch_size", 16)
    if not (isinstance(batch_size, int) and 0 < batch_size <= MAX_BATCH):
        raise ModelError(f"batch_size must be a positive integer, at most {MAX_BATCH}; got "
                         f"{_describe(batch_size)}", "batch_size")
    return Study(spec, tuple(parameters), design, tuple(metrics), method,
                 str(data.get("title", "")), batch_size, shape, dict(data.get("tune", {})),
                 source)


def _column(item, method, dim, where):
    """What a parameter contributes to the design: values or a distribution."""
    if method in ("random", "lhs"):
        dist = item.get("distribution")
        if not isinstance(dist, Mapping) or dist.get("kind") not in DISTRIBUTIONS:
            raise ModelError(f"{method} sampling needs distribution = {{kind = 'normal', mean "
                             "= .., std = ..} or {kind = 'uniform', low = .., high = ..}",
                             f"{where}.distribution")
        keys = ("mean", "std") if dist["kind"] == "normal" else ("low", "high")
        _keys(dist, f"{where}.distribution", {"kind", *keys}, required=keys)
        numbers = {k: _si(dist[k], dim, f"{where}.distribution.{k}") for k in keys}
        if dist["kind"] == "normal" and not numbers["std"] >= 0:
            raise ModelError("std must be >= 0", f"{where}.distribution.std")
        if dist["kind"] == "uniform" and not numbers["low"] <= numbers["high"]:
            raise ModelError("low must be <= high", f"{where}.distribution")
        return Distribution(dist["kind"], **numbers)
    if "range" in item:
        r = item["range"]
        _keys(r, f"{where}.range", {"start", "stop", "num", "spacing"},
              required=("start", "stop", "num"))
        start, stop = (_si(r[k], dim, f"{where}.range.{k}") for k in ("start", "stop"))
        spacing = r.get("spacing", "linear")
        if spacing not in ("linear", "log") or not (isinstance(r["num"], int) and r["num"] > 0):
            raise ModelError("range needs num >= 1 and spacing 'linear' or 'log'",
                             f"{where}.range")
        if r["num"] > MAX_POINTS:  # checked before anything is allocated
            raise ModelError(f"num = {r['num']:.3g} is more than the {MAX_POINTS:,} points a "
                             "study may have; use fewer", f"{where}.range.num")
        if spacing == "log" and not (start > 0 and stop > 0):
            raise ModelError("a log range needs start and stop > 0", f"{where}.range")
        return (np.geomspace if spacing == "log" else np.linspace)(start, stop, r["num"])
    if "values" not in item:
        raise ModelError(f"{method} sampling needs values = [...] or range = {{start, stop, "
                         "num}}", where)
    values = _numbers(item["values"], dim, f"{where}.values")
    if not values:
        raise ModelError("values is empty", f"{where}.values")
    return np.array(values)


def _design(method, columns, sampling):
    if method == "grid":
        return full_grid(columns), tuple(len(c) for c in columns)
    if method == "list":
        lengths = {len(c) for c in columns}
        if len(lengths) != 1:
            raise ModelError(f"list sampling pairs the i-th values of every parameter, so "
                             f"they need equal lengths; got {[len(c) for c in columns]}",
                             "parameters")
        return list_of_cases(columns), ()
    samples, seed = sampling.get("samples"), sampling.get("seed")
    if not (isinstance(samples, int) and samples > 0) or not isinstance(seed, int) \
            or isinstance(seed, bool) or seed < 0:
        raise ModelError(f"{method} sampling needs samples = N (> 0) and seed = an integer "
                         ">= 0, so that runs are reproducible", "sampling")
    return random_design(columns, samples, seed, latin_hypercube=method == "lhs"), ()


def _numbers(values, dim, where) -> list[float]:
    return [_si(v, dim, f"{where}[{i}]") for i, v in enumerate(_list(values, where))]


def _si(value, dim: str, where: str) -> float:
    """A sample in SI units; a temperature in degC ("-40 degC", "233.15 K", or -40)."""
    if dim == "temperature":
        return temperature_c(value, where, bare="degC")
    return to_si(value, dim, where)


def _list(value, where) -> Sequence:
    if not isinstance(value, list):
        raise ModelError(f"expected a list, got {type(value).__name__}", where)
    return value


def _describe(value: Any) -> str:
    text = repr(value)
    return f"{type(value).__name__} {text if len(text) <= 40 else text[:37] + '...'}"


def _keys(data, where, allowed, required=()) -> None:
    if not isinstance(data, Mapping):
        raise ModelError(f"expected a table, got {type(data).__name__}", where or "(top level)")
    for key in data:
        if key not in allowed:
            raise ModelError(f"unknown key {key!r}; allowed keys: {', '.join(sorted(allowed))}",
                             f"{where}.{key}" if where else key)
    for key in required:
        if key not in data:
            raise ModelError(f"missing key {key!r}", where or "(top level)")
