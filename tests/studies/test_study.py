"""The study file: sampling plans and every error named by file and key path."""

import copy

import numpy as np
import pytest

import mstmm
from mstmm.errors import ModelError
from mstmm.studies import Study, read_study

BASE = {
    "model": str(mstmm.example_path()),
    "parameters": [{"name": "damping", "mode": "scale", "values": [0.5, 1.0, 2.0],
                    "path": "joints.platform_isolators.mounts[*].damping"}],
    "metrics": [{"kind": "natural_frequencies", "first": 3}]}


def _with(**changes):
    data = copy.deepcopy(BASE)
    for dotted, value in changes.items():
        target = data
        *head, last = dotted.split("__")
        for key in head:
            target = target[int(key)] if key.isdigit() else target[key]
        target[last] = value
    return data


def test_grid_list_and_range_designs():
    grid = Study.from_dict(_with(parameters=[
        BASE["parameters"][0],
        {"name": "x", "path": "joints.foundation_isolators.mounts[0].at[0]", "mode": "offset",
         "range": {"start": "-2 mm", "stop": "2 mm", "num": 3}}]))
    assert grid.grid_shape == (3, 3) and len(grid) == 9
    assert np.allclose(grid.design[:3, 1], [-0.002, 0.0, 0.002])
    assert grid.parameters[1].units == "m"
    listed = Study.from_dict(_with(sampling={"method": "list"}, parameters=[
        BASE["parameters"][0],
        {"name": "m", "path": "bodies.platform.mass", "values": ["2 kg", "2.5 kg", "3 kg"]}]))
    assert listed.design.tolist() == [[0.5, 2.0], [1.0, 2.5], [2.0, 3.0]]
    logs = Study.from_dict(_with(parameters__0__range={"start": 0.1, "stop": 10, "num": 3,
                                                       "spacing": "log"},
                                 parameters__0__values=None))
    assert np.allclose(logs.design[:, 0], [0.1, 1.0, 10.0])


def test_random_designs_are_reproducible():
    data = _with(sampling={"method": "random", "samples": 50, "seed": 3},
                 parameters__0__distribution={"kind": "normal", "mean": 1.0, "std": 0.1})
    a, b = Study.from_dict(data), Study.from_dict(data)
    assert np.array_equal(a.design, b.design) and a.design.shape == (50, 1)
    other = Study.from_dict({**data, "sampling": {"method": "random", "samples": 50, "seed": 4}})
    assert not np.array_equal(a.design, other.design)
    assert abs(a.design.mean() - 1.0) < 0.05


def _drop_values(data):
    del data["parameters"][0]["values"]
    return data


@pytest.mark.parametrize("data, path, message", [
    (_with(parameters__0__path="joints.upper.mounts[*].damping"), "parameters[0].path",
     "unknown joint 'upper'"),
    (_with(parameters__0__mode="value", parameters__0__path="bodies.platform.mass",
           parameters__0__values=["2 kg", "5 N*s/m"]), "parameters[0].values[1]",
     "has dimension"),
    (_with(parameters__0__bounds=[0.6, 3.0]), "parameters[0]", "outside bounds"),
    (_with(sampling={"method": "random", "samples": 1000, "seed": 1},
           parameters__0__path="bodies.platform.mass",
           parameters__0__distribution={"kind": "normal", "mean": 1.0, "std": 0.5}),
     "parameters[0]", "non-positive"),
    (_with(sampling={"method": "random", "samples": 10},
           parameters__0__distribution={"kind": "uniform", "low": 0.5, "high": 2.0}),
     "sampling", "seed"),
    (_with(sampling={"method": "sobol"}), "sampling.method", "unknown sampling method"),
    (_with(sampling={"method": "random", "samples": 10, "seed": 1}),
     "parameters[0].distribution", "needs distribution"),
    (_drop_values(_with()), "parameters[0]", "needs values"),
    (_with(sampling={"method": "list"}, parameters=[
        BASE["parameters"][0], {"name": "m", "path": "bodies.platform.mass",
                                "values": [1.0, 2.0]}]), "parameters", "equal lengths"),
    (_with(parameters=[BASE["parameters"][0], BASE["parameters"][0]]), "parameters",
     "unique"),
    (_with(parameters__0__colour="red"), "parameters[0].colour", "unknown key"),
    (_with(metrics=[{"kind": "fatigue"}]), "metrics[0].kind", "unknown metric kind"),
    (_with(metrics=[{"kind": "random", "response": "platform.y"}]), "metrics[0]",
     "missing key 'psd'"),
    (_with(metrics=[{"kind": "random", "response": "platform.y", "psd": "nope.csv"}]),
     "metrics[0].psd", "neither a PSD file nor a preset"),
    (_with(metrics=[{"kind": "random", "response": "plaform.y", "psd": "gevs-qual"}]),
     "metrics[0]", "plaform"),
    (_with(metrics=[{"kind": "natural_frequencies", "first": 3},
                    {"kind": "natural_frequencies", "first": 6}]), "metrics[1].name",
     "both give"),
    (_with(metrics=[{"kind": "natural_frequencies"}]), "metrics[0].first", "either first"),
    (_with(batch_size=0), "batch_size", "positive integer"),
    (_with(parameters__0__name="mode"), "parameters[0].name", "also a result variable"),
])
def test_errors_name_the_key_before_anything_runs(data, path, message):
    with pytest.raises(ModelError, match=message) as exc:
        Study.from_dict(data)
    assert exc.value.path == path


def test_file_errors_name_the_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("model = 'x.toml'\n[[parameters]\n")
    with pytest.raises(ModelError, match="TOML syntax error") as exc:
        read_study(bad)
    assert str(bad) in str(exc.value)
    missing_model = tmp_path / "study.toml"
    missing_model.write_text("model = 'nowhere.toml'\nparameters = []\nmetrics = []\n")
    with pytest.raises(ModelError, match="no such file") as exc:
        read_study(missing_model)
    assert "nowhere.toml" in str(exc.value)
