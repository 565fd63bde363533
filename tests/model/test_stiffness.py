"""Isolator-group stiffness about the carried centre of mass, and the elastic centre."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import eigh
from scipy.spatial.transform import Rotation

import mstmm
from mstmm.model.stiffness import isolator_stiffness
from mstmm.solvers import NewtonEulerModel


def _block(mounts, centroid=(0.0, 0.0, 0.0), mass=3.0, inertia=(0.02, 0.03, 0.04)):
    return {"bodies": {"imu": {"mass": mass, "centroid": list(centroid),
                               "inertia": list(inertia)}},
            "joints": {"iso": {"connects": ["base", "imu"], "mounts": mounts}}}


def test_single_body_matches_newton_euler_stiffness():
    """Random oriented 6-value mounts: K about the CoM is the body's Newton–Euler K
    (assembled independently, about the body centroid); at the elastic centre the
    coupling block of the same mounts, moved centroid, is symmetric."""
    rng = np.random.default_rng(7)
    mounts = [{"at": rng.uniform(-0.1, 0.1, 3).tolist(),
               "stiffness": rng.uniform(1e4, 9e4, 6).tolist(),
               "axes": Rotation.random(random_state=rng.integers(1 << 30)).as_matrix().tolist()}
              for _ in range(5)]
    centroid = [0.01, -0.02, 0.03]
    model = mstmm.Model.from_dict(_block(mounts, centroid))
    group = model.isolator_stiffness()["iso"]
    expected = NewtonEulerModel(model.spec).stiffness
    np.testing.assert_allclose(group.stiffness, expected, rtol=0, atol=1e-12 * abs(expected).max())
    assert group.carried_mass_kg == 3.0
    np.testing.assert_allclose(group.centre_of_mass_m, centroid, atol=1e-15)
    moved = NewtonEulerModel(mstmm.Model.from_dict(
        _block(mounts, group.elastic_centre_m.tolist())).spec).stiffness
    ktr = moved[:3, 3:]
    np.testing.assert_allclose(ktr, ktr.T, atol=1e-10 * abs(moved).max())
    np.testing.assert_allclose(group.offset_m, group.elastic_centre_m - np.array(centroid))
    assert group.coupling_at_centre_of_mass > 1e-3 and not group.decoupled


# Harris' Shock and Vibration Handbook, ch. 3: a rigid body on four equal mounts at
# (±a, ±b, -h) below its centre of mass (two vertical planes of symmetry).
A, B, H, M = 0.12, 0.08, 0.05, 4.0
KX, KY, KZ = 3e4, 5e4, 8e4
I_XX, I_YY, I_ZZ = 0.03, 0.05, 0.06


def _harris():
    mounts = [{"at": [sx * A, sy * B, -H], "stiffness": [KX, KY, KZ]}
              for sx in (-1, 1) for sy in (-1, 1)]
    return mstmm.Model.from_dict(_block(mounts, mass=M, inertia=(I_XX, I_YY, I_ZZ)))


def test_harris_four_mounts_stiffness_and_modes():
    model = _harris()
    group = model.isolator_stiffness()["iso"]
    k = group.stiffness
    # Entries written out by hand: u = θ × r at each mount, r = (±a, ±b, -h).
    assert k[2, 2] == pytest.approx(4 * KZ, rel=1e-14)
    assert k[0, 4] == pytest.approx(-4 * KX * H, rel=1e-14)
    assert k[1, 3] == pytest.approx(4 * KY * H, rel=1e-14)
    assert k[4, 4] == pytest.approx(4 * (KX * H**2 + KZ * A**2), rel=1e-14)
    assert k[3, 3] == pytest.approx(4 * (KY * H**2 + KZ * B**2), rel=1e-14)
    np.testing.assert_allclose(group.elastic_centre_m, [0, 0, -H], atol=1e-14)
    assert group.decoupled
    f = model.natural_frequencies(1e4)
    vertical = np.sqrt(4 * KZ / M) / (2 * np.pi)                 # Harris eq. 3.x
    x_beta = np.sqrt(eigh([[4 * KX, -4 * KX * H], [-4 * KX * H, 4 * (KX * H**2 + KZ * A**2)]],
                          np.diag([M, I_YY]), eigvals_only=True)) / (2 * np.pi)
    y_alpha = np.sqrt(eigh([[4 * KY, 4 * KY * H], [4 * KY * H, 4 * (KY * H**2 + KZ * B**2)]],
                           np.diag([M, I_XX]), eigvals_only=True)) / (2 * np.pi)
    yaw = np.sqrt(4 * (KX * B**2 + KY * A**2) / I_ZZ) / (2 * np.pi)
    expected = np.sort(np.r_[vertical, x_beta, y_alpha, yaw])
    np.testing.assert_allclose(f, expected, rtol=1e-9)


@pytest.mark.parametrize("ratio", [0.1, 0.5, 1.0, 3.0, 12.0])
def test_matched_layout_is_block_diagonal_for_any_ratio(ratio):
    """Eight axisymmetric mounts at the corners of a box around the CoM, axes at the
    CoM: each couples by −k_r [p]× only (its axial part has n ∥ p), and Σ p = 0."""
    centre = np.array([0.02, 0.1, -0.01])
    half = np.array([0.09, 0.06, 0.04])
    corners = [centre + half * np.array(s) for s in np.ndindex(2, 2, 2)
               for s in [np.array(s) * 2 - 1]]
    mounts = [{"at": p.tolist(), "axis": (centre - p).tolist(),
               "stiffness": {"axial": 2e4 * ratio, "radial": 2e4}} for p in corners]
    group = mstmm.Model.from_dict(_block(mounts, centre.tolist())).isolator_stiffness()["iso"]
    k = group.stiffness
    assert abs(k[:3, 3:]).max() < 1e-12 * abs(k).max()
    assert group.coupling_at_centre_of_mass < 1e-12 and group.decoupled
    np.testing.assert_allclose(group.offset_m, 0, atol=1e-14)
    # the same mounts about a centre of mass 1 cm higher are coupled
    high = mstmm.Model.from_dict(_block(mounts, (centre + [0, 0, 0.01]).tolist()))
    shifted = high.isolator_stiffness()["iso"]
    assert shifted.coupling_at_centre_of_mass > 1e-3
    np.testing.assert_allclose(shifted.offset_m, [0, 0, -0.01], atol=1e-14)


def test_carried_side_of_a_chain_and_unknown_joint():
    data = {"bodies": {"a": {"mass": 1.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]},
                       "b": {"mass": 3.0, "centroid": [0, 0, 0.4], "inertia": [1, 1, 1]}},
            "joints": {"ja": {"connects": ["base", "a"], "at": [0, 0, 0],
                              "stiffness": [1e4] * 6},
                       "jb": {"connects": ["a", "b"], "at": [0, 0, 0.2],
                              "stiffness": [1e4] * 6}}}
    model = mstmm.Model.from_dict(data)
    groups = isolator_stiffness(model.spec)
    assert groups["ja"].carried_mass_kg == 4.0
    np.testing.assert_allclose(groups["ja"].centre_of_mass_m, [0, 0, 0.3], atol=1e-15)
    # the carried inertia about the CoM: two unit tensors plus parallel-axis terms
    np.testing.assert_allclose(groups["ja"].inertia_kg_m2,
                               np.diag([2 + 1 * 0.09 + 3 * 0.01] * 2 + [2]), atol=1e-14)
    assert groups["jb"].carried_mass_kg == 3.0
    with pytest.raises(mstmm.errors.ModelError, match="unknown joint 'nope'"):
        isolator_stiffness(model.spec, ["nope"])


def test_check_prints_and_writes_the_stiffness():
    """``mstmm check`` (text and --json) carries the same numbers as the API."""
    import json

    from typer.testing import CliRunner

    from mstmm.cli import app
    path = str(mstmm.example_path())
    runner = CliRunner()
    out = runner.invoke(app, ["check", path, "--json"])
    assert out.exit_code == 0, out.output
    groups = json.loads(out.output)["isolator_stiffness"]
    api = mstmm.load(path).isolator_stiffness()
    assert set(groups) == set(api)
    for name, group in api.items():
        assert groups[name]["stiffness_6x6"] == group.stiffness.tolist()
        assert groups[name]["elastic_centre_offset_m"] == group.offset_m.tolist()
        assert groups[name]["decoupled"] is group.decoupled
    text = runner.invoke(app, ["check", path])
    assert text.exit_code == 0 and "6x6 platform_isolators" in text.output
    assert "elastic centre" in text.output
