"""Static overload against K⁻¹F of the Newton–Euler model (dense solve)."""

import numpy as np
import pytest
from hypothesis import given, strategies as st

import mstmm
from mstmm.analyses.time.overload import static_overload
from mstmm.errors import ModelError, SelectionError
from mstmm.model import parse_model
from mstmm.solvers import NewtonEulerModel
from random_models import random_tree

G = 9.80665


@given(st.integers(0, 10_000), st.sampled_from(["x", "y", "z", "rx", "base.ry", "rz"]))
def test_static_matches_dense_newton_euler(seed, axis):
    spec = mstmm.Model.from_dict(random_tree(seed)).spec
    result = static_overload(spec, 15 * G, axis)
    ne = NewtonEulerModel(spec)
    a = np.zeros(6)
    a[mstmm.model.DOFS.index(axis.split(".")[-1])] = 15 * G
    expected = np.linalg.solve(ne.stiffness, -ne.mass @ ne.rigid_motion @ a).reshape(-1, 6)
    scale = np.abs(expected).max()
    np.testing.assert_allclose(result.displacement, expected, rtol=1e-9, atol=1e-9 * scale)
    # Mount deflections: first body of connects relative to the second = −(NE incidence).
    delta = -(ne.incidence @ expected.ravel()).reshape(-1, 6)[:, :3]
    np.testing.assert_allclose(result.mounts.peak_deflection, np.abs(delta), rtol=1e-9,
                               atol=1e-9 * np.abs(delta).max())


def test_bodies_lag_the_base():
    model = mstmm.load(mstmm.example_path())
    result = static_overload(model.spec, 15 * G, "y")
    assert np.all(result.displacement[:, 1] < 0)
    data = result.to_dict()
    assert set(data["bodies"]) == set(model.spec.bodies)
    assert len(data["bodies"]["platform"]["displacement"]) == 6
    assert all(len(m["peak_deflection_m"]) == 3 for m in data["mounts"].values())


def test_mechanism_is_a_model_error():
    # Three collinear 3-value mounts: free rotation about their line (x).
    data = {"bodies": {"m": {"mass": 1.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
            "joints": {"k": {"connects": ["base", "m"], "mounts": [
                {"at": [x, 0, 0], "stiffness": [1e5, 1e5, 1e5]} for x in (-0.1, 0.0, 0.1)]}}}
    spec = parse_model(data)
    with pytest.raises(ModelError, match="rx"):
        static_overload(spec, G, "y")


def test_bad_axis():
    spec = mstmm.load(mstmm.example_path()).spec
    with pytest.raises(SelectionError, match="unknown axis"):
        static_overload(spec, G, "w")
