"""Modal tables and mode shapes of models with beams, against independent references.

* An FE model (`beam_fe`: cubic Hermite bending, linear axial and torsion, consistent mass,
  no mstmm code) of a platform on four isolators carrying an IMU on a flexible bracket,
  assembled here with the bodies and mounts; its eigenvectors, normalised with the FE mass,
  give each body's, mount's and beam family's energy, and Γ = φᵀ M R.  The FE quantities of
  a mode converge as c₂h² + c₄h⁴; three meshes extrapolated leave O(h⁶), and the spread of
  two extrapolations (meshes n/2..2n and n..4n) estimates what the reference leaves.
* The FE model's complete set of modes: Σ_k Γ_k² = Rᵀ M R exactly, so the FE partial sums
  give mstmm's remainder above its last mode; and Rᵀ M R in closed form (a uniform rod).
* The classical cantilever mode shape cosh − cos − σ(sinh − sin), normalised by a scipy
  quadrature, inside a beam.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad
from scipy.linalg import eigh
from scipy.optimize import brentq

import mstmm
from mstmm.analyses.modal.tables import modal_tables
from beam_fe import element_matrices, extrapolated, rigid_map
from mstmm.model.schema import parse_model

E, NU, RHO = 70e9, 0.33, 2700.0
WIDTH, HEIGHT = 0.012, 0.004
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
MOUNT_K = np.array([2e5, 2.5e5, 4e5])
FAMILIES = ((0, 6), (3, 9), (1, 5, 7, 11), (2, 4, 8, 10))   # local: axial, torsion, xy, xz
MAX_HZ = 6000.0


def _section():
    a, c = max(WIDTH, HEIGHT), min(WIDTH, HEIGHT)
    j = a * c**3 * (1 / 3 - 0.21 * (c / a) * (1 - c**4 / (12 * a**4)))
    return (WIDTH * HEIGHT, WIDTH * HEIGHT**3 / 12, HEIGHT * WIDTH**3 / 12, j)


def _axes():
    x = (END - START) / np.linalg.norm(END - START)
    y = np.array(Y_AXIS) - (np.array(Y_AXIS) @ x) * x
    y /= np.linalg.norm(y)
    return np.array([x, y, np.cross(x, y)])


PROPS = (E, E / (2 * (1 + NU)), RHO, *_section())


def _mass(mass, inertia):
    out = np.zeros((6, 6))
    out[:3, :3] = mass * np.eye(3)
    out[3:, 3:] = inertia
    return out


def _body(centroid, mass, inertia):
    return {"mass": mass, "centroid": centroid.tolist(), "inertia": inertia.tolist()}


def _beam_table(connects, loss_factor=0.0):
    return {"connects": connects, "from": START.tolist(), "to": END.tolist(), "E": "70 GPa",
            "nu": NU, "density": "2.7 g/cm^3", "y_axis": Y_AXIS, "loss_factor": loss_factor,
            "section": {"shape": "rectangle", "width": "12 mm", "height": "4 mm"}}


def _isolated(loss_factor=0.0):
    mounts = [{"at": p.tolist(), "stiffness": MOUNT_K.tolist()} for p in MOUNT_POINTS]
    return mstmm.Model(parse_model({
        "bodies": {"platform": _body(PLATFORM_CENTROID, PLATFORM_MASS, PLATFORM_INERTIA),
                   "imu": _body(IMU_CENTROID, IMU_MASS, IMU_INERTIA)},
        "joints": {"isolators": {"connects": ["platform", "base"], "mounts": mounts}},
        "beams": {"bracket": _beam_table(["platform", "imu"], loss_factor)}}),
        kernels="numpy")


def _family_beam(n, family):
    """(K, M) of the bracket's ``family`` (None: all) on n elements, end nodes welded to the
    platform and the IMU: DOFs platform 6, interior nodes, IMU 6."""
    ke, me = element_matrices(np.linalg.norm(END - START) / n, *PROPS)
    if family is not None:
        keep = np.zeros(12, bool)
        keep[list(family)] = True
        ke, me = ke * np.outer(keep, keep), me * np.outer(keep, keep)
    t = np.kron(np.eye(4), _axes())
    ke, me = t.T @ ke @ t, t.T @ me @ t
    size = 6 * (n + 1)
    K, M = np.zeros((size, size)), np.zeros((size, size))
    for e in range(n):
        K[6 * e:6 * e + 12, 6 * e:6 * e + 12] += ke
        M[6 * e:6 * e + 12, 6 * e:6 * e + 12] += me
    weld = np.eye(size)
    weld[:6, :6] = rigid_map(START - PLATFORM_CENTROID)
    weld[-6:, -6:] = rigid_map(END - IMU_CENTROID)
    return weld.T @ K @ weld, weld.T @ M @ weld


def _fe(n, nmodes):
    """FE per mode: ω, Γ (6), kinetic shares (platform, imu, 4 families), strain shares
    (4 mounts, 4 families); and the sums over all modes and Rᵀ M R."""
    K, M = _family_beam(n, None)
    M[:6, :6] += _mass(PLATFORM_MASS, PLATFORM_INERTIA)
    M[-6:, -6:] += _mass(IMU_MASS, IMU_INERTIA)
    mounts = []
    for p in MOUNT_POINTS:
        lever = rigid_map(p - PLATFORM_CENTROID)[:3]
        k = np.zeros(K.shape)
        k[:6, :6] = lever.T @ np.diag(MOUNT_K) @ lever
        mounts.append(k)
        K = K + k
    s = 1 / np.sqrt(np.diag(M))       # equilibrated: the same eigenpairs, less rounding
    w2, phi = eigh(K * np.outer(s, s), M * np.outer(s, s))
    phi = s[:, None] * phi
    nodes = START + np.linspace(0, 1, n + 1)[1:-1, None] * (END - START)
    R = np.vstack([rigid_map(PLATFORM_CENTROID), *(rigid_map(p) for p in nodes),
                   rigid_map(IMU_CENTROID)])
    gamma = phi.T @ M @ R
    families = [_family_beam(n, f) for f in FAMILIES]
    phi = phi[:, :nmodes]
    # the sign rule of mstmm: the largest entry of the bodies' motion positive
    bodies = np.vstack([phi[:6], phi[-6:]])
    sign = np.sign(bodies[np.argmax(np.abs(bodies), axis=0), np.arange(nmodes)])
    form = lambda A: np.einsum("ik,ij,jk->k", phi, A, phi)   # noqa: E731
    kinetic = np.stack([np.einsum("ik,ij,jk->k", phi[:6], _mass(PLATFORM_MASS,
                                                                PLATFORM_INERTIA), phi[:6]),
                        np.einsum("ik,ij,jk->k", phi[-6:], _mass(IMU_MASS, IMU_INERTIA),
                                  phi[-6:])] + [form(m) for _, m in families], axis=1)
    strain = np.stack([form(k) for k in mounts] + [form(k) for k, _ in families],
                      axis=1) / w2[:nmodes, None]
    return {"omega": np.sqrt(w2[:nmodes]), "gamma": gamma[:nmodes] * sign[:, None],
            "kinetic": kinetic, "strain": strain,
            "effective_mass": np.cumsum(gamma**2, axis=0)[:nmodes], "rigid": R.T @ M @ R}


@pytest.fixture(scope="module")
def isolated():
    model = _isolated()
    modes = model.mode_shapes(MAX_HZ)
    tables = modal_tables(model.spec, modes)
    nmodes = len(modes.frequencies_hz)
    meshes = {n: _fe(n, nmodes) for n in (4, 8, 16, 32)}
    ref = {key: extrapolated([meshes[n][key] for n in (8, 16, 32)]) for key in meshes[4]}
    other = {key: extrapolated([meshes[n][key] for n in (4, 8, 16)]) for key in meshes[4]}
    return model, modes, tables, ref, other, meshes[32]


def _mstmm_quantities(tables):
    kinetic = np.hstack([tables.kinetic_energy_by_body, tables.beam_kinetic_energy[:, 0]])
    strain = np.hstack([tables.strain_energy_by_element, tables.beam_strain_energy[:, 0]])
    return {"gamma": tables.participation, "kinetic": kinetic, "strain": strain,
            "effective_mass": np.cumsum(tables.effective_mass, axis=0)}


def test_energy_shares_and_effective_masses_against_fe(isolated):
    _, modes, tables, ref, other, _ = isolated
    assert len(modes.frequencies_hz) == 14
    assert tables.beams == ("beams.bracket",)
    # The FE reference's own error is its rounding (eigenvectors of a pencil whose
    # condition grows like n⁴) and O(h⁶) truncation: the spread of two extrapolations,
    # measured 1e-10 to 8e-7 of each quantity's largest entry.  mstmm must lie within
    # twice that spread plus 1e-9 (measured: within 1.2 spreads; frequencies 2e-7).
    assert_allclose(2 * np.pi * modes.frequencies_hz, ref["omega"],
                    rtol=1e-9 + 2 * np.abs(other["omega"] / ref["omega"] - 1).max())
    for key, value in _mstmm_quantities(tables).items():
        scale = np.abs(ref[key]).max()
        error = np.abs(value - ref[key]).max(axis=1) / scale
        spread = np.abs(ref[key] - other[key]).max(axis=1) / scale
        assert np.all(error <= 1e-9 + 2 * spread), (key, error, spread)
        assert error.max() < 2e-6, key
    # every mode's energies add up: the mode is exact (Rayleigh quotient 1)
    assert_allclose(tables.rayleigh_ratio, 1.0, rtol=1e-11)
    kinetic = tables.kinetic_energy_by_body.sum(1) + tables.kinetic_energy_by_beam.sum(1)
    strain = tables.strain_energy_by_element.sum(1) + tables.strain_energy_by_beam.sum(1)
    assert_allclose(kinetic, 1.0, rtol=1e-13)
    assert_allclose(strain, 1.0, rtol=1e-13)


def _rod_inertia(start, end, mass, polar):
    """Inertia about the origin of a uniform rod (its rotary inertia about its axis only)."""
    c, d = 0.5 * (start + end), end - start
    second = mass * (np.outer(c, c) + np.outer(d, d) / 12)
    axis = d / np.linalg.norm(d)
    return np.trace(second) * np.eye(3) - second + polar * np.outer(axis, axis)


def _body_inertia(centroid, mass, inertia):
    return inertia + mass * (centroid @ centroid * np.eye(3) - np.outer(centroid, centroid))


def test_rigid_mass_is_the_total_mass_and_inertia(isolated):
    _, _, tables, _, _, fine = isolated
    area, iy, iz, _ = _section()
    length = np.linalg.norm(END - START)
    rod = RHO * area * length
    total = PLATFORM_MASS + IMU_MASS + rod
    first = PLATFORM_MASS * PLATFORM_CENTROID + IMU_MASS * IMU_CENTROID + rod * 0.5 * (
        START + END)
    inertia = (_body_inertia(PLATFORM_CENTROID, PLATFORM_MASS, PLATFORM_INERTIA)
               + _body_inertia(IMU_CENTROID, IMU_MASS, IMU_INERTIA)
               + _rod_inertia(START, END, rod, RHO * (iy + iz) * length))
    expected = np.zeros((6, 6))
    expected[:3, :3] = total * np.eye(3)
    expected[3:, 3:] = inertia
    skew = np.array([[0, -first[2], first[1]], [first[2], 0, -first[0]],
                     [-first[1], first[0], 0]])
    expected[:3, 3:], expected[3:, :3] = -skew, skew
    assert_allclose(tables.rigid_mass, expected, rtol=0, atol=1e-13 * total)
    assert_allclose(tables.rigid_mass, fine["rigid"], rtol=0, atol=1e-13 * total)


def test_effective_masses_sum_to_the_total_mass():
    # Every mode below 60 kHz (31): the FE model's complete set sums to Rᵀ M R exactly, so
    # its partial sums give what mstmm's modes leave.  On soft isolators the beam's own
    # modes are nearly free-free and take almost no effective mass: the 31 modes hold the
    # total mass and inertia to 2e-12 (measured), beams included.
    model = _isolated()
    tables = model.modal_tables(60000)
    n = len(tables.frequencies_hz)
    meshes = {k: _fe(k, n) for k in (8, 16, 32, 64)}
    ref = extrapolated([meshes[k]["effective_mass"] for k in (16, 32, 64)])
    other = extrapolated([meshes[k]["effective_mass"] for k in (8, 16, 32)])
    total = np.diag(meshes[64]["rigid"])
    mine = np.cumsum(tables.effective_mass, axis=0)
    # measured: at most 2.2 spreads (6e-8 of the total) for the low modes, 2e-12 above
    # (the spread of one partial sum can vanish by chance where two FE errors cross: the
    # bound is twice the largest spread of each direction, 5e-7 of the total)
    error, spread = np.abs(mine - ref) / total, np.abs(ref - other) / total
    assert np.all(error <= 1e-11 + 2 * spread.max(axis=0))
    assert_allclose(tables.cumulative_effective_mass_fraction[-1], 1, rtol=0, atol=1e-11)


def _cantilever(tip_mass):
    bodies = {"imu": _body(IMU_CENTROID, tip_mass, IMU_INERTIA * tip_mass / IMU_MASS)}
    return mstmm.Model(parse_model({"bodies": bodies,
                                    "beams": {"bracket": _beam_table(["base", "imu"])}}),
                       kernels="numpy")


def _fe_cantilever(n, nmodes, tip_mass):
    """Clamped at ``from``: per mode the running sum of Γ², and Γ (sign-free: squared)."""
    K, M = _family_beam(n, None)
    M[:6, :6] = 0.0                                       # (the platform's DOFs: clamped)
    M[-6:, -6:] += _mass(tip_mass, IMU_INERTIA * tip_mass / IMU_MASS)
    s = 1 / np.sqrt(np.diag(M[6:, 6:]))
    w2, phi = eigh(K[6:, 6:] * np.outer(s, s), M[6:, 6:] * np.outer(s, s),
                   subset_by_index=[0, nmodes - 1])
    phi = s[:, None] * phi
    nodes = START + np.linspace(0, 1, n + 1)[1:-1, None] * (END - START)
    # the clamped node moves with the base: its mass coupling loads the free DOFs too
    R = np.vstack([rigid_map(START), *(rigid_map(p) for p in nodes), rigid_map(IMU_CENTROID)])
    R[:6] = rigid_map(START) @ np.linalg.inv(rigid_map(START - PLATFORM_CENTROID))
    return np.cumsum((phi.T @ M[6:] @ R) ** 2, axis=0)


def test_cantilever_effective_mass_partial_sums_approach_the_total():
    # A cantilever with a light tip mass: its bending modes take effective mass like
    # 1/β_n² (the remainder after N modes falls like 1/N); the partial sums against the
    # clamped FE model, and the remainder positive, small and falling.
    tip = 0.004
    model = _cantilever(tip)
    tables = model.modal_tables(50000)
    n = len(tables.frequencies_hz)
    meshes = {k: _fe_cantilever(k, n, tip) for k in (16, 32, 64, 128)}
    ref = extrapolated([meshes[k] for k in (32, 64, 128)])
    other = extrapolated([meshes[k] for k in (16, 32, 64)])
    total = np.diag(tables.rigid_mass)
    mine = np.cumsum(tables.effective_mass, axis=0)
    error = np.abs(mine - ref) / total
    spread = np.abs(ref - other) / total
    # measured: within 3e-8 of the total, the FE's own floor (its spread, 3e-8; one
    # partial sum's spread vanishes by chance, so the bound takes each direction's largest)
    assert np.all(error <= 1e-9 + 2 * spread.max(axis=0))
    assert error.max() < 2e-7
    remainder = 1 - tables.cumulative_effective_mass_fraction[-1]   # measured 0.2% to 8%
    assert np.all((remainder > 1e-3) & (remainder < 0.1)), remainder
    assert np.all(np.diff(tables.cumulative_effective_mass_fraction, axis=0) >= 0)


def _cantilever_mode(beta, xi):
    sigma = (np.cosh(beta) + np.cos(beta)) / (np.sinh(beta) + np.sin(beta))
    return (np.cosh(beta * xi) - np.cos(beta * xi)
            - sigma * (np.sinh(beta * xi) - np.sin(beta * xi)))


def test_shape_along_a_cantilever_is_the_closed_form():
    # A bare cantilever (free end): the bending modes in its stiff-free plane against
    # cosh − cos − σ(sinh − sin), mass-normalised by quadrature (∫ ρA φ² = 1).
    length = 0.3
    model = mstmm.Model.from_dict({"bodies": {}, "beams": {"arm": {
        "connects": ["base", "free"], "from": [0, 0, 0], "to": [length, 0, 0],
        "E": E, "nu": NU, "density": RHO, "y_axis": [0, 1, 0],
        "section": {"shape": "rectangle", "width": "12 mm", "height": "4 mm"}}}})
    xi = np.array([0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0])
    area, iy, _, _ = _section()
    # bending in the local xz plane (w, about Iy = the thin direction): the lowest modes
    roots = [brentq(lambda b: np.cos(b) * np.cosh(b) + 1, lo, lo + 2.5)
             for lo in (1.0, 4.0, 7.0)]
    omega = np.array(roots) ** 2 / length**2 * np.sqrt(E * iy / (RHO * area))
    modes = model.mode_shapes(omega[-1] / (2 * np.pi) * 1.001, beam_points=xi)
    assert modes.beams == ("beams.arm",)
    z_modes = np.flatnonzero(np.abs(modes.beam_shapes[:, 0, -1, 2]) >
                             0.5 * np.abs(modes.beam_shapes[:, 0, -1, :3]).max(axis=1))
    assert_allclose(2 * np.pi * modes.frequencies_hz[z_modes], omega, rtol=1e-12)
    # Known limit: the 3rd (β = 7.855) lies 8e-4 (in Ω²) from the 2nd clamped–clamped pole
    # of D (β = 7.853); M_eff = −∂D/∂Ω² there has entries 1e6 times the beam's mass whose
    # quadratic form with the mode cancels to O(1), so its finite-difference rounding
    # leaves the normalisation 1.4e-5 off (measured); the shape itself (its ratios) is exact.
    for k, beta, tol in zip(z_modes, roots, (1e-9, 1e-9, 3e-5)):
        norm = np.sqrt(RHO * area * length * quad(lambda x, b=beta: _cantilever_mode(b, x) ** 2,
                                                  0, 1, epsabs=0, epsrel=1e-13)[0])
        expected = _cantilever_mode(beta, xi) / norm
        shape = modes.beam_shapes[k, 0, :, 2]
        expected *= np.sign(expected[-1] * shape[-1])
        assert_allclose(shape, expected, rtol=0, atol=tol * np.abs(expected).max())
        assert_allclose(shape / shape[-1], expected / expected[-1], rtol=0, atol=1e-9)
        # θy = −w' (the slope), and the other DOFs at rest
        assert_allclose(modes.beam_shapes[k, 0, :, [0, 1, 3, 5]], 0,
                        atol=1e-9 * np.abs(expected).max())
