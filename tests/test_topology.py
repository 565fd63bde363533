import gc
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


# -- issue 10 item 16 / issue 13 item 5: no recursion, an O(N) centre ------------------------

import time  # noqa: E402

import pytest  # noqa: E402

from mstmm import topology  # noqa: E402
from mstmm.model import parse_model  # noqa: E402


def _chain(n: int) -> dict:
    bodies = {f"b{i}": {"mass": 1.0, "centroid": [0, 0, 0.01 * i], "inertia": [1e-3] * 3}
              for i in range(n)}
    joints = {f"j{i}": {"connects": [f"b{i - 1}" if i else "base", f"b{i}"],
                        "at": [0, 0, 0.01 * i - 0.005], "stiffness": [1e5] * 6}
              for i in range(n)}
    return {"bodies": bodies, "joints": joints}


def _centre_by_every_eccentricity(component, neighbours) -> str:
    """The previous O(N^2) definition: least eccentricity, then most neighbours, then name."""
    def eccentricity(start):
        distance, frontier = {start: 0}, [start]
        while frontier:
            nxt = []
            for body in frontier:
                for other in neighbours[body]:
                    if other not in distance:
                        distance[other] = distance[body] + 1
                        nxt.append(other)
            frontier = nxt
        return max(distance.values())
    return min(component, key=lambda b: (eccentricity(b), -len(neighbours[b]), b))


@pytest.mark.parametrize("seed", range(60))
def test_centre_equals_the_least_eccentricity_definition(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 40))
    names = [f"n{int(k)}" for k in rng.permutation(n)]  # names unrelated to the shape
    neighbours = {name: set() for name in names}
    for i in range(1, n):
        j = int(rng.integers(max(0, i - 3), i)) if rng.random() < 0.5 else int(rng.integers(i))
        neighbours[names[i]].add(names[j])
        neighbours[names[j]].add(names[i])
    component = sorted(names)
    assert topology._centre(component, neighbours) == _centre_by_every_eccentricity(
        component, neighbours)


def test_depth_of_a_3000_body_chain_needs_no_recursion():
    (tree,) = build_forest(parse_model(_chain(3000)))
    # Rooted at b1499 (of the two middle bodies, the first by name): b2999 is 1500 hinges away.
    assert tree.depth == 1500
    assert tree.root == "b1499"


def test_a_20000_body_chain_is_oriented_in_linear_time(monkeypatch):
    # Time the topology work only: the hinge elements' 6x6 algebra is not topology.
    monkeypatch.setattr(topology, "hinge_element", lambda joints: joints[0].name)

    def best_of_five(n):
        spec = parse_model(_chain(n))
        elapsed = []
        for _ in range(5):  # the best of five, as the machine may be shared
            # The cyclic garbage collector's passes grow with every live object (measured:
            # 0.15 s of a 0.7 s orientation at 20000 bodies): time the algorithm without it.
            gc.collect()
            gc.disable()
            try:
                start = time.perf_counter()
                (tree,) = build_forest(spec)
                elapsed.append(time.perf_counter() - start)
            finally:
                gc.enable()
        return tree, min(elapsed)

    small, t_small = best_of_five(5000)
    tree, t_large = best_of_five(20000)
    assert (tree.root, tree.depth) == ("b10000", 10000)
    # A ratio measured in one run, not a wall-clock bound (a loaded machine slows both
    # alike): linear work gives about 4 for 4x the bodies, the old search from every body
    # (N^2) gives 16; a clean-clone CI measured 8.9 once with the best of three (the larger
    # dicts' cache misses), so the bound sits between at 11.
    assert t_large / t_small < 11.0, (t_small, t_large)
