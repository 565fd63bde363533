"""Parameter paths against the same change made by hand in the TOML data."""

import copy
import tomllib

import numpy as np
import pytest
from numpy.testing import assert_allclose

import mstmm
from mstmm.errors import ModelError
from mstmm.model import parse_model
from mstmm.studies.parameters import Parameter, apply_values, resolve_leaves

def _plain(node):
    """The example with its temperature tables replaced by their 20 degC rows (the model as
    loaded), so that paths edit plain lists; scaling tables: tests/studies/test_scaled_tables.py."""
    if isinstance(node, dict) and "temperature_c" in node:
        return node["values"][node["temperature_c"].index(20)]
    if isinstance(node, dict):
        return {k: _plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_plain(v) for v in node]
    return node


RAW = _plain(tomllib.loads(mstmm.example_path().read_text()))
SPEC = parse_model(RAW)


def _assert_same_model(a, b):
    for name, body in a.bodies.items():
        other = b.bodies[name]
        assert_allclose([body.mass], [other.mass], rtol=1e-14)
        assert_allclose(body.centroid, other.centroid, rtol=1e-14, atol=1e-16)
        assert_allclose(body.inertia, other.inertia, rtol=1e-14, atol=1e-18)
    for ja, jb in zip(a.joints, b.joints):
        assert_allclose(ja.reference, jb.reference, rtol=1e-14, atol=1e-16)
        for ma, mb in zip(ja.mounts, jb.mounts):
            for field in ("at", "stiffness", "damping", "loss_factor"):
                assert_allclose(getattr(ma, field), getattr(mb, field), rtol=1e-14, atol=1e-16)


def _apply(path, mode, value):
    parameter = Parameter("p", path, mode).resolve(SPEC)
    leaves = resolve_leaves(SPEC, [parameter], np.array([[value]]))
    return apply_values(SPEC, leaves, 0)


def test_scaled_mass():
    raw = copy.deepcopy(RAW)
    raw["bodies"]["platform"]["mass"] = 2.35 * 1.1
    _assert_same_model(_apply("bodies.platform.mass", "scale", 1.1), parse_model(raw))


def test_value_on_every_mount():
    raw = copy.deepcopy(RAW)
    for mount in raw["joints"]["platform_isolators"]["mounts"]:
        mount["damping"][1] = 50.0
    _assert_same_model(_apply("joints.platform_isolators.mounts[*].damping[1]", "value", 50.0),
                       parse_model(raw))


def test_offset_mount_position_moves_the_joint_reference():
    raw = copy.deepcopy(RAW)
    raw["joints"]["foundation_isolators"]["mounts"][2]["at"][0] = "-84 mm"
    moved = _apply("joints.foundation_isolators.mounts[2].at[0]", "offset", 0.002)
    _assert_same_model(moved, parse_model(raw))
    assert moved.joints[4].reference[0] != SPEC.joints[4].reference[0]


def test_single_spring_rotational_stiffness_and_mount_lists():
    raw = copy.deepcopy(RAW)
    raw["joints"]["gyro_x_hinge"]["stiffness"][3] = "5.2e3 N*m/rad"
    _assert_same_model(_apply("joints.gyro_x_hinge.stiffness[3]", "scale", 2.0),
                       parse_model(raw))
    raw = copy.deepcopy(RAW)
    for m in (0, 3):
        for i in (0, 2):
            raw["joints"]["platform_isolators"]["mounts"][m]["stiffness"][i] *= 0.5
    _assert_same_model(_apply("joints.platform_isolators.mounts[0,3].stiffness[0,2]", "scale",
                              0.5), parse_model(raw))


def test_symmetric_inertia_entry():
    raw = copy.deepcopy(RAW)
    raw["bodies"]["platform"]["inertia"][0][1] = "2 kg*cm^2"
    raw["bodies"]["platform"]["inertia"][1][0] = "2 kg*cm^2"
    _assert_same_model(_apply("bodies.platform.inertia[0][1]", "value", 2e-4), parse_model(raw))


def test_parameters_apply_in_order():
    first = Parameter("a", "bodies.platform.mass", "value").resolve(SPEC)
    second = Parameter("b", "bodies.platform.mass", "scale").resolve(SPEC)
    leaves = resolve_leaves(SPEC, [first, second], np.array([[2.0, 1.5], [3.0, 2.0]]))
    assert leaves[("body", "platform", "mass")].tolist() == [3.0, 6.0]


@pytest.mark.parametrize("path, mode, message", [
    ("bodies.plattform.mass", "scale", "unknown body 'plattform'"),
    ("joints.upper.mounts[*].damping", "scale", "unknown joint 'upper'"),
    ("bodies.platform.volume", "scale", "one of mass, centroid, inertia"),
    ("joints.platform_isolators.mounts[7].damping", "scale", "index [7]"),
    ("joints.platform_isolators.damping", "scale", "mounts[k]"),
    ("joints.platform_isolators.mounts[*].stiffness", "value", "different dimensions"),
    ("platform.mass", "scale", "cannot read the path"),
    ("bodies.platform.mass", "double", "unknown mode"),
])
def test_bad_paths_are_explained(path, mode, message):
    with pytest.raises(ModelError, match=message.replace("[", r"\[").replace("]", r"\]")) as exc:
        Parameter("p", path, mode).resolve(SPEC, "parameters[0]")
    assert exc.value.path.startswith("parameters[0]")


def test_impossible_samples_are_refused_before_running():
    mass = Parameter("m", "bodies.platform.mass", "offset").resolve(SPEC)
    with pytest.raises(ModelError, match="non-positive at 1 of 2 points") as exc:
        resolve_leaves(SPEC, [mass], np.array([[0.1], [-3.0]]), ["parameters[0]"])
    assert exc.value.path == "parameters[0]"
    bounded = Parameter("m", "bodies.platform.mass", "scale", bounds=(0.5, 2.0)).resolve(SPEC)
    with pytest.raises(ModelError, match=r"outside bounds \[0.5, 2\]"):
        resolve_leaves(SPEC, [bounded], np.array([[1.0], [2.5]]))
    inertia = Parameter("i", "bodies.platform.inertia[0][0]", "value").resolve(SPEC)
    with pytest.raises(ModelError, match="triangle inequality"):
        resolve_leaves(SPEC, [inertia], np.array([[1.0]]))
