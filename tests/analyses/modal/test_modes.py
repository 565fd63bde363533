"""Natural frequencies by the Wittrick–Williams count and mode shapes by MSTMM inverse
iteration, against scipy.linalg.eigh(K, M) of the Newton–Euler model."""

import copy

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

import mstmm
from mstmm.analyses.modal.modes import bisect_natural_frequencies
from random_models import random_tree


def eigh_frequencies(model, max_hz):
    return model.natural_frequencies(max_hz, method="newton-euler")


@given(seed=st.integers(0, 2**32 - 1))
def test_every_natural_frequency_below_5_khz_is_found(seed):
    model = mstmm.Model.from_dict(random_tree(seed))
    found = model.natural_frequencies(5000)
    reference = eigh_frequencies(model, 5000)
    assert len(found) == len(reference)
    assert_allclose(found, reference, rtol=1e-9, atol=0)


def test_bundled_example_modes():
    model = mstmm.load(mstmm.example_path())
    assert_allclose(model.natural_frequencies(3000), eigh_frequencies(model, 3000),
                    rtol=1e-9, atol=0)


def single_body(stiffness, inertia=(2e-3, 2e-3, 2e-3)):
    return {"bodies": {"cube": {"mass": 1.5, "centroid": [0, 0, 0], "inertia": list(inertia)}},
            "joints": {"spring": {"connects": ["cube", "base"], "at": [0, 0, 0],
                                  "stiffness": list(stiffness)}}}


def test_exactly_repeated_roots_have_their_multiplicity():
    """An isotropic body on an isotropic spring: two roots, each of multiplicity 3."""
    model = mstmm.Model.from_dict(single_body([6e5] * 3 + [8e2] * 3))
    found = model.natural_frequencies(1000)
    translation = np.sqrt(6e5 / 1.5) / (2 * np.pi)
    rotation = np.sqrt(8e2 / 2e-3) / (2 * np.pi)
    assert_allclose(found, sorted([translation] * 3 + [rotation] * 3), rtol=1e-12)


def twin_gyros(mass_perturbation=0.0):
    """Two identical gyros on one hinge point: their antiphase modes leave the platform
    still, so each is a system mode exactly at a clamped-subtree frequency, where the
    gyro's pivot block is singular."""
    gyro = {"mass": 0.6, "centroid": [0.02, 0.11, 0.01],
            "inertia": [[5e-4, 2e-5, 0], [2e-5, 6e-4, 1e-5], [0, 1e-5, 4.5e-4]]}
    hinge = {"at": [0.015, 0.1, 0.0], "stiffness": [5e6, 7e6, 6e6, 2e3, 2.5e3, 1.8e3]}
    other = copy.deepcopy(gyro)
    other["mass"] *= 1 + mass_perturbation
    return {"bodies": {
        "platform": {"mass": 2.0, "centroid": [0.0, 0.1, 0.0], "inertia": [5e-3, 6e-3, 7e-3]},
        "gyro_a": gyro, "gyro_b": other},
        "joints": {
            "hinge_a": {"connects": ["gyro_a", "platform"], **hinge},
            "hinge_b": {"connects": ["gyro_b", "platform"], **hinge},
            "isolators": {"connects": ["platform", "base"], "mounts": [
                {"at": [x, 0.07, z], "stiffness": [4e4, 1.5e5, 4e4]}
                for x, z in ((0.06, 0.05), (-0.06, 0.05), (-0.06, -0.05), (0.06, -0.04))]}}}


def test_system_modes_at_clamped_subtree_frequencies_are_counted():
    model = mstmm.Model.from_dict(twin_gyros())
    found = model.natural_frequencies(5000)
    reference = eigh_frequencies(model, 5000)
    assert len(found) == len(reference) == 18
    assert_allclose(found, reference, rtol=1e-9)


def twin_instruments(mass_perturbation):
    """Two copies of one instrument on the vehicle: every root is double, or
    near-double when one copy's gyro is heavier by ``mass_perturbation``."""
    data = {"bodies": {}, "joints": {}}
    for prefix, perturbation in (("a_", 0.0), ("b_", mass_perturbation)):
        copy_ = twin_gyros(perturbation)
        for name, body in copy_["bodies"].items():
            data["bodies"][prefix + name] = body
        for name, joint in copy_["joints"].items():
            joint["connects"] = [c if c == "base" else prefix + c for c in joint["connects"]]
            data["joints"][prefix + name] = joint
    return data


def test_exactly_double_roots_of_twin_instruments():
    model = mstmm.Model.from_dict(twin_instruments(0.0))
    found = model.natural_frequencies(5000)
    assert len(found) == 36
    assert_allclose(found[::2], found[1::2], rtol=1e-13)
    assert_allclose(found, eigh_frequencies(model, 5000), rtol=1e-9)


def test_near_double_roots_are_resolved():
    model = mstmm.Model.from_dict(twin_instruments(mass_perturbation=1e-7))
    found = model.natural_frequencies(5000)
    reference = eigh_frequencies(model, 5000)
    gaps = np.diff(reference) / reference[1:]
    assert gaps.min() < 1e-7  # the pairs really are near-double
    assert len(found) == len(reference)
    assert_allclose(found, reference, rtol=1e-9)


def test_bisection_on_a_known_count():
    roots = np.array([0.5, 1.0, 1.0 + 1e-11, 3.0, 3.0, 3.0, 7.0])
    count = lambda w: np.sum(roots[None, :] < np.asarray(w)[:, None], axis=1)  # noqa: E731
    assert_allclose(bisect_natural_frequencies(count, 5.0), roots[:6], rtol=1e-12)


def test_mode_count_matches_eigh():
    model = mstmm.Model.from_dict(random_tree(7))
    reference = eigh_frequencies(model, 1e6)
    trial = np.geomspace(1, 5000, 300)
    assert np.array_equal(model.mode_count(trial), np.searchsorted(reference, trial))


@pytest.mark.parametrize("data", [random_tree(3), twin_gyros()], ids=["random", "repeated"])
def test_mode_shapes_span_the_newton_euler_eigenspaces(data):
    model = mstmm.Model.from_dict(data)
    ours = model.mode_shapes(3000)
    reference = model.mode_shapes(3000, method="newton-euler")
    assert_allclose(ours.frequencies_hz, reference.frequencies_hz, rtol=1e-9)
    mass = model.newton_euler.mass
    phi = ours.shapes.reshape(len(ours.shapes), -1)
    psi = reference.shapes.reshape(len(reference.shapes), -1)
    assert_allclose(phi @ mass @ phi.T, np.eye(len(phi)), atol=1e-9)
    # Compare eigenspaces (repeated roots have no unique basis): M-orthogonal projectors.
    f = reference.frequencies_hz
    groups = np.split(np.arange(len(f)), np.flatnonzero(np.diff(f) > 1e-6 * f[1:]) + 1)
    for g in groups:
        p_ours = phi[g].T @ phi[g] @ mass
        p_ref = psi[g].T @ psi[g] @ mass
        assert_allclose(p_ours, p_ref, atol=1e-7 * np.abs(p_ref).max())
