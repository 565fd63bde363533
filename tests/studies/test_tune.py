"""Tuning: the bundled demo recovers 25/46/85 Hz, and a constrained minimum is a minimum."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import mstmm
from mstmm.model import parse_model
from mstmm.model.writer import model_to_dict
from mstmm.solvers import NewtonEulerModel
from mstmm.studies import Study, read_study, tune
from mstmm.studies.parameters import apply_values, resolve_leaves

EXAMPLE = mstmm.example_path()
PSD = str(mstmm.example_path("lgsimu-psd.csv"))


def test_demo_recovers_the_target_frequencies_from_a_detuned_start():
    study = read_study(mstmm.example_path("lgsimu-tune.toml"))
    detuned = apply_values(study.model, resolve_leaves(  # the start really is detuned
        study.model, study.parameters, np.array([[0.6, 1.4, 0.7]])), 0)
    start_hz, _ = NewtonEulerModel(detuned).natural_frequencies()
    assert np.abs(start_hz[[2, 4, 8]] / [25, 46, 85] - 1).max() > 0.1
    result = tune(study)
    assert result.success
    # Independent check: eigh(K, M) of the tuned model, after a round trip through TOML.
    tuned = parse_model(model_to_dict(result.model))
    hz, _ = NewtonEulerModel(tuned).natural_frequencies()
    assert_allclose(hz[[2, 4, 8]], [25.0, 46.0, 85.0], rtol=1e-3)
    for original, found in zip(study.model.joints, tuned.joints):
        for a, b in zip(original.mounts, found.mounts):
            assert_allclose(b.stiffness, a.stiffness, rtol=1e-3)
    assert "| natural_frequency_hz[mode=3] = 25 |" in result.report()


@pytest.mark.thorough   # 12 s
def test_minimum_attitude_error_subject_to_an_rms_limit():
    study = Study.from_dict({
        "model": str(EXAMPLE),
        "parameters": [{"name": "damping", "mode": "scale", "bounds": [0.25, 4.0],
                        "path": "joints.platform_isolators.mounts[*].damping"}],
        "metrics": [{"kind": "attitude", "body": "platform", "psd": PSD},
                    {"kind": "random", "response": "platform.y", "psd": PSD}],
        "tune": {"start": {"damping": 0.5},
                 "minimize": "mean_attitude_error_magnitude_deg_per_h",
                 "targets": [{"variable": "grms", "at_most": 1.40}]}})
    result = tune(study)
    assert result.success
    best = result.parameters["damping"]
    # A scan of the same study: the optimum is the most damped feasible design.
    metrics = [{"kind": "attitude", "body": "platform", "psd": PSD},
               {"kind": "random", "response": "platform.y", "psd": PSD}]
    scan = Study.from_dict({
        "model": str(EXAMPLE), "metrics": metrics,
        "parameters": [{"name": "damping", "mode": "scale",
                        "values": np.linspace(0.25, 4, 61).tolist(),
                        "path": "joints.platform_isolators.mounts[*].damping"}]}).run(workers=1)
    feasible = scan.grms.values <= 1.40
    assert result.achieved[0] <= 1.40 * (1 + 1e-6)
    assert result.objective <= scan.mean_attitude_error_magnitude_deg_per_h.values[
        feasible].min() * (1 + 1e-6)
    # the limit is active: the error falls with damping all the way to the bound 4, while
    # the Grms has its minimum 1.38 near 2.3 and rises again, through 1.40 near 3.2
    assert_allclose(result.achieved[0], 1.40, rtol=1e-4)
    assert 1.0 < best < 4.0


@pytest.mark.parametrize("tune_table, path, message", [
    ({}, "tune", "no \\[tune\\] table"),
    ({"targets": [{"variable": "nope", "equals": 1.0}]}, "tune.targets[0].variable",
     "unknown variable 'nope'"),
    ({"targets": [{"variable": "natural_frequency_hz", "equals": 25.0}]},
     "tune.targets[0].select", "select = {mode = ..}"),
    ({"targets": [{"variable": "natural_frequency_hz", "select": {"mode": 40}, "equals": 1.0}]},
     "tune.targets[0].select.mode", "is not one of"),
    ({"targets": [{"variable": "natural_frequency_hz", "select": {"mode": 1}}]},
     "tune.targets[0]", "exactly one of"),
    ({"start": {"k": 9.0}, "targets": [{"variable": "natural_frequency_hz",
                                        "select": {"mode": 1}, "equals": 15.0}]},
     "tune.start", "outside its bounds"),
])
def test_tuning_errors_are_explained(tune_table, path, message):
    study = Study.from_dict({
        "model": str(EXAMPLE),
        "parameters": [{"name": "k", "mode": "scale", "bounds": [0.5, 2.0],
                        "path": "joints.platform_isolators.mounts[*].stiffness"}],
        "metrics": [{"kind": "natural_frequencies", "first": 3}], "tune": tune_table})
    with pytest.raises(mstmm.ModelError, match=message) as exc:
        tune(study)
    assert exc.value.path == path


def test_tuning_needs_bounds():
    study = Study.from_dict({
        "model": str(EXAMPLE),
        "parameters": [{"name": "k", "mode": "scale", "values": [1.0],
                        "path": "joints.platform_isolators.mounts[*].stiffness"}],
        "metrics": [{"kind": "natural_frequencies", "first": 3}],
        "tune": {"targets": [{"variable": "natural_frequency_hz", "select": {"mode": 1},
                              "equals": 15.0}]}})
    with pytest.raises(mstmm.ModelError, match="bounds") as exc:
        tune(study)
    assert exc.value.path == "parameters[0].bounds"
