"""The Hermite–Newton mode search (`_newton_search`, used with the compiled sweep) against
scipy.linalg.eigh(K, M) of the dense Newton–Euler model to 1e-10 with counts equal, and
its cost: sweeps per mode on the benchmark's stiff chain."""

import sys
from pathlib import Path

import numpy as np
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

import mstmm
from mstmm.analyses.modal._newton_search import newton_search
from mstmm.analyses.modal.search import find_natural_frequencies
from mstmm.solvers._mode_derivative import fit_brackets, sturm_sweep_with_derivative
from random_models import random_tree

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "benchmarks"))
from models import chain  # noqa: E402


def eigh_omega(model, omega_max):
    ne = model.newton_euler
    omega = np.sqrt(scipy.linalg.eigh(ne.stiffness, ne.mass, eigvals_only=True))
    return omega[omega < omega_max]


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_random_trees_to_1e10_of_eigh(seed):
    model = mstmm.Model.from_dict(random_tree(seed))
    omega_max = 2 * np.pi * 5000
    found = find_natural_frequencies(model.riccati, omega_max)
    reference = eigh_omega(model, omega_max)
    assert len(found) == len(reference)
    assert_allclose(found, reference, rtol=1e-10, atol=0)


def square_root_omega(model, omega_max):
    """σ of F = diag(√k) B R⁻¹ (K = FᵀF·, M = RᵀR body by body): the square-root form of
    the Newton–Euler model, absolute error ~eps·σ_max where eigh's is ~eps·λ_max."""
    import scipy.sparse
    ne = model.newton_euler
    inverse = scipy.sparse.block_diag(
        [scipy.linalg.solve_triangular(scipy.linalg.cholesky(b.mass_matrix), np.eye(6))
         for b in model.spec.bodies.values()], format="csr")
    factor = (scipy.sparse.diags(np.sqrt(ne.mount_stiffness)) @ ne.incidence
              @ inverse).toarray()
    sigma = np.sort(scipy.linalg.svdvals(factor))
    return sigma[sigma < omega_max]


def test_a_chain_of_thirty_against_eigh_and_the_square_root_form():
    """eigh's soft modes of a 30-body chain are 2.5e-10 off (eps·λ_max); the square-root
    form resolves them, and the search agrees with it to 1e-12."""
    model = mstmm.Model.from_dict(chain(30, damped=False))
    omega_max = 2 * np.pi * 3000
    found = find_natural_frequencies(model.riccati, omega_max)
    reference = eigh_omega(model, omega_max)
    assert len(found) == len(reference) > 40
    assert_allclose(found, reference, rtol=1e-9, atol=0)
    assert_allclose(found, square_root_omega(model, omega_max), rtol=1e-12, atol=0)


def test_sweeps_per_mode_on_the_stiff_benchmark_chain():
    """benchmarks/modes.py's 100-body chain: 92 modes below 2 kHz for under 5.5 sweeps of
    trial frequencies each (measured 4.7, the isolation by counts included; the Brent
    search took 8.3)."""
    model = mstmm.Model.from_dict(chain(100, damped=False, stiffness_scale=100))
    trials = []

    def evaluate(omega, slope):
        trials.append(len(omega))
        return sturm_sweep_with_derivative(model.riccati, omega, slope)
    omega_max = 2 * np.pi * 2000
    found = newton_search(evaluate, omega_max, 1e-13, fit_brackets)
    assert len(found) == int(model.riccati.mode_count(np.array([omega_max]))[0]) == 92
    assert sum(trials) / len(found) < 5.5
    # The vectorised fit (numpy) takes the same steps: the same roots.
    vectorised = newton_search(evaluate, omega_max, 1e-13)
    assert_allclose(vectorised, found, rtol=1e-13, atol=0)
