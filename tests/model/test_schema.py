"""Model files from the user's side: travel, names, deep or huge input (issue 10, 12)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import mstmm
from mstmm.errors import ModelError
from mstmm.model import parse_model, read_model_file
from mstmm.model.writer import model_to_dict


def _data(**mount):
    return {"bodies": {"imu": {"mass": 1.0, "centroid": [0, 0, 0], "inertia": [1e-3] * 3}},
            "joints": {"iso": {"connects": ["imu", "base"], "mounts": [
                {"at": [0.05 * np.cos(a), 0.05 * np.sin(a), 0], "stiffness": [1e5] * 3, **mount}
                for a in (0, 2.1, 4.2)]}}}


def test_travel_is_one_length_or_three():
    spec = mstmm.Model.from_dict(_data(travel="4 mm")).spec
    assert_allclose(spec.joints[0].mounts[0].travel, [4e-3] * 3, rtol=1e-15)
    spec = mstmm.Model.from_dict(_data(travel=["4 mm", "3 mm", 0.005])).spec
    assert_allclose(spec.joints[0].mounts[2].travel, [4e-3, 3e-3, 5e-3], rtol=1e-15)
    assert mstmm.Model.from_dict(_data()).spec.joints[0].mounts[0].travel is None


def test_travel_survives_writing_the_model():
    spec = mstmm.Model.from_dict(_data(travel=["4 mm", "3 mm", 0.005])).spec
    again = parse_model(model_to_dict(spec))
    assert_allclose(again.joints[0].mounts[1].travel, [4e-3, 3e-3, 5e-3], rtol=0)


@pytest.mark.parametrize("travel, fragment", [
    ("-4 mm", r"mounts\[0\]\.travel: travel must be a positive length"),
    (["4 mm", "0 mm", "4 mm"], r"mounts\[0\]\.travel\[1\]: travel must be a positive"),
    (["4 mm", "4 mm"], r"mounts\[0\]\.travel: expected one length"),
    ("4 g", r"mounts\[0\]\.travel: '4 g' has dimension"),
    ("inf mm", "not a finite number")])
def test_bad_travel(travel, fragment):
    with pytest.raises(ModelError, match=fragment):
        mstmm.Model.from_dict(_data(travel=travel))


def test_the_example_declares_its_travel_as_an_assumption():
    spec = mstmm.load(mstmm.example_path()).spec
    for joint in spec.joints:
        if joint.name.endswith("isolators"):
            assert all(m.travel is not None and np.all(m.travel > 0) for m in joint.mounts)
    text = mstmm.example_path().read_text()
    assert "travel" in text and "ASSUMPTION" in text


@pytest.mark.parametrize("name", ["imu\nx", "imu\tx", "a\rb"])
def test_names_with_control_characters_are_refused(name):
    data = _data()
    data["bodies"] = {name: data["bodies"]["imu"]}
    data["joints"]["iso"]["connects"] = [name, "base"]
    with pytest.raises(ModelError, match="control character"):
        mstmm.Model.from_dict(data)


def test_a_400_digit_integer_mass_names_its_key():
    data = _data()
    data["bodies"]["imu"]["mass"] = int("1" * 400)
    with pytest.raises(ModelError, match=r"bodies\.imu\.mass: the number .* far out of range"):
        mstmm.Model.from_dict(data)


def test_a_1e300_kg_mass_is_refused():
    data = _data()
    data["bodies"]["imu"]["mass"] = "1e300 kg"
    with pytest.raises(ModelError, match=r"bodies\.imu\.mass: '1e300 kg' is out of range: "
                                         r"values must be at most 1e\+15"):
        mstmm.Model.from_dict(data)


def _file(tmp_path, text: str):
    path = tmp_path / "model.toml"
    path.write_text(text)
    return path


def test_a_toml_file_nested_5000_deep_is_one_message(tmp_path):
    path = _file(tmp_path, "title = " + "[" * 5000 + "]" * 5000 + "\n")
    with pytest.raises(ModelError, match=r"model\.toml: arrays or tables are nested too deeply"):
        read_model_file(path)


def test_a_5000_digit_integer_in_a_file_is_one_message(tmp_path):
    path = _file(tmp_path, "[bodies.b]\nmass = " + "1" * 5000 + "\n")
    with pytest.raises(ModelError, match=r"model\.toml: cannot read a value \(Exceeds the limit"):
        read_model_file(path)


def test_a_binary_model_file_is_one_message(tmp_path):
    path = tmp_path / "model.toml"
    path.write_bytes(b"\xff\xfe\x00binary")
    with pytest.raises(ModelError, match=r"model\.toml: not a UTF-8 text file"):
        mstmm.load(path)


def test_a_hostile_unit_string_in_a_file_names_file_and_key(tmp_path):
    path = _file(tmp_path, '[bodies.b]\nmass = "10**10**10 kg"\ncentroid = [0, 0, 0]\n'
                           'inertia = [1, 1, 1]\n[joints]\n')
    with pytest.raises(ModelError, match=r"model\.toml: bodies\.b\.mass: cannot read"):
        mstmm.load(path)


_HOSTILE = [None, True, 0, -1, 1e308, float("nan"), float("inf"), 10**400, "", "abc", "5 g",
            "10**10**10 kg", "1e999 kg", [], [1], [1, 2], [[1]], {}, {"a": 1}, "2 kg*", "(",
            "3 m^99", "nan kg", {"frequency_hz": [1, 2], "values": [[1, 2, 3], [4, 5]]},
            {"frequency_hz": ["a"], "values": [[1, 1, 1]]}, [[1, 2, 3]] * 3, "0.03",
            ["1 mm"] * 3, 1e-300, "x" * 200, [float("nan")] * 3, [1e300] * 6,
            {"frequency_hz": [1, 10], "values": [[1, 0, 1], [1, 1, 1]]}]


def _paths(node, prefix=()):
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(
        node, list) else ()
    for key, value in items:
        yield prefix + (key,)
        yield from _paths(value, prefix + (key,))


#: Values no key of a model accepts (the title, a free string, is not mutated with them).
_ALWAYS_INVALID = [None, True, float("nan"), float("inf"), 10**400, "(", "nan kg", "1e999 kg",
                   "10**10**10 kg", [float("nan")] * 3, {"a": 1}]


def _key_path(path) -> str:
    return "".join(f"[{k}]" if isinstance(k, int) else (f".{k}" if i else k)
                   for i, k in enumerate(path))


def test_mutated_example_models_raise_only_model_errors():
    """Every mutation raises a ModelError or nothing else; a value no key accepts is always
    refused, by a message naming the mutated key or the table that holds it."""
    import copy
    import random
    import tomllib
    base = tomllib.loads(mstmm.example_path().read_text())
    paths = [p for p in _paths(base) if p != ("title",)]
    rng = random.Random(1)
    refused = 0
    for _ in range(400):
        data = copy.deepcopy(base)
        path = rng.choice(paths)
        node = data
        for key in path[:-1]:
            node = node[key]
        hostile = rng.random() < 0.5
        value = copy.deepcopy(rng.choice(_ALWAYS_INVALID if hostile else _HOSTILE))
        if isinstance(node[path[-1]], dict) and rng.random() < 0.3:
            node[path[-1]][rng.choice(["damping_ratio", "travel", "damping", "bogus"])] = value
            where = _key_path(path)
        else:
            node[path[-1]] = value
            where = _key_path(path[:-1])
        if not hostile:
            try:
                mstmm.Model.from_dict(data)  # model checks and the topology
            except ModelError:
                pass
            continue
        with pytest.raises(ModelError) as info:
            mstmm.Model.from_dict(data)
        assert info.value.path.startswith(where), (path, value, str(info.value))
        refused += 1
    assert refused > 150  # about half of the 400 mutations


def test_nan_inertia_is_named_as_not_finite_rather_than_not_positive_definite():
    data = _data()
    data["bodies"]["imu"]["inertia"] = [float("nan"), 1e-3, 1e-3]
    with pytest.raises(ModelError, match=r"bodies\.imu\.inertia\[0\]: nan is not a finite"):
        mstmm.Model.from_dict(data)
