"""The model-file keys of snubbers and two-sided travel (issue 19 §4): what they read as,
the one-line refusals, and the writer's round trip."""

import tomllib

import numpy as np
import pytest

import mstmm
from mstmm.errors import ModelError
from mstmm.model.writer import model_to_toml


def _model(**mount):
    joint = {"connects": ["m", "base"], "at": [0, 0, 0], "stiffness": [4e4] * 6, **mount}
    return mstmm.Model.from_dict({"bodies": {"m": {"mass": 1.0, "centroid": [0, 0, 0],
                                                   "inertia": [1, 1, 1]}},
                                  "joints": {"k": joint}})


def test_snubber_and_two_sided_travel_read_in_si():
    mount = _model(travel={"positive": "1 mm", "negative": ["2 mm", "1.5 mm", "1 mm"]},
                   snubber={"stiffness": "400 N/mm", "damping": "10 N*s/m",
                            "hardening": "1 N/mm^3"}).spec.joints[0].mounts[0]
    np.testing.assert_array_equal(mount.travel, [1e-3] * 3)
    np.testing.assert_allclose(mount.travel_negative, [2e-3, 1.5e-3, 1e-3], rtol=1e-15)
    np.testing.assert_allclose(mount.snubber.stiffness, [4e5] * 3, rtol=1e-15)
    np.testing.assert_allclose(mount.snubber.hardening, [1e9] * 3, rtol=1e-15)
    assert mount.snubber.axes.all()


def test_axisymmetric_snubber():
    from mstmm.model.mounts import parse_mount
    mount = parse_mount({"at": [0, 0, 0], "axis": [0, 1, 0],
                         "stiffness": {"axial": 4e4, "radial": 2e4},
                         "travel": {"axial": "1 mm", "radial": "2 mm"},
                         "snubber": {"stiffness": {"axial": 4e5, "radial": 0}}}, "m")
    np.testing.assert_array_equal(mount.snubber.stiffness, [0, 0, 4e5])
    assert mount.snubber.axes.tolist() == [False, False, True]


@pytest.mark.parametrize("mount, where, says", [
    ({"snubber": {"stiffness": 1e5}}, "joints.k.snubber", "add travel"),
    ({"travel": "1 mm", "snubber": {"damping": 5}}, "joints.k.snubber", "needs a stiffness"),
    ({"travel": "1 mm", "snubber": "stiff"}, "joints.k.snubber", "expected a table"),
    ({"travel": "1 mm", "snubber": {"stiffness": [1, 2]}}, "joints.k.snubber.stiffness",
     "three"),
    ({"travel": "1 mm", "snubber": {"stiffness": "4 N"}}, "joints.k.snubber.stiffness", ""),
    ({"travel": "1 mm", "snubber": {"stiffness": 1e5, "gap": 1}}, "joints.k.snubber", "gap"),
    ({"travel": "1 mm", "snubber": {"stiffness": 0}}, "joints.k.snubber", "no stop"),
    ({"travel": {"positive": "1 mm"}}, "joints.k.travel", "negative"),
    ({"travel": {"positive": "1 mm", "negative": "-1 mm"}}, "joints.k.travel.negative",
     "positive"),
])
def test_bad_snubbers_are_refused_with_the_key_path(mount, where, says):
    with pytest.raises(ModelError) as error:
        _model(**mount)
    text = str(error.value)
    assert text.startswith(where) and says in text and "\n" not in text


def test_the_writer_round_trips_snubbers_and_two_sided_travel():
    spec = _model(travel={"positive": "1 mm", "negative": "0.5 mm"},
                  snubber={"stiffness": 4e5, "damping": 12.5, "hardening": 3e11}).spec
    again = mstmm.Model.from_dict(tomllib.loads(model_to_toml(spec))).spec
    a, b = spec.joints[0].mounts[0], again.joints[0].mounts[0]
    np.testing.assert_array_equal(a.travel, b.travel)
    np.testing.assert_array_equal(a.travel_negative, b.travel_negative)
    for key in ("stiffness", "damping", "hardening"):
        np.testing.assert_array_equal(getattr(a.snubber, key), getattr(b.snubber, key))


def test_an_axis_given_zero_stiffness_has_no_stop_whatever_the_hardening():
    from mstmm.model.mounts import parse_mount
    mount = parse_mount({"at": [0, 0, 0], "axis": [1, 1, 0],
                         "stiffness": {"axial": 5e4, "radial": 2e4}, "travel": "1 mm",
                         "snubber": {"stiffness": {"axial": 5e5, "radial": 0},
                                     "hardening": 1e12, "damping": 20}}, "m")
    assert mount.snubber.axes.tolist() == [False, False, True]
    np.testing.assert_array_equal(mount.snubber.hardening, [0, 0, 1e12])
    np.testing.assert_array_equal(mount.snubber.damping, [0, 0, 20])
    cubic = parse_mount({"at": [0, 0, 0], "stiffness": [5e4] * 3, "travel": "1 mm",
                         "snubber": {"hardening": 1e12}}, "m")
    assert cubic.snubber.axes.all()
