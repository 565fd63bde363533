"""Evaluate a batch of design points with a leading design axis.

The points' variants share one topology, so their frequency responses come
from one :class:`~mstmm.solvers.DesignBatch` sweep over (point, frequency)
pairs.  A point that cannot be built or solved (say a joint that becomes
statically singular) is recorded with its reason and the rest go on.  The
damping of mounts declared with ``damping_ratio`` is derived again for the
batch (:mod:`mstmm.studies.derived`), as reading the edited file would.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..analyses.frequency.frf import SolverFrf
from ..errors import DesignBatchError, MstmmError
from ..model import ModelSpec
from ..solvers import BatchMember, DesignBatch, RiccatiSolver
from .derived import ratio_damping
from .metrics import Metric
from .parameters import Parameter, apply_values, resolve_leaves

__all__ = ["BatchResult", "evaluate_points"]


@dataclass
class BatchResult:
    """Metric values of consecutive design points.

    ``values[name]`` has shape ``(npoints, *extra_dims)``; ``error[i]`` is "" for
    a point that was evaluated and the reason otherwise (its values are NaN).
    """

    values: dict[str, np.ndarray]
    error: np.ndarray


class _OneByOne:
    """The batch interface over separate solvers, for variants that cannot be stacked
    (tabulated joints)."""

    def __init__(self, solvers: Sequence[RiccatiSolver]) -> None:
        self.solvers = solvers

    def mode_count(self, omega, members):
        out = np.zeros(len(omega), dtype=int)
        for m in np.unique(members):
            rows = members == m
            out[rows] = self.solvers[m].mode_count(omega[rows], warn_doubtful=False)
        return out

    def determinant(self, omega, members):
        sign, logdet = np.ones(len(omega)), np.zeros(len(omega))
        for m in np.unique(members):
            rows = members == m
            sign[rows], logdet[rows] = self.solvers[m].determinant(omega[rows])
        return sign, logdet

    def design_response(self, omega, bodies, columns):
        return np.stack([s.base_response(omega, bodies=bodies, columns=columns)
                         for s in self.solvers])

    def member(self, k: int) -> BatchMember:
        return BatchMember(self, k)


def evaluate_points(spec: ModelSpec, parameters: Sequence[Parameter], samples: np.ndarray,
                    metrics: Sequence[Metric], derive_damping: bool = True) -> BatchResult:
    """Every metric at every design point (rows of ``samples``), batched.

    Parameters
    ----------
    spec : ModelSpec
        The base model.
    parameters : sequence of Parameter
        Resolved against ``spec``.
    samples : ndarray, shape (npoints, nparameters)
    metrics : sequence of Metric
    derive_damping : bool
        Convert ``damping_ratio`` again at every point (the default: a point equals the
        model file with its values written in).  False keeps every damping as loaded
        (``tune`` with ``keep = "damping"``).

    Returns
    -------
    BatchResult
    """
    samples = np.atleast_2d(np.asarray(samples, dtype=float))
    n = len(samples)
    values = {v.name: np.full((n, *v.shape), np.nan) for m in metrics for v in m.variables()}
    error = np.full(n, "", dtype=object)
    leaves = resolve_leaves(spec, parameters, samples)
    derived = ratio_damping(spec, leaves) if derive_damping else {}
    base = RiccatiSolver(spec)
    specs, solvers = {}, {}
    for p in range(n):
        try:
            specs[p] = apply_values(spec, leaves, p, derived)
            solvers[p] = base.variant(specs[p])
        except MstmmError as exc:
            error[p] = str(exc)
    ok = sorted(solvers)
    if len(ok) > 1:
        try:
            _evaluate_batch(ok, specs, solvers, metrics, values, error)
        except (MstmmError, np.linalg.LinAlgError):  # isolate the point that breaks the batch
            for p in ok:
                single = evaluate_points(specs[p], [], np.zeros((1, 0)), metrics)
                error[p] = single.error[0]
                for name, array in single.values.items():
                    values[name][p] = array[0]
    elif ok:
        try:
            _evaluate_batch(ok, specs, solvers, metrics, values, error)
        except (MstmmError, np.linalg.LinAlgError) as exc:  # recorded; the study goes on
            error[ok[0]] = f"{type(exc).__name__}: {exc}"
    for p in np.flatnonzero(error != "").tolist():
        for array in values.values():
            array[p] = np.nan
    return BatchResult(values, error)


def _evaluate_batch(ok, specs, solvers, metrics, values, error) -> None:
    """Fill ``values`` (and per-point metric errors) for the points ``ok`` in one batch."""
    batch: DesignBatch | _OneByOne
    try:
        batch = DesignBatch([solvers[p] for p in ok])
    except DesignBatchError:  # tabulated joints: same results, solved point by point
        batch = _OneByOne([solvers[p] for p in ok])
    # Group the metrics' grids so that each distinct grid is swept once for the batch.
    needs: list[tuple] = []
    for metric in metrics:
        for frequency, column, bodies in metric.grids():
            for k, (known, cols, names) in enumerate(needs):
                if np.array_equal(known.hz, frequency.hz):
                    needs[k] = (known, sorted({*cols, column}),
                                list(dict.fromkeys(names + bodies)))
                    break
            else:
                needs.append((frequency, [column], list(bodies)))
    members = [batch.member(k) for k in range(len(ok))]
    for frequency, cols, names in needs:
        motion = batch.design_response(frequency.omega, names, cols)
        for k, member in enumerate(members):
            member.remember(frequency.omega, names, cols, motion[k])
    models = [SolverFrf(specs[p], member) for p, member in zip(ok, members)]
    for metric in metrics:
        batched = metric.evaluate_batch(batch, models)
        if batched is not None:
            for name, array in batched.items():
                values[name][ok] = array
            continue
        for k, p in enumerate(ok):
            try:
                for name, value in metric.evaluate(models[k]).items():
                    values[name][p] = value
            except MstmmError as exc:
                error[p] = error[p] or f"{metric.kind}: {exc}"
