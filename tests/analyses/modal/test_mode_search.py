"""Natural frequencies by count isolation and Brent, against scipy.linalg.eigh(K, M) of the
Newton–Euler model (values and counts) and against plain bisection on the old count."""

import copy

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

import mstmm
from mstmm.analyses.modal.search import find_natural_frequencies, search_natural_frequencies
from mstmm.analyses.modal.modes import bisect_design_natural_frequencies
from mstmm.errors import MstmmError, SearchOptionError
from random_models import random_tree

OMEGA_MAX = 2 * np.pi * 5000


def eigh_omega(model, omega_max=OMEGA_MAX):
    ne = model.newton_euler
    omega = np.sqrt(scipy.linalg.eigh(ne.stiffness, ne.mass, eigvals_only=True))
    return omega[omega < omega_max]


def old_bisection(model, omega_max=OMEGA_MAX):
    """Bisection to 1e-13 on `RiccatiSolver.mode_count` (Jacobi pivots, general sweep)."""
    roots, _ = bisect_design_natural_frequencies(
        lambda w, owner: model.riccati.mode_count(w), np.array([omega_max]))
    return roots


def check_against_eigh(model, omega_max=OMEGA_MAX):
    found = find_natural_frequencies(model.riccati, omega_max)
    reference = eigh_omega(model, omega_max)
    assert len(found) == len(reference)
    assert_allclose(found, reference, rtol=1e-9, atol=0)
    return found, reference


# -- constructed models ---------------------------------------------------------------

GYRO = {"mass": 0.6, "centroid": [0.02, 0.11, 0.01],
        "inertia": [[5e-4, 2e-5, 0], [2e-5, 6e-4, 1e-5], [0, 1e-5, 4.5e-4]]}
HINGE = {"at": [0.015, 0.1, 0.0], "stiffness": [5e6, 7e6, 6e6, 2e3, 2.5e3, 1.8e3]}


def star(branches, depth=1, perturbation=0.0):
    """A platform on isolators carrying ``branches`` identical chains of ``depth`` bodies,
    all hinged at one point.  The branches' antisymmetric modes leave the platform still:
    each is a system mode of multiplicity branches − 1 exactly at a frequency of the
    clamped branch, where the branch's pivot is singular.  ``perturbation`` makes the
    last branch's bodies heavier by that relative amount."""
    data = {"bodies": {"platform": {"mass": 2.0, "centroid": [0.0, 0.1, 0.0],
                                    "inertia": [5e-3, 6e-3, 7e-3]}},
            "joints": {"isolators": {"connects": ["platform", "base"], "mounts": [
                {"at": [x, 0.07, z], "stiffness": [4e4, 1.5e5, 4e4]}
                for x, z in ((0.06, 0.05), (-0.06, 0.05), (-0.06, -0.05), (0.06, -0.04))]}}}
    for b in range(branches):
        up = "platform"
        for level in range(depth):
            name = f"g{b}_{level}"
            body = copy.deepcopy(GYRO)
            body["centroid"] = [0.02, 0.11 + 0.03 * level, 0.01]
            if b == branches - 1:
                body["mass"] *= 1 + perturbation
            data["bodies"][name] = body
            data["joints"][f"h{b}_{level}"] = {
                "connects": [name, up], **HINGE, "at": [0.015, 0.1 + 0.03 * level, 0.0]}
            up = name
    return data


def isotropic_chain(n):
    """Bodies on the z axis, isotropic about it, on springs equal in x and y: every
    bending mode in the x-z plane has a twin in the y-z plane (exact double roots)."""
    bodies, joints = {}, {}
    for i in range(n):
        z = 0.04 * i
        bodies[f"b{i}"] = {"mass": 0.5 + 0.1 * (i % 3), "centroid": [0, 0, z],
                           "inertia": [2e-3, 2e-3, 1e-3 + 1e-4 * (i % 2)]}
        joints[f"j{i}"] = {"connects": [f"b{i}", f"b{i - 1}" if i else "base"],
                           "at": [0, 0, z - 0.02],
                           "stiffness": [3e6, 3e6, 8e6, 2e3, 2e3, 5e3]}
    return {"bodies": bodies, "joints": joints}


def twin_instruments(perturbation):
    """Two copies of a two-branch star on the vehicle: every root is double, or a
    cluster when one copy is heavier by ``perturbation``."""
    data = {"bodies": {}, "joints": {}}
    for prefix, eps in (("a_", 0.0), ("b_", perturbation)):
        part = star(2, perturbation=0.0)
        for name, body in part["bodies"].items():
            body = copy.deepcopy(body)
            body["mass"] *= 1 + eps
            data["bodies"][prefix + name] = body
        for name, joint in part["joints"].items():
            joint["connects"] = [c if c == "base" else prefix + c for c in joint["connects"]]
            data["joints"][prefix + name] = joint
    return data


def multiplicities(omega, rtol=1e-9):
    groups = np.split(omega, np.flatnonzero(np.diff(omega) > rtol * omega[1:]) + 1)
    return [len(g) for g in groups]


# -- tests ----------------------------------------------------------------------------

def clamped_branch(depth):
    """One branch of `star` with its hinge to the platform fixed to the base."""
    part = star(1, depth)
    del part["bodies"]["platform"], part["joints"]["isolators"]
    part["joints"]["h0_0"]["connects"] = ["g0_0", "base"]
    return part


@pytest.mark.parametrize("branches, depth", [(2, 1), (3, 1), (3, 2)])
def test_symmetric_branches_exact_multiplicity_at_a_clamped_subtree_frequency(branches, depth):
    model = mstmm.Model.from_dict(star(branches, depth))
    found, reference = check_against_eigh(model)
    # Every clamped-branch frequency is a system root of multiplicity branches − 1 (the
    # antisymmetric modes), in eigh and in the search.
    omega_c = eigh_omega(mstmm.Model.from_dict(clamped_branch(depth)))
    assert len(omega_c) == 6 * depth
    for roots in (reference, found):
        near = np.abs(roots[:, None] / omega_c[None, :] - 1) < 1e-10
        assert np.array_equal(near.sum(axis=0), np.full(len(omega_c), branches - 1))
    # There a branch's pivot is singular for the default root: the hard case for counts.
    assert model.riccati.worst_transmissibility(omega_c[:1])[0] > 1e6


def test_exact_double_roots_of_an_isotropic_chain():
    model = mstmm.Model.from_dict(isotropic_chain(20))
    found, reference = check_against_eigh(model, 2 * np.pi * 3000)
    counts = multiplicities(reference)
    assert counts.count(2) >= 10
    assert multiplicities(found) == counts
    doubles = np.flatnonzero(np.diff(found) <= 1e-9 * found[1:])
    assert_allclose(found[doubles], found[doubles + 1], rtol=1e-12)


def test_exact_double_roots_of_twin_instruments():
    model = mstmm.Model.from_dict(twin_instruments(0.0))
    found, _ = check_against_eigh(model)
    assert_allclose(found[::2], found[1::2], rtol=1e-12)


@pytest.mark.parametrize("perturbation", [1e-7, 2e-10])
def test_clusters_are_resolved(perturbation):
    """Pairs of roots closer than ``perturbation`` (down to 4e-13 relative): both
    members found, and their gaps as eigh gives them."""
    model = mstmm.Model.from_dict(twin_instruments(perturbation))
    found, reference = check_against_eigh(model)
    gaps = np.diff(reference)[::2] / reference[1::2]
    assert np.all(gaps < perturbation)  # 4e-13 to 1e-10 relative with 2e-10
    # eigh's roots carry ~1e-15 relative error here, the search's ~1e-13.
    assert_allclose(np.diff(found)[::2], np.diff(reference)[::2], rtol=0,
                    atol=3e-13 * reference.max())


def test_nearly_repeated_branches():
    """One branch of three heavier by 1e-10: the double root splits into a cluster."""
    model = mstmm.Model.from_dict(star(3, 1, perturbation=1e-10))
    found, reference = check_against_eigh(model)
    close = np.diff(reference) / reference[1:]
    assert (close < 1e-9).sum() == 6  # six clusters of two within 1e-10 or so
    assert_allclose(np.diff(found), np.diff(reference), rtol=0, atol=3e-13 * reference.max())


@given(seed=st.integers(0, 2**32 - 1))
def test_random_trees_against_eigh_and_the_old_bisection(seed):
    model = mstmm.Model.from_dict(random_tree(seed))
    found, _ = check_against_eigh(model)
    old = old_bisection(model)
    assert len(old) == len(found)
    assert_allclose(found, old, rtol=1e-12, atol=0)


RUBBER = {"frequency_hz": [1.0, 20.0, 200.0, 2000.0],
          "values": [[1.0e5, 3.0e5, 1.0e5], [1.2e5, 3.5e5, 1.2e5], [1.6e5, 4.6e5, 1.5e5],
                     [2.4e5, 6.5e5, 2.2e5]]}


def test_frequency_dependent_joints_use_the_general_sweep():
    """Tabulated rubber: each root Ω_r is an eigenvalue of (K(Ω_r), M), and the search
    agrees with bisection on the general sweep's count."""
    data = random_tree(3, nbodies=4, base_connections=1)
    data["joints"]["rubber"] = {"connects": ["b0", "base"], "mounts": [
        {"at": [x, -0.05, z], "stiffness": copy.deepcopy(RUBBER)}
        for x, z in ((0.07, 0.06), (-0.07, 0.06), (0.0, -0.08))]}
    model = mstmm.Model.from_dict(data)
    found = find_natural_frequencies(model.riccati, OMEGA_MAX)
    old = old_bisection(model)
    assert len(found) == len(old) > 10
    assert_allclose(found, old, rtol=1e-12, atol=0)
    ne = model.newton_euler
    stiffness = ne.dynamic_stiffness(found, damped=False).real
    for omega, k in zip(found, stiffness):
        squares = scipy.linalg.eigh(k, ne.mass, eigvals_only=True)
        assert np.min(np.abs(squares / omega**2 - 1)) < 1e-9


def test_nothing_below_the_limit():
    model = mstmm.Model.from_dict(star(2))
    lowest = eigh_omega(model)[0]
    assert find_natural_frequencies(model.riccati, 0.5 * lowest).size == 0


@pytest.mark.parametrize("omega_max, rtol", [(0.0, 1e-13), (np.inf, 1e-13), (-1.0, 1e-13),
                                              (100.0, 0.0), (100.0, 0.5)])
def test_bad_options(omega_max, rtol):
    model = mstmm.Model.from_dict(star(2))
    with pytest.raises(SearchOptionError, match="omega_max|rtol") as info:
        find_natural_frequencies(model.riccati, omega_max, rtol)
    assert isinstance(info.value, MstmmError) and isinstance(info.value, ValueError)


def test_count_only_search_bisects():
    roots = np.array([0.5, 1.0, 1.0 + 1e-11, 3.0, 3.0, 3.0, 7.0])

    def evaluate(w):
        return (roots[None, :] < np.asarray(w)[:, None]).sum(axis=1), None, None
    assert_allclose(search_natural_frequencies(evaluate, 5.0), roots[:6], rtol=1e-12)
