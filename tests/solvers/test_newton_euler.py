"""The Newton–Euler eigenproblem in square-root form against the textbook eigh(K, M)."""

import numpy as np
import scipy.linalg
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

import mstmm
from random_models import random_tree


@given(seed=st.integers(0, 2**32 - 1))
def test_square_root_form_matches_eigh_on_random_trees(seed):
    ne = mstmm.Model.from_dict(random_tree(seed, undamped=True)).newton_euler
    hz, shapes = ne.natural_frequencies()
    eigenvalues = scipy.linalg.eigh(ne.stiffness, ne.mass, eigvals_only=True)
    lam = (2 * np.pi * hz) ** 2
    # eigh's own error is eps·λ_max, so compare on that absolute scale.
    assert_allclose(lam, eigenvalues, rtol=1e-9, atol=1e-12 * eigenvalues.max())
    phi = shapes.reshape(len(hz), -1).T
    assert_allclose(phi.T @ ne.mass @ phi, np.eye(len(hz)), atol=1e-9)
    residual = ne.stiffness @ phi - ne.mass @ phi * lam
    assert np.abs(residual).max() <= 1e-9 * np.abs(ne.stiffness @ phi).max()


def test_square_root_form_of_the_bundled_example():
    ne = mstmm.load(mstmm.example_path()).newton_euler
    hz, _ = ne.natural_frequencies()
    reference = np.sqrt(scipy.linalg.eigh(ne.stiffness, ne.mass, eigvals_only=True)) / (2 * np.pi)
    assert_allclose(hz, reference, rtol=1e-11)
