"""Beams in closed loops, against an independent finite-element model.

Two loop models of a platform on isolators, an IMU and a housing:

* ``joint``: the beams ``bracket`` (platform–IMU) and ``strap`` (IMU–housing) tie the IMU
  to both, and the joint ``tie`` (housing–platform) closes the loop: the joint is cut,
  the beams stay in the tree;
* ``beams``: a triangle of beams, ``rib`` (housing–platform) closing it: a loop of beams
  alone, so the beam ``rib`` is cut and enters with its exact 12x12 D(Ω).

The reference assembles the beams' finite elements (`beam_fe`: consistent mass) with the
rigid bodies and springs here, sharing no code with mstmm: `scipy.linalg.eigh` for the
modes, a dense solve for the FRF.  Its error is estimated from the spread of neighbouring
extrapolations (`beam_fe.extrapolated`); the tolerances state what they leave.
"""

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_array_equal

import mstmm
from beam_fe import extrapolated, rigid_map, welded_beam
from mstmm.analyses.modal.search import find_natural_frequencies
from mstmm.elements.beam import BeamElement
from mstmm.errors import ModelError
from mstmm.model.schema import parse_model
from mstmm.solvers.riccati.solver import RiccatiSolver

E, NU, RHO = 70e9, 0.33, 2700.0
WIDTH, HEIGHT = 0.012, 0.004
BODIES = {
    "platform": (np.array([0.0, 0.0, 0.0]), 0.8, np.diag([6e-4, 8e-4, 7e-4])),
    "imu": (np.array([0.11, 0.03, 0.035]), 0.15,
            np.array([[9e-5, 1e-5, -4e-6], [1e-5, 7e-5, 6e-6], [-4e-6, 6e-6, 8e-5]])),
    "housing": (np.array([0.05, 0.10, 0.02]), 0.4, np.diag([2e-4, 3e-4, 2.5e-4])),
}
BEAMS = {  # connects, from, to, y_axis
    "bracket": ("platform", "imu", [0.02, 0.01, 0.01], [0.1, 0.03, 0.03], [0, 0.2, 1]),
    "strap": ("imu", "housing", [0.1, 0.04, 0.035], [0.06, 0.09, 0.03], [0, 0, 1]),
    "rib": ("housing", "platform", [0.04, 0.09, 0.015], [0.0, 0.02, 0.005], [0, 0, 1]),
}
LOOPS = {"joint": ["bracket", "strap"], "beams": ["bracket", "strap", "rib"]}
MOUNTS = np.array([[0.04, 0.05, -0.02], [-0.06, 0.05, -0.02], [0.04, -0.04, -0.02],
                   [-0.06, -0.04, -0.02]])
MOUNT_K, MOUNT_C = np.array([2e5, 2.5e5, 4e5]), np.array([30.0, 35.0, 50.0])
TIE_AT = np.array([0.02, 0.06, 0.01])
TIE_K = np.array([3e5, 2e5, 4e5, 30.0, 40.0, 20.0])
TIE_C = np.array([20.0, 30.0, 25.0, 0.01, 0.01, 0.02])
OMEGA_MAX = 2 * np.pi * 2400    # the modes test: the FE reference converged below it
COUNT_MAX = 2 * np.pi * 8000    # the counts test: through the beams' first poles


def _beam_table(name, loss_factor=0.0):
    a, b, start, end, y_axis = BEAMS[name]
    return {"connects": [a, b], "from": start, "to": end, "E": "70 GPa", "nu": NU,
            "density": "2.7 g/cm^3", "y_axis": y_axis, "loss_factor": loss_factor,
            "section": {"shape": "rectangle", "width": "12 mm", "height": "4 mm"}}


def loop_model(loop, loss_factor=0.0, order=None):
    """The model file's table of one of the two loop models."""
    joints = {"isolators": {"connects": ["platform", "base"], "mounts": [
        {"at": p.tolist(), "stiffness": MOUNT_K.tolist(), "damping": MOUNT_C.tolist()}
        for p in MOUNTS]}}
    if loop == "joint":
        joints["tie"] = {"connects": ["housing", "platform"], "at": TIE_AT.tolist(),
                         "stiffness": TIE_K.tolist(), "damping": TIE_C.tolist()}
    return {"bodies": {k: {"mass": m, "centroid": c.tolist(), "inertia": i.tolist()}
                       for k, (c, m, i) in BODIES.items()},
            "joints": joints,
            "beams": {name: _beam_table(name, loss_factor) for name in order or LOOPS[loop]}}


# -- the finite-element reference ---------------------------------------------------------

def _props():
    a, c = max(WIDTH, HEIGHT), min(WIDTH, HEIGHT)
    j = a * c**3 * (1 / 3 - 0.21 * (c / a) * (1 - c**4 / (12 * a**4)))
    return (E, E / (2 * (1 + NU)), RHO, WIDTH * HEIGHT, WIDTH * HEIGHT**3 / 12,
            HEIGHT * WIDTH**3 / 12, j)


def _axes(start, end, y_axis):
    x = (end - start) / np.linalg.norm(end - start)
    y = np.asarray(y_axis, float) - (np.asarray(y_axis, float) @ x) * x
    y /= np.linalg.norm(y)
    return np.array([x, y, np.cross(x, y)])


def fe_matrices(loop, n, loss_factor=0.0):
    """(K, C, M, base forcing K_b, C_b) of the FE model: each body's 6 DOFs (the order of
    BODIES) first, then every beam's interior nodes; K complex with the beams' 1 + iη."""
    names = list(BODIES)
    beams = LOOPS[loop]
    size = 6 * len(names) + 6 * (n - 1) * len(beams)
    K, C, M = np.zeros((size, size), complex), np.zeros((size, size)), np.zeros((size, size))
    kb, cb = np.zeros((size, 6), complex), np.zeros((size, 6))
    for i, (_, mass, inertia) in enumerate(BODIES.values()):
        M[6 * i:6 * i + 3, 6 * i:6 * i + 3] += mass * np.eye(3)
        M[6 * i + 3:6 * i + 6, 6 * i + 3:6 * i + 6] += inertia
    for k, name in enumerate(beams):
        a, b, start, end, y_axis = BEAMS[name]
        start, end = np.array(start), np.array(end)
        kk, mm = welded_beam(start, end, _axes(start, end, y_axis), n, _props(),
                             BODIES[a][0], BODIES[b][0])
        inner = 6 * len(names) + 6 * (n - 1) * k
        dofs = np.r_[6 * names.index(a) + np.arange(6), inner + np.arange(6 * (n - 1)),
                     6 * names.index(b) + np.arange(6)]
        K[np.ix_(dofs, dofs)] += kk * (1 + 1j * loss_factor)
        M[np.ix_(dofs, dofs)] += mm
    springs = [("base", "platform", p, np.r_[MOUNT_K, 0, 0, 0], np.r_[MOUNT_C, 0, 0, 0])
               for p in MOUNTS]
    if loop == "joint":
        springs.append(("platform", "housing", TIE_AT, TIE_K, TIE_C))
    for a, b, point, stiffness, damping in springs:  # u = L_b x_b − L_a x_a (or − the base)
        rows = np.zeros((6, size))
        ib = names.index(b)
        rows[:, 6 * ib:6 * ib + 6] = rigid_map(point - BODIES[b][0])
        base = rigid_map(point) if a == "base" else np.zeros((6, 6))
        if a != "base":
            ia = names.index(a)
            rows[:, 6 * ia:6 * ia + 6] = -rigid_map(point - BODIES[a][0])
        for matrix, coupling, values in ((K, kb, stiffness), (C, cb, damping)):
            matrix += rows.T @ np.diag(values) @ rows
            coupling += rows.T @ np.diag(values) @ base
    return K, C, M, kb, cb


def fe_modes(loop, n, count, vectors=False):
    """The lowest ``count`` natural frequencies of the FE model, rad/s: eigh's, each refined
    by inverse iteration at a fixed shift with the Rayleigh quotient of the inverse
    (``vectors``: and the iterated eigenvectors, mass-normalised, (count, DOFs)).

    eigh's eigenvalues carry an absolute error of about ε λ_max, and the small rotary
    masses of fine elements make λ_max large: eigh alone leaves 4e-4 on the first mode at
    64 elements (measured), the refinement about 1e-10 there (its error is the residual
    of the solves, not ε λ_max).
    """
    K, _, M, _, _ = fe_matrices(loop, n)
    K = K.real
    scale = 1 / np.sqrt(np.diag(M))                      # equilibrated: same eigenvalues
    values, basis = scipy.linalg.eigh(K * np.outer(scale, scale), M * np.outer(scale, scale))
    out, shapes = [], []
    for j in range(count):
        shift, x = values[j] * (1 - 1e-7), scale * basis[:, j]
        for _ in range(3):
            factors = scipy.linalg.lu_factor(K - shift * M)
            for _ in range(2):
                y = scipy.linalg.lu_solve(factors, M @ x)
                value = shift + (x @ M @ x) / (x @ M @ y)
                x = y / np.linalg.norm(y)
            shift = value * (1 - 1e-7)
        out.append(value)
        shapes.append(x / np.sqrt(x @ M @ x))
    if vectors:
        return np.sqrt(np.array(out)), np.array(shapes)
    return np.sqrt(np.array(out))


def fe_frf(loop, n, omega, loss_factor=0.0):
    """(nf, 3, 6, 6): the bodies' centroid motions per unit base motion, FE model."""
    K, C, M, kb, cb = fe_matrices(loop, n, loss_factor)
    nb = 6 * len(BODIES)
    return np.array([np.linalg.solve(K - w**2 * M + 1j * w * C, kb + 1j * w * cb)[:nb]
                     for w in omega]).reshape(len(omega), len(BODIES), 6, 6)


def best_reference(candidates, scale=None):
    """Per row (a mode, or a frequency's FRF), the mean of the two neighbouring
    extrapolations (coarse to fine) that agree best, and twice their spread.

    Truncation dominates the error of coarse meshes and rounding that of fine ones
    (eigh's ε λ_max, the dense solve's conditioning); the best-agreeing pair lies where
    both are small, and its spread bounds the errors of both there (measured: by 2x or
    more wherever a finer reference could tell).  ``scale``: per-row magnitudes to
    measure the spread of array rows in (max norm over the other axes).
    """
    candidates = np.asarray(candidates)
    spread = np.abs(np.diff(candidates, axis=0))
    if candidates.ndim > 2:
        spread = spread.reshape(*spread.shape[:2], -1).max(axis=2) / scale
    best = np.argmin(spread, axis=0)
    rows = np.arange(candidates.shape[1])
    return (0.5 * (candidates[best, rows] + candidates[best + 1, rows]),
            2 * spread[best, rows])


# -- tests --------------------------------------------------------------------------------

def test_which_connection_is_cut():
    joint = mstmm.Model.from_dict(loop_model("joint"))
    beams = mstmm.Model.from_dict(loop_model("beams"))
    # a joint is cut in preference to a beam, whatever the order in the file
    assert [(t["cut_joints"], t["cut_beams"]) for t in joint.summary()["trees"]] == [
        (["tie"], [])]
    # in a loop of beams alone, the beam that closes it in file order
    assert [(t["cut_joints"], t["cut_beams"]) for t in beams.summary()["trees"]] == [
        ([], ["rib"])]
    other = mstmm.Model.from_dict(loop_model("beams", order=["rib", "strap", "bracket"]))
    assert other.summary()["trees"][0]["cut_beams"] == ["bracket"]
    # a joint in parallel with a cut beam is cut with it (not merged into a hinge)
    data = loop_model("beams")
    data["joints"]["shim"] = {"connects": ["platform", "housing"], "at": [0.02, 0.05, 0.01],
                              "stiffness": [1e5] * 6}
    trees = mstmm.Model.from_dict(data).summary()["trees"]
    assert (trees[0]["cut_joints"], trees[0]["cut_beams"]) == (["shim"], ["rib"])


@pytest.mark.parametrize("loop", ["joint", "beams"])
def test_modes_against_the_fe_model(loop):
    solver = RiccatiSolver(parse_model(loop_model(loop)), kernels="numpy")
    found = find_natural_frequencies(solver, OMEGA_MAX)
    k = len(found)
    meshes = {n: fe_modes(loop, n, k + 2) for n in (2, 4, 8, 16, 32)}
    reference, uncertainty = best_reference(
        [extrapolated([meshes[n] for n in mesh]) for mesh in ((2, 4, 8), (4, 8, 16),
                                                            (8, 16, 32))])
    uncertainty = uncertainty + 1e-10 * reference   # the refined eigenvalues' own
    assert k == np.sum(reference < OMEGA_MAX) and k >= 12
    # The FE reference is converged to 1e-9 relative (its estimate; 1e-10 for most modes;
    # above 2.4 kHz its estimate grows to 1e-6 with these meshes), and mstmm lies within
    # 1e-10 plus that estimate (measured: 2e-10 at most).
    assert np.all(uncertainty[:k] < 1e-9 * reference[:k])
    error = np.abs(found - reference[:k])
    assert np.all(error <= uncertainty[:k]), error / reference[:k]
    between = np.r_[0.5 * (reference[1:k] + reference[:k - 1]), OMEGA_MAX]
    assert_array_equal(solver.mode_count(between), np.arange(1, k + 1))


@pytest.mark.parametrize("loop", ["joint", "beams"])
def test_counts_through_the_poles_of_the_beams(loop):
    # On a grid to 8 kHz and at 1e-9 on either side of every beam's clamped–clamped
    # frequency (where J₀, the tree's pivots and, for the cut beam, n₊(Δ) step), the
    # count equals the number of FE natural frequencies below (grid points within 1e-5 of
    # an FE mode, more than its error there, left out).
    solver = RiccatiSolver(parse_model(loop_model(loop)), kernels="numpy")
    poles = _clamped_frequencies(solver, COUNT_MAX)
    assert len(poles) >= (2 if loop == "joint" else 3)
    count = int(solver.mode_count(np.array([COUNT_MAX]))[0])
    reference = extrapolated([fe_modes(loop, n, count + 3) for n in (8, 16, 32)])
    assert reference[count - 1] < COUNT_MAX < reference[count]
    grid = np.sort(np.r_[poles * (1 - 1e-9), poles * (1 + 1e-9),
                         np.linspace(1.0, COUNT_MAX, 400)])
    grid = grid[np.abs(grid[:, None] / reference[None, :] - 1).min(axis=1) > 1e-5]
    assert_array_equal(solver.mode_count(grid), np.searchsorted(reference, grid))


def _clamped_frequencies(solver, omega_max):
    """Every beam's clamped–clamped frequencies below ``omega_max`` (from its J₀ steps)."""
    out = []
    for beam in solver.beams:
        grid = np.linspace(0.0, omega_max, 400001)
        steps = np.flatnonzero(np.diff(beam.clamped_count(grid)))
        for lo, hi in zip(grid[steps], grid[steps + 1]):
            for _ in range(60):       # bisection on the count: the pole to rounding
                mid = 0.5 * (lo + hi)
                lo, hi = (lo, mid) if beam.clamped_count(np.array([mid]))[0] > \
                    beam.clamped_count(np.array([lo]))[0] else (mid, hi)
            out.append(lo)
    return np.array(sorted(out))


@pytest.mark.parametrize("loop, loss_factor, kernels", [
    ("joint", 0.0, "numpy"), ("joint", 0.01, "compiled"), ("beams", 0.0, "compiled"),
    ("beams", 0.01, "numpy")])
def test_frf_against_the_fe_model(loop, loss_factor, kernels):
    omega = 2 * np.pi * np.array([0.05, 3.0, 40.0, 150.0, 420.0, 1000.0, 2600.0, 6000.0])
    solver = RiccatiSolver(parse_model(loop_model(loop, loss_factor)), kernels=kernels)
    h = solver.base_response(omega)
    meshes = {n: fe_frf(loop, n, omega, loss_factor) for n in (2, 4, 8, 16, 32, 64)}
    scale = np.abs(meshes[16]).max(axis=(1, 2, 3))
    reference, uncertainty = best_reference(
        [extrapolated([meshes[n] for n in mesh]) for mesh in ((2, 4, 8), (4, 8, 16),
                                                            (8, 16, 32), (16, 32, 64))],
        scale)
    error = np.abs(h - reference).max(axis=(1, 2, 3)) / scale
    # The FE reference's estimated error stays below 5e-8 (at 2.6 kHz; 1e-8 or less
    # elsewhere); mstmm lies within 1e-9 plus that estimate.
    assert uncertainty.max() < 1e-7, uncertainty
    assert np.all(error <= 1e-9 + uncertainty), (error, uncertainty)


def test_frf_next_to_a_pole_of_the_cut_beam():
    # At a clamped–clamped frequency Ω_p of the cut beam its D(Ω) has a pole (a rank-one
    # part c φφᵀ/(Ω − Ω_p)) while the model's response is smooth; at 1e-9 and 1e-7 from it
    # the FRF must hold.  (Closer, the regular part of D, a difference of entries of size
    # 1/(Ω − Ω_p), costs precision: 2e-8 at 1e-11, 1.5e-6 at 1e-13, measured against a
    # fit of the smooth response; the beam in the tree loses the same.)
    solver = RiccatiSolver(parse_model(loop_model("beams")), kernels="numpy")
    rib = next(b for b in solver.beams if b.name == "rib")
    pole = _clamped_frequencies(_OneBeam(rib), 2 * np.pi * 5000)[0]
    omega = pole * np.array([1 - 1e-9, 1 + 1e-9, 1 + 1e-7])
    h = solver.base_response(omega)
    meshes = {n: fe_frf("beams", n, omega) for n in (8, 16, 32, 64, 128)}
    scale = np.abs(meshes[128]).max(axis=(1, 2, 3))
    reference, uncertainty = best_reference(
        [extrapolated([meshes[n] for n in mesh]) for mesh in ((8, 16, 32), (16, 32, 64),
                                                            (32, 64, 128))], scale)
    error = np.abs(h - reference).max(axis=(1, 2, 3)) / scale
    assert uncertainty.max() < 5e-8, uncertainty
    assert np.all(error <= 1e-9 + uncertainty), (error, uncertainty)


class _OneBeam:
    """Just the ``beams`` of a solver, for `_clamped_frequencies`."""

    def __init__(self, beam: BeamElement) -> None:
        self.beams = (beam,)


def test_mode_shapes_of_a_loop_of_beams_against_the_fe_eigenvectors():
    # shapes by inverse iteration with the loop-aware load solve, normalised with the
    # beams' exact mass (the cut beam's included), against the mass-normalised FE vectors
    model = mstmm.Model(parse_model(loop_model("beams")), kernels="numpy")
    modes = model.mode_shapes(1500)
    k = len(modes.shapes)
    assert k >= 8

    def fe(n):
        bodies = fe_modes("beams", n, k, vectors=True)[1][:, :6 * len(BODIES)]
        biggest = np.argmax(np.abs(bodies), axis=1)
        return bodies * np.sign(bodies[np.arange(k), biggest])[:, None]
    meshes = {n: fe(n) for n in (2, 4, 8, 16, 32)}
    shapes = modes.shapes.reshape(k, 1, -1)
    scale = np.abs(shapes).max(axis=(1, 2))
    reference, uncertainty = best_reference(
        [extrapolated([meshes[n] for n in mesh])[:, None] for mesh in ((2, 4, 8), (4, 8, 16),
                                                                     (8, 16, 32))], scale)
    error = np.abs(shapes - reference).max(axis=(1, 2)) / scale
    assert np.all(error <= 1e-8 + uncertainty), (error, uncertainty)
    assert uncertainty.max() < 1e-6, uncertainty


def test_time_stepping_refuses_a_loop_with_beams_in_one_line():
    from mstmm.solvers.transient import TreeData
    model = mstmm.Model.from_dict(loop_model("beams"))
    assert model.riccati.has_cuts      # the frequency domain takes it
    with pytest.raises(ModelError) as caught:
        TreeData.from_spec(model.spec)
    assert "\n" not in str(caught.value) and "beams" in str(caught.value)
