"""Long chains and wide trees against the sparse Newton–Euler solve, up to 5 kHz, and mode
counts on long chains, repeated frequencies included."""

import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse.linalg as spla
from numpy.testing import assert_allclose

import mstmm

sys.path.insert(0, str(Path(__file__).parents[2] / "benchmarks"))
from models import branched, chain  # noqa: E402

FREQ_HZ = np.geomspace(0.5, 5000, 60)


@pytest.mark.parametrize("make, n", [(chain, 300), (branched, 300)])
def test_long_chain_and_wide_tree_match_sparse_newton_euler(make, n):
    model = mstmm.Model.from_dict(make(n))
    assert model.forest[0].depth >= (n // 2 if make is chain else 4)
    responses = [f"b{n - 1}.y", f"b{n // 2}.rz", "b0.x"]
    ours = model.frf(FREQ_HZ, "base.y", responses)
    ne = model.newton_euler
    index = list(model.spec.bodies)
    dofs = [6 * index.index(f"b{n - 1}") + 1, 6 * index.index(f"b{n // 2}") + 5, 0]
    reference = ne.sparse_base_response(2 * np.pi * FREQ_HZ, column=1, dofs=dofs)
    excess = np.abs(ours - reference) - (1e-8 * np.abs(reference) + 1e-12)
    assert excess.max() <= 0


def test_modes_of_a_long_stiff_chain_match_eigsh_count_and_square_root_values():
    model = mstmm.Model.from_dict(chain(200, damped=False, stiffness_scale=100))
    found = model.natural_frequencies(2000)
    ne = model.newton_euler
    vals = spla.eigsh(ne.sparse_stiffness, k=len(found) + 20, M=ne.sparse_mass, sigma=0,
                      which="LM", return_eigenvectors=False)
    by_eigsh = np.sort(np.sqrt(vals) / (2 * np.pi))
    by_eigsh = by_eigsh[by_eigsh < 2000]
    assert len(found) == len(by_eigsh)
    # cond(K, M) ~1e9: eigsh's lowest modes are off by ~6e-9, the square-root form (an
    # SVD of diag(√k) B R⁻¹, good to eps·√cond) resolves them to ~1e-12.
    hz, _ = ne.natural_frequencies()
    reference = hz[hz < 2000]
    assert len(reference) == len(found)
    assert_allclose(found, reference, rtol=1e-9)


def test_repeated_frequencies_of_identical_chains():
    """Three identical chains on one base: every root has multiplicity three."""
    single = chain(40, damped=False, stiffness_scale=100)
    data = {"bodies": {}, "joints": {}}
    for copy in "abc":
        for name, body in single["bodies"].items():
            data["bodies"][copy + name] = body
        for name, joint in single["joints"].items():
            data["joints"][copy + name] = dict(
                joint, connects=[c if c == "base" else copy + c for c in joint["connects"]])
    model = mstmm.Model.from_dict(data)
    found = model.natural_frequencies(2000)
    alone = mstmm.Model.from_dict(single).natural_frequencies(2000)
    assert len(found) == 3 * len(alone)
    assert_allclose(found.reshape(-1, 3), np.repeat(alone[:, None], 3, axis=1), rtol=1e-12)
