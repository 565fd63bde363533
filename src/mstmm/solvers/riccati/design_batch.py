"""Design variants of one model, swept together with a leading design axis."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ...errors import DesignBatchError, SolverError
from .plan import Plan
from .solver import PlanSet, RiccatiSolver

__all__ = ["BatchMember", "DesignBatch"]


class DesignBatch:
    """Design variants of one model, solved together with a leading design axis.

    Variants share the topology (bodies, joints, what connects to what) and
    differ in masses, inertias, positions and joint coefficients.  Every
    sweep then runs over (variant, frequency) pairs at once, so a batch costs
    about as much as one solve at ``len(solvers) * nf`` frequencies, not a
    Python loop over variants.  The batch holds its variants' solvers and a
    `PlanSet` of their stacked plans (composition: it is not a solver itself).

    Parameters
    ----------
    solvers : sequence of RiccatiSolver
        One per variant (each already checked for static restraint).

    Raises
    ------
    DesignBatchError
        If the variants differ in topology or use tabulated joints (those are
        solved one by one by the caller).

    Examples
    --------
    >>> import numpy as np, mstmm
    >>> from mstmm.model.variants import scale_joint
    >>> spec = mstmm.load(mstmm.example_path()).spec
    >>> variants = [scale_joint(spec, "platform_isolators", stiffness=s) for s in (0.5, 1, 2)]
    >>> batch = DesignBatch([RiccatiSolver(v) for v in variants])
    >>> batch.design_response(2 * np.pi * np.array([10.0, 50.0]), ["platform"], [1]).shape
    (3, 2, 1, 6, 1)
    """

    def __init__(self, solvers: Sequence[RiccatiSolver]) -> None:
        first = solvers[0]
        for other in solvers[1:]:
            if (list(other.spec.bodies) != list(first.spec.bodies)
                    or [(p.names, p.parent.tolist()) for p in other.forest]
                    != [(p.names, p.parent.tolist()) for p in first.forest]):
                raise DesignBatchError("design variants must share one topology")
        if any(plan.tree.cuts or plan.tree.beam_cuts for s in solvers for plan in s.forest):
            raise DesignBatchError("design variants with closed loops are solved one by one")
        if any(plan.has_tabulated for s in solvers for plan in s.forest):
            raise DesignBatchError("design variants with tabulated joints are solved one by one")
        if any(plan.has_beams for s in solvers for plan in s.forest):
            raise DesignBatchError("design variants with beams are solved one by one")
        self.solvers = tuple(solvers)
        self.spec = first.spec
        self.plans = PlanSet(first.spec.bodies,
                             [Plan.stack(group) for group in zip(*(s.forest for s in solvers))],
                             self._stacked_rooted_at)

    def _stacked_rooted_at(self, body: str) -> Plan:
        return Plan.stack([s.plans.rooted_at(body) for s in self.solvers])

    def __len__(self) -> int:
        return len(self.solvers)

    def member(self, k: int) -> "BatchMember":
        """A view of variant ``k`` that answers like a solver (see `BatchMember`)."""
        return BatchMember(self, k)

    def base_response(self, omega: np.ndarray, damped: bool = True,
                      bodies: Sequence[str] | None = None,
                      columns: Sequence[int] = tuple(range(6)),
                      members: np.ndarray | None = None) -> np.ndarray:
        """`RiccatiSolver.base_response` where ``members[f]`` is the variant of ``omega[f]``."""
        omega = np.asarray(omega, dtype=float)
        if members is None or len(members) != len(omega):
            raise SolverError("a design batch needs the variant of every frequency (members)")
        return self.plans.solve(omega, bodies, list(columns), None, damped, True,
                                np.asarray(members))

    def design_response(self, omega: np.ndarray, bodies: Sequence[str] | None = None,
                        columns: Sequence[int] = tuple(range(6)), damped: bool = True
                        ) -> np.ndarray:
        """`RiccatiSolver.base_response` of every variant at the same frequencies.

        Returns
        -------
        ndarray, shape (ndesign, nf, nbodies, 6, ncolumns)
        """
        omega = np.asarray(omega, dtype=float)
        members = np.repeat(np.arange(len(self)), len(omega))
        out = self.base_response(np.tile(omega, len(self)), damped, bodies, columns, members)
        return out.reshape(len(self), len(omega), *out.shape[1:])

    def mode_count(self, omega: np.ndarray, members: np.ndarray) -> np.ndarray:
        # Used by the batched root finder only (see `RiccatiSolver.mode_count`).
        return self.plans.mode_count(np.asarray(omega, dtype=float), np.asarray(members),
                                     warn_doubtful=False)

    def determinant(self, omega: np.ndarray, members: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
        return self.plans.determinant(np.asarray(omega, dtype=float), np.asarray(members))


class BatchMember:
    """One variant of a `DesignBatch`, answering `SupportsBaseResponse`.

    Responses computed for the whole batch (:meth:`DesignBatch.design_response`)
    can be handed to it with :meth:`remember`; it answers from them when asked
    for exactly those frequencies, bodies and columns, and otherwise solves
    with its own variant's solver.  Both give the same numbers: the stacked
    sweep is the same arithmetic per variant.
    """

    def __init__(self, batch, k: int) -> None:
        self.batch, self.k = batch, k
        self.spec = batch.solvers[k].spec
        self._known: list[tuple[np.ndarray, list[str], list[int], np.ndarray]] = []

    @property
    def riccati_solver(self) -> RiccatiSolver:
        """This variant's own solver (for counts and anything the batch did not sweep)."""
        return self.batch.solvers[self.k]

    def remember(self, omega: np.ndarray, bodies: Sequence[str], columns: Sequence[int],
                 motion: np.ndarray) -> None:
        """Keep this variant's ``motion`` (nf, nbodies, 6, ncolumns) for those inputs."""
        self._known.append((np.asarray(omega, float), list(bodies), list(columns), motion))

    def base_response(self, omega: np.ndarray, damped: bool = True,
                      bodies: Sequence[str] | None = None,
                      columns: Sequence[int] = tuple(range(6))) -> np.ndarray:
        omega = np.asarray(omega, dtype=float)
        if damped and bodies is not None:
            for known_omega, names, cols, motion in self._known:
                if (known_omega.shape == omega.shape and np.array_equal(known_omega, omega)
                        and set(bodies) <= set(names) and set(columns) <= set(cols)):
                    rows = [names.index(b) for b in bodies]
                    return motion[:, rows][..., [cols.index(c) for c in columns]]
        return self.batch.solvers[self.k].base_response(omega, damped, bodies, columns)
