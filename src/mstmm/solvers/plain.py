"""MSTMM in the paper's plain form: products of 12x12 transfer matrices.

Kept as ``method="mstmm-plain"`` for comparison with the paper.  It is
exact in exact arithmetic but mixes growing and decaying solutions:
measured against Newton–Euler it keeps 1e-8 relative accuracy only while
the transfer paths are short and the frequency is low (see the module
tests and the README for the measured range).  Use the Riccati form
(:mod:`mstmm.solvers.riccati`) for anything else.

Notes
-----
Automatic deduction for any tree (Rui's theorem).  Each end state is kept
as an affine function z = Φ [X; w] of the unknown boundary vector X and the
base motion w, so only the columns that matter are propagated:

* a free input end (a body with no children and no base joint, at its
  centroid) has z = [r, Θ, 0, 0] with r, Θ unknown;
* a base end (one per joint to the base) has z = [L(P) w, m, q] with the
  wrench m, q unknown;
* a hinge maps z through its transfer matrix; a body maps its main input
  through U_B and adds U_k z_Ik for each auxiliary input, which also gives 6
  geometric equations G_k z_I1 − [I 0] z_Ik = 0;
* the root's output is a free end at its centroid: z_root − [X_root; 0] = 0
  (the root "contributes −I").

That gives 12 + 6·(number of auxiliary inputs) equations in as many
unknowns, U_sub X = −U_w w, of an order set by the boundary ends, not by
the number of bodies.
"""

from __future__ import annotations

import numpy as np

from ..elements import RigidBody, point_map, static_stiffness_is_singular
from ..errors import SolverError
from ..model.beams import refuse_beams
from ..model.spec import ModelSpec
from ..topology import transfer_equation_order, Tree, build_forest, refuse_cuts

__all__ = ["PlainSolver"]


class PlainSolver:
    """Plain-product MSTMM for every tree of a model.

    Examples
    --------
    >>> import numpy as np, mstmm
    >>> model = mstmm.Model.from_dict({
    ...     "bodies": {"mass": {"mass": 2.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
    ...     "joints": {"spring": {"connects": ["base", "mass"], "at": [0, 0, 0],
    ...                           "stiffness": [8e4] * 6}}})
    >>> solver = PlainSolver(model.spec)
    >>> solver.order()    # 12 equations: one root, no auxiliary inputs
    [12]
    """

    def __init__(self, spec: ModelSpec, root: str | None = None) -> None:
        refuse_beams(spec, "method 'mstmm-plain'")
        self.spec = spec
        self.forest = build_forest(spec, root)
        refuse_cuts(self.forest, "method 'mstmm-plain'", "use method='mstmm'")
        self.body_index = {name: i for i, name in enumerate(spec.bodies)}
        for tree in self.forest:
            for hinge in [*tree.hinge.values(), *sum(tree.base_hinges.values(), ())]:
                if static_stiffness_is_singular(hinge.stiffness):
                    raise SolverError(
                        "method 'mstmm-plain' inverts every joint's stiffness, and the joint "
                        f"at {np.round(hinge.reference, 6).tolist()} (mounts: "
                        f"{len(hinge.mounts)}) is singular on its own; use method='mstmm'")

    def order(self) -> list[int]:
        """Order of the overall transfer equation U_sub of each tree."""
        return [transfer_equation_order(t) for t in self.forest]

    def base_response(self, omega: np.ndarray, damped: bool = True) -> np.ndarray:
        """Centroid motion per unit base motion, shape (nf, nbodies, 6, 6)."""
        omega = np.asarray(omega, dtype=float)
        out = np.zeros((len(omega), len(self.spec.bodies), 6, 6), complex)
        for tree in self.forest:
            with np.errstate(over="ignore", invalid="ignore"):
                equations, main_inputs, nunknown = self._deduce(tree, omega, damped)
            bad = ~np.isfinite(equations).all(axis=(1, 2))
            if bad.any():
                raise SolverError(
                    f"the plain transfer-matrix products overflow at {bad.sum()} of "
                    f"{len(omega)} frequencies (from {omega[bad].min() / (2 * np.pi):.4g} Hz) "
                    f"on this {tree.depth}-deep tree; use method='mstmm', the stable form")
            unknowns = np.linalg.solve(equations[:, :, :nunknown], -equations[:, :, nunknown:])
            augmented = np.concatenate(
                [unknowns, np.broadcast_to(np.eye(6), (len(omega), 6, 6))], axis=1)
            for name, (point, phi) in main_inputs.items():
                body = self.spec.bodies[name]
                state = phi[:, :6] @ augmented
                out[:, self.body_index[name]] = point_map(body.centroid - point) @ state
        return out

    def overall_matrix(self, omega: np.ndarray, damped: bool = False) -> list[np.ndarray]:
        """U_sub of each tree, shape (nf, n, n): singular at the natural frequencies."""
        omega = np.asarray(omega, dtype=float)
        result = []
        for tree in self.forest:
            equations, _, nunknown = self._deduce(tree, omega, damped)
            result.append(equations[:, :, :nunknown])
        return result

    def _deduce(self, tree: Tree, omega, damped):
        nf = len(omega)
        w = omega if damped else np.zeros_like(omega)
        # Unknown slots: 6 per free tip, 6 per base end, 6 for the root's free end.
        layout: dict[tuple[str, str] | tuple[str, str, int] | str, int] = {}
        nunknown = 0
        for name in tree.order:
            if not _inputs(tree, name):
                layout[("free", name)] = nunknown
                nunknown += 6
            for k in range(len(tree.base_hinges[name])):
                layout[("base", name, k)] = nunknown
                nunknown += 6
        layout["root"] = nunknown
        nunknown += 6
        ncol = nunknown + 6
        outputs: dict[str, np.ndarray] = {}          # output state of each body below
        main_inputs: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        equations: list[np.ndarray] = []
        for name in tree.order:
            body = self.spec.bodies[name]
            ends = []      # (point, Φ of the input end state)
            for child in tree.children[name]:
                hinge = tree.hinge[child]
                ends.append((hinge.reference, hinge.transfer_matrix(w) @ outputs.pop(child)))
            for k, hinge in enumerate(tree.base_hinges[name]):
                phi = np.zeros((nf, 12, ncol), complex)
                col = layout[("base", name, k)]
                phi[:, 6:12, col:col + 6] = np.eye(6)
                phi[:, 0:6, nunknown:] = point_map(hinge.reference)
                ends.append((hinge.reference, hinge.transfer_matrix(w) @ phi))
            if not ends:
                phi = np.zeros((nf, 12, ncol), complex)
                col = layout[("free", name)]
                phi[:, 0:6, col:col + 6] = np.eye(6)
                ends.append((body.centroid, phi))
            is_root = name == tree.root
            output = body.centroid if is_root else tree.hinge[name].reference
            element = RigidBody(body, [p for p, _ in ends], output)
            main_inputs[name] = ends[0]
            state = element.transfer_matrix(omega) @ ends[0][1]
            for k in range(1, len(ends)):
                state = state + element.auxiliary_transfer_matrix(k) @ ends[k][1]
                equations.append(element.geometric_matrix(k) @ ends[0][1] - ends[k][1][:, :6])
            if is_root:
                state = state.copy()
                col = layout["root"]
                state[:, 0:6, col:col + 6] -= np.eye(6)
                equations.append(state)
            else:
                outputs[name] = state
        return np.concatenate(equations, axis=1), main_inputs, nunknown


def _inputs(tree: Tree, name: str) -> list:
    return [*tree.children[name], *tree.base_hinges[name]]
