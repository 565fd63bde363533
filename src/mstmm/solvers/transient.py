"""Time stepping and static solves on the tree: the Riccati sweep at a real Laplace value.

Notes
-----
In coordinates relative to the base's rigid motion w (theory.md §7), with
x_b the 6-vector centroid motion of body b::

    M ẍ + C ẋ + K x = −M R ẅ,      R_b = point_map(c_b)

Newmark average acceleration (β = ¼, γ = ½) with a fixed step h needs, at
every step, a solve with K + (2/h) C + (4/h²) M (for the new acceleration,
:func:`._transient_kernels.step_chunk`).  That is the frequency sweep
of :mod:`.riccati` with s² → 4/h², s → 2/h: every impedance real and
positive definite.  It is factored once per step size in tree order: per
body c with hinge at P to its parent p, L_c = point_map(P − c_c),
L_p = point_map(P − c_p), hinge impedance Z = K_h + s C_h::

    Π_c = A_c + L_cᵀ Z L_c,   Y_Q = Π_c⁻¹ L_cᵀ Z L_p,
    A_p += T_cᵀ A_c Y_Q,      T_c = L_c⁻¹ L_p       (stable series form)

A step then propagates loads tip to root (g_p += Y_Qᵀ g_c, y_c = Π_c⁻¹ g_c)
and displacements root to tip (x_c = y_c + Y_Q x_p): O(N) 6-vector work.
The static problem K x = f is the same elimination at s = 0.

Only constant-coefficient joints (viscous damping) have a time-domain model
here; a loss factor or a stiffness table is frequency dependent (use the FFT
route of :mod:`mstmm.analyses.time.transient_fft`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..elements import inverse_point_map, point_map
from ..errors import ModelError
from ..model.beams import refuse_beams
from ..model.spec import BASE, DOFS, ModelSpec
from ..topology import build_forest
from . import _transient_kernels as kernels
from .loops_transient import cut_step_chunk, static_with_cuts

__all__ = ["SignalSet", "TreeData", "TreeStepper", "StepRun"]


@dataclass(frozen=True)
class TreeData:
    """Per-body constants of a forest in processing order (children before parents).

    Every array has the bodies on axis 0; ``index[k]`` is the position of
    processing-order body k in the model file, ``parent[k]`` its parent's
    processing position (-1 at a root).
    """

    names: tuple[str, ...]
    index: np.ndarray
    parent: np.ndarray
    mass: np.ndarray
    rigid_map: np.ndarray      # R_b, (nb, 6, 6)
    k_base: np.ndarray
    c_base: np.ndarray
    k_pivot: np.ndarray
    c_pivot: np.ndarray
    k_coupling: np.ndarray
    c_coupling: np.ndarray
    transfer: np.ndarray
    c_diag: np.ndarray         # diagonal blocks of the global C (as seen by each body)
    k_diag: np.ndarray         # diagonal blocks of the global K
    cuts: tuple = ()           # loop-closing joints, cut (added back by loops_transient)

    @classmethod
    def from_spec(cls, spec: ModelSpec, static: bool = False) -> "TreeData":
        """Build the data; ``static`` accepts frequency-dependent joints (their
        reference stiffness is used, for static solves only)."""
        if not static:
            refuse_beams(spec, "time stepping (method='step')",
                         "use method='fft' (or 'auto'), which solves them exactly from "
                         "their dynamic stiffness")
        names: list[str] = []
        parent: list[int] = []
        # Any root gives the same solution; rooting at a body on the base skips the centre
        # search of build_forest, which is O(N²) on a chain.
        on_base = next((j.other(BASE) for j in spec.joints if j.to_base), None)
        forest = build_forest(spec, root=on_base)
        cuts = tuple(cut for tree in forest for cut in tree.cuts)  # closed loops
        for cut in cuts if not static else ():
            _constant_coefficients(cut.element, f"joint {', '.join(cut.joints)}")
        for tree in forest:
            start = len(names)
            local = {n: start + i for i, n in enumerate(tree.order)}
            names += tree.order
            parent += [local[tree.parent[n]] if n in tree.parent else -1 for n in tree.order]
        nb = len(names)
        z = np.zeros((nb, 6, 6))
        k_base, c_base, k_piv, c_piv, k_cpl, c_cpl, transfer = (z.copy() for _ in range(7))
        mass, rigid = z.copy(), z.copy()
        trees = {n: t for t in forest for n in t.order}
        for k, name in enumerate(names):
            body, tree = spec.bodies[name], trees[name]
            mass[k] = body.mass_matrix
            rigid[k] = point_map(body.centroid)
            for hinge in tree.base_hinges[name]:
                if not static:
                    _constant_coefficients(hinge, f"joint to the base of {name!r}")
                lever = point_map(hinge.reference - body.centroid)
                k_base[k] += lever.T @ hinge.stiffness @ lever
                c_base[k] += lever.T @ hinge.damping @ lever
                k_base[k] += _beam_pivot(hinge, name, body.centroid)
            if parent[k] < 0:
                continue
            hinge = tree.hinge[name]
            if not static:
                _constant_coefficients(hinge, f"joint between {name!r} and {names[parent[k]]!r}")
            up = spec.bodies[names[parent[k]]]
            lc, lp = point_map(hinge.reference - body.centroid), point_map(
                hinge.reference - up.centroid)
            k_piv[k], c_piv[k] = lc.T @ hinge.stiffness @ lc, lc.T @ hinge.damping @ lc
            k_cpl[k], c_cpl[k] = lc.T @ hinge.stiffness @ lp, lc.T @ hinge.damping @ lp
            transfer[k] = inverse_point_map(hinge.reference - body.centroid) @ lp
            # A beam's static stiffness has the rigid motions in its null space, so it
            # couples like a hinge of pivot Z = K̃_cc: coupling Z T (static solves only).
            z = _beam_pivot(hinge, name, body.centroid)
            k_piv[k] += z
            k_cpl[k] += z @ transfer[k]
        # Diagonal blocks of the global C and K: a hinge adds L_pᵀ X L_p = Tᵀ (L_cᵀ X L_c) T
        # to its parent (T = L_c⁻¹ L_p); its off-diagonal block is −(L_cᵀ X L_p).
        c_diag, k_diag = c_base + c_piv, k_base + k_piv
        for k, p in enumerate(parent):
            if p >= 0:
                c_diag[p] += transfer[k].T @ c_piv[k] @ transfer[k]
                k_diag[p] += transfer[k].T @ k_piv[k] @ transfer[k]
        order = {n: i for i, n in enumerate(spec.bodies)}
        return cls(tuple(names), np.array([order[n] for n in names]), np.array(parent),
                   mass, rigid, k_base, c_base, k_piv, c_piv, k_cpl, c_cpl, transfer, c_diag,
                   k_diag, cuts)

    def factor(self, s0: float, s1: float) -> tuple[np.ndarray, np.ndarray]:
        """Inverse pivots and gains of s0 M + K + s1 C; ModelError at a singular pivot."""
        pinv, gain, pivots, bad = kernels.factor(
            self.parent, self.mass, self.k_base, self.c_base, self.k_pivot, self.c_pivot,
            self.k_coupling, self.c_coupling, self.transfer, float(s0), float(s1))
        if bad >= 0:
            raise _mechanism(self, int(bad), pivots[bad])
        return pinv, gain


def _beam_pivot(hinge, body: str, centroid: np.ndarray) -> np.ndarray:
    """Σ L_cᵀ K_cc L_c over the beams of ``hinge`` (a `BeamHinge`; zero for a joint):
    their static stiffness at the centroid of ``body``, the end welded to it."""
    out = np.zeros((6, 6))
    for beam in getattr(hinge, "beams", ()):
        end = beam.spec.connects.index(body)
        own = slice(6 * end, 6 * end + 6)
        lever = point_map(beam.end_points()[end] - centroid)
        k = beam.dynamic_stiffness(np.zeros(1))[0].real
        out += lever.T @ k[own, own] @ lever
    return out


def _constant_coefficients(hinge, where: str) -> None:
    if hinge.frequency_dependent or np.any(hinge.complex_stiffness.imag):
        raise ModelError(
            f"the {where} has a loss factor or a stiffness table: its stiffness depends on "
            "frequency, which time stepping cannot model; use method='fft' (or 'auto')",
            "joints")


def _mechanism(data: TreeData, position: int, pivot: np.ndarray) -> ModelError:
    """Name the subtree and the direction the static stiffness leaves free."""
    diag = np.sqrt(np.abs(np.diagonal(pivot))) + 1e-300
    _, vectors = np.linalg.eigh(pivot / diag[:, None] / diag[None, :])
    direction = vectors[:, 0] / diag
    direction /= np.abs(direction).max()
    dof = DOFS[int(np.argmax(np.abs(direction)))]
    subtree, stack = [], [position]
    while stack:
        p = stack.pop()
        subtree.append(data.names[p])
        stack.extend(np.flatnonzero(data.parent == p).tolist())
    return ModelError(
        f"the static stiffness is singular: {', '.join(sorted(subtree))} can move freely "
        f"along {dof} (of {data.names[position]!r}, a rigid-body mode); add stiffness in that "
        "direction (non-collinear mounts or rotational stiffness)", "joints")


@dataclass(frozen=True)
class SignalSet:
    """Scalar outputs, each a sum of up to two body terms and a base term.

    ``body[s, t]`` is a processing-order body (-1: none), ``selector[s, t]``
    the row applied to its displacement, velocity or acceleration
    (``quantity[s]`` 0, 1, 2), ``base[s]`` the row applied to the base's
    motion of the same order at the origin (6,): zero for relative signals.
    """

    names: tuple[str, ...]
    body: np.ndarray
    selector: np.ndarray
    quantity: np.ndarray
    base: np.ndarray

    def __len__(self) -> int:
        return len(self.names)


@dataclass(frozen=True)
class StepRun:
    """Raw output of one fixed-step run.

    ``history`` (nout, nrecord) holds the recorded signals every ``every``
    steps; ``window`` (nsignals, 7) the samples around each signal's largest
    sample, at step ``best_index`` (-3..+3, NaN where missing);
    ``jump_value``/``jump_index`` the largest left-limit value at a jump.
    Rows 0..n-1 track the signals' maxima, rows n..2n-1 the maxima of their
    negations (minus their minima).
    """

    step_s: float
    nsteps: int
    every: int
    history: np.ndarray
    best_index: np.ndarray
    window: np.ndarray
    jump_value: np.ndarray
    jump_index: np.ndarray


class TreeStepper:
    """Newmark average acceleration on the tree, and static solves.

    Parameters
    ----------
    spec : ModelSpec
        A model with constant-coefficient joints (stiffness and viscous damping).
    static : bool
        Only static solves will be made: frequency-dependent joints are
        accepted with their reference stiffness.

    Examples
    --------
    >>> import numpy as np, mstmm
    >>> model = mstmm.Model.from_dict({
    ...     "bodies": {"m": {"mass": 1.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
    ...     "joints": {"k": {"connects": ["base", "m"], "at": [0, 0, 0],
    ...                      "stiffness": [1e4] * 6}}})
    >>> stepper = TreeStepper(model.spec)
    >>> x = stepper.static(np.array([[0.0, -9.80665, 0, 0, 0, 0]]))
    >>> round(float(x[0, 1]) * 1e3, 6)   # mm of sag under 1 g along -y
    -0.980665
    """

    def __init__(self, spec: ModelSpec, static: bool = False) -> None:
        self.spec = spec
        self.data = TreeData.from_spec(spec, static)
        self._position = {n: i for i, n in enumerate(self.data.names)}

    def position(self, body: str) -> int:
        """Processing-order position of ``body``."""
        return self._position[body]

    def static(self, loads: np.ndarray) -> np.ndarray:
        """Solve K x = f for centroid wrenches ``loads`` (nbodies, 6) in file order.

        Returns the centroid displacements (nbodies, 6) in file order.  Raises
        ModelError naming the free direction if K is singular.
        """
        pinv, gain = self.data.factor(0.0, 0.0)
        local = np.ascontiguousarray(np.asarray(loads, float)[self.data.index])
        x = kernels.solve(self.data.parent, pinv, gain, local)
        if self.data.cuts:
            x = static_with_cuts(self.data, self.spec, pinv, gain, local, x)
        out = np.empty_like(x)
        out[self.data.index] = x
        return out

    def run(self, step_s: float, nsteps: int, columns: list[int], forcing, signals: SignalSet,
            record: np.ndarray, every: int, chunk: int = 1 << 14) -> StepRun:
        """Step from rest for ``nsteps`` steps of ``step_s``.

        Parameters
        ----------
        columns : list of int
            Excited base DOFs.
        forcing : callable
            ``forcing(start, stop) -> (accel, jumps)``: base acceleration
            (right values) at steps start..stop-1 as (n, ncol) and the jumps
            there (right minus left), SI.
        signals : SignalSet
        record : ndarray of int
            Signals whose history is kept, every ``every`` steps.
        """
        d = self.data
        h = float(step_s)
        pinv, gain = d.factor(4.0 / h**2, 2.0 / h)
        cols = list(columns)
        force_map = np.ascontiguousarray(d.mass @ d.rigid_map[:, :, cols])
        rigid_map = np.ascontiguousarray(d.rigid_map[:, :, cols])
        base = np.ascontiguousarray(signals.base[:, cols])
        ns = 2 * len(signals)              # trackers: maxima of y and of −y
        nb, ncol = len(d.names), len(cols)
        record = np.asarray(record, dtype=np.int64)
        nout = nsteps // every + 1
        hist = np.zeros((nout, len(record)))
        best = np.zeros(ns)
        best_index = np.full(ns, -1, dtype=np.int64)
        window = np.full((ns, 7), np.nan)
        ring = np.full((ns, 3), np.nan)
        pending = np.zeros(ns, dtype=np.int64)
        jump_best = np.full(ns, -np.inf)
        jump_value = np.zeros(ns)
        jump_index = np.full(ns, -1, dtype=np.int64)
        accel0, _ = forcing(0, 1)
        motion = np.zeros((3, ncol))               # base (w, ẇ, ẅ)
        motion[2] = accel0[0]
        state = np.zeros((3, nb, 6))               # relative (x, v, a)
        state[2] = -(rigid_map @ motion[2])        # at rest: M a = F = −M R ẅ
        sig = (signals.body, signals.selector, signals.quantity, base)
        kernels.observe(0, state, motion, *sig, record, every, 0, hist, best,
                        best_index, window, ring, pending)
        step_chunk = kernels.step_chunk if not d.cuts else cut_step_chunk(
            d, self.spec, pinv, gain, 2.0 / h)        # closed loops: loops_transient
        for start in range(1, nsteps + 1, chunk):
            stop = min(start + chunk, nsteps + 1)
            accel, jumps = forcing(start, stop)
            step_chunk(start - 1, h, d.parent, pinv, gain, force_map,
                               rigid_map, d.c_diag, d.c_coupling, d.k_diag, d.k_coupling,
                               np.ascontiguousarray(accel, float),
                               np.ascontiguousarray(jumps, float), state, motion,
                               *sig, record, every, 0, hist, best, best_index, window, ring,
                               pending, jump_best, jump_value, jump_index)
        return StepRun(h, nsteps, every, hist, best_index, window,
                       np.where(jump_index >= 0, jump_value, np.nan), jump_index)

