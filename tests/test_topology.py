import sys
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


def _lines_executed(function, *args) -> int:
    """Python lines executed by ``function(*args)``: a work count that a loaded machine
    does not change (unlike a wall-clock time)."""
    count = 0

    def trace(frame, event, arg):
        nonlocal count
        if event == "line":
            count += 1
        return trace

    previous = sys.gettrace()  # a debugger's or coverage's tracer is put back
    sys.settrace(trace)
    try:
        function(*args)
    finally:
        sys.settrace(previous)
    return count


def test_orienting_a_chain_does_work_linear_in_its_bodies(monkeypatch):
    # Count the topology work only: the hinge elements' 6x6 algebra is not topology.
    monkeypatch.setattr(topology, "hinge_element", lambda joints: joints[0].name)
    small, large = parse_model(_chain(2000)), parse_model(_chain(8000))
    (tree,) = build_forest(large)
    assert (tree.root, tree.depth) == ("b3999", 4000)
    ratio = _lines_executed(build_forest, large) / _lines_executed(build_forest, small)
    # Linear work gives 4 for 4x the bodies (measured 4.00); the old search from every
    # body (N^2) gives 16. Wall-clock scaling of the whole job, the build included, is
    # measured in benchmarks/scaling.py, not in a timed test.
    assert ratio < 4.05, ratio
