"""MSTMM (Riccati and plain) against the independent Newton–Euler model."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

import mstmm
from random_models import random_tree

FREQ_HZ = np.geomspace(0.1, 5000, 500)


def assert_frf_close(actual, reference, rtol=1e-8, atol=1e-12):
    """The issue's accuracy target, |H − H_ref| ≤ rtol |H_ref| + atol, element-wise."""
    excess = np.abs(actual - reference) - (rtol * np.abs(reference) + atol)
    worst = np.unravel_index(np.argmax(excess), excess.shape)
    assert excess.max() <= 0, (f"worst at {worst}: {actual[worst]} vs {reference[worst]}")


def test_paper_one_dof_example_matches_closed_form():
    """Section 2 of the paper: mass on a spring-damper on a moving base."""
    m, k, d = 2.5, 4.0e5, 35.0
    model = mstmm.Model.from_dict({
        "bodies": {"mass": {"mass": m, "centroid": [0, 0, 0], "inertia": [1e-2, 1e-2, 1e-2]}},
        "joints": {"hinge": {"connects": ["mass", "base"], "at": [0, 0, 0],
                             "stiffness": [k, k, k, 1e3, 1e3, 1e3],
                             "damping": [d, d, d, 0, 0, 0]}}})
    omega = 2 * np.pi * FREQ_HZ
    closed_form = (k + 1j * omega * d) / (k - m * omega**2 + 1j * omega * d)
    for method in mstmm.METHODS:
        h = model.frf(FREQ_HZ, "base.y", "mass.y", method=method)
        assert_allclose(h, closed_form, rtol=1e-12, atol=0, err_msg=method)


@given(seed=st.integers(0, 2**32 - 1))
def test_riccati_matches_newton_euler_on_random_trees(seed):
    model = mstmm.Model.from_dict(random_tree(seed))
    ricatti = model.base_response(FREQ_HZ)
    reference = model.base_response(FREQ_HZ, method="newton-euler")
    assert_frf_close(ricatti, reference)


@pytest.mark.parametrize("seed", range(6))
def test_deep_chains_and_two_base_connections(seed):
    model = mstmm.Model.from_dict(random_tree(seed, nbodies=8, chain=True, base_connections=2))
    assert model.forest[0].depth >= 4
    assert_frf_close(model.base_response(FREQ_HZ),
                     model.base_response(FREQ_HZ, method="newton-euler"))


@pytest.mark.parametrize("seed", range(6))
def test_plain_matches_newton_euler_in_its_range(seed):
    """The plain form is exact in exact arithmetic: on shallow trees at low frequency
    it meets the same target (its range of validity, see test_plain_precision)."""
    model = mstmm.Model.from_dict(random_tree(seed, nbodies=3))
    f = np.geomspace(0.1, 200, 200)
    assert_frf_close(model.base_response(f, method="mstmm-plain"),
                     model.base_response(f, method="newton-euler"))


def test_bundled_example_matches_newton_euler():
    model = mstmm.load(mstmm.example_path())
    responses = [f"{b}.{d}" for b in model.spec.bodies for d in ("x", "y", "z", "rx", "ry", "rz")]
    responses += [f"platform.{p}.y" for p in model.spec.bodies["platform"].points]
    low = FREQ_HZ[FREQ_HZ <= 100]  # the plain form's range on this model (test_plain_precision)
    for excite in ("base.x", "base.y", "base.rz"):
        for method, f in (("mstmm", FREQ_HZ), ("mstmm-plain", low)):
            h = model.frf(f, excite, responses, method=method)
            assert_frf_close(h, model.frf(f, excite, responses, method="newton-euler"))


def test_independent_trees_meeting_only_at_the_base():
    """Two instruments on one vehicle: each tree is solved on its own."""
    a, b = random_tree(1, nbodies=3), random_tree(2, nbodies=4)
    merged = {"bodies": {**{f"a_{k}": v for k, v in a["bodies"].items()},
                         **{f"b_{k}": v for k, v in b["bodies"].items()}},
              "joints": {}}
    for prefix, tree in (("a_", a), ("b_", b)):
        for name, joint in tree["joints"].items():
            joint = dict(joint)
            joint["connects"] = [c if c == "base" else prefix + c for c in joint["connects"]]
            merged["joints"][prefix + name] = joint
    model = mstmm.Model.from_dict(merged)
    assert len(model.forest) == 2
    alone = mstmm.Model.from_dict(b).frf(FREQ_HZ, "base.z", "b2.ry")
    assert_allclose(model.frf(FREQ_HZ, "base.z", "b_b2.ry"), alone, rtol=1e-12, atol=0)
    assert_frf_close(model.base_response(FREQ_HZ),
                     model.base_response(FREQ_HZ, method="newton-euler"))
