"""Responses must not depend on the frame, names, file order or the choice of root."""

import copy

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation

import mstmm
from random_models import random_tree

FREQ_HZ = np.geomspace(0.5, 3000, 120)
SEEDS = [1, 5, 9]


def map_points(data, transform):
    """Apply ``transform`` to every position in a model dictionary."""
    data = copy.deepcopy(data)
    for body in data["bodies"].values():
        body["centroid"] = transform(body["centroid"])
    for joint in data["joints"].values():
        for mount in joint.get("mounts", [joint]):
            mount["at"] = transform(mount["at"])
    return data


def close(a, b, rtol=1e-9):
    assert_allclose(a, b, rtol=rtol, atol=1e-12 * np.abs(b).max())


@pytest.mark.parametrize("seed", SEEDS)
def test_translating_the_model_changes_no_response_to_translation(seed):
    data = random_tree(seed)
    shift = np.array([0.3, -1.2, 0.7])
    moved = map_points(data, lambda p: (np.asarray(p) + shift).tolist())
    a = mstmm.Model.from_dict(data).base_response(FREQ_HZ)[..., :3]
    b = mstmm.Model.from_dict(moved).base_response(FREQ_HZ)[..., :3]
    close(b, a)


def isotropic(data):
    """Isotropic mounts, so that a rotated model is still diagonal in global axes."""
    data = copy.deepcopy(data)
    for joint in data["joints"].values():
        for mount in joint.get("mounts", [joint]):
            for key in ("stiffness", "damping"):
                if key in mount:
                    v = mount[key]
                    mount[key] = [float(np.mean(v[:3]))] * 3 + (
                        [float(np.mean(v[3:]))] * 3 if len(v) == 6 else [])
    return data


@pytest.mark.parametrize("seed", SEEDS)
def test_rotating_the_model_rotates_the_responses(seed):
    data = isotropic(random_tree(seed))
    rot = Rotation.from_euler("xyz", [0.3, -0.7, 1.1]).as_matrix()
    turned = map_points(data, lambda p: (rot @ p).tolist())
    for body in turned["bodies"].values():
        body["inertia"] = (rot @ np.asarray(body["inertia"]) @ rot.T).tolist()
    r6 = np.kron(np.eye(2), rot)
    a = mstmm.Model.from_dict(data).base_response(FREQ_HZ)
    b = mstmm.Model.from_dict(turned).base_response(FREQ_HZ)
    # Body motion per base motion transforms as H' = R H Rᵀ.
    close(b, r6 @ a @ r6.T)


@pytest.mark.parametrize("seed", SEEDS)
def test_renaming_and_reordering_change_nothing(seed):
    data = random_tree(seed)
    names = {name: f"renamed_{i}" for i, name in enumerate(reversed(list(data["bodies"])))}
    renamed = {"bodies": {names[k]: v for k, v in reversed(list(data["bodies"].items()))},
               "joints": {}}
    for k, joint in reversed(list(data["joints"].items())):
        joint = dict(joint)
        joint["connects"] = [names.get(c, c) for c in reversed(joint["connects"])]
        if "mounts" in joint:
            joint["mounts"] = list(reversed(joint["mounts"]))
        renamed["joints"][f"joint_{k}"] = joint
    a = mstmm.Model.from_dict(data)
    b = mstmm.Model.from_dict(renamed)
    for body in data["bodies"]:
        responses_a = [f"{body}.{d}" for d in ("x", "y", "z", "rx", "ry", "rz")]
        responses_b = [f"{names[body]}.{d}" for d in ("x", "y", "z", "rx", "ry", "rz")]
        for excite in ("base.x", "base.ry"):
            close(b.frf(FREQ_HZ, excite, responses_b), a.frf(FREQ_HZ, excite, responses_a))
    assert_allclose(b.natural_frequencies(3000), a.natural_frequencies(3000), rtol=1e-12)


@pytest.mark.parametrize("seed", SEEDS)
def test_the_choice_of_root_changes_nothing(seed):
    spec = mstmm.Model.from_dict(random_tree(seed)).spec
    reference = mstmm.Model(spec).base_response(FREQ_HZ)
    for root in spec.bodies:
        model = mstmm.Model(spec, root=root)
        assert model.forest[0].root == root
        close(model.base_response(FREQ_HZ), reference)
        assert_allclose(model.natural_frequencies(3000), mstmm.Model(spec).natural_frequencies(
            3000), rtol=1e-12)


def test_symmetric_model_under_y_excitation_does_not_rotate():
    mounts = [{"at": [x, 0.0, z], "stiffness": [3e4, 1e5, 3e4], "damping": [5, 20, 5]}
              for x in (-0.05, 0.05) for z in (-0.04, 0.04)]
    data = {"bodies": {
        "foundation": {"mass": 2.0, "centroid": [0, 0.03, 0], "inertia": [8e-3, 1.2e-2, 9e-3]},
        "platform": {"mass": 1.5, "centroid": [0, 0.09, 0], "inertia": [5e-3, 7e-3, 6e-3]},
        "gyro": {"mass": 0.5, "centroid": [0, 0.13, 0], "inertia": [4e-4, 5e-4, 4.5e-4]}},
        "joints": {
            "lower": {"connects": ["foundation", "base"], "mounts": mounts},
            "upper": {"connects": ["platform", "foundation"],
                      "mounts": [dict(m, at=[m["at"][0], 0.06, m["at"][2]]) for m in mounts]},
            "hinge": {"connects": ["gyro", "platform"], "at": [0, 0.12, 0],
                      "stiffness": [1e6, 2e6, 1e6, 500, 800, 500]}}}
    model = mstmm.Model.from_dict(data)
    for method in mstmm.METHODS:
        h = model.frf(FREQ_HZ, "base.y", [f"{b}.{d}" for b in data["bodies"]
                                          for d in ("y", "rx", "ry", "rz", "x", "z")],
                      method=method)
        translations_y = np.abs(h[:, ::6])
        others = np.abs(np.delete(h, np.s_[::6], axis=1))
        assert others.max() <= 1e-14 * translations_y.max(), method
