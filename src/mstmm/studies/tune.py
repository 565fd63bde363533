"""Tuning: parameter values that meet targets, by scipy.optimize with bounds.

The ``[tune]`` table of a study file::

    [tune]
    start = {platform_axial = 0.6, foundation = 1.4}   # default: the model as written
    minimize = "mean_attitude_error_rate_deg_per_h"    # optional
    keep = "damping_ratio"       # or "damping" (the default): see below

    [[tune.targets]]
    variable = "natural_frequency_hz"
    select = {mode = 3}          # a position along the variable's extra dims
    equals = 25.0                # or at_most / at_least
    tolerance = 1e-3             # relative; the default

    [[tune.targets]]
    variable = "natural_frequency_hz"
    mode = "sensor.z"            # the mode with the largest kinetic-energy share in
    equals = 40.0                # sensor's z translation, chosen at every evaluation

The search starts from the model as written (a ``scale`` at 1, an ``offset``
at 0, a ``value`` at the file's value; clipped to the bounds) unless
``start`` gives a value.  Targets are described in :mod:`mstmm.studies.targets`.

``keep`` says what a change of stiffness leaves alone.  With ``"damping"``
the viscous coefficients c stay as they are, so damping ratios drift (a
stiffness ×4 halves them); a mount declared with ``damping_ratio`` then gets
the damping it was loaded with written in its place.  With ``"damping_ratio"``
a mount declared with ``damping_ratio`` keeps its ratio: its c is derived
again at every evaluation from the trial stiffness and load, and the tuned
file keeps ``damping_ratio`` as written.  Every c of a mount given in N*s/m
whose stiffness a parameter moves is scaled with the square root of that
stiffness, c = c₀ √(k/k₀): a single DOF keeps ζ = c/(2√(km)), and a body on
one isolator group whose stiffnesses scale together keeps the damping ratio
of every mode (the eigenproblem λ²M + λ√s C + s K scales to λ = √s μ).  Such
a mount's damping then cannot be a parameter too.

The result is a success only when every target is met within its relative
``tolerance`` (``equals``: |achieved/value − 1| ≤ tolerance; ``at_most`` /
``at_least``: exceeded by at most tolerance·|value|), whatever the
least-squares solver reports; with ``minimize`` the minimisation must also
have converged.

Every parameter needs ``bounds``.  Without ``minimize`` the targets are met
by bounded least squares (``equals`` as relative residuals, ``at_most`` /
``at_least`` as one-sided penalties); with it, SLSQP minimises the variable
(its norm over extra dims) subject to the targets.  Finite-difference
Jacobians are evaluated as one design batch: the point and its n
perturbations are solved together.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np
import scipy.optimize

from ..errors import MstmmError, ModelError, SolverError
from ..model import ModelSpec
from ..units import to_si
from .derived import ratio_damping
from .evaluate import evaluate_points
from .parameters import Parameter, apply_values, resolve_leaves
from .study import Study
from .targets import Target, dominant_modes, parse_target, pick

__all__ = ["KEEP", "Target", "TuneResult", "tune"]

_STEP = 1e-6  # relative finite-difference step in the normalised parameters
#: What a change of stiffness keeps: the viscous damping, or the damping ratio.
KEEP = ("damping", "damping_ratio")


@dataclass(frozen=True)
class TuneResult:
    """Tuned parameters, the tuned model and the achieved target values.

    ``start`` holds where the search began; ``modes`` gives, for each target on a mode
    chosen by its dominant DOF, (mode number, share of its kinetic energy in that DOF) at
    the result, and None for the other targets.
    """

    parameters: dict[str, float]
    start: dict[str, float]
    model: ModelSpec
    targets: tuple[Target, ...]
    achieved: np.ndarray
    objective: float | None
    success: bool
    message: str
    evaluations: int
    moved: tuple[tuple, ...] = ()
    keep: str = "damping"
    modes: tuple[tuple[int, float] | None, ...] = ()

    def report(self) -> str:
        """A short Markdown report."""
        verdict = ("every target met within its tolerance" if self.success
                   else "NOT every target met")
        lines = ["# Tuning report", "",
                 f"{self.message.rstrip('.')} after {self.evaluations} model evaluations: "
                 f"{verdict}; a stiffness change keeps the {self.keep}.", "",
                 "| parameter | start | tuned |", "|---|---|---|"]
        lines += [f"| {k} | {self.start[k]:.6g} | {v:.6g} |" for k, v in self.parameters.items()]
        lines += ["", "| target | achieved | relative error | tolerance | met |",
                  "|---|---|---|---|---|"]
        modes = self.modes or (None,) * len(self.targets)
        for target, value, mode in zip(self.targets, self.achieved, modes):
            rel = (value - target.value) / target.value if target.value else value
            label = str(target) if mode is None else (
                f"{target} (mode {mode[0]}, {100 * mode[1]:.0f}% of its kinetic energy there)")
            lines.append(f"| {label} | {value:.6g} | {rel:+.2e} | {target.tolerance:.1e} | "
                         f"{'yes' if target.met(value) else 'NO'} |")
        if self.objective is not None:
            lines += ["", f"Minimised objective: {self.objective:.6g}"]
        return "\n".join(lines) + "\n"


def tune(study: Study) -> TuneResult:
    """Find parameter values that meet the study's ``[tune]`` targets.

    Raises
    ------
    ModelError
        For a missing or malformed ``[tune]`` table or unbounded parameters;
        it names the study file.
    SolverError
        If the model cannot be evaluated at a trial point.

    Examples
    --------
    >>> import mstmm
    >>> from mstmm.studies import Study
    >>> study = Study.from_dict({"model": str(mstmm.example_path()),
    ...     "parameters": [{"name": "k", "mode": "scale", "bounds": [0.5, 2.0],
    ...                     "path": "joints.foundation_isolators.mounts[*].stiffness"}],
    ...     "metrics": [{"kind": "natural_frequencies", "first": 1}],
    ...     "tune": {"targets": [{
    ...         "variable": "natural_frequency_hz", "select": {"mode": 1}, "equals": 16.0}]}})
    >>> result = tune(study)
    >>> result.success, round(float(result.achieved[0]), 4)
    (True, 16.0)
    """
    try:
        return _tune(study)
    except ModelError as exc:
        if study.source and not exc.source:
            raise exc.with_source(study.source) from None
        raise
    except MstmmError as exc:
        if study.source and study.source not in str(exc):
            raise type(exc)(f"{study.source}: {exc}") from None
        raise


def _tune(study: Study) -> TuneResult:
    settings = study.tune
    if not isinstance(settings, Mapping) or not settings:
        raise ModelError("the study has no [tune] table to tune by; add one, e.g. [tune] then "
                         "[[tune.targets]] with variable = \"natural_frequency_hz\", select = "
                         "{mode = 1}, equals = 25.0", "tune")
    settings = dict(settings)
    unknown = set(settings) - {"start", "targets", "minimize", "keep"}
    if unknown:
        raise ModelError(f"unknown key {sorted(unknown)[0]!r}; allowed: start, targets, "
                         "minimize, keep", f"tune.{sorted(unknown)[0]}")
    keep = settings.get("keep", "damping")
    if keep not in KEEP:
        raise ModelError(f"keep = {keep!r}: use \"damping\" (c unchanged) or "
                         "\"damping_ratio\" (c scaled with the square root of k)", "tune.keep")
    start_given = settings.get("start", {})
    if not isinstance(start_given, Mapping):
        raise ModelError("start is a table of parameter values, e.g. start = {k = 1.2}",
                         "tune.start")
    variables = {v.name: v for m in study.metrics for v in m.variables()}
    modal = {v.name for m in study.metrics if m.kind == "natural_frequencies"
             for v in m.variables() if v.dims}
    given = settings.get("targets", [])
    if not isinstance(given, list):
        raise ModelError(f"targets must be an array of tables ([[tune.targets]]), got "
                         f"{type(given).__name__}", "tune.targets")
    targets = tuple(parse_target(t, i, variables, modal, study.model)
                    for i, t in enumerate(given))
    minimize = settings.get("minimize")
    if minimize is not None and (not isinstance(minimize, str) or minimize not in variables):
        raise ModelError(f"unknown variable {minimize!r}; the metrics give "
                         f"{', '.join(variables)}", "tune.minimize")
    if not targets and minimize is None:
        raise ModelError("give [[tune.targets]] or minimize = VARIABLE", "tune")
    lower, upper = _bounds(study)
    start = _start(study, start_given, lower, upper)
    span = upper - lower
    counter = {"n": 0}
    parameters, augment = _kept_damping(study, keep)
    derive = keep == "damping_ratio"  # damping_ratio mounts: c derived at every point
    wanted: dict[str, list[tuple[str, int]]] = {}
    for t in targets:
        if t.dominant is not None:
            wanted.setdefault(t.variable, []).append(t.dominant[1:])

    def evaluate(u: np.ndarray) -> dict:
        x = lower + np.atleast_2d(u) * span
        counter["n"] += len(x)
        samples = augment(x)
        result = evaluate_points(study.model, parameters, samples, study.metrics, derive)
        bad = np.flatnonzero(result.error != "")
        if bad.size:
            raise SolverError(f"cannot evaluate the model at {dict(zip(_names(study), x[bad[0]]))}"
                              f": {result.error[bad[0]]}")
        values: dict = dict(result.values)
        for name, dofs in wanted.items():  # modes chosen by their dominant DOF, chosen again
            chosen = dominant_modes(study.model, parameters, samples, values[name], dofs,
                                    derive)
            values.update({(name, *key): found for key, found in chosen.items()})
        return values

    def chosen(values, t: Target):
        return None if t.dominant is None else values[(t.variable, *t.dominant[1:])][0]

    def measured(values) -> np.ndarray:  # (npoints, ntargets)
        return np.column_stack([pick(values[t.variable], t, variables[t.variable],
                                     chosen(values, t))
                                for t in targets]) if targets else np.zeros((1, 0))

    def margins(values) -> np.ndarray:
        """Relative target margins (npoints, ntargets): 0 when an ``equals`` target is met,
        >= 0 when an ``at_most`` / ``at_least`` one is."""
        ratio = measured(values) / np.array([t.value for t in targets]) - 1
        sense = np.array([{"equals": 1, "at_most": -1, "at_least": 1}[t.kind] for t in targets])
        return ratio * sense

    def residuals(values) -> np.ndarray:
        m = margins(values)
        equality = np.array([t.kind == "equals" for t in targets])
        return np.where(equality, m, np.maximum(-m, 0))

    def with_jacobian(u, f):
        """f at u and its forward-difference Jacobian, from one batch of n + 1 points."""
        h = _STEP * np.maximum(1.0, np.abs(u))
        step = np.where(u + h > 1, -h, h)
        points = np.vstack([u, u + np.diag(step)])
        values = f(evaluate(points))
        return values[0], ((values[1:] - values[0]) / step[:, None]).T

    u0 = (start - lower) / span
    if minimize is None:
        cache: dict[str, Any] = {}

        def fun(u):
            cache["u"], (cache["f"], cache["j"]) = u.copy(), with_jacobian(u, residuals)
            return cache["f"]

        def jac(u):
            return cache["j"] if "u" in cache and np.array_equal(cache["u"], u) else with_jacobian(
                u, residuals)[1]

        sol = scipy.optimize.least_squares(fun, u0, jac=jac, bounds=(0, 1), xtol=1e-12,
                                           ftol=1e-12, gtol=1e-12)
        u, converged, message, objective = sol.x, sol.success, sol.message, None
    else:
        var = variables[minimize]

        def objective_of(values):
            v = values[minimize].reshape(len(values[minimize]), -1)
            return np.linalg.norm(v, axis=1)[:, None] if var.dims else v

        constraints = []
        for kind in ("eq", "ineq"):
            rows = [k for k, t in enumerate(targets) if (t.kind == "equals") == (kind == "eq")]
            if rows:
                def g(values, rows=rows):
                    return margins(values)[:, rows]
                constraints.append({"type": kind, "fun": lambda u, g=g: g(evaluate(u))[0],
                                    "jac": lambda u, g=g: with_jacobian(u, g)[1]})
        sol = scipy.optimize.minimize(
            lambda u: objective_of(evaluate(u))[0, 0], u0,
            jac=lambda u: with_jacobian(u, objective_of)[1][0], method="SLSQP",
            bounds=[(0, 1)] * len(u0), constraints=constraints,
            options={"ftol": 1e-10, "maxiter": 200})
        u, converged, message = sol.x, sol.success, sol.message
        objective = float(objective_of(evaluate(u))[0, 0])
    x = lower + u * span
    final = evaluate(u)
    achieved = measured(final)[0]
    def found(t: Target) -> tuple[int, float] | None:  # mode number, share, at the result
        if t.dominant is None:
            return None
        index, share = final[(t.variable, *t.dominant[1:])]
        return int(index[0]) + 1, float(share[0])
    modes = tuple(found(t) for t in targets)
    leaves = resolve_leaves(study.model, parameters, augment(x[None]))
    derived = ratio_damping(study.model, leaves) if derive else {}
    model = apply_values(study.model, leaves, 0, derived)
    names = _names(study)
    missed = [f"{t} (achieved {a:.6g})" for t, a in zip(targets, achieved) if not t.met(a)]
    success = bool(converged or minimize is None) and not missed
    message = str(message)
    if missed:
        message = (f"{message.rstrip('.')}; target not met within its tolerance: "
                   f"{'; '.join(missed)}")
    elif minimize is not None and not converged:
        message = f"{message.rstrip('.')}; the minimisation did not converge"
    return TuneResult(dict(zip(names, x.tolist())), dict(zip(names, start.tolist())), model,
                      targets, achieved, objective, success, message, counter["n"],
                      tuple(leaves), keep, modes)


def _names(study: Study) -> list[str]:
    return [p.name for p in study.parameters]


def _kept_damping(study: Study, keep: str):
    """The parameters to evaluate, and a map from tuned samples to their samples.

    With ``keep = "damping_ratio"`` each damping coefficient (given in N*s/m) of a mount
    DOF whose stiffness a parameter moves becomes a derived ``value`` parameter,
    c = c₀ √(k/k₀); mounts declared with ``damping_ratio`` are converted again instead
    (:mod:`mstmm.studies.derived`)."""
    parameters = list(study.parameters)
    if keep == "damping":
        for k, p in enumerate(parameters):
            if any(leaf.key[0] == "mount" and leaf.key[3] == "damping_ratio"
                   for leaf in p.leaves):
                raise ModelError(f"parameters[{k}] moves a damping_ratio, but keep = "
                                 "\"damping\" holds every damping as loaded; set keep = "
                                 "\"damping_ratio\" in [tune]", "tune.keep")
        return parameters, lambda x: np.atleast_2d(x)
    moved = {leaf.key: k for k, p in enumerate(parameters) for leaf in p.leaves}
    derived, sources = [], []
    for key in dict.fromkeys(k for k in moved if k[0] == "mount" and k[3] == "stiffness"):
        _, joint, m, _, i = key
        damping = ("mount", joint, m, "damping", i)
        if damping in moved:
            raise ModelError(f"keep = \"damping_ratio\" sets {_path(damping)} from its stiffness, "
                             f"and parameters[{moved[damping]}] moves it too; drop one",
                             "tune.keep")
        mount = next(j for j in study.model.joints if j.name == joint).mounts[m]
        k0, c0 = float(mount.stiffness[i]), float(mount.damping[i])
        if c0 == 0 or mount.damping_ratio is not None:
            continue
        if k0 == 0:
            raise ModelError(f"keep = \"damping_ratio\" needs a non-zero stiffness at "
                             f"{_path(key)} to scale its damping from", "tune.keep")
        parameter = Parameter(f"keep:{_path(damping)}", _path(damping)).resolve(
            study.model, "tune.keep")
        derived.append(parameter)
        sources.append((key, k0, c0))
    if not derived:
        return parameters, lambda x: np.atleast_2d(x)

    def augment(x: np.ndarray) -> np.ndarray:
        x = np.atleast_2d(x)
        leaves = resolve_leaves(study.model, study.parameters, x)
        extra = np.column_stack([c0 * np.sqrt(leaves[key] / k0) for key, k0, c0 in sources])
        return np.hstack([x, extra])

    return parameters + derived, augment


def _path(key: tuple) -> str:
    return f"joints.{key[1]}.mounts[{key[2]}].{key[3]}[{key[4]}]"


def _bounds(study: Study) -> tuple[np.ndarray, np.ndarray]:
    bounds = []
    for i, p in enumerate(study.parameters):
        if p.bounds is None or not (np.isfinite(p.bounds).all() and p.bounds[0] < p.bounds[1]):
            raise ModelError("tuning needs bounds = [LOW, HIGH] (finite, LOW < HIGH) on every "
                             "parameter", f"parameters[{i}].bounds")
        bounds.append(p.bounds)
    return np.array([b[0] for b in bounds]), np.array([b[1] for b in bounds])


def _start(study, given, lower, upper) -> np.ndarray:
    names = _names(study)
    unknown = set(given) - set(names)
    if unknown:
        raise ModelError(f"unknown parameter {sorted(unknown)[0]!r}; parameters: "
                         f"{', '.join(names)}", "tune.start")
    start = np.array([to_si(given[p.name], p.dimension, f"tune.start.{p.name}")
                      if p.name in given else np.clip(_as_written(study, p), lo, hi)
                      for p, lo, hi in zip(study.parameters, lower, upper)])
    outside = ~((start >= lower) & (start <= upper))
    if outside.any():
        raise ModelError(f"start of {names[int(np.flatnonzero(outside)[0])]} is outside its "
                         "bounds", "tune.start")
    return start


def _as_written(study: Study, parameter: Parameter) -> float:
    """The parameter's value in the model as written: a scale 1, an offset 0, or the
    file's value (of the first value it moves)."""
    base = {"scale": 1.0, "offset": 0.0}.get(parameter.mode)
    return parameter.leaves[0].base_value(study.model) if base is None else base
