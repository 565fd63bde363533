"""Oriented mounts (issue 19 §1) against references that share no code with mstmm.

* Random trees whose every mount has random orthonormal axes, against M, C, K
  assembled here with numpy from K_g = Aᵀ diag(k) A (modes 1e-9 with equal
  counts, FRF 1e-8 |H|).
* A rigid rotation of a whole model (positions, inertias and mount axes) leaves
  its natural frequencies unchanged: the rotated model has only oriented mounts,
  the original none.
* Harris (Shock and Vibration Handbook, ch. 3): a body on four mounts inclined
  by θ in a symmetric layout has the decoupled vertical mode
  f = √(4 k_z/m)/2π, k_z = k_a cos²θ + k_r sin²θ (1e-12), and its vertical
  transmissibility is that of an SDOF; a study's ``tilt`` moves θ.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest
from scipy.linalg import eigh
from scipy.spatial.transform import Rotation

import mstmm
from mstmm.studies.parameters import Parameter, apply_values, resolve_leaves
from tests.random_models import random_tree


def _orient(model: dict, seed: int) -> dict:
    """Every mount and spring of ``model`` gets random right-handed orthonormal axes."""
    rng = np.random.default_rng(1000 + seed)
    out = copy.deepcopy(model)
    for joint in out["joints"].values():
        for mount in joint.get("mounts", [joint]):
            mount["axes"] = Rotation.random(random_state=rng).as_matrix().tolist()
    return out


def _skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def _reference(model: dict):
    """M, K, C and the base forcing K_b, C_b, assembled from the dictionary alone."""
    names = list(model["bodies"])
    n = 6 * len(names)
    m, k, c = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    kb, cb = np.zeros((n, 6)), np.zeros((n, 6))
    for i, body in enumerate(model["bodies"].values()):
        m[6 * i:6 * i + 3, 6 * i:6 * i + 3] = body["mass"] * np.eye(3)
        m[6 * i + 3:6 * i + 6, 6 * i + 3:6 * i + 6] = np.array(body["inertia"])
    for joint in model["joints"].values():
        for mount in joint.get("mounts", [joint]):
            a = np.array(mount.get("axes", np.eye(3)))
            p = np.array(mount["at"], float)
            values = {key: np.zeros(6) for key in ("stiffness", "damping")}
            for key in values:
                given = np.array(mount.get(key, np.zeros(3)), float)
                values[key][:len(given)] = given
            mats = {}
            for key, v in values.items():  # the mount's 6x6 in global axes
                g = np.zeros((6, 6))
                g[:3, :3] = a.T @ np.diag(v[:3]) @ a
                g[3:, 3:] = a.T @ np.diag(v[3:]) @ a
                mats[key] = g
            # δ = (motion of side b at p) − (motion of side a at p), any sign will do.
            blocks = []
            for sign, side in zip((-1.0, 1.0), joint["connects"]):
                centre = (np.zeros(3) if side == "base"
                          else np.array(model["bodies"][side]["centroid"], float))
                lever = np.eye(6)
                lever[:3, 3:] = -_skew(p - centre)
                blocks.append((sign, side, lever))
            for s1, b1, l1 in blocks:
                if b1 == "base":
                    continue
                r1 = slice(6 * names.index(b1), 6 * names.index(b1) + 6)
                for s2, b2, l2 in blocks:
                    for key, target, base in (("stiffness", k, kb), ("damping", c, cb)):
                        block = s1 * s2 * l1.T @ mats[key] @ l2
                        if b2 == "base":
                            base[r1] -= block
                        else:
                            r2 = slice(6 * names.index(b2), 6 * names.index(b2) + 6)
                            target[r1, r2] += block
    return m, k, c, kb, cb


@pytest.mark.parametrize("seed", range(8))
def test_random_oriented_trees_match_an_independent_assembly(seed):
    data = _orient(random_tree(seed), seed)
    model = mstmm.Model.from_dict(data)
    m, k, c, kb, cb = _reference(data)
    expected = np.sqrt(np.abs(eigh(k, m, eigvals_only=True))) / (2 * np.pi)
    # A band edge midway between two reference modes, so the counts are unambiguous.
    cut = 0.5 * (expected[-8] + expected[-7])
    found = model.natural_frequencies(cut)
    below = expected[expected < cut]
    assert len(found) == len(below)
    np.testing.assert_allclose(found, below, rtol=1e-9, atol=0)
    freq = np.geomspace(0.5, 3000.0, 60)
    h = model.base_response(freq)                        # (nf, nbodies, 6, 6)
    reference = _frf(data, m, k, c, kb, cb, 2 * np.pi * freq).reshape(h.shape)
    # Element-wise 1e-8 |H| (a 1e-14 floor of the column's largest value for exact zeros).
    scale = np.abs(reference).max(axis=(1, 2), keepdims=True)
    assert np.all(np.abs(h - reference) <= 1e-8 * np.maximum(np.abs(reference), 1e-6 * scale))
    assert np.all(np.abs(h - reference) <= 1e-8 * np.abs(reference) + 1e-14 * scale)


def _frf(data, m, k, c, kb, cb, omega):
    """Centroid motion per unit base motion, (nf, 6n, 6).

    Below ω² = ‖K‖/‖M‖ the motion is solved relative to the rigid base motion
    x_r (which strains no mount): (K − Ω²M + iΩC) y = Ω² M x_r, x = x_r + y, so
    that the small parts of x keep their digits; above, x directly.  One step of
    iterative refinement with the residual in extended precision."""
    w = omega[:, None, None]
    dynamic = k[None] - w ** 2 * m[None] + 1j * w * c[None]
    rigid = np.vstack([np.block([[np.eye(3), -_skew(np.array(b["centroid"], float))],
                                 [np.zeros((3, 3)), np.eye(3)]])
                       for b in data["bodies"].values()])
    low = (omega ** 2 < np.linalg.norm(k) / np.linalg.norm(m))[:, None, None]
    rhs = np.where(low, w ** 2 * (m @ rigid)[None], kb[None] + 1j * w * cb[None])
    y = np.linalg.solve(dynamic, rhs)
    residual = rhs.astype(np.clongdouble) - dynamic.astype(np.clongdouble) @ y
    y = y + np.linalg.solve(dynamic, residual.astype(complex))
    return np.where(low, rigid[None] + y, y)


def _rotated(model: dict, q: np.ndarray) -> dict:
    """The whole model turned rigidly by q about the origin (the base with it)."""
    out = copy.deepcopy(model)
    for body in out["bodies"].values():
        body["centroid"] = (q @ np.array(body["centroid"])).tolist()
        body["inertia"] = (q @ np.array(body["inertia"]) @ q.T).tolist()
    for joint in out["joints"].values():
        for mount in joint.get("mounts", [joint]):
            mount["at"] = (q @ np.array(mount["at"])).tolist()
            mount["axes"] = (np.array(mount.get("axes", np.eye(3))) @ q.T).tolist()
    return out


@pytest.mark.parametrize("seed", range(4))
def test_turning_a_whole_model_leaves_its_modes(seed):
    data = random_tree(40 + seed)
    q = Rotation.random(random_state=seed).as_matrix()
    plain = mstmm.Model.from_dict(data)
    turned = mstmm.Model.from_dict(_rotated(data, q))
    assert all(m.oriented for j in turned.spec.joints for m in j.mounts)
    f0 = plain.natural_frequencies(1500.0)
    np.testing.assert_allclose(turned.natural_frequencies(1500.0), f0, rtol=1e-9)
    # Mount deflections are in the mount's own axes, so they do not change either.
    names = [n for n in mstmm.analyses.frequency.mount_response.mount_names(plain.spec)][:6]
    freq = np.array([3.0, 40.0, 300.0])
    a = plain.frf(freq, excite="base.y", response=names)
    # Base y of the original model is base (q e_y) of the turned one: combine columns.
    from mstmm.analyses.frequency.mount_response import mount_deflection
    from mstmm.analyses.selection import parse_mount_response
    points = [parse_mount_response(n, turned.spec) for n in names]
    bodies = sorted({s for p in points for s in p.sides if s != "base"})
    omega = 2 * np.pi * freq
    turned_h = np.zeros((len(freq), len(names)), complex)
    for j in range(3):
        x = turned.riccati.base_response(omega, bodies=bodies, columns=[j])[..., 0]
        turned_h += q[j, 1] * mount_deflection(x, bodies, points, j)
    np.testing.assert_allclose(turned_h, a,
                               rtol=1e-9, atol=1e-12)


def _four_inclined(theta: float, k_axial: float, k_radial: float, mass: float,
                   explicit_axes: bool = False) -> dict:
    """Four mounts at 45°, 135°, ... in the plane z = -0.04 below the centroid, each with
    its axis inclined by θ from vertical towards the centre line."""
    mounts = []
    for phi in np.radians([45.0, 135.0, 225.0, 315.0]):
        radial = np.array([np.cos(phi), np.sin(phi), 0.0])
        axis = np.cos(theta) * np.array([0, 0, 1.0]) - np.sin(theta) * radial
        mount = {"at": (0.08 * radial + [0, 0, -0.04]).tolist()}
        if explicit_axes:   # local x tangential, z the axis
            x = np.array([-np.sin(phi), np.cos(phi), 0.0])
            mount["axes"] = [x.tolist(), np.cross(axis, x).tolist(), axis.tolist()]
            mount["stiffness"] = [k_radial, k_radial, k_axial]
        else:
            mount["axis"] = (2.5 * axis).tolist()        # any length
            mount["stiffness"] = {"axial": k_axial, "radial": k_radial}
        mounts.append(mount)
    return {"bodies": {"imu": {"mass": mass, "centroid": [0, 0, 0],
                               "inertia": [4e-3, 5e-3, 6e-3]}},
            "joints": {"iso": {"connects": ["imu", "base"], "mounts": mounts}}}


def _vertical(theta, k_axial, k_radial, mass):
    return np.sqrt(4 * (k_axial * np.cos(theta) ** 2 + k_radial * np.sin(theta) ** 2)
                   / mass) / (2 * np.pi)


@pytest.mark.parametrize(("theta_deg", "explicit"), [(0.0, False), (20.0, False), (35.0, True),
                                                     (60.0, False)])
def test_harris_four_inclined_mounts_vertical_mode(theta_deg, explicit):
    theta, ka, kr, mass = np.radians(theta_deg), 2.0e5, 5.0e4, 1.3
    model = mstmm.Model.from_dict(_four_inclined(theta, ka, kr, mass, explicit))
    expected = _vertical(theta, ka, kr, mass)
    found = model.natural_frequencies(5 * expected)
    assert np.min(np.abs(found / expected - 1)) < 1e-12
    # The vertical mode is decoupled: base z drives the body along z alone, as an SDOF.
    freq = np.array([0.3, 0.7, 1.4, 3.0]) * expected
    h = model.base_response(freq, damped=False)[:, 0, :, 2]
    ratio = 1 / (1 - (freq / expected) ** 2)
    np.testing.assert_allclose(h[:, 2].real, ratio, rtol=1e-10)
    assert np.max(np.abs(np.delete(h, 2, axis=1))) < 1e-10


def test_tilt_parameter_moves_the_inclination():
    theta0, ka, kr, mass = np.radians(20.0), 2.0e5, 5.0e4, 1.3
    spec = mstmm.Model.from_dict(_four_inclined(theta0, ka, kr, mass, True)).spec
    parameter = Parameter("tilt", "joints.iso.mounts[*].tilt[0]", "value").resolve(spec, "p")
    assert parameter.dimension == "angle" and len(parameter.leaves) == 4
    delta = np.radians([-20.0, 0.0, 15.0, 40.0])
    values = resolve_leaves(spec, [parameter], delta[:, None])
    for point, d in enumerate(delta):
        tilted = mstmm.Model(apply_values(spec, values, point))
        # Rodrigues: the axis turned about the tangent x by d (x × z = −y).
        mount = spec.joints[0].mounts[0]
        x, y, z = mount.axes
        new_z = np.cos(d) * z - np.sin(d) * y
        theta = np.arccos(new_z[2])
        expected = _vertical(theta, ka, kr, mass)
        # +d about the counter-clockwise tangent turns the axis outwards: θ0 − d.
        assert np.isclose(theta, abs(theta0 - d), rtol=0, atol=1e-12)
        found = tilted.natural_frequencies(5 * expected)
        assert np.min(np.abs(found / expected - 1)) < 1e-12


def test_tilt_cannot_be_scaled():
    spec = mstmm.Model.from_dict(_four_inclined(0.3, 2e5, 5e4, 1.0, True)).spec
    with pytest.raises(mstmm.errors.ModelError, match="cannot be scaled"):
        Parameter("t", "joints.iso.mounts[*].tilt[0]", "scale").resolve(spec, "parameters[0]")


def test_models_without_axes_are_unchanged_by_identity_axes():
    data = random_tree(7)
    with_identity = copy.deepcopy(data)
    for joint in with_identity["joints"].values():
        for mount in joint.get("mounts", [joint]):
            mount["axes"] = np.eye(3).tolist()
    a, b = mstmm.Model.from_dict(data), mstmm.Model.from_dict(with_identity)
    freq = np.geomspace(1, 2000, 30)
    assert np.array_equal(a.base_response(freq), b.base_response(freq))
