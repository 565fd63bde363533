"""The modal_decoupling study metric against hand-computed energy fractions and scipy."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

import mstmm
from mstmm.errors import ModelError
from mstmm.model.writer import model_to_toml
from mstmm.studies import Study

A, B, H, M = 0.12, 0.08, 0.05, 4.0
INERTIA = np.array([0.03, 0.05, 0.06])
K = [3e4, 5e4, 8e4]
C = [20.0, 30.0, 50.0]
FACTORS = [1.0, 3.0]   # the first mount's stiffness: symmetric, then not


def _data(factor=1.0):
    mounts = [{"at": [sx * A, sy * B, -H], "stiffness": [k * (factor if i == 0 else 1.0)
                                                          for k in K], "damping": C}
              for i, (sx, sy) in enumerate([(-1, -1), (-1, 1), (1, -1), (1, 1)])]
    return {"bodies": {"imu": {"mass": M, "centroid": [0, 0, 0], "inertia": INERTIA.tolist()}},
            "joints": {"iso": {"connects": ["base", "imu"], "mounts": mounts}}}


def _skew(r):
    return np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])


def _by_hand(factor):
    """K, C by hand; kinetic-energy fractions m φ² / (J θ) θ of eigh(K, M); the pencil."""
    mass = np.diag(np.r_[[M] * 3, INERTIA])
    k = np.zeros((6, 6))
    c = np.zeros((6, 6))
    for mount in _data(factor)["joints"]["iso"]["mounts"]:
        t = np.hstack([np.eye(3), -_skew(np.array(mount["at"]))])
        k += t.T @ np.diag(mount["stiffness"]) @ t
        c += t.T @ np.diag(mount["damping"]) @ t
    w2, phi = scipy.linalg.eigh(k, mass)
    energy = (phi * (mass @ phi)).T                     # (mode, dof), rows sum to 1
    lam = scipy.linalg.eigvals(np.block([[np.zeros((6, 6)), np.eye(6)],
                                         [-np.linalg.solve(mass, k), -np.linalg.solve(mass, c)]]))
    lam = lam[lam.imag > 0]
    lam = lam[np.argsort(np.abs(lam))]
    return energy, -lam.real / np.abs(lam), lam.imag / (2 * np.pi)


def test_sweep_gives_the_energy_fractions_and_damping(tmp_path):
    path = tmp_path / "m.toml"
    path.write_text(model_to_toml(mstmm.Model.from_dict(_data()).spec))
    result = Study.from_dict({
        "model": str(path),
        "parameters": [{"name": "k0", "mode": "scale", "values": FACTORS,
                        "path": "joints.iso.mounts[0].stiffness"}],
        "metrics": [{"kind": "modal_decoupling", "first": 6}]}).run(workers=1)
    for point, factor in enumerate(FACTORS):
        r = result.isel(point=point)
        energy, zeta, damped = _by_hand(factor)
        assert_allclose(r.kinetic_energy_fraction, energy, atol=1e-9)
        assert_allclose(r.direction_decoupling, energy.max(axis=1), atol=1e-9)
        assert_allclose(r.damping_ratio, zeta, rtol=1e-9)
        assert_allclose(r.damped_frequency_hz, damped, rtol=1e-9)
    # symmetric layout: the vertical mode is fully decoupled; the stiffened mount couples it
    assert np.max(result.isel(point=0).direction_decoupling) == pytest.approx(1.0, abs=1e-12)
    assert np.max(result.isel(point=1).direction_decoupling) < 0.999


def test_bad_first_is_refused(tmp_path):
    path = tmp_path / "m.toml"
    path.write_text(model_to_toml(mstmm.Model.from_dict(_data()).spec))
    with pytest.raises(ModelError, match="metrics\\[0\\].first"):
        Study.from_dict({"model": str(path),
                         "parameters": [{"name": "k0", "mode": "scale", "values": [1.0],
                                         "path": "joints.iso.mounts[0].stiffness"}],
                         "metrics": [{"kind": "modal_decoupling", "first": 7}]})


def test_tune_bounds_the_decoupling_from_below(tmp_path):
    """Stiffening one mount couples every mode; tuning its stiffness so that the third
    mode (yaw in the symmetric layout) is 99.99 % decoupled recovers the symmetric
    layout (factor 1)."""
    from mstmm.studies.tune import tune
    path = tmp_path / "m.toml"
    path.write_text(model_to_toml(mstmm.Model.from_dict(_data()).spec))
    result = tune(Study.from_dict({
        "model": str(path),
        "parameters": [{"name": "k0", "mode": "scale", "bounds": [0.5, 4.0],
                        "path": "joints.iso.mounts[0].stiffness"}],
        "metrics": [{"kind": "modal_decoupling", "first": 6}],
        "tune": {"start": {"k0": 2.0},
                 "targets": [{"variable": "direction_decoupling", "select": {"mode": 3},
                              "at_least": 0.9999}]}}))
    assert result.success
    energy, *_ = _by_hand(result.parameters["k0"])
    assert energy.max(axis=1)[2] >= 0.9999 * (1 - 1e-3)
    assert abs(result.parameters["k0"] - 1.0) < 0.05
