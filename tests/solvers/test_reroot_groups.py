"""Re-rooting at clamped subtree resonances: one new plan serves every offender on its path.

Rooting a tree at R reverses exactly the hinges between the old root and R, so the
deepest offending body serves all offenders above it.  Checked on the grouping itself
(chains and branches) and on responses against a 30-digit solve.
"""

import numpy as np

import mstmm
from mstmm.solvers.riccati.planset import _reroot_groups
from random_models import random_tree
from reference import exact_base_response
from test_clamped_resonance import clamped_subtree


def _plan(data, root):
    return mstmm.Model(mstmm.Model.from_dict(data).spec, root=root).riccati.forest[0]


def _chain(n):
    bodies = {f"b{i}": {"mass": 1.0, "centroid": [0.1 * i, 0, 0], "inertia": [1, 1, 1]}
              for i in range(n)}
    joints = {f"j{i}": {"connects": [f"b{i}", f"b{i - 1}" if i else "base"],
                        "at": [0.1 * i - 0.05, 0, 0], "stiffness": [1e4] * 6}
              for i in range(n)}
    return {"bodies": bodies, "joints": joints}


def test_offenders_on_one_path_share_one_new_root():
    plan = _plan(_chain(8), "b0")
    at = {name: i for i, name in enumerate(plan.names)}
    offenders = np.array([at["b2"], at["b6"], at["b4"], at["b6"]])
    groups = _reroot_groups(plan, offenders)
    assert [(plan.names[r], sorted(plan.names[p] for p in s)) for r, s in groups] == [
        ("b6", ["b2", "b4", "b6"])]


def test_offenders_on_two_branches_need_two_roots():
    # b0 on the base; b1 and b2 hang from b0; b3 from b1, b4 from b2.
    data = _chain(5)
    for child, parent in (("b2", "b0"), ("b3", "b1"), ("b4", "b2")):
        data["joints"][f"j{child[1:]}"]["connects"] = [child, parent]
    plan = _plan(data, "b0")
    at = {name: i for i, name in enumerate(plan.names)}
    groups = _reroot_groups(plan, np.array([at["b1"], at["b3"], at["b4"]]))
    named = sorted((plan.names[r], sorted(plan.names[p] for p in s)) for r, s in groups)
    assert named == [("b3", ["b1", "b3"]), ("b4", ["b4"])]


def test_two_clamped_resonances_in_one_call_build_one_extra_plan():
    data = random_tree(11, nbodies=6, chain=True, undamped=True, base_connections=1)
    model = mstmm.Model(mstmm.Model.from_dict(data).spec, root="b0")
    freqs = [float(mstmm.Model.from_dict(clamped_subtree(data, first)).natural_frequencies(
        5000, method="newton-euler")[0]) for first in (2, 4)]
    worst = model.riccati.worst_transmissibility(2 * np.pi * np.array(freqs))
    assert (worst > 1e6).all()  # the default root meets both singular pivots
    ours = model.base_response(freqs)[:, :, :, 1]
    assert len(model.riccati.plans._plans) == 2  # b0 and one new root for both
    for k, f in enumerate(freqs):
        exact = exact_base_response(model, f, column=1)
        assert np.max(np.abs(ours[k] - exact) / np.abs(exact)) < 1e-9
