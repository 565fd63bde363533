"""MSTMM in Riccati (impedance) form: the stable default solver.

The package: `plan` (frequency-independent data of an oriented tree),
`sweep` (the elimination in its three forms), `planset` (chunking, re-rooting,
counting over a set of trees), `solver` (this module: the solver of one
model, its static check and public sweeps), `design_batch` (variants swept together).

Instead of multiplying 12x12 transfer matrices, which mixes growing and
decaying solutions and loses every digit on deep trees at high frequency,
each tip-to-root step carries the *relation* between wrench and motion: a
6x6 dynamic impedance and a forcing term.

Notes
-----
For body c with centroid motion x_c (6-vector) let A_c be the impedance of
c and everything tip-side of it, at its centroid, and g_c the wrench its
base joints and loads apply::

    A_c x_c = g_c + (wrench of the hinge to the parent p)

The hinge at P has impedance Ẑ = K(1 + iη) + iΩC.  With L_c = point_map(P − C_c),
L_p = point_map(P − C_p) its wrench on c is L_cᵀ Ẑ (L_p x_p − L_c x_c).  So,
with the pivot Π_c = A_c + L_cᵀ Ẑ L_c, Q_c = L_cᵀ Ẑ L_p and
[Y_Q, Y_g] = Π_c⁻¹ [Q_c, g_c]::

    x_c = Y_g + Y_Q x_p                         (back-substitution)
    impedance added to p:  T_cᵀ A_c Y_Q,  T_c = L_c⁻¹ L_p
    forcing added to p:    Y_Qᵀ g_c

T_cᵀ A_c Y_Q is L_pᵀ Z_B (Z_B + Ẑ)⁻¹ Ẑ L_p with Z_B = L_c⁻ᵀ A_c L_c⁻¹, the
stable series form; Ẑ − Ẑ (Z_B + Ẑ)⁻¹ Ẑ is never used, it cancels
catastrophically at low frequency.  The pivots are the 6x6 pivot blocks of
a tree-ordered block elimination of the Newton–Euler dynamic stiffness, so
for an undamped system their negative eigenvalues count the natural
frequencies below Ω (Sylvester, Wittrick–Williams).

Implementation
--------------
* Everything frequency-independent (mass, congruences of each hinge's
  stiffness and damping, base forcing) is built once per root.
* Bodies are processed in levels of equal height, all bodies of a level in
  one batched operation: a wide tree costs one Python step per level, a
  chain one per body.  The pivots of a level are built, solved and
  condensed by one compiled kernel (`._kernels.condense`).
* Frequencies are processed in chunks, so memory stays bounded for 10⁶
  frequencies; only the bodies on the paths from the root to the requested
  ones keep their gains for back-substitution, and the root is put on a
  requested body.
* A clamped subtree resonance makes Π_c nearly singular while the system is
  regular; the error then grows like 1e-16 × the subtree's transmissibility
  |Y_Q|.  Such frequencies are re-solved with the tree rooted at the
  offending body, where that subtree no longer exists.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ...elements import static_stiffness_is_singular
from ...errors import ModelError
from ...model.spec import ModelSpec
from ...topology import Tree, build_forest, reroot, with_joints_of
from ..mechanism import describe_mechanism
from ...elements.beam import BeamElement
from .beams import clamped_count, pole_factor
from .plan import Plan
from .kernels import resolve_kernels
from .loops import LoopPlanSet
from .planset import PlanSet
from .sweep import response_sweep, static_pivots

__all__ = ["PlanSet", "RiccatiSolver"]

class RiccatiSolver:
    """Stable MSTMM solver for every tree of a model.

    Parameters
    ----------
    spec : ModelSpec
    root : str, optional
        Root body for full-model solves (default: the centre of each tree).
    forest : sequence of Tree, optional
        Oriented trees to reuse (see :meth:`variant`).

    Examples
    --------
    >>> import numpy as np, mstmm
    >>> model = mstmm.Model.from_dict({
    ...     "bodies": {"mass": {"mass": 2.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
    ...     "joints": {"spring": {"connects": ["base", "mass"], "at": [0, 0, 0],
    ...                           "stiffness": [8e4] * 6}}})
    >>> x = RiccatiSolver(model.spec).base_response(np.array([0.0]))
    >>> x.shape   # (nf, nbodies, 6 DOF, 6 base DOF)
    (1, 1, 6, 6)
    """

    def __init__(self, spec: ModelSpec, root: str | None = None,
                 forest: Sequence[Tree] | None = None, kernels: str = "compiled") -> None:
        self.spec = spec
        self.root = root
        #: ``"compiled"`` or ``"numpy"`` (``"auto"`` resolved by the model's size).
        self.kernels = resolve_kernels(kernels, len(spec.bodies))
        self.body_index = {name: i for i, name in enumerate(spec.bodies)}
        points = [b.centroid for b in spec.bodies.values()]
        points += [j.reference for j in spec.joints]
        points += [p for b in spec.beams for p in (b.start, b.end)]
        #: The model's beams (exact members: their J₀ joins the mode count).
        self.beams = tuple(BeamElement(b) for b in spec.beams)
        spread = float(np.max(np.linalg.norm(np.array(points) - np.mean(points, axis=0), axis=1)))
        self.length_scale = spread if spread > 0 else 1.0
        trees = build_forest(spec, root) if forest is None else forest
        self.plans: PlanSet | LoopPlanSet = PlanSet(
            spec.bodies, [self._plan(t) for t in trees], self._plan_rooted_at)
        for plan in self.plans.forest:
            self._check_statically_restrained(plan)
        if self.has_cuts:  # closed loops: the cut joints added back per frequency (loops.py)
            self.plans = LoopPlanSet(self.plans, spec)
            if self.plans.statically_singular():
                body = next(b for p in self.forest for b in (
                    *(c.bodies[0] for c in p.tree.cuts), *(c.bodies[0] for c in p.tree.beam_cuts)))
                raise ModelError(*describe_mechanism(spec, body))

    @property
    def has_cuts(self) -> bool:
        """Whether loop-closing joints (or beams) were cut (`mstmm.solvers.riccati.loops`)."""
        return any(plan.tree.cuts or plan.tree.beam_cuts for plan in self.plans.forest)

    @property
    def forest(self) -> tuple[Plan, ...]:
        return self.plans.forest

    def variant(self, spec: ModelSpec) -> "RiccatiSolver":
        """A solver for a design variant of this model (same topology, other values),
        reusing this one's tree orientation instead of searching the joint graph again."""
        return RiccatiSolver(spec, self.root,
                             tuple(with_joints_of(plan.tree, spec) for plan in self.forest),
                             self.kernels)

    def _plan(self, tree: Tree) -> Plan:
        return Plan.build(tree, self.spec, self.body_index, self.length_scale, self.kernels)

    def _plan_rooted_at(self, body: str) -> Plan:
        # Re-orient the tree already built (O(N), its hinge elements reused) rather than
        # search the joint graph and build every element again.
        tree = next(p.tree for p in self.plans.forest if body in p.tree.children)
        return self._plan(reroot(tree, body))

    def _check_statically_restrained(self, plan: Plan) -> None:
        """Every pivot of the static (Ω = 0) elimination must be positive definite, which is
        the case exactly when the global stiffness K is (Sylvester).  A singular pivot's null
        vector is the free motion: it names the bodies that move, in which DOFs, and the
        joints that would have to restrain it."""
        for position, pivot in static_pivots(plan):
            if not static_stiffness_is_singular(pivot):
                continue
            raise _mechanism_error(self.spec, plan, position, pivot)

    # -- responses -----------------------------------------------------------

    def base_response(self, omega: np.ndarray, damped: bool = True,
                      bodies: Sequence[str] | None = None,
                      columns: Sequence[int] = tuple(range(6)),
                      members: np.ndarray | None = None) -> np.ndarray:
        """Centroid motion of bodies per unit base motion.

        Parameters
        ----------
        omega : ndarray, shape (nf,)
            Angular frequencies, rad/s.
        damped : bool
            Include the joints' damping (viscous and hysteretic).
        bodies : sequence of str, optional
            Bodies wanted (default: all, in file order).  Asking for few
            bodies is faster: the root moves to the first and only the paths
            to the others are back-substituted.
        columns : sequence of int
            Base DOFs (0..5 for x..rz at the global origin) to excite.
        members : ndarray of int, shape (nf,), optional
            Unused here (the signature of `DesignBatch.base_response`).

        Returns
        -------
        ndarray, shape (nf, nbodies, 6, ncolumns)
            ``[f, b, i, j]``: DOF i of body b per unit motion of base DOF ``columns[j]``.
        """
        return self.plans.solve(np.asarray(omega, dtype=float), bodies, list(columns), None,
                                damped, reroot=True)

    def load_response(self, omega: np.ndarray, loads: np.ndarray, damped: bool = True,
                      reroot: bool = True) -> np.ndarray:
        """Centroid motion of every body under wrenches applied at the centroids, base fixed.

        ``loads`` has shape (nf, nbodies, 6, nrhs); the result has the same
        shape.  ``reroot=False`` skips the clamped-resonance check, for
        inverse iteration, which solves next to a singularity on purpose.
        """
        return self.plans.solve(np.asarray(omega, dtype=float), None, [],
                                np.asarray(loads, complex), damped, reroot)

    # -- mode counting -------------------------------------------------------

    def determinant(self, omega: np.ndarray, members: np.ndarray | None = None
                    ) -> tuple[np.ndarray, np.ndarray]:
        """Sign and log|det| of the undamped dynamic stiffness D(Ω), base fixed.

        det D is the product of the Riccati pivots' determinants; it changes
        sign only at natural frequencies of odd multiplicity.  With beams it is
        multiplied by their clamped–clamped characteristic functions, which cancel the
        poles of their exact dynamic stiffness (`.beams.pole_factor`).
        """
        omega = np.asarray(omega, dtype=float)
        sign, logdet = self.plans.determinant(omega)
        if self.beams:  # times the members' clamped–clamped factors: no poles left
            beam_sign, beam_log = pole_factor(self.beams, omega)
            sign, logdet = sign * beam_sign, logdet + beam_log
        return sign, logdet

    def mode_count(self, omega: np.ndarray, members: np.ndarray | None = None,
                   warn_doubtful: bool = True) -> np.ndarray:
        """Number of undamped natural frequencies below each ``omega`` (base fixed).

        Counts the negative eigenvalues of the 6x6 pivots of the undamped
        sweep (Sylvester's law of inertia).  Frequencies where a non-root
        pivot is nearly singular are counted at a frequency shifted by a few
        1e-14 relative, where the count is reliable; if it stays doubtful a
        warning names the frequencies (``warn_doubtful=False`` silences it for
        root finders: a trial that close to a root only moves the root within
        its bracket, already 1e-13 wide).  Tabulated joints enter with their
        real stiffness at each trial frequency.
        """
        omega = np.asarray(omega, dtype=float)
        count = self.plans.mode_count(omega, None, warn_doubtful)
        # Wittrick–Williams: the pivots' count plus each beam's clamped–clamped count J₀.
        return count + clamped_count(self.beams, omega) if self.beams else count

    def count_and_determinant(self, omega: np.ndarray, warn_doubtful: bool = False
                              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """`mode_count`, then `determinant`'s sign and log|det|, from one elimination per
        tree with cuts (the loop-aware search's evaluation; the beams' J₀ and pole factors
        added as in those two)."""
        omega = np.asarray(omega, dtype=float)
        if not isinstance(self.plans, LoopPlanSet):
            return (self.mode_count(omega, warn_doubtful=warn_doubtful),
                    *self.determinant(omega))
        count, sign, logdet = self.plans.count_and_determinant(omega, warn_doubtful)
        if self.beams:
            beam_sign, beam_log = pole_factor(self.beams, omega)
            count = count + clamped_count(self.beams, omega)
            sign, logdet = sign * beam_sign, logdet + beam_log
        return count, sign, logdet

    def worst_transmissibility(self, omega: np.ndarray) -> np.ndarray:
        """Largest scaled subtree transmissibility |Y_Q| of the default-root sweep (nf,).

        Large values flag frequencies next to a clamped subtree resonance.
        """
        omega = np.asarray(omega, dtype=float)
        worst = np.zeros(len(omega))
        for plan in self.forest:
            part = response_sweep(plan, omega, [1], None, True,
                                  np.array([plan.root_position]))
            worst = np.maximum(worst, part.worst)
        return worst


def _mechanism_error(spec: ModelSpec, plan: Plan, position: int, pivot: np.ndarray
                     ) -> ModelError:
    """The error for a singular static pivot, describing the free motion."""
    message, path = describe_mechanism(spec, plan.names[position])
    return ModelError(message, path)
