"""MSTMM in Riccati (impedance) form: the stable default solver.

The package: `plan` (frequency-independent data of an oriented tree),
`sweep` (the elimination in its three forms), `solver` (this module:
chunking, re-rooting, counting), `design_batch` (variants swept together).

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

import warnings
from typing import Sequence

import numpy as np

from ...elements import static_stiffness_is_singular
from ...errors import ModelError
from ...model.spec import ModelSpec
from ...topology import Tree, build_forest, reroot, with_joints_of
from ..mechanism import describe_mechanism
from .plan import Plan
from .sweep import count_sweep, response_sweep, static_pivots

__all__ = ["PlanSet", "RiccatiSolver"]

#: Subtree transmissibility above which a frequency is re-solved with another root.
_TRANSMISSIBILITY_LIMIT = 1e6
#: Working-memory budget of one frequency chunk, bytes.
_CHUNK_BYTES = 24 * 2**20
#: Memory budget of the gains kept on the paths to the wanted bodies, bytes.
_KEPT_BYTES = 512 * 2**20
#: Relative frequency shifts at which a doubtful mode count is re-taken.
_COUNT_SHIFTS = (0.0, 3e-14, -5e-14, 8e-14)


class PlanSet:
    """The oriented trees of one model (or of a stacked design batch) and their sweeps.

    ``rooted_at(body)`` gives the plan of the tree holding ``body`` with the
    root on it (built on demand and kept).  `RiccatiSolver` and
    `DesignBatch` both delegate their sweeps to one of these.
    """

    def __init__(self, body_names: Sequence[str], forest: Sequence[Plan], rooted_at) -> None:
        self.body_names = list(body_names)
        self.forest = tuple(forest)
        self._rooted_at = rooted_at
        self._plans = {plan.tree.root: plan for plan in self.forest}

    def rooted_at(self, body: str) -> Plan:
        if body not in self._plans:
            self._plans[body] = self._rooted_at(body)
        return self._plans[body]

    def solve(self, omega, bodies, columns, loads, damped, reroot, members=None):
        names = self.body_names if bodies is None else list(bodies)
        nrhs = len(columns) if loads is None else loads.shape[-1]
        out = np.zeros((len(omega), len(names), 6, nrhs), complex)
        for plan in self.forest:
            rows = [i for i, n in enumerate(names) if n in plan.tree.parent
                    or n == plan.tree.root]
            if not rows:
                continue  # an independent tree with nothing asked of it
            if bodies is not None:
                plan = self.rooted_at(names[rows[0]])
            wanted = [names[i] for i in rows]
            out[:, rows] = self._solve_tree(plan, omega, wanted, columns, loads, damped,
                                            3 if reroot else None, members)
        return out

    def _solve_tree(self, plan, omega, wanted, columns, loads, damped, attempts, members=None):
        """Solve one tree; ``attempts`` re-rootings are left (None: do not check)."""
        position = {n: i for i, n in enumerate(plan.names)}
        wanted_positions = np.array([position[n] for n in wanted])
        nrhs = len(columns) if loads is None else loads.shape[-1]
        # The level-wide temporaries set the chunk (_CHUNK_BYTES); the gains kept on the
        # paths to ``wanted`` are written once per level, so they may take up to
        # _KEPT_BYTES: on a long path (a re-rooted chain: the response 10^4 hinges from
        # the root) a chunk of one frequency made each re-solved frequency its own
        # O(N)-level sweep.
        nkept = len(plan.kept_positions(wanted_positions)) + 1
        chunk = min(_chunk_size(plan, 0, nrhs),
                    max(1, _KEPT_BYTES // (16 * 6 * (6 + max(nrhs, 1)) * 2 * nkept)))
        out = np.zeros((len(omega), len(wanted), 6, nrhs), complex)
        worst = np.zeros(len(omega))
        worst_position = np.zeros(len(omega), dtype=int)
        singular = np.zeros(len(omega), dtype=bool)
        for start in range(0, len(omega), chunk):
            s = slice(start, start + chunk)
            part = response_sweep(plan, omega[s], columns, None if loads is None else loads[s],
                                  damped, wanted_positions, _part(members, s))
            out[s], worst[s], worst_position[s] = part.motion, part.worst, part.worst_position
            singular[s] = part.singular_root
        if singular.any() and attempts is not None:
            warnings.warn(
                f"MSTMM: the dynamic stiffness is exactly singular at {_hz_list(omega[singular])}"
                " Hz (an undamped natural frequency); the response there is NaN. Add damping "
                "or move the frequencies off the resonance.", RuntimeWarning, stacklevel=2)
        bad = np.flatnonzero(worst > _TRANSMISSIBILITY_LIMIT)
        if bad.size == 0 or attempts is None:
            return out
        if attempts == 0:
            warnings.warn(
                "MSTMM: a subtree is within a relative "
                f"{1 / worst[bad].min():.1e} of a clamped resonance at "
                f"{_hz_list(omega[bad])} Hz and no other root avoids it; results there may "
                "lose digits. Add a little damping or shift the frequencies.",
                RuntimeWarning, stacklevel=2)
            return out
        for root, offenders in _reroot_groups(plan, worst_position[bad]):
            sel = bad[np.isin(worst_position[bad], offenders)]
            other = self.rooted_at(plan.names[root])
            out[sel] = self._solve_tree(other, omega[sel], wanted, columns,
                                        None if loads is None else loads[sel], damped,
                                        attempts - 1, _part(members, sel))
        return out

    def determinant(self, omega, members=None):
        sign, logdet = np.ones(len(omega)), np.zeros(len(omega))
        for plan in self.forest:
            chunk = _chunk_size(plan, 0, 1)
            for start in range(0, len(omega), chunk):
                s = slice(start, start + chunk)
                part = count_sweep(plan, omega[s], _part(members, s))
                sign[s] *= part.sign
                logdet[s] += part.logdet
        return sign, logdet

    def mode_count(self, omega, members=None, warn_doubtful=True):
        count = np.zeros(len(omega), dtype=int)
        for plan in self.forest:
            chunk = _chunk_size(plan, 0, 1)
            pending = np.arange(len(omega))
            for attempt, shift in enumerate(_COUNT_SHIFTS):
                trial = omega[pending] * (1 + shift)
                trial_members = _part(members, pending)
                tree_count = np.zeros(len(trial), dtype=int)
                doubtful = np.zeros(len(trial), dtype=bool)
                for start in range(0, len(trial), chunk):
                    s = slice(start, start + chunk)
                    part = count_sweep(plan, trial[s], _part(trial_members, s))
                    tree_count[s], doubtful[s] = part.counts, part.doubtful
                if attempt == len(_COUNT_SHIFTS) - 1 and doubtful.any() and warn_doubtful:
                    warnings.warn(
                        "MSTMM: the mode count at "
                        f"{_hz_list(omega[pending[doubtful]])} Hz stays doubtful after "
                        f"{len(_COUNT_SHIFTS) - 1} shifted retries (a clamped subtree "
                        "frequency coincides with it); it is taken as computed.",
                        RuntimeWarning, stacklevel=2)
                if attempt == len(_COUNT_SHIFTS) - 1:
                    doubtful[:] = False
                count[pending[~doubtful]] += tree_count[~doubtful]
                pending = pending[doubtful]
                if pending.size == 0:
                    break
        return count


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
                 forest: Sequence[Tree] | None = None) -> None:
        self.spec = spec
        self.root = root
        self.body_index = {name: i for i, name in enumerate(spec.bodies)}
        points = [b.centroid for b in spec.bodies.values()]
        points += [j.reference for j in spec.joints]
        spread = float(np.max(np.linalg.norm(np.array(points) - np.mean(points, axis=0), axis=1)))
        self.length_scale = spread if spread > 0 else 1.0
        trees = build_forest(spec, root) if forest is None else forest
        self.plans = PlanSet(spec.bodies, [self._plan(t) for t in trees], self._plan_rooted_at)
        for plan in self.plans.forest:
            self._check_statically_restrained(plan)

    @property
    def forest(self) -> tuple[Plan, ...]:
        return self.plans.forest

    def variant(self, spec: ModelSpec) -> "RiccatiSolver":
        """A solver for a design variant of this model (same topology, other values),
        reusing this one's tree orientation instead of searching the joint graph again."""
        return RiccatiSolver(spec, self.root,
                             tuple(with_joints_of(plan.tree, spec) for plan in self.forest))

    def _plan(self, tree: Tree) -> Plan:
        return Plan.build(tree, self.spec, self.body_index, self.length_scale)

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
        sign only at natural frequencies of odd multiplicity.
        """
        return self.plans.determinant(np.asarray(omega, dtype=float))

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
        return self.plans.mode_count(np.asarray(omega, dtype=float), None, warn_doubtful)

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


def _reroot_groups(plan: Plan, offending: np.ndarray) -> list[tuple[int, list[int]]]:
    """New roots for the frequencies whose worst subtree hangs below ``offending``.

    Rooting the tree at a body R reverses exactly the hinges on the path from
    the old root to R, so every offending body on that path gets the other
    side of its hinge as its subtree.  One new root, the deepest offender not
    yet served, therefore serves all offenders above it: a chain needs one
    re-rooted plan, whatever the number of offending frequencies, instead of
    one plan (an O(N) build) per offender.
    """
    depth = np.zeros(len(plan.parent), dtype=int)
    for i in range(len(plan.parent) - 2, -1, -1):  # parents come after their children
        depth[i] = depth[plan.parent[i]] + 1
    remaining = {int(p) for p in np.unique(offending)}
    groups = []
    for root in sorted(remaining, key=lambda p: (-depth[p], p)):
        if root not in remaining:
            continue
        served, p = [], root
        while p >= 0:
            if p in remaining:
                served.append(p)
                remaining.discard(p)
            p = int(plan.parent[p])
        groups.append((root, served))
    return groups


def _chunk_size(plan: Plan, nkept: int, nrhs: int) -> int:
    """Frequencies per chunk: about ten level-wide temporaries plus the kept gains.

    A level thousands of bodies wide is batched over its bodies alone: a
    16-frequency floor made the 5000-body tree's chunks 30 MB per array and
    its time per body 1.2x that of the 1000-body tree (measured).
    """
    per_frequency = 16 * 6 * (6 + max(nrhs, 1)) * (10 * plan.max_width + 2 * nkept)
    return int(max(1, _CHUNK_BYTES // per_frequency))


def _part(members: np.ndarray | None, index) -> np.ndarray | None:
    return None if members is None else members[index]


def _hz_list(omega: np.ndarray, limit: int = 5) -> str:
    hz = omega / (2 * np.pi)
    text = ", ".join(f"{f:.6g}" for f in hz[:limit])
    return text + (f" and {len(hz) - limit} more" if len(hz) > limit else "")
