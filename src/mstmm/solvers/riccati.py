"""MSTMM in Riccati (impedance) form: the stable default solver.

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

from ..elements import inverse_point_map, point_map, static_stiffness_is_singular
from ..errors import ModelError
from ..model.spec import ModelSpec
from ..topology import Tree, build_forest, with_joints_of
from ._kernels import condense, count_pivots

__all__ = ["DesignBatch", "RiccatiSolver"]

#: Subtree transmissibility above which a frequency is re-solved with another root.
_TRANSMISSIBILITY_LIMIT = 1e6
#: Relative size of a non-root pivot eigenvalue below which a mode count is re-taken
#: at a slightly shifted frequency (the count is unreliable at a clamped subtree frequency).
_COUNT_PIVOT_TOL = 1e-11
#: Working-memory budget of one frequency chunk, bytes.
_CHUNK_BYTES = 24 * 2**20


def _solve(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Batched solve that survives exactly singular members.

    Returns the solutions and a mask (over all but the last two axes) of the
    members that were singular; their solutions are NaN.
    """
    try:
        return np.linalg.solve(a, b), np.zeros(a.shape[:-2], dtype=bool)
    except np.linalg.LinAlgError:
        pass
    flat_a = a.reshape(-1, *a.shape[-2:])
    flat_b = b.reshape(-1, *b.shape[-2:])
    x = np.full(flat_b.shape, np.nan, dtype=np.result_type(a, b))
    singular = np.zeros(len(flat_a), dtype=bool)
    for k in range(len(flat_a)):  # rare path: only when a member is exactly singular
        try:
            x[k] = np.linalg.solve(flat_a[k], flat_b[k])
        except np.linalg.LinAlgError:
            singular[k] = True
    return x.reshape(b.shape), singular.reshape(a.shape[:-2])


def _affine(constant: np.ndarray, factor: np.ndarray, slope: np.ndarray, out: np.ndarray
            ) -> None:
    """``out[...] = constant + factor * slope`` without a full-size temporary.

    ``out`` may be a strided view (the real or imaginary part of a complex
    array); writing into it in place is about three times faster than
    assigning a broadcast expression to it.
    """
    np.multiply(factor, slope, out=out)
    out += constant


#: Frequency-independent arrays of a level; (nl, 6, 6) each, or (ndesign, nl, 6, 6) stacked.
_CONSTANTS = ("mass", "base_a", "base_c", "force_a", "force_c", "pivot_a", "pivot_c",
              "coupling_a", "coupling_c", "transfer_t")


class _Level:
    """Bodies of equal height in one oriented tree, with their stacked constants."""

    def __init__(self, positions, plan) -> None:
        self.positions = np.asarray(positions)
        steps = [plan.steps[p] for p in positions]
        self.index = np.array([s["index"] for s in steps])
        self.mass = np.array([s["mass"] for s in steps])
        self.base_a = np.array([s["base_a"] for s in steps])
        self.base_c = np.array([s["base_c"] for s in steps])
        self.force_a = np.array([s["force_a"] for s in steps])
        self.force_c = np.array([s["force_c"] for s in steps])
        self.tabulated_base = [(k, h, lb, l0) for k, s in enumerate(steps)
                               for h, lb, l0 in s["tabulated_base"]]
        self.is_root = steps[0]["parent"] is None
        if self.is_root:
            return
        self.pivot_a = np.array([s["pivot_a"] for s in steps])
        self.pivot_c = np.array([s["pivot_c"] for s in steps])
        self.coupling_a = np.array([s["coupling_a"] for s in steps])
        self.coupling_c = np.array([s["coupling_c"] for s in steps])
        self.transfer_t = np.array([s["transfer"].T for s in steps])
        self.tabulated = [(k, s["hinge"], s["to_point"], s["parent_to_point"])
                          for k, s in enumerate(steps) if s["hinge"].frequency_dependent]
        # Children grouped by parent, for one reduceat per level.
        parents = np.array([s["parent"] for s in steps])
        self.order = np.argsort(parents, kind="stable")
        sorted_parents = parents[self.order]
        self.starts = np.flatnonzero(np.r_[True, sorted_parents[1:] != sorted_parents[:-1]])
        self.parents = sorted_parents[self.starts]

    @classmethod
    def stacked(cls, levels: Sequence["_Level"]) -> "_Level":
        """One level of several design variants: their constants on a new leading axis."""
        out = object.__new__(cls)
        out.__dict__.update(levels[0].__dict__)
        for name in _CONSTANTS:
            if hasattr(levels[0], name):
                setattr(out, name, np.stack([getattr(level, name) for level in levels]))
        return out


class _Plan:
    """Frequency-independent data of one tree oriented from a given root."""

    def __init__(self, tree: Tree, spec: ModelSpec, body_index: dict[str, int],
                 length_scale: float) -> None:
        self.tree = tree
        self.nbodies = len(spec.bodies)
        order = list(tree.order)
        position = {name: i for i, name in enumerate(order)}
        self.names = order
        self.parent = np.array([position.get(tree.parent.get(n), -1) for n in order])
        height = np.zeros(len(order), dtype=int)
        for i, name in enumerate(order):  # children come first
            if self.parent[i] >= 0:
                height[self.parent[i]] = max(height[self.parent[i]], height[i] + 1)
        self.steps = [self._step(name, tree, spec, body_index, position) for name in order]
        self.levels = [_Level(np.flatnonzero(height == h), self) for h in range(height.max() + 1)]
        self.slot = np.zeros(len(order), dtype=int)
        self.level_of = np.zeros(len(order), dtype=int)
        for k, level in enumerate(self.levels):
            self.level_of[level.positions] = k
            self.slot[level.positions] = np.arange(len(level.positions))
        for level in self.levels[:-1]:
            # Where each parent's summed contributions go: (level, rows of the sums, slots).
            dest = self.level_of[level.parents]
            level.destinations = [(int(d), np.flatnonzero(dest == d),
                                   self.slot[level.parents[dest == d]]) for d in np.unique(dest)]
        scale = np.r_[np.ones(3), np.full(3, length_scale)]
        self.scale2 = (scale[:, None] / scale[None, :]) ** 2
        self.max_width = max(len(level.positions) for level in self.levels)

    @staticmethod
    def _step(name, tree, spec, body_index, position) -> dict:
        body = spec.bodies[name]
        step = {"index": body_index[name], "mass": body.mass_matrix,
                "base_a": np.zeros((6, 6), complex), "base_c": np.zeros((6, 6)),
                "force_a": np.zeros((6, 6), complex), "force_c": np.zeros((6, 6)),
                "tabulated_base": []}
        for hinge in tree.base_hinges[name]:
            lever, lever_base = point_map(hinge.reference - body.centroid), point_map(
                hinge.reference)
            if hinge.frequency_dependent:
                step["tabulated_base"].append((hinge, lever, lever_base))
                continue
            step["base_a"] += lever.T @ hinge.complex_stiffness @ lever
            step["base_c"] += lever.T @ hinge.damping @ lever
            step["force_a"] += lever.T @ hinge.complex_stiffness @ lever_base
            step["force_c"] += lever.T @ hinge.damping @ lever_base
        parent = tree.parent.get(name)
        step["parent"] = position[parent] if parent is not None else None
        if parent is None:
            return step
        hinge = tree.hinge[name]
        up = spec.bodies[parent]
        to_point = point_map(hinge.reference - body.centroid)
        parent_to_point = point_map(hinge.reference - up.centroid)
        step.update(
            hinge=hinge, to_point=to_point, parent_to_point=parent_to_point,
            pivot_a=to_point.T @ hinge.complex_stiffness @ to_point,
            pivot_c=to_point.T @ hinge.damping @ to_point,
            coupling_a=to_point.T @ hinge.complex_stiffness @ parent_to_point,
            coupling_c=to_point.T @ hinge.damping @ parent_to_point,
            transfer=inverse_point_map(hinge.reference - body.centroid) @ parent_to_point)
        return step

    @classmethod
    def stacked(cls, plans: Sequence["_Plan"]) -> "_Plan":
        """Plans of design variants with one topology, swept together (see ``members``)."""
        if any(getattr(level, "tabulated", ()) or level.tabulated_base for plan in plans
               for level in plan.levels):
            raise ValueError("design variants with tabulated joints are solved one by one")
        out = object.__new__(cls)
        out.__dict__.update(plans[0].__dict__)
        out.levels = [_Level.stacked(group) for group in zip(*(p.levels for p in plans))]
        return out

    def kept_positions(self, wanted: np.ndarray) -> np.ndarray:
        """Positions on the paths from the root to ``wanted`` (root excluded)."""
        keep = set()
        for p in wanted:
            while self.parent[p] >= 0 and p not in keep:
                keep.add(int(p))
                p = self.parent[p]
        return np.array(sorted(keep), dtype=int)

    def sweep(self, omega, columns, loads, damped, wanted, count=False, static_pivots=False,
              members=None):
        """One chunk: tip-to-root sweep, then back-substitution to ``wanted`` positions.

        For a stacked plan, ``members[k]`` is the design variant of ``omega[k]``.

        Returns (motion (nf, nwanted, 6, nrhs), worst transmissibility (nf,),
        position where it occurs (nf,), None, None).  With ``count`` the first
        item is (sign, log|det|) of D(Ω) and the last two are the mode count
        and the doubtful-count mask; with ``static_pivots`` it returns the
        list of (position, real pivot) instead.
        """
        nf = len(omega)
        w = (omega if damped else np.zeros_like(omega))[:, None, None, None]
        w2 = (omega**2)[:, None, None, None]
        nrhs = 0 if count else (len(columns) if loads is None else loads.shape[-1])
        keep = set(self.kept_positions(wanted).tolist()) if not count else set()
        pending_a: dict[int, np.ndarray] = {}
        pending_g: dict[int, np.ndarray] = {}
        gains: dict[int, np.ndarray] = {}
        worst = np.zeros(nf)
        worst_position = np.full(nf, -1)
        counts = np.zeros(nf, dtype=int) if count else None
        doubtful = np.zeros(nf, dtype=bool) if count else None
        logdet = np.zeros(nf) if count else None
        sign = np.ones(nf) if count else None
        root_motion = None
        collected = []
        real = (lambda m: m) if damped else np.real  # undamped: drop loss factors too
        pick = (lambda m: m) if members is None else (lambda m: m[members])
        # Undamped sweeps (mode counts, static checks) are real: half the memory traffic
        # and real arithmetic.
        dtype = complex if damped or np.iscomplexobj(loads) else float
        iw = 1j * omega if damped else np.zeros(nf, dtype)
        for k, level in enumerate(self.levels):
            nl = len(level.positions)
            # Assemble real and imaginary parts separately: fewer complex temporaries.
            a = np.empty((nf, nl, 6, 6), dtype)
            _affine(pick(level.base_a.real), -w2, pick(level.mass), a.real)
            if damped:
                _affine(pick(level.base_a.imag), w, pick(level.base_c), a.imag)
            elif dtype is complex:
                a.imag = 0.0
            if k in pending_a:
                a = a + pending_a.pop(k)
            g = np.zeros((nf, nl, 6, nrhs), dtype)
            if k in pending_g:
                g = g + pending_g.pop(k)
            if nrhs and loads is None:
                g = g + real(pick(level.force_a[..., columns]))
                if damped:
                    g = g + 1j * w * pick(level.force_c[..., columns])
            elif nrhs:
                g = g + loads[:, level.index]
            for slot, hinge, lever, lever_base in level.tabulated_base:
                z = real(hinge.impedance(omega))
                a[:, slot] += lever.T @ z @ lever
                if nrhs and loads is None:
                    g[:, slot] += (lever.T @ z @ lever_base)[..., columns]
            if level.is_root:
                if static_pivots:
                    return collected + [(len(self.names) - 1, a[:, 0].real)]
                if count:
                    self._count(a, counts, doubtful, sign, logdet, root=True)
                else:
                    root_motion, _ = _solve(a[:, 0], g[:, 0])
                break
            hinges = self._hinge_constants(level, omega, real, dtype, members)
            kept_here = np.flatnonzero(np.isin(level.positions, list(keep))) if keep else ()
            # The forcing columns' solution is only needed on the paths to the responses.
            y, added_a, added_g, measure, pivot = condense(
                a, np.ascontiguousarray(g), iw, *hinges, self.scale2, len(kept_here) > 0,
                count or static_pivots)
            if count:
                self._count(pivot, counts, doubtful, sign, logdet, root=False)
            if static_pivots:
                collected += [(p, pivot[:, slot].real) for slot, p in enumerate(level.positions)]
            if not count:  # counts judge their pivots directly (see _count)
                best = np.argmax(measure, axis=1)
                measure = measure[np.arange(nf), best]
                larger = measure > worst
                worst[larger] = measure[larger]
                worst_position[larger] = level.positions[best[larger]]
            if len(level.starts) == 1:  # one parent (a chain, or a star like the LGSIMU)
                sums_a = added_a.sum(axis=1, keepdims=True)
                sums_g = added_g.sum(axis=1, keepdims=True)
            else:
                sums_a = np.add.reduceat(added_a[:, level.order], level.starts, axis=1)
                sums_g = np.add.reduceat(added_g[:, level.order], level.starts, axis=1)
            for dest, rows, slots in level.destinations:
                if dest not in pending_a:
                    width = len(self.levels[dest].positions)
                    pending_a[dest] = np.zeros((nf, width, 6, 6), dtype)
                    pending_g[dest] = np.zeros((nf, width, 6, nrhs), dtype)
                pending_a[dest][:, slots] += sums_a[:, rows]
                pending_g[dest][:, slots] += sums_g[:, rows]
            for slot in kept_here:
                gains[int(level.positions[slot])] = y[:, slot]
        if count:
            return (sign, logdet), worst, worst_position, counts, doubtful
        motion = {len(self.names) - 1: root_motion}
        for position in sorted(keep, reverse=True):  # parents come after children in order
            y = gains[position]
            motion[position] = y[..., 6:] + y[..., :6] @ motion[self.parent[position]]
        out = np.stack([motion[p] for p in wanted], axis=1)
        return out, worst, worst_position, None, None

    @staticmethod
    def _hinge_constants(level, omega, real, dtype, members) -> tuple:
        """The hinge arguments of `condense` for one level, with their row index."""
        def contiguous(m, kind=float):
            return np.ascontiguousarray(m if members is not None else m[None], kind)
        out = [contiguous(real(level.pivot_a), dtype), contiguous(level.pivot_c),
               contiguous(real(level.coupling_a), dtype), contiguous(level.coupling_c),
               contiguous(level.transfer_t)]
        rows = np.zeros(len(omega), np.int64) if members is None else np.asarray(members,
                                                                                np.int64)
        if level.tabulated:  # one row per frequency (design batches never have these)
            out = [np.repeat(m, len(omega), axis=0) for m in out]
            for slot, hinge, to_point, parent_to_point in level.tabulated:
                z = real(hinge.impedance(omega))
                out[0][:, slot] = to_point.T @ z @ to_point
                out[2][:, slot] = to_point.T @ z @ parent_to_point
                out[1][:, slot] = out[3][:, slot] = 0.0
            rows = np.arange(len(omega), dtype=np.int64)
        return (*out, rows)

    @staticmethod
    def _count(pivot, counts, doubtful, sign, logdet, root):
        # det D(Ω) is the product of the pivot determinants (a polynomial in Ω²); the root's
        # singularity is a mode, a non-root pivot's makes the count doubtful.
        count_pivots(np.ascontiguousarray(pivot.real), not root, _COUNT_PIVOT_TOL, counts,
                     doubtful, sign, logdet)


class RiccatiSolver:
    """Stable MSTMM solver for every tree of a model.

    Parameters
    ----------
    spec : ModelSpec
    root : str, optional
        Root body for full-model solves (default: the centre of each tree).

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
        self.forest = tuple(self._plan(t) for t in trees)
        self._plans: dict[str, _Plan] = {}
        for plan in self.forest:
            self._plans[plan.tree.root] = plan
        for plan in self.forest:
            self._check_statically_restrained(plan)

    def variant(self, spec: ModelSpec) -> "RiccatiSolver":
        """A solver for a design variant of this model (same topology, other values),
        reusing this one's tree orientation instead of searching the joint graph again."""
        return RiccatiSolver(spec, self.root,
                             tuple(with_joints_of(plan.tree, spec) for plan in self.forest))

    def _check_statically_restrained(self, plan: _Plan) -> None:
        """Every pivot of the static (Ω = 0) elimination must be positive definite, which is
        the case exactly when the global stiffness K is (Sylvester).  A singular pivot names
        the subtree left free to move by the joints that hold it."""
        pivots = plan.sweep(np.zeros(1), [], None, False, np.array([], int),
                            static_pivots=True)
        for position, pivot in pivots:
            if not static_stiffness_is_singular(pivot[0]):
                continue
            tree = plan.tree
            body = plan.names[position]
            subtree, stack = [], [body]
            while stack:
                b = stack.pop()
                subtree.append(b)
                stack.extend(tree.children[b])
            names = [j.name for j in self.spec.joints
                     if (set(j.connects) & set(subtree)) and not set(j.connects) <= set(subtree)]
            raise ModelError(
                f"the static stiffness of joints {', '.join(names)} is singular: it leaves "
                f"{', '.join(sorted(subtree))} free to move (a zero-frequency mechanism: e.g. "
                "mounts on one line, or 3-value springs, with no rotational stiffness); add "
                "non-collinear mounts or rotational stiffness",
                f"joints.{names[0]}" if len(names) == 1 else "joints")

    def _plan(self, tree: Tree) -> _Plan:
        return _Plan(tree, self.spec, self.body_index, self.length_scale)

    def _rooted_at(self, body: str) -> _Plan:
        if body not in self._plans:
            tree = next(t for t in build_forest(self.spec, root=body) if body in t.order)
            self._plans[body] = self._plan(tree)
        return self._plans[body]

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
            For a :class:`DesignBatch`, the design variant of each frequency.

        Returns
        -------
        ndarray, shape (nf, nbodies, 6, ncolumns)
            ``[f, b, i, j]``: DOF i of body b per unit motion of base DOF ``columns[j]``.
        """
        return self._solve(np.asarray(omega, dtype=float), bodies, list(columns), None, damped,
                           reroot=True, members=members)

    def load_response(self, omega: np.ndarray, loads: np.ndarray, damped: bool = True,
                      reroot: bool = True) -> np.ndarray:
        """Centroid motion of every body under wrenches applied at the centroids, base fixed.

        ``loads`` has shape (nf, nbodies, 6, nrhs); the result has the same
        shape.  ``reroot=False`` skips the clamped-resonance check, for
        inverse iteration, which solves next to a singularity on purpose.
        """
        return self._solve(np.asarray(omega, dtype=float), None, [],
                           np.asarray(loads, complex), damped, reroot)

    def _solve(self, omega, bodies, columns, loads, damped, reroot, members=None):
        names = list(self.spec.bodies) if bodies is None else list(bodies)
        nrhs = len(columns) if loads is None else loads.shape[-1]
        out = np.zeros((len(omega), len(names), 6, nrhs), complex)
        for plan in self.forest:
            rows = [i for i, n in enumerate(names) if n in plan.tree.parent
                    or n == plan.tree.root]
            if not rows:
                continue  # an independent tree with nothing asked of it
            if bodies is not None:
                plan = self._rooted_at(names[rows[0]])
            wanted = [names[i] for i in rows]
            out[:, rows] = self._solve_tree(plan, omega, wanted, columns, loads, damped,
                                            3 if reroot else None, members)
        return out

    def _solve_tree(self, plan, omega, wanted, columns, loads, damped, attempts, members=None):
        """Solve one tree; ``attempts`` re-rootings are left (None: do not check)."""
        position = {n: i for i, n in enumerate(plan.names)}
        wanted_positions = np.array([position[n] for n in wanted])
        nrhs = len(columns) if loads is None else loads.shape[-1]
        chunk = self._chunk_size(plan, len(plan.kept_positions(wanted_positions)) + 1, nrhs)
        out = np.zeros((len(omega), len(wanted), 6, nrhs), complex)
        worst = np.zeros(len(omega))
        worst_position = np.zeros(len(omega), dtype=int)
        for start in range(0, len(omega), chunk):
            s = slice(start, start + chunk)
            motion, worst[s], worst_position[s], _, _ = plan.sweep(
                omega[s], columns, None if loads is None else loads[s], damped, wanted_positions,
                members=_part(members, s))
            out[s] = motion
        bad = np.flatnonzero(worst > _TRANSMISSIBILITY_LIMIT)
        if bad.size == 0 or attempts is None:
            return out
        if attempts == 0:
            warnings.warn(
                "MSTMM: a subtree is within a relative "
                f"{1 / worst[bad].min():.1e} of a clamped resonance at "
                f"{_hz_list(omega[bad])} Hz and no other root avoids it; results there may "
                "lose digits. Add a little damping or shift the frequencies.",
                RuntimeWarning, stacklevel=5)
            return out
        for offending in np.unique(worst_position[bad]):
            sel = bad[worst_position[bad] == offending]
            other = self._rooted_at(plan.names[offending])
            out[sel] = self._solve_tree(other, omega[sel], wanted, columns,
                                        None if loads is None else loads[sel], damped,
                                        attempts - 1, _part(members, sel))
        return out

    @staticmethod
    def _chunk_size(plan, nkept, nrhs) -> int:
        """Frequencies per chunk: about ten level-wide temporaries plus the kept gains.

        A level thousands of bodies wide is batched over its bodies alone: a
        16-frequency floor made the 5000-body tree's chunks 30 MB per array and
        its time per body 1.2x that of the 1000-body tree (measured).
        """
        per_frequency = 16 * 6 * (6 + max(nrhs, 1)) * (10 * plan.max_width + 2 * nkept)
        return int(max(1, _CHUNK_BYTES // per_frequency))

    # -- mode counting -------------------------------------------------------

    def determinant(self, omega: np.ndarray, members: np.ndarray | None = None
                    ) -> tuple[np.ndarray, np.ndarray]:
        """Sign and log|det| of the undamped dynamic stiffness D(Ω), base fixed.

        det D is the product of the Riccati pivots' determinants; it changes
        sign only at natural frequencies of odd multiplicity.
        """
        omega = np.asarray(omega, dtype=float)
        sign, logdet = np.ones(len(omega)), np.zeros(len(omega))
        for plan in self.forest:
            chunk = self._chunk_size(plan, 0, 1)
            for start in range(0, len(omega), chunk):
                s = slice(start, start + chunk)
                (tree_sign, tree_log), *_ = plan.sweep(omega[s], [], None, False,
                                                      np.array([], int), count=True,
                                                      members=_part(members, s))
                sign[s] *= tree_sign
                logdet[s] += tree_log
        return sign, logdet

    def mode_count(self, omega: np.ndarray, members: np.ndarray | None = None) -> np.ndarray:
        """Number of undamped natural frequencies below each ``omega`` (base fixed).

        Counts the negative eigenvalues of the 6x6 pivots of the undamped
        sweep (Sylvester's law of inertia).  Frequencies where a non-root
        pivot is nearly singular are counted at a frequency shifted by a few
        1e-14 relative, where the count is reliable.  Tabulated joints enter
        with their real stiffness at each trial frequency.
        """
        omega = np.asarray(omega, dtype=float)
        count = np.zeros(len(omega), dtype=int)
        shifts = (0.0, 3e-14, -5e-14, 8e-14)
        for plan in self.forest:
            chunk = self._chunk_size(plan, 0, 1)
            pending = np.arange(len(omega))
            for attempt, shift in enumerate(shifts):
                trial = omega[pending] * (1 + shift)
                trial_members = _part(members, pending)
                tree_count = np.zeros(len(trial), dtype=int)
                doubtful = np.zeros(len(trial), dtype=bool)
                for start in range(0, len(trial), chunk):
                    s = slice(start, start + chunk)
                    *_, tree_count[s], doubtful[s] = plan.sweep(
                        trial[s], [], None, False, np.array([], int), count=True,
                        members=_part(trial_members, s))
                if attempt == len(shifts) - 1:
                    doubtful[:] = False  # accept the last try rather than loop forever
                count[pending[~doubtful]] += tree_count[~doubtful]
                pending = pending[doubtful]
                if pending.size == 0:
                    break
        return count

    def worst_transmissibility(self, omega: np.ndarray) -> np.ndarray:
        """Largest scaled subtree transmissibility |Y_Q| of the default-root sweep (nf,).

        Large values flag frequencies next to a clamped subtree resonance.
        """
        omega = np.asarray(omega, dtype=float)
        worst = np.zeros(len(omega))
        for plan in self.forest:
            _, w, *_ = plan.sweep(omega, [1], None, True, np.array([len(plan.names) - 1]))
            worst = np.maximum(worst, w)
        return worst


class DesignBatch(RiccatiSolver):
    """Design variants of one model, solved together with a leading design axis.

    Variants share the topology (bodies, joints, what connects to what) and
    differ in masses, inertias, positions and joint coefficients.  Every
    sweep then runs over (variant, frequency) pairs at once, so a batch costs
    about as much as one solve at ``len(solvers) * nf`` frequencies, not a
    Python loop over variants.

    Parameters
    ----------
    solvers : sequence of RiccatiSolver
        One per variant (each already checked for static restraint).

    Raises
    ------
    ValueError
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
                raise ValueError("design variants must share one topology")
        self.spec, self.root = first.spec, first.root
        self.body_index = first.body_index
        self.length_scale = first.length_scale
        self.solvers = tuple(solvers)
        self.forest = tuple(_Plan.stacked(group) for group in zip(*(s.forest for s in solvers)))
        self._plans = {plan.tree.root: plan for plan in self.forest}

    def __len__(self) -> int:
        return len(self.solvers)

    def _rooted_at(self, body: str) -> _Plan:
        if body not in self._plans:
            self._plans[body] = _Plan.stacked([s._rooted_at(body) for s in self.solvers])
        return self._plans[body]

    def design_response(self, omega: np.ndarray, bodies: Sequence[str] | None = None,
                        columns: Sequence[int] = tuple(range(6)), damped: bool = True
                        ) -> np.ndarray:
        """:meth:`base_response` of every variant at the same frequencies.

        Returns
        -------
        ndarray, shape (ndesign, nf, nbodies, 6, ncolumns)
        """
        omega = np.asarray(omega, dtype=float)
        members = np.repeat(np.arange(len(self)), len(omega))
        out = self.base_response(np.tile(omega, len(self)), damped, bodies, columns, members)
        return out.reshape(len(self), len(omega), *out.shape[1:])


def _part(members: np.ndarray | None, index) -> np.ndarray | None:
    return None if members is None else members[index]


def _hz_list(omega: np.ndarray, limit: int = 5) -> str:
    hz = omega / (2 * np.pi)
    text = ", ".join(f"{f:.6g}" for f in hz[:limit])
    return text + (f" and {len(hz) - limit} more" if len(hz) > limit else "")
