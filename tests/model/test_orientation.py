"""Reading oriented mounts: ``axes``, ``axis`` with {axial, radial}, and their errors."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from typer.testing import CliRunner

import mstmm
from mstmm.cli import app
from mstmm.errors import ModelError
from mstmm.model import parse_model

C, S = 0.6, 0.8
BASE = {
    "bodies": {"imu": {"mass": 2.0, "centroid": [0, 0, 0], "inertia": [3e-3, 3e-3, 3e-3]}},
    "joints": {"iso": {"connects": ["imu", "base"], "mounts": [
        {"at": [0.05, 0, 0], "stiffness": [1e5, 2e5, 3e5]},
        {"at": [-0.05, 0, 0], "stiffness": [1e5, 2e5, 3e5]},
        {"at": [0, 0.05, 0.01], "stiffness": [1e5, 2e5, 3e5]},
        {"at": [0, -0.05, 0.01], "stiffness": [1e5, 2e5, 3e5]}]}}}


def _with(**mount2) -> dict:
    data = copy.deepcopy(BASE)
    data["joints"]["iso"]["mounts"][2].update(mount2)
    return data


def _message(data) -> str:
    with pytest.raises(ModelError) as info:
        parse_model(data, "m.toml")
    return str(info.value)


def test_axes_give_the_rotated_stiffness():
    a = [[1, 0, 0], [0, C, S], [0, -S, C]]
    spec = parse_model(_with(axes=a))
    mount = spec.joints[0].mounts[2]
    assert mount.oriented and np.allclose(mount.axes, a, rtol=0, atol=1e-15)
    # The element's reduced stiffness at the mount: Aᵀ diag(k) A, computed here by hand.
    group = mstmm.Model(spec).newton_euler
    k_local = np.diag([1e5, 2e5, 3e5])
    expected = np.array(a, float).T @ k_local @ np.array(a, float)
    block = group.incidence.toarray()[12:15, :3]                 # mount 2's rows, body DOFs
    k_mount = block.T @ np.diag(group.mount_stiffness[12:15]) @ block
    np.testing.assert_allclose(k_mount, expected, rtol=1e-14, atol=1e-9)


def test_axis_with_axial_and_radial():
    axis = [0, 3.0, 4.0]                                         # not unit length
    spec = parse_model(_with(axis=axis, stiffness={"axial": "3e5 N/m", "radial": 1e5},
                             damping={"axial": 30, "radial": 10}, travel={"axial": "2 mm",
                                                                           "radial": "4 mm"}))
    mount = spec.joints[0].mounts[2]
    n = np.array(axis) / 5
    np.testing.assert_allclose(mount.axes[2], n, rtol=0, atol=1e-15)
    np.testing.assert_allclose(mount.axes @ mount.axes.T, np.eye(3), atol=1e-15)
    assert np.linalg.det(mount.axes) > 0
    # k = k_r I + (k_a − k_r) n nᵀ whatever the radial frame.
    a = mount.axes
    np.testing.assert_allclose(a.T @ np.diag(mount.stiffness[:3]) @ a,
                               1e5 * np.eye(3) + 2e5 * np.outer(n, n), rtol=1e-14, atol=1e-9)
    np.testing.assert_allclose(mount.damping[:3], [10, 10, 30])
    np.testing.assert_allclose(mount.travel, [4e-3, 4e-3, 2e-3])


CASES = {
    "not-orthonormal": (dict(axes=[[1, 0, 0], [0, 0.6, 0.83], [0, -0.8, 0.6]]),
                        ["joints.iso.mounts[2].axes", "not orthonormal",
                         "max |A Aᵀ − I| = 0.0489"]),
    "left-handed": (dict(axes=[[1, 0, 0], [0, 0, 1], [0, 1, 0]]),
                    ["joints.iso.mounts[2].axes", "left-handed", "det = -1"]),
    "not-3x3": (dict(axes=[[1, 0, 0], [0, 1, 0]]), ["joints.iso.mounts[2].axes",
                                                   "three rows"]),
    "zero-axis": (dict(axis=[0, 0, 0]), ["joints.iso.mounts[2].axis", "zero length"]),
    "both": (dict(axis=[0, 0, 1], axes=[[1, 0, 0], [0, 1, 0], [0, 0, 1]]),
             ["joints.iso.mounts[2].axis", "not both"]),
    "axial-without-axis": (dict(stiffness={"axial": 1e5, "radial": 2e4}),
                           ["joints.iso.mounts[2].stiffness", "needs the mount's axis"]),
    "axis-not-axisymmetric": (dict(axis=[0, 1, 1]),
                              ["joints.iso.mounts[2].stiffness", "axisymmetric",
                               "100000 and 200000"]),
    "axial-missing": (dict(axis=[0, 0, 1], stiffness={"axial": 1e5}),
                      ["joints.iso.mounts[2].stiffness", "missing key 'radial'"]),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_orientation_gets_one_clear_line(case, tmp_path):
    mount2, fragments = CASES[case]
    text = _message(_with(**mount2))
    for fragment in fragments:
        assert fragment in text, (fragment, text)


def test_cli_prints_one_line_and_exits_1(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("""
[bodies.imu]
mass = 2.0
centroid = [0, 0, 0]
inertia = [3e-3, 3e-3, 3e-3]
[joints.spring]
connects = ["imu", "base"]
at = [0, 0, 0]
stiffness = [1e5, 1e5, 1e5, 10, 10, 10]
axes = [[1, 0, 0], [0, 1, 0], [0, 0.1, 1]]
""")
    result = CliRunner().invoke(app, ["check", str(path)], catch_exceptions=False)
    assert result.exit_code == 1
    assert "Traceback" not in result.output
    assert "joints.spring.axes" in result.output and "not orthonormal" in result.output
    assert len(result.output.strip().splitlines()) == 1


def test_damping_ratio_along_an_oriented_spring():
    # One 6-value spring at the centroid of an isotropic body: c_i = 2ζ√(k_i m) along
    # each local axis (and 2ζ√(kr_i J) about it), so every mode has exactly ζ.
    a = [[C, S, 0], [-S, C, 0], [0, 0, 1]]
    k = [1e5, 2e5, 4e5, 10.0, 20.0, 40.0]
    spec = parse_model({
        "bodies": {"b": {"mass": 2.0, "centroid": [0, 0, 0], "inertia": [3e-3] * 3}},
        "joints": {"s": {"connects": ["base", "b"], "at": [0, 0, 0], "stiffness": k,
                         "damping_ratio": 0.05, "axes": a}}})
    c = spec.joints[0].mounts[0].damping
    load = np.array([2.0] * 3 + [3e-3] * 3)
    np.testing.assert_allclose(c, 2 * 0.05 * np.sqrt(np.array(k) * load), rtol=1e-14)


def test_identity_axes_keep_the_damping_ratio_rule():
    data = copy.deepcopy(BASE)
    for mount in data["joints"]["iso"]["mounts"]:
        mount["damping_ratio"] = 0.04
    plain = parse_model(data)
    for mount in data["joints"]["iso"]["mounts"]:
        mount["axes"] = np.eye(3).tolist()
    oriented = parse_model(data)
    for a, b in zip(plain.joints[0].mounts, oriented.joints[0].mounts):
        np.testing.assert_allclose(b.damping, a.damping, rtol=1e-15)


def test_written_model_keeps_its_axes():
    from mstmm.model.writer import model_to_dict
    spec = parse_model(_with(axes=[[1, 0, 0], [0, C, S], [0, -S, C]]))
    again = parse_model(model_to_dict(spec))
    np.testing.assert_array_equal(again.joints[0].mounts[2].axes, spec.joints[0].mounts[2].axes)


@pytest.mark.parametrize("form", ["axes", "axis"])
def test_a_tuned_tilt_is_written_back(form):
    from mstmm.model.schema import load_toml_text
    from mstmm.model.writer import edit_model_text
    from mstmm.studies.parameters import Parameter, apply_values, resolve_leaves
    orientation = ("axes = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\nstiffness = [1e5, 1e5, 3e5]\n"
                   if form == "axes" else
                   "axis = [0, 0, 2]\nstiffness = {axial = 3e5, radial = 1e5}\n")
    text = ('[bodies.box]\nmass = 2\ncentroid = [0, 0, 0]\ninertia = [1, 1, 1]\n'
            '[joints.spring]\nconnects = ["base", "box"]\nat = [0, 0, 0]\n' + orientation)
    spec = parse_model(load_toml_text(text, "box.toml"))
    parameter = Parameter("t", "joints.spring.tilt[0]", "value").resolve(spec, "p")
    tuned = apply_values(spec, resolve_leaves(spec, [parameter], [[np.radians(30.0)]]), 0)
    again = parse_model(load_toml_text(edit_model_text(text, tuned, [
        leaf.key for leaf in parameter.leaves], "box.toml"), "box.toml"))
    # Turned 30° about x: the axial direction is (0, −sin 30°, cos 30°).
    np.testing.assert_allclose(again.joints[0].mounts[0].axes[2], [0, -0.5, np.sqrt(0.75)],
                               atol=1e-15)
    k = again.joints[0].mounts[0]
    a = k.axes
    np.testing.assert_allclose(a.T @ np.diag(k.stiffness[:3]) @ a,
                               tuned.joints[0].mounts[0].axes.T @ np.diag([1e5, 1e5, 3e5])
                               @ tuned.joints[0].mounts[0].axes, rtol=1e-12, atol=1e-7)
