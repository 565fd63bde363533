import numpy as np

import mstmm
from mstmm.topology import build_forest
from random_models import random_tree


def test_root_is_the_centre_and_order_is_children_first():
    spec = mstmm.Model.from_dict(random_tree(0, nbodies=7, chain=True, base_connections=1)).spec
    (tree,) = build_forest(spec)
    assert tree.root == "b3"  # the middle of a 7-body chain
    assert tree.depth == 3
    position = {b: i for i, b in enumerate(tree.order)}
    for child, parent in tree.parent.items():
        assert position[child] < position[parent]
    assert tree.order[-1] == tree.root


def test_parallel_joints_act_as_one_hinge():
    data = random_tree(2, nbodies=3, chain=True, base_connections=1)
    data["joints"]["extra"] = {"connects": ["b2", "b1"], "at": [0.0, 0.05, 0.02],
                               "stiffness": [1e5, 2e5, 3e5, 10, 20, 30]}
    model = mstmm.Model.from_dict(data)
    assert len(model.forest[0].hinge) == 2
    f = np.geomspace(1, 3000, 100)
    ne = model.base_response(f, method="newton-euler")
    assert np.max(np.abs(model.base_response(f) - ne) - 1e-8 * np.abs(ne)) <= 1e-12
