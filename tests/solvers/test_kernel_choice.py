"""The kernel choice is the solver's (``kernels=`` of `Model`), never process state: small
models in a CLI process sweep with the numpy kernels (``"auto"``), with the compiled
answers, and numba is never imported."""

import subprocess
import sys

import numpy as np
import pytest
from numpy.testing import assert_allclose

import mstmm
from mstmm.errors import SelectionError
from mstmm.solvers.riccati.kernels import kernel_module, resolve_kernels
from random_models import random_tree


def _answers(model):
    f = np.geomspace(1.0, 2000.0, 300)
    h = np.asarray(model.frf(f, "base.y", "platform.y"))
    hz = model.natural_frequencies(500.0)
    counts = model.riccati.mode_count(2 * np.pi * np.array([30.0, 100.0, 800.0]))
    return h, hz, counts


def test_the_choice_is_explicit_by_model_size_only_for_auto_and_compiled_by_default():
    assert resolve_kernels("auto", 12) == "numpy" and resolve_kernels("auto", 13) == "compiled"
    assert resolve_kernels("compiled", 1) == "compiled"
    assert kernel_module("numpy").__name__.endswith("_numpy_kernels")
    assert kernel_module("compiled").__name__.endswith("._kernels")
    model = mstmm.load(mstmm.example_path())
    assert model.riccati.kernels == "compiled"
    assert all(plan.kernels == "compiled" for plan in model.riccati.forest)
    small = mstmm.load(mstmm.example_path(), kernels="auto")
    assert small.riccati.kernels == "numpy"
    # one model's choice does not touch another's (there is no process-wide switch)
    assert mstmm.load(mstmm.example_path()).riccati.kernels == "compiled"
    assert small.riccati.variant(small.spec).kernels == "numpy"
    with pytest.raises(SelectionError, match="kernels: expected one of"):
        mstmm.load(mstmm.example_path(), kernels="fast")


def test_numpy_kernels_give_the_compiled_answers_on_the_example():
    compiled = _answers(mstmm.load(mstmm.example_path()))
    twin = _answers(mstmm.load(mstmm.example_path(), kernels="numpy"))
    assert_allclose(twin[0], compiled[0], rtol=1e-11, atol=1e-13 * np.abs(compiled[0]).max())
    assert len(twin[1]) == len(compiled[1])
    assert_allclose(twin[1], compiled[1], rtol=1e-11)
    assert np.array_equal(twin[2], compiled[2])
    # ... and both against the independent Newton–Euler eigenvalues.
    reference = mstmm.load(mstmm.example_path()).natural_frequencies(500.0,
                                                                     method="newton-euler")
    assert_allclose(twin[1], reference, rtol=1e-9)


@pytest.mark.parametrize("command", [
    ["modes", "--max-hz", "200"], ["frf", "--response", "platform.y"], ["check"]])
def test_a_cli_run_on_a_small_model_never_imports_numba(command):
    # (nor scipy.optimize, 0.6 s to import, used only by the plain method's search)
    code = ("import sys; from mstmm.cli import app\n"
            f"sys.argv = ['mstmm', {command[0]!r}, {str(mstmm.example_path())!r}, "
            f"*{command[1:]!r}]\n"
            "try:\n    app()\nexcept SystemExit as exc:\n    assert not exc.code, exc.code\n"
            "print('numba' in sys.modules or 'scipy.optimize' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True)
    assert done.stdout.strip().splitlines()[-1] == "False"


@pytest.mark.parametrize("seed", range(6))
def test_numpy_kernels_give_the_compiled_answers_on_random_trees(seed):
    data = random_tree(seed)
    model = mstmm.Model.from_dict(data)
    last = list(model.spec.bodies)[-1]
    f = np.geomspace(0.5, 3000.0, 200)
    omega = 2 * np.pi * np.array([5.0, 50.0, 500.0, 3000.0])
    compiled = (np.asarray(model.frf(f, "base.y", f"{last}.rz")), model.riccati.mode_count(omega))
    model = mstmm.Model.from_dict(data, kernels="numpy")
    h = np.asarray(model.frf(f, "base.y", f"{last}.rz"))
    assert_allclose(h, compiled[0], rtol=1e-9, atol=1e-12 * np.abs(compiled[0]).max())
    assert np.array_equal(model.riccati.mode_count(omega), compiled[1])
