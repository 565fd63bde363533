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

The hinge at P has impedance Ẑ = K + iΩC; with L_c = point_map(P − C_c),
L_p = point_map(P − C_p) and u_p = L_p x_p its wrench on c is
L_cᵀ Ẑ (u_p − L_c x_c).  So, with the pivot Π_c = A_c + L_cᵀ Ẑ L_c and
[Y_K, Y_g] = Π_c⁻¹ [L_cᵀ Ẑ, g_c]::

    x_c = Y_g + Y_K u_p                        (back-substitution)
    wrench on p at P = −Z_S u_p + Y_Kᵀ g_c
    Z_S = L_c⁻ᵀ A_c Y_K  ( = Z_B (Z_B + Ẑ)⁻¹ Ẑ, Z_B = L_c⁻ᵀ A_c L_c⁻¹ )

The form Ẑ − Ẑ L_c Y_K is never used: it cancels catastrophically at low
frequency.  Children add into the parent's A and g; base joints add their
impedance and the base-motion forcing.  The pivots are exactly the 6x6
pivot blocks of a tree-ordered block elimination of the Newton–Euler
dynamic stiffness, so for an undamped system their negative eigenvalues
count the natural frequencies below Ω (Sylvester, Wittrick–Williams).

A clamped subtree resonance makes Π_c nearly singular while the system is
regular; the error then grows like 1e-16 × the subtree's transmissibility.
Such frequencies are detected and re-solved with the tree rooted at the
offending body, where that subtree no longer exists.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from ..elements import IsolatorGroup, inverse_point_map, point_map
from ..model.spec import BASE, ModelSpec
from ..topology import Tree, build_forest

__all__ = ["RiccatiSolver"]

#: Subtree transmissibility above which a frequency is re-solved with another root.
_TRANSMISSIBILITY_LIMIT = 1e6
#: Relative size of a non-root pivot eigenvalue below which a mode count is re-taken
#: at a slightly shifted frequency (the count is unreliable exactly at a clamped
#: subtree frequency).
_COUNT_PIVOT_TOL = 1e-11


@dataclass(frozen=True)
class _Step:
    """Frequency-independent data of one body in one oriented tree."""

    index: int                  # position of the body in ModelSpec.bodies
    mass: np.ndarray            # 6x6 at the centroid
    base: tuple                 # (hinge, L_body, L_base) per base joint
    parent: int | None          # position of the parent step, None for the root
    hinge: IsolatorGroup | None
    to_point: np.ndarray | None     # L_c: centroid motion -> motion at the hinge point
    from_point_t: np.ndarray | None  # L_c^-T
    parent_to_point: np.ndarray | None  # L_p


class _PreparedTree:
    def __init__(self, tree: Tree, spec: ModelSpec, body_index: dict[str, int],
                 length_scale: float) -> None:
        self.tree = tree
        self.nbodies = len(spec.bodies)
        position = {name: i for i, name in enumerate(tree.order)}
        steps = []
        for name in tree.order:
            body = spec.bodies[name]
            base = tuple((h, point_map(h.reference - body.centroid), point_map(h.reference))
                         for h in tree.base_hinges[name])
            if name == tree.root:
                steps.append(_Step(body_index[name], body.mass_matrix, base, None, None,
                                   None, None, None))
                continue
            hinge = tree.hinge[name]
            up = spec.bodies[tree.parent[name]]
            steps.append(_Step(
                body_index[name], body.mass_matrix, base, position[tree.parent[name]], hinge,
                point_map(hinge.reference - body.centroid),
                inverse_point_map(hinge.reference - body.centroid).T,
                point_map(hinge.reference - up.centroid)))
        self.steps = steps
        # Makes the hinge transmissibility dimensionless: rotations times a model length.
        scale = np.r_[np.ones(3), np.full(3, length_scale)]
        self._scale = scale[:, None] / scale[None, :]

    def sweep(self, omega, loads, damped, want_pivots=False):
        """One tip-to-root sweep and root-to-tip back-substitution.

        Returns centroid motions (nf, nsteps, 6, nrhs), the worst hinge
        transmissibility (nf,), the step where it occurs (nf,), and the pivots
        if asked.
        """
        nf = len(omega)
        w = omega if damped else np.zeros_like(omega)
        w2 = (omega**2)[:, None, None]
        nrhs = 6 if loads is None else loads.shape[-1]
        n = len(self.steps)
        impedance = [np.zeros((nf, 6, 6), complex) for _ in range(n)]
        forcing = [np.zeros((nf, 6, nrhs), complex) for _ in range(n)]
        gains, offsets, pivots = [None] * n, [None] * n, [None] * n
        worst = np.zeros(nf)
        worst_step = np.full(nf, -1)
        for i, step in enumerate(self.steps):
            a = impedance[i] - w2 * step.mass
            g = forcing[i]
            for hinge, lever, lever_base in step.base:
                z = hinge.impedance(w)
                a = a + lever.T @ z @ lever
                if loads is None:
                    g = g + lever.T @ z @ lever_base
            if loads is not None:
                g = g + loads[:, step.index]
            if step.parent is None:
                pivots[i] = a
                offsets[i], _ = _solve(a, g)
                continue
            z = step.hinge.impedance(w)
            coupling = step.to_point.T @ z
            pivot = a + coupling @ step.to_point
            pivots[i] = pivot
            y, singular = _solve(pivot, np.concatenate([coupling, g], axis=-1))
            y_k, y_g = y[..., :6], y[..., 6:]
            gains[i], offsets[i] = y_k, y_g
            transmit = np.abs(step.to_point @ y_k) * self._scale
            measure = np.where(singular, np.inf, transmit.max(axis=(1, 2)))
            larger = measure > worst
            worst[larger] = measure[larger]
            worst_step[larger] = i
            seen = step.from_point_t @ a @ y_k
            lp = step.parent_to_point
            impedance[step.parent] = impedance[step.parent] + lp.T @ seen @ lp
            forcing[step.parent] = forcing[step.parent] + lp.T @ (np.swapaxes(y_k, 1, 2) @ g)
        motion = np.zeros((nf, n, 6, nrhs), complex)
        for i in range(n - 1, -1, -1):
            step = self.steps[i]
            if step.parent is None:
                motion[:, i] = offsets[i]
            else:
                motion[:, i] = offsets[i] + gains[i] @ (step.parent_to_point
                                                        @ motion[:, step.parent])
        return motion, worst, worst_step, (pivots if want_pivots else None)


def _solve(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Batched solve that survives exactly singular members.

    Returns the solutions and a mask of the members that were singular
    (their solutions are NaN), so that callers re-solve those frequencies.
    """
    try:
        return np.linalg.solve(a, b), np.zeros(len(a), dtype=bool)
    except np.linalg.LinAlgError:
        pass
    x = np.full(b.shape, np.nan, dtype=np.result_type(a, b))
    singular = np.zeros(len(a), dtype=bool)
    for k in range(len(a)):  # rare path: only when a member is exactly singular
        try:
            x[k] = np.linalg.solve(a[k], b[k])
        except np.linalg.LinAlgError:
            singular[k] = True
    return x, singular


class RiccatiSolver:
    """Stable MSTMM solver for every tree of a model.

    Parameters
    ----------
    spec : ModelSpec
    root : str, optional
        Root body (default: the centre of each tree).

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

    def __init__(self, spec: ModelSpec, root: str | None = None) -> None:
        self.spec = spec
        self.body_index = {name: i for i, name in enumerate(spec.bodies)}
        points = [b.centroid for b in spec.bodies.values()]
        points += [j.reference for j in spec.joints]
        spread = float(np.max(np.linalg.norm(np.array(points) - np.mean(points, axis=0), axis=1)))
        self.length_scale = spread if spread > 0 else 1.0
        self.forest = tuple(self._prepare(t) for t in build_forest(spec, root))
        self._rerooted: dict[str, _PreparedTree] = {}

    def _prepare(self, tree: Tree) -> _PreparedTree:
        return _PreparedTree(tree, self.spec, self.body_index, self.length_scale)

    def _rooted_at(self, body: str) -> _PreparedTree:
        if body not in self._rerooted:
            tree = next(t for t in build_forest(self.spec, root=body) if body in t.order)
            self._rerooted[body] = self._prepare(tree)
        return self._rerooted[body]

    # -- responses -----------------------------------------------------------

    def base_response(self, omega: np.ndarray, damped: bool = True) -> np.ndarray:
        """Centroid motion of every body per unit base motion.

        Parameters
        ----------
        omega : ndarray, shape (nf,)
            Angular frequencies, rad/s.
        damped : bool
            Include the joints' damping.

        Returns
        -------
        ndarray, shape (nf, nbodies, 6, 6)
            ``[f, b, i, j]``: DOF i of body b (at its centroid) per unit
            motion of base DOF j (at the global origin).
        """
        return self._solve(np.asarray(omega, dtype=float), None, damped)

    def load_response(self, omega: np.ndarray, loads: np.ndarray, damped: bool = True,
                      reroot: bool = True) -> np.ndarray:
        """Centroid motion of every body under wrenches applied at the centroids, base fixed.

        ``loads`` has shape (nf, nbodies, 6, nrhs); the result has the same
        shape.  ``reroot=False`` skips the clamped-resonance check, for
        inverse iteration, which solves next to a singularity on purpose.
        """
        return self._solve(np.asarray(omega, dtype=float), np.asarray(loads, complex), damped,
                           3 if reroot else 0)

    def _solve(self, omega, loads, damped, attempts=3):
        nrhs = 6 if loads is None else loads.shape[-1]
        out = np.zeros((len(omega), len(self.spec.bodies), 6, nrhs), complex)
        for prepared in self.forest:
            self._solve_tree(prepared, omega, loads, damped, out, attempts, warn=attempts > 0)
        return out

    def _solve_tree(self, prepared, omega, loads, damped, out, attempts, warn=True):
        motion, worst, worst_step, _ = prepared.sweep(omega, loads, damped)
        index = [s.index for s in prepared.steps]
        out[:, index] = motion
        bad = np.flatnonzero(worst > _TRANSMISSIBILITY_LIMIT)
        if bad.size == 0 or not warn:
            return
        if attempts == 0:
            warnings.warn(
                "MSTMM: a subtree is within a relative "
                f"{1 / worst[bad].min():.1e} of a clamped resonance at "
                f"{_hz_list(omega[bad])} Hz and no other root avoids it; results there may "
                "lose digits. Add a little damping or shift the frequencies.",
                RuntimeWarning, stacklevel=4)
            return
        for step in np.unique(worst_step[bad]):
            sel = bad[worst_step[bad] == step]
            body = prepared.tree.order[step]
            other = self._rooted_at(body)
            sub_loads = None if loads is None else loads[sel]
            sub = np.zeros((len(sel),) + out.shape[1:], complex)
            self._solve_tree(other, omega[sel], sub_loads, damped, sub, attempts - 1)
            out[np.ix_(sel, index)] = sub[:, index]

    # -- mode counting -------------------------------------------------------

    def mode_count(self, omega: np.ndarray) -> np.ndarray:
        """Number of undamped natural frequencies below each ``omega`` (base fixed).

        Counts the negative eigenvalues of the 6x6 pivots of the undamped
        sweep (Sylvester's law of inertia).  Frequencies where a non-root
        pivot is nearly singular are counted at a frequency shifted by a few
        1e-14 relative, where the count is reliable.
        """
        omega = np.asarray(omega, dtype=float)
        count = np.zeros(len(omega), dtype=int)
        shifts = (0.0, 3e-14, -5e-14, 8e-14)
        for prepared in self.forest:
            pending = np.arange(len(omega))
            for attempt, shift in enumerate(shifts):
                tree_count, doubtful = self._count(prepared, omega[pending] * (1 + shift))
                if attempt == len(shifts) - 1:
                    doubtful[:] = False  # accept the last try rather than loop forever
                count[pending[~doubtful]] += tree_count[~doubtful]
                pending = pending[doubtful]
                if pending.size == 0:
                    break
        return count

    @staticmethod
    def _count(prepared, omega):
        loads = np.zeros((len(omega), prepared.nbodies, 6, 1))
        *_, pivots = prepared.sweep(omega, loads, damped=False, want_pivots=True)
        count = np.zeros(len(omega), dtype=int)
        doubtful = np.zeros(len(omega), dtype=bool)
        for step, pivot in zip(prepared.steps, pivots):
            finite = np.isfinite(pivot).all(axis=(1, 2))
            doubtful |= ~finite  # downstream of an exactly singular pivot
            eig = np.linalg.eigvalsh(np.where(finite[:, None, None], pivot.real, 0.0))
            count += np.sum(eig < 0, axis=1)
            if step.parent is not None:
                size = np.abs(eig).max(axis=1)
                doubtful |= np.abs(eig).min(axis=1) <= _COUNT_PIVOT_TOL * size
        return count, doubtful


def _hz_list(omega: np.ndarray, limit: int = 5) -> str:
    hz = omega / (2 * np.pi)
    text = ", ".join(f"{f:.6g}" for f in hz[:limit])
    return text + (f" and {len(hz) - limit} more" if len(hz) > limit else "")
