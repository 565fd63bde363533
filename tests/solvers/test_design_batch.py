"""DesignBatch: many variants of one topology in one sweep, against Newton–Euler."""

import copy

import numpy as np
import pytest
from numpy.testing import assert_allclose

import mstmm
from mstmm.analyses.modal.modes import bisect_design_natural_frequencies
from mstmm.solvers import DesignBatch, NewtonEulerModel, RiccatiSolver
from random_models import random_tree


def _variants(seed, count):
    """Random trees of one topology: masses, stiffnesses and positions all differ."""
    base = random_tree(seed, nbodies=5)
    rng = np.random.default_rng(seed + 1000)
    out = []
    for _ in range(count):
        data = copy.deepcopy(base)
        for body in data["bodies"].values():
            body["mass"] *= rng.uniform(0.5, 2.0)
            body["centroid"] = (np.array(body["centroid"]) + rng.uniform(-0.01, 0.01, 3)).tolist()
        for joint in data["joints"].values():
            for mount in joint.get("mounts", [joint]):
                mount["stiffness"] = (np.array(mount["stiffness"])
                                      * rng.uniform(0.5, 2.0)).tolist()
        out.append(mstmm.Model.from_dict(data).spec)
    return out


@pytest.mark.parametrize("seed", [3, 11])
def test_batched_responses_match_newton_euler_per_variant(seed):
    specs = _variants(seed, 6)
    batch = DesignBatch([RiccatiSolver(s) for s in specs])
    omega = 2 * np.pi * np.geomspace(0.5, 3000, 60)
    x = batch.design_response(omega)
    for k, spec in enumerate(specs):
        reference = NewtonEulerModel(spec).base_response(omega)
        scale = np.abs(reference).max(axis=(1, 2), keepdims=True)
        assert np.all(np.abs(x[k] - reference) <= 1e-8 * np.abs(reference) + 1e-12 * scale)


def test_batched_mode_count_and_frequencies_match_eigh():
    specs = _variants(5, 8)
    batch = DesignBatch([RiccatiSolver(s) for s in specs])
    roots, owner = bisect_design_natural_frequencies(
        batch.mode_count, np.full(len(specs), 2 * np.pi * 5000.0),
        determinant=batch.determinant, first=7)
    assert_allclose(np.bincount(owner), 7)
    for k, spec in enumerate(specs):
        hz, _ = NewtonEulerModel(spec).natural_frequencies()
        assert_allclose(roots[owner == k] / (2 * np.pi), hz[:7], rtol=1e-9)


def test_variants_of_different_topology_are_refused():
    a = RiccatiSolver(mstmm.Model.from_dict(random_tree(1, nbodies=4, chain=True)).spec)
    b = RiccatiSolver(mstmm.Model.from_dict(random_tree(2, nbodies=4, chain=False)).spec)
    with pytest.raises(ValueError, match="topology"):
        DesignBatch([a, b])
