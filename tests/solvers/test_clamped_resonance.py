"""An undamped subtree makes its Riccati pivot singular at the subtree's clamped natural
frequencies although the whole system is regular there.  The solver must detect this and
re-solve those frequencies with another root."""

import numpy as np
import pytest

import mstmm
from random_models import random_tree
from reference import exact_base_response


def clamped_subtree(data, first):
    """Bodies b<first>.. of a chain with the hinge to b<first-1> fixed to the base."""
    bodies = {k: v for k, v in data["bodies"].items() if int(k[1:]) >= first}
    joints = {k: dict(v) for k, v in data["joints"].items()
              if k.startswith("j") and int(k[1:]) >= first}
    joints[f"j{first}"]["connects"] = [f"b{first}", "base"]
    return {"bodies": bodies, "joints": joints}


@pytest.mark.parametrize("first", [2, 4])
def test_frf_exactly_at_a_clamped_subtree_frequency(first):
    data = random_tree(11, nbodies=6, chain=True, undamped=True, base_connections=1)
    model = mstmm.Model(mstmm.Model.from_dict(data).spec, root="b0")
    clamped = mstmm.Model.from_dict(clamped_subtree(data, first))
    f_c = float(clamped.natural_frequencies(5000, method="newton-euler")[0])
    # The default root really meets the singular pivot here.
    assert model.riccati.worst_transmissibility(np.array([2 * np.pi * f_c]))[0] > 1e6
    exact = exact_base_response(model, f_c, column=1)
    ours = model.base_response([f_c])[0, :, :, 1]
    assert np.max(np.abs(ours - exact) / np.abs(exact)) < 1e-9


def test_a_design_batch_re_roots_at_a_clamped_subtree_frequency():
    from mstmm.solvers import DesignBatch
    data = random_tree(11, nbodies=6, chain=True, undamped=True, base_connections=1)
    model = mstmm.Model(mstmm.Model.from_dict(data).spec, root="b0")
    f_c = float(mstmm.Model.from_dict(clamped_subtree(data, 2)).natural_frequencies(
        5000, method="newton-euler")[0])
    stiffer = mstmm.model.scale_joint(model.spec, "j0", stiffness=1.5)  # subtree unchanged
    other = mstmm.Model(stiffer, root="b0")
    batch = DesignBatch([model.riccati, other.riccati])
    omega = 2 * np.pi * np.array([0.5 * f_c, f_c])
    for m in (model, other):
        assert m.riccati.worst_transmissibility(omega[1:])[0] > 1e6
    x = batch.design_response(omega)
    for k, m in enumerate([model, other]):
        exact = exact_base_response(m, f_c, column=1)
        assert np.max(np.abs(x[k, 1, :, :, 1] - exact) / np.abs(exact)) < 1e-9
