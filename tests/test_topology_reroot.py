"""reroot(tree, body) must equal the tree build_forest(spec, root=body) builds from scratch."""

import numpy as np
import pytest

import mstmm
from mstmm.errors import ModelError
from mstmm.topology import build_forest, reroot
from random_models import random_tree


def _same_element(a, b):
    for name in ("reference", "stiffness", "damping", "complex_stiffness"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


@pytest.mark.parametrize("seed", range(12))
def test_reroot_equals_a_fresh_orientation_at_every_body(seed):
    spec = mstmm.Model.from_dict(random_tree(seed)).spec
    tree = build_forest(spec)[0]
    for body in tree.order:
        fresh = next(t for t in build_forest(spec, root=body) if body in t.order)
        ours = reroot(tree, body)
        assert (ours.root, ours.order) == (fresh.root, fresh.order)
        assert dict(ours.parent) == dict(fresh.parent)
        assert dict(ours.children) == dict(fresh.children)
        assert ours.hinge.keys() == fresh.hinge.keys()
        for child in ours.hinge:
            _same_element(ours.hinge[child], fresh.hinge[child])
        assert ours.base_hinges.keys() == fresh.base_hinges.keys()
        for b, hinges in ours.base_hinges.items():
            assert len(hinges) == len(fresh.base_hinges[b])
            for h, g in zip(hinges, fresh.base_hinges[b]):
                _same_element(h, g)


def test_reroot_at_a_body_of_another_tree_is_refused():
    spec = mstmm.Model.from_dict(random_tree(0)).spec
    with pytest.raises(ModelError, match="cannot root the tree at 'nobody'"):
        reroot(build_forest(spec)[0], "nobody")
