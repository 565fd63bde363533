"""A rigid IMU on a flexible bracket, against an independent finite-element model.

The reference is a fine FE discretisation (`beam_fe`: cubic Hermite bending, linear
axial/torsion, consistent mass) assembled here with the rigid bodies and isolators in
the Newton–Euler way (theory notes §4), sharing no code with mstmm.  It converges as
c₂h² + c₄h⁴; three meshes extrapolated (`beam_fe.extrapolated`) leave O(h⁶), and the
FE model's own rounding grows with its size (its condensation at 384 elements is good to
about 1e-7), so the meshes below are chosen where both are small: the tolerances state
what they leave.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.linalg import eigh

from beam_fe import extrapolated, rigid_map, welded_beam
from mstmm.analyses.frequency.frf import SolverFrf
from mstmm.analyses.modal.search import find_natural_frequencies
from mstmm.model.spec import DOFS
from mstmm.model.schema import parse_model
from mstmm.solvers.riccati.solver import RiccatiSolver

E, NU, RHO = 70e9, 0.33, 2700.0
WIDTH, HEIGHT = 0.012, 0.004                   # rectangle: local y, local z
START, END = np.array([0.0, 0.02, 0.01]), np.array([0.09, 0.05, 0.04])
Y_AXIS = [0.0, 0.2, 1.0]
IMU_CENTROID = END + np.array([0.012, -0.006, 0.015])
IMU_MASS = 0.15
IMU_INERTIA = np.array([[9e-5, 1e-5, -4e-6], [1e-5, 7e-5, 6e-6], [-4e-6, 6e-6, 8e-5]])

PLATFORM_CENTROID = np.array([-0.01, 0.015, 0.0])
PLATFORM_MASS = 0.8
PLATFORM_INERTIA = np.diag([6e-4, 8e-4, 7e-4])
MOUNT_POINTS = np.array([[0.04, 0.05, -0.02], [-0.06, 0.05, -0.02], [0.04, -0.04, -0.02],
                         [-0.06, -0.04, -0.02]])
MOUNT_K, MOUNT_C = np.array([2e5, 2.5e5, 4e5]), np.array([30.0, 35.0, 50.0])


def _section():
    a, c = max(WIDTH, HEIGHT), min(WIDTH, HEIGHT)
    j = a * c**3 * (1 / 3 - 0.21 * (c / a) * (1 - c**4 / (12 * a**4)))
    return (WIDTH * HEIGHT, WIDTH * HEIGHT**3 / 12, HEIGHT * WIDTH**3 / 12, j)


def _axes():
    x = (END - START) / np.linalg.norm(END - START)
    y = np.array(Y_AXIS) - (np.array(Y_AXIS) @ x) * x
    y /= np.linalg.norm(y)
    return np.array([x, y, np.cross(x, y)])


def _props():
    area, iy, iz, j = _section()
    return (E, E / (2 * (1 + NU)), RHO, area, iy, iz, j)


def _beam_table(connects, loss_factor=0.0):
    return {"connects": connects, "loss_factor": loss_factor, "from": START.tolist(), "to": END.tolist(),
            "E": "70 GPa", "nu": NU, "density": "2.7 g/cm^3", "y_axis": Y_AXIS,
            "section": {"shape": "rectangle", "width": "12 mm", "height": "4 mm"}}


def _body(centroid, mass, inertia):
    return {"mass": mass, "centroid": centroid.tolist(), "inertia": inertia.tolist()}


def _mass(mass, inertia):
    out = np.zeros((6, 6))
    out[:3, :3] = mass * np.eye(3)
    out[3:, 3:] = inertia
    return out


def test_imu_on_a_cantilever_bracket_modes_and_counts():
    spec = parse_model({"bodies": {"imu": _body(IMU_CENTROID, IMU_MASS, IMU_INERTIA)},
                        "beams": {"bracket": _beam_table(["base", "imu"])}})
    solver = RiccatiSolver(spec, kernels="numpy")
    omega_max = 2 * np.pi * 10000
    found = find_natural_frequencies(solver, omega_max)

    def fe(n):
        K, M = welded_beam(START, END, _axes(), n, _props(), None, IMU_CENTROID)
        M[-6:, -6:] += _mass(IMU_MASS, IMU_INERTIA)
        K, M = K[6:, 6:], M[6:, 6:]                          # node 0 clamped
        s = 1 / np.sqrt(np.diag(M))                          # equilibrated: same eigenvalues
        w2 = eigh(K * np.outer(s, s), M * np.outer(s, s), eigvals_only=True)
        return np.sqrt(w2[:len(found) + 2])
    meshes = {n: fe(n) for n in (8, 16, 32, 64)}
    coarse = extrapolated([meshes[n] for n in (8, 16, 32)])
    reference = extrapolated([meshes[n] for n in (16, 32, 64)])
    assert len(found) == np.sum(reference < omega_max)
    # The FE reference's own error: truncation O(h⁶) on coarse meshes, and on fine ones the
    # rounding of its eigenvalues (≈ eps λ_max/λ, λ_max growing like n⁴): estimated by the
    # spread of two extrapolations, 1e-10 to 2e-8 here (measured).  mstmm must lie within
    # that estimate (twice) plus 1e-9.
    uncertainty = 2 * np.abs(reference - coarse)[:len(found)]
    assert np.all(np.abs(found - reference[:len(found)])
                  <= 1e-9 * reference[:len(found)] + uncertainty)
    assert np.all(uncertainty < 1e-6 * reference[:len(found)])
    between = np.r_[0.5 * (reference[1:len(found)] + reference[:len(found) - 1]), omega_max]
    assert_allclose(solver.mode_count(between), np.arange(1, len(found) + 1))


def _isolated_spec(loss_factor=0.0):
    mounts = [{"at": p.tolist(), "stiffness": MOUNT_K.tolist(), "damping": MOUNT_C.tolist()}
              for p in MOUNT_POINTS]
    return parse_model({
        "bodies": {"platform": _body(PLATFORM_CENTROID, PLATFORM_MASS, PLATFORM_INERTIA),
                   "imu": _body(IMU_CENTROID, IMU_MASS, IMU_INERTIA)},
        "joints": {"isolators": {"connects": ["platform", "base"], "mounts": mounts}},
        "beams": {"bracket": _beam_table(["platform", "imu"], loss_factor)}})


def _fe_response(n, omega, loss_factor=0.0):
    """Centroid motions of (platform, imu) per unit base motion at the origin, FE model;
    the beam's stiffness times 1 + iη (hysteretic damping)."""
    K, M = welded_beam(START, END, _axes(), n, _props(), PLATFORM_CENTROID, IMU_CENTROID)
    K = K * (1 + 1j * loss_factor)
    size = K.shape[0]
    C = np.zeros(K.shape)
    M[:6, :6] += _mass(PLATFORM_MASS, PLATFORM_INERTIA)
    M[-6:, -6:] += _mass(IMU_MASS, IMU_INERTIA)
    kb, cb = np.zeros((size, 6)), np.zeros((size, 6))
    for p in MOUNT_POINTS:  # a 3-axis spring between the platform and the base at p
        lever = rigid_map(p - PLATFORM_CENTROID)[:3]
        base = rigid_map(p)[:3]
        for matrix, coupling, values in ((K, kb, MOUNT_K), (C, cb, MOUNT_C)):  # noqa: B007
            matrix[:6, :6] += lever.T @ np.diag(values) @ lever
            coupling[:6] += lever.T @ np.diag(values) @ base
    out = []
    for w in omega:
        x = np.linalg.solve(K - w**2 * M + 1j * w * C, kb + 1j * w * cb)
        quarter, half = 6 * (n // 4), 6 * (n // 2)  # interior nodes at ξ = 1/4 and 1/2
        out.append(np.stack([x[:6], x[-6:], x[quarter:quarter + 6], x[half:half + 6]]))
    return np.array(out)


def _mstmm_response(solver, omega):
    """(nf, 4, 6, 6) as `_fe_response`: platform, imu, beam at ξ = 1/4 and 1/2."""
    model_frf = SolverFrf(solver.spec, solver)
    bodies = solver.base_response(omega, bodies=["platform", "imu"])
    names = [f"beams.bracket[{xi}].{d}" for xi in (0.25, 0.5) for d in DOFS]
    beam = np.stack([model_frf.frf(omega / (2 * np.pi), f"base.{e}", names, squeeze=False)
                     for e in DOFS], axis=-1).reshape(len(omega), 2, 6, 6)
    return np.concatenate([bodies, beam], axis=1)


@pytest.mark.parametrize("loss_factor", [0.0, 0.02])
def test_frf_of_an_isolated_imu_on_a_bracket(loss_factor):
    # platform on damped isolators, the IMU welded to it by the beam: a hinge beam; the
    # responses of the bodies and of two interior points of the beam (beams.NAME[xi].DOF)
    omega = 2 * np.pi * np.array([0.05, 1.0, 17.0, 60.0, 140.0, 333.0, 900.0, 2500.0, 7000.0])
    meshes = {n: _fe_response(n, omega, loss_factor) for n in (4, 8, 16, 32, 64)}
    reference = extrapolated([meshes[n] for n in (8, 16, 32)])
    # As for the modes: the FE reference's error (truncation on coarse meshes, rounding of
    # its solve on fine ones: 1e-8 at 32 elements, 3e-7 at 64, measured) is estimated by
    # its spread from a neighbouring extrapolation: the coarser one below 1 kHz (where
    # rounding dominates), the finer one above (truncation); mstmm must lie within twice
    # that plus 1e-9.  The estimate stays below 1.1e-6 (at 7 kHz; 1e-7 or less elsewhere).
    other = np.where((omega < 2 * np.pi * 1000)[:, None, None, None],
                     extrapolated([meshes[n] for n in (4, 8, 16)]),
                     extrapolated([meshes[n] for n in (16, 32, 64)]))
    scale = np.abs(reference).max(axis=(1, 2, 3))
    uncertainty = 2 * np.abs(reference - other).max(axis=(1, 2, 3)) / scale
    assert uncertainty.max() < 2e-6
    for kernels in ("numpy", "compiled"):
        solver = RiccatiSolver(_isolated_spec(loss_factor), kernels=kernels)
        h = _mstmm_response(solver, omega)
        error = np.abs(h - reference).max(axis=(1, 2, 3)) / scale
        assert np.all(error <= 1e-9 + uncertainty), (error, uncertainty)
    # at low frequency the FE model is exact with few elements (static shapes): 4 suffice
    assert np.abs(h[:2] - meshes[4][:2]).max() < 1e-9 * scale[:2].max()


def test_beam_end_points_move_with_their_bodies():
    solver = RiccatiSolver(_isolated_spec(), kernels="numpy")
    omega = 2 * np.pi * np.array([3.0, 300.0, 3000.0])
    frf = SolverFrf(solver.spec, solver)
    x = solver.base_response(omega, bodies=["platform", "imu"])    # (nf, 2, 6, 6)
    for xi, body, centroid, point in ((0, 0, PLATFORM_CENTROID, START),
                                      (1, 1, IMU_CENTROID, END)):
        rigid = np.einsum("ij,fjk->fik", rigid_map(point - centroid), x[:, body])
        for e, excite in enumerate(DOFS):
            h = frf.frf(omega / (2 * np.pi), f"base.{excite}",
                        [f"beams.bracket[{xi}].{d}" for d in DOFS])
            assert_allclose(h, rigid[..., e], rtol=1e-13, atol=1e-15 * np.abs(rigid).max())


def test_mode_shapes_against_the_fe_eigenvectors():
    # shapes normalised with the beams' exact mass −∂D/∂Ω² against the FE eigenvectors
    # normalised with the FE mass (which holds the beam's consistent mass): the IMU's motion
    import mstmm
    model = mstmm.Model(parse_model({
        "bodies": {"imu": _body(IMU_CENTROID, IMU_MASS, IMU_INERTIA)},
        "beams": {"bracket": _beam_table(["base", "imu"])}}), kernels="numpy")
    modes = model.mode_shapes(6000)
    assert len(modes.shapes) == 8

    def fe(n):
        K, M = welded_beam(START, END, _axes(), n, _props(), None, IMU_CENTROID)
        M[-6:, -6:] += _mass(IMU_MASS, IMU_INERTIA)
        _, vectors = eigh(K[6:, 6:], M[6:, 6:])
        imu = vectors[-6:, :len(modes.shapes)].T
        return imu * np.sign(imu[np.arange(len(imu)), np.argmax(np.abs(imu), axis=1)])[:, None]
    meshes = {n: fe(n) for n in (4, 8, 16, 32)}
    reference = extrapolated([meshes[n] for n in (8, 16, 32)])
    other = extrapolated([meshes[n] for n in (4, 8, 16)])
    scale = np.abs(reference).max(axis=1)
    error = np.abs(modes.shapes[:, 0] - reference).max(axis=1) / scale
    uncertainty = 2 * np.abs(reference - other).max(axis=1) / scale
    # Measured: the first five modes (to 900 Hz) within 1e-9, the three above 2 kHz within
    # 6e-6 (the FE eigenvectors' own error there; their spread is 3e-5)
    assert np.all(error <= 1e-8 + uncertainty), (error, uncertainty)
    assert np.all(error[:5] < 2e-9)


def test_frf_at_the_clamped_frequencies_of_the_beam_subtree():
    # Rooted at the platform, the IMU on its bracket is a subtree clamped at the platform:
    # its pivot is singular at the cantilever's frequencies (which the first test finds),
    # and the sweep must re-root there (as for joints) and stay accurate.
    cantilever = parse_model({"bodies": {"imu": _body(IMU_CENTROID, IMU_MASS, IMU_INERTIA)},
                              "beams": {"bracket": _beam_table(["base", "imu"])}})
    clamped = find_natural_frequencies(RiccatiSolver(cantilever, kernels="numpy"),
                                       2 * np.pi * 1000)
    omega = np.r_[clamped, clamped * (1 + 1e-9)]
    solver = RiccatiSolver(_isolated_spec(), root="platform", kernels="numpy")
    assert solver.worst_transmissibility(omega).min() > 1e8    # next to singular
    h = solver.base_response(omega)                               # all bodies: re-rooted
    meshes = {n: _fe_response(n, omega)[:, :2] for n in (4, 8, 16, 32)}
    reference = extrapolated([meshes[n] for n in (8, 16, 32)])
    scale = np.abs(reference).max(axis=(1, 2, 3))
    error = np.abs(h - reference).max(axis=(1, 2, 3)) / scale
    uncertainty = 2 * np.abs(reference - extrapolated([meshes[n] for n in (4, 8, 16)])).max(
        axis=(1, 2, 3)) / scale
    # as in the FRF test: within 1e-9 plus twice the FE reference's estimated error
    assert np.all(error <= 1e-9 + uncertainty) and uncertainty.max() < 1e-7, (error,
                                                                              uncertainty)
