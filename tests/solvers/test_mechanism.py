"""A mechanism is blamed on the joint that leaves it free (issue 10, item 6)."""

import numpy as np
import pytest

import mstmm


def _three_bodies(ab_stiffness):
    return {"bodies": {n: {"mass": 1.0, "centroid": [0, 0, z], "inertia": [1e-3] * 3}
                       for n, z in (("a", 0.0), ("b", 0.1), ("c", 0.2))},
            "joints": {"iso": {"connects": ["base", "a"], "at": [0, 0, -0.05],
                               "stiffness": [1e5] * 6},
                       "ab": {"connects": ["a", "b"], "at": [0, 0, 0.05],
                              "stiffness": ab_stiffness},
                       "bc": {"connects": ["b", "c"], "at": [0, 0, 0.15],
                              "stiffness": [1e5] * 6}}}


def test_a_three_value_spring_is_named_with_the_bodies_it_leaves_free():
    with pytest.raises(mstmm.ModelError) as info:
        mstmm.Model.from_dict(_three_bodies([1e5] * 3))
    message = str(info.value)
    assert message.startswith("joints.ab:")
    assert "3 free motions" in message       # the three rotations about the spring's point
    assert "b in" in message and "c in" in message and "a in" not in message
    assert "iso" not in message


def test_a_free_model_names_its_joints_to_the_base():
    data = _three_bodies([1e5] * 6)
    data["joints"]["iso"]["stiffness"] = [0.0] * 6
    with pytest.raises(mstmm.ModelError, match=r"joints\.iso: .*6 free motions"):
        mstmm.Model.from_dict(data)


def test_the_same_model_restrained_is_accepted():
    model = mstmm.Model.from_dict(_three_bodies([1e5] * 6))
    assert np.all(np.isfinite(model.natural_frequencies(1e4)))
