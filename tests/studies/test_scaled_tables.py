"""A study that scales a coefficient tabulated against temperature (or frequency) scales
its table (issue 19: the bundled example's studies vary its rubber mounts): every point
equals the direct analysis of the model file with the scaled table typed in."""

from __future__ import annotations

import numpy as np
import pytest

import mstmm
from mstmm.studies.parameters import Parameter, apply_values, resolve_leaves

T = [-40, 20, 70]
K = [[4e5, 3e5, 5e5], [2e5, 1.5e5, 2.5e5], [1e5, 0.8e5, 1.2e5]]
C = [[30.0, 30.0, 30.0], [6.0, 6.0, 6.0]]
HZ = [10, 1000]
ETA = [[[0.3] * 3, [0.4] * 3], [[0.1] * 3, [0.15] * 3]]


def _model(k_scale=(1.0, 1.0, 1.0), c_scale=1.0, eta_scale=1.0) -> dict:
    return {"bodies": {"m": {"mass": 2.0, "centroid": [0.01, 0, 0.01],
                             "inertia": [0.01, 0.012, 0.015]}},
            "reference_temperature": "20 degC",
            "joints": {"iso": {"connects": ["base", "m"], "mounts": [
                {"at": [0.05, 0, 0],
                 "stiffness": {"temperature_c": T, "values": [
                     [v * s for v, s in zip(row, k_scale)] for row in K]},
                 "damping": {"temperature_c": [-40, 70],
                             "values": [[v * c_scale for v in row] for row in C]}},
                {"at": [-0.05, 0.01, 0], "stiffness": [2e5, 1e5, 3e5], "damping": [10.0] * 3},
                {"at": [0, 0.05, 0.01], "stiffness": [2e5, 2e5, 2e5],
                 "loss_factor": {"temperature_c": [-40, 70], "frequency_hz": HZ, "values": [
                     [[v * eta_scale for v in r] for r in block] for block in ETA]}}]}}}


def _point(spec, parameters, row):
    resolved = [p.resolve(spec, f"parameters[{i}]") for i, p in enumerate(parameters)]
    values = resolve_leaves(spec, resolved, np.array([row], dtype=float))
    return mstmm.Model(apply_values(spec, values, 0))


F = np.geomspace(5, 500, 80)


@pytest.mark.parametrize("temperature", [None, "-10 degC", "70 degC"])
def test_scaling_a_temperature_table_equals_the_scaled_table_typed_in(temperature):
    spec = mstmm.Model.from_dict(_model()).spec
    parameters = [Parameter("k", "joints.iso.mounts[0].stiffness[1,2]", "scale"),
                  Parameter("c", "joints.iso.mounts[0].damping", "scale"),
                  Parameter("eta", "joints.iso.mounts[2].loss_factor", "scale")]
    row = [1.7, 0.4, 2.5]
    if temperature is not None:   # the temperature first, then the scales
        parameters.insert(0, Parameter("t", "temperature"))
        row.insert(0, float(temperature.split()[0]))          # degC
    point = _point(spec, parameters, row)
    direct = mstmm.Model.from_dict(_model((1.0, 1.7, 1.7), 0.4, 2.5), temperature=temperature)
    assert np.allclose(point.natural_frequencies(1e4), direct.natural_frequencies(1e4),
                       rtol=1e-12, atol=0)
    a, b = point.frf(F, "base.z", ["m.z", "m.rx"]), direct.frf(F, "base.z", ["m.z", "m.rx"])
    assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(b))
    # and the point's tables are the scaled ones, so the model at another temperature too
    tables = point.spec.joints[0].mounts[0].temperature_tables
    np.testing.assert_allclose(tables["stiffness"].values[:, :3],
                               np.array(K) * [1.0, 1.7, 1.7], rtol=1e-15)
    np.testing.assert_allclose(tables["damping"].values[:, :3], np.array(C) * 0.4, rtol=1e-15)


def test_a_scaled_frequency_table_of_loss_factor_scales_too():
    data = _model()
    data["joints"]["iso"]["mounts"][2]["loss_factor"] = {"frequency_hz": HZ,
                                                         "values": ETA[0]}
    spec = mstmm.Model.from_dict(data).spec
    point = _point(spec, [Parameter("eta", "joints.iso.mounts[2].loss_factor", "scale")], [2.0])
    data["joints"]["iso"]["mounts"][2]["loss_factor"]["values"] = [[2 * v for v in r]
                                                                   for r in ETA[0]]
    direct = mstmm.Model.from_dict(data)
    a, b = point.frf(F, "base.z", "m.z"), direct.frf(F, "base.z", "m.z")
    assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(b))


def test_a_tuned_table_is_written_back_row_by_row():
    """edit_model_text (how mstmm tune writes its result) rewrites every row of a scaled
    temperature table, 1-D and 2-D, and the file reads back as the tuned model."""
    import tomlkit
    from mstmm.model import parse_model
    from mstmm.model.schema import load_toml_text
    from mstmm.model.writer import edit_model_text
    text = tomlkit.dumps(_model())
    spec = parse_model(load_toml_text(text, "m.toml"))
    parameters = [Parameter("k", "joints.iso.mounts[0].stiffness[2]", "scale"),
                  Parameter("eta", "joints.iso.mounts[2].loss_factor", "scale")]
    tuned = _point(spec, parameters, [1.25, 0.5]).spec
    keys = [("mount", "iso", 0, "stiffness", 2)] + [("mount", "iso", 2, "loss_factor", i)
                                                    for i in range(3)]
    again = parse_model(load_toml_text(edit_model_text(text, tuned, keys, "m.toml"), "m.toml"))
    expected = parse_model(_model((1.0, 1.0, 1.25), eta_scale=0.5))
    for key, table in expected.joints[0].mounts[0].temperature_tables.items():
        np.testing.assert_allclose(again.joints[0].mounts[0].temperature_tables[key].values,
                                   table.values, rtol=1e-12)
    np.testing.assert_allclose(
        again.joints[0].mounts[2].temperature_tables["loss_factor"].values,
        expected.joints[0].mounts[2].temperature_tables["loss_factor"].values, rtol=1e-12)
