"""Rubber isolators: hysteretic loss factor and stiffness / loss factor tabulated against
frequency, against the Newton–Euler direct solve with the same complex stiffness."""

import copy

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

import mstmm
from mstmm.errors import ModelError, SolverError
from random_models import random_tree

FREQ_HZ = np.geomspace(0.1, 5000, 400)

RUBBER = {"frequency_hz": [1.0, 20.0, 200.0, 2000.0],
          "values": [[1.0e5, 3.0e5, 1.0e5], [1.2e5, 3.5e5, 1.2e5], [1.6e5, 4.6e5, 1.5e5],
                     [2.4e5, 6.5e5, 2.2e5]]}
LOSS = {"frequency_hz": [1.0, 100.0, 3000.0], "values": [[0.08] * 3, [0.15] * 3, [0.25] * 3]}


def rubber_model(seed=3):
    data = random_tree(seed, nbodies=4, base_connections=1)
    data["joints"]["rubber"] = {"connects": ["b0", "base"], "mounts": [
        {"at": [x, -0.05, z], "stiffness": copy.deepcopy(RUBBER), "loss_factor": copy.deepcopy(LOSS)}
        for x, z in ((0.07, 0.06), (-0.07, 0.06), (0.0, -0.08))]}
    # and a hysteretic hinge between two bodies
    hinge = data["joints"]["j2"]
    for mount in hinge.get("mounts", [hinge]):
        mount["loss_factor"] = [0.12] * len(mount["stiffness"])
    return mstmm.Model.from_dict(data)


def test_loss_factor_and_tables_match_newton_euler():
    model = rubber_model()
    ours = model.base_response(FREQ_HZ)
    reference = model.base_response(FREQ_HZ, method="newton-euler")
    excess = np.abs(ours - reference) - (1e-8 * np.abs(reference) + 1e-12)
    assert excess.max() <= 0
    # The plain form shares the same joint impedance; it is checked in its range.
    low = FREQ_HZ[FREQ_HZ < 50]
    plain = model.base_response(low, method="mstmm-plain")
    assert_allclose(plain, model.base_response(low, method="newton-euler"), rtol=1e-7,
                    atol=1e-12)


def test_tables_interpolate_log_log_and_hold_their_end_values():
    model = rubber_model()
    mount = next(j for j in model.spec.joints if j.name == "rubber").mounts[0]
    k = mount.dynamic_stiffness(2 * np.pi * np.array([0.1, 20.0, np.sqrt(20 * 200), 1e4]))
    f1, f2 = 20.0, 200.0
    k1, k2, eta1 = 3.5e5, 4.6e5, 0.08 + (0.15 - 0.08) * np.log(np.sqrt(20 * 200)) / np.log(100)
    expected_mid = np.sqrt(k1 * k2)  # log-log midpoint
    assert k[0, 1].real == pytest.approx(3.0e5)                 # below the table: first row
    assert k[1, 1] == pytest.approx(3.5e5 * (1 + 1j * (0.08 + 0.07 * np.log(20) / np.log(100))))
    assert k[2, 1].real == pytest.approx(expected_mid, rel=1e-12)
    assert k[2, 1].imag == pytest.approx(expected_mid * eta1, rel=1e-12)
    assert k[3, 1] == pytest.approx(6.5e5 * (1 + 0.25j))       # above the table: last row
    del f1, f2


def test_natural_frequencies_with_tabulated_stiffness_solve_the_nonlinear_problem():
    """Each root ω satisfies det(Re K(ω) − ω² M) = 0: ω² is an eigenvalue of the pencil
    frozen at ω (checked with eigh, independently of the count)."""
    model = rubber_model()
    found = model.natural_frequencies(2000)
    ne = model.newton_euler
    for f in found:
        k = ne.dynamic_stiffness(np.array([2 * np.pi * f]), damped=False)[0].real
        eig = np.sqrt(scipy.linalg.eigh(k, ne.mass, eigvals_only=True)) / (2 * np.pi)
        assert np.min(np.abs(eig - f)) < 1e-9 * f
    with pytest.raises(SolverError, match="tabulated"):
        model.natural_frequencies(2000, method="newton-euler")


def test_table_errors():
    data = {"bodies": {"b": {"mass": 1.0, "centroid": [0, 0, 0], "inertia": [1e-3] * 3}},
            "joints": {"j": {"connects": ["b", "base"], "at": [0, 0, 0],
                             "stiffness": {"frequency_hz": [10, 5], "values": [[1e5] * 6] * 2}}}}
    with pytest.raises(ModelError, match="joints.j.stiffness.frequency_hz.*increasing"):
        mstmm.Model.from_dict(data)
    data["joints"]["j"]["stiffness"] = {"frequency_hz": [10, 50], "values": [[1e5] * 6]}
    with pytest.raises(ModelError, match="one row per frequency"):
        mstmm.Model.from_dict(data)
    data["joints"]["j"]["stiffness"] = [1e5] * 6
    data["joints"]["j"]["loss_factor"] = ["0.1 N"] * 6
    with pytest.raises(ModelError, match="loss_factor\\[0\\]"):
        mstmm.Model.from_dict(data)
