"""Study metrics against the single-model analyses of independently built variants."""

import dataclasses

import numpy as np
import pytest
from scipy.optimize import minimize_scalar
from numpy.testing import assert_allclose

import mstmm
from mstmm.analyses.attitude.frequency_domain import DEG_PER_H, attitude_error_random, attitude_error_sine
from mstmm.environments import SineInput
from mstmm.frequency import Frequency
from mstmm.model import scale_joint
from mstmm.solvers import NewtonEulerModel
from mstmm.errors import SolverError
from mstmm.studies import Study

EXAMPLE = mstmm.example_path()
PSD = str(mstmm.example_path("lgsimu-psd.csv"))
FACTORS = [0.5, 2.0]


@pytest.fixture(scope="module")
def result():
    study = Study.from_dict({
        "model": str(EXAMPLE),
        "parameters": [{"name": "damping", "mode": "scale", "values": FACTORS,
                        "path": "joints.platform_isolators.mounts[*].damping"}],
        "metrics": [
            {"kind": "natural_frequencies", "first": 6},
            {"kind": "natural_frequencies", "band_hz": [30, 60], "name": "band"},
            {"kind": "random", "response": "platform.y", "psd": PSD},
            {"kind": "index", "response": "platform.y", "psd": PSD, "limit": "2 g",
             "min_drop_db_per_octave": 6.0},
            {"kind": "attitude", "body": "platform", "psd": PSD,
             "accelerometer": "platform.accelerometer_x"},
            {"kind": "sine_attitude", "body": "platform", "points": 300},
            {"kind": "peak_transmissibility", "response": "platform.accelerometer_y.y"},
            {"kind": "sine", "response": "gyro_x.y", "frequencies_hz": [25.0, 150.0],
             "amplitude": "2 g"}]})
    return study.run(workers=1)


def _variant(factor):
    return mstmm.Model(scale_joint(mstmm.load(EXAMPLE).spec, "platform_isolators",
                                   damping=factor))


@pytest.mark.parametrize("point", [0, 1])
def test_every_metric_equals_the_direct_analysis(result, point):
    model = _variant(FACTORS[point])
    r = result.isel(point=point)
    psd = mstmm.RandomSpectrum.read(PSD)
    hz, _ = model.newton_euler.natural_frequencies()  # independent: eigh(K, M)
    assert_allclose(r.natural_frequency_hz, hz[:6], rtol=1e-9)
    band = hz[(hz >= 30) & (hz < 60)]
    assert int(r.band_modes_in_band) == len(band)
    assert_allclose(r.band_natural_frequency_hz[:len(band)], band, rtol=1e-9)
    assert np.isnan(r.band_natural_frequency_hz[len(band):]).all()
    # Defaults on both sides: a study point is the direct analysis with the same settings.
    rms = mstmm.random_response(model, {"base.y": psd}, "platform.y")
    assert float(r.grms) == float(rms.rms[0])  # exact: the same analysis, same defaults
    verdict = rms.check(2.0, 200.0, 6.0)
    assert bool(r.index_pass) == verdict.passed
    assert_allclose(r.index_slope_db_per_octave, verdict.slope_db_per_octave, rtol=1e-9)
    att = attitude_error_random(model, {"base.y": psd}, "platform", 20e-3,
                                accelerometer="platform.accelerometer_x")
    assert_allclose(r.mean_attitude_error_rate_deg_per_h, att.mean_error_rate * DEG_PER_H,
                    rtol=1e-9)
    assert_allclose(r.mean_sculling_rate_m_per_s2, att.mean_sculling_rate, rtol=1e-9)
    sine = SineInput(Frequency.from_range(5, 2000, 300, log=True), 9.80665, "acceleration")
    err = np.linalg.norm(attitude_error_sine(model, sine, "platform", 20e-3).error_rate,
                         axis=1) * DEG_PER_H
    assert_allclose(r.max_attitude_error_rate_deg_per_h, err.max(), rtol=1e-9)
    grid = Frequency.from_range(1, 2000, 2000, log=True)
    h = np.abs(model.frf(grid, "base.y", "platform.accelerometer_y.y", method="newton-euler"))
    # The true peak, found independently: scipy's bounded search on the Newton–Euler FRF.
    k = int(np.argmax(h))
    best = minimize_scalar(lambda f: -abs(model.frf([f], "base.y", "platform.accelerometer_y.y",
                                                    method="newton-euler")[0]),
                           bounds=(grid.hz[k - 1], grid.hz[k + 1]), method="bounded",
                           options={"xatol": 1e-9})
    assert float(r.peak_transmissibility) >= h.max()
    assert_allclose(r.peak_transmissibility, -best.fun, rtol=1e-9)
    assert_allclose(r.peak_frequency_hz, best.x, rtol=2e-6)
    a = np.abs(model.frf([25.0, 150.0], "base.y", "gyro_x.y", method="newton-euler",
                         quantity="acceleration", per="displacement")) * 2 / (2 * np.pi * np.array(
                             [25.0, 150.0])) ** 2  # 2 g in, g out
    assert_allclose(r.sine_amplitude, a, rtol=1e-9)


def test_more_damping_lowers_the_response(result):
    assert result.grms[1] < result.grms[0]
    assert result.max_attitude_error_rate_deg_per_h[1] < result.max_attitude_error_rate_deg_per_h[0]


def test_a_singular_point_is_recorded_and_the_rest_goes_on():
    study = Study.from_dict({
        "model": str(EXAMPLE),
        "parameters": [{"name": "k", "mode": "scale", "values": [1.0, 0.0, 0.5],
                        "path": "joints.foundation_isolators.mounts[*].stiffness"}],
        "metrics": [{"kind": "natural_frequencies", "first": 3},
                    {"kind": "random", "response": "platform.y", "psd": PSD}]})
    result = study.run(workers=1)
    errors = result.error.values.tolist()
    assert errors[0] == errors[2] == ""
    assert "foundation_isolators" in errors[1] and "singular" in errors[1]
    assert np.isnan(result.grms[1]) and np.isfinite(result.grms[[0, 2]]).all()
    assert result.attrs["failed_points"] == 1


def test_tabulated_joints_are_solved_point_by_point(tmp_path):
    model = tmp_path / "rubber.toml"
    model.write_text("""
[bodies.box]
mass = 2.0
centroid = [0, 0.05, 0]
inertia = [0.01, 0.012, 0.011]
[joints.rubber]
connects = ["box", "base"]
mounts = [
  {at = [0.05, 0, 0.05], stiffness = {frequency_hz = [1, 1000], values = [[1e4, 2e4, 1e4], [3e4, 6e4, 3e4]]}, loss_factor = [0.1, 0.1, 0.1]},
  {at = [-0.05, 0, 0.05], stiffness = [1e4, 2e4, 1e4], loss_factor = [0.1, 0.1, 0.1]},
  {at = [0, 0, -0.06], stiffness = [1e4, 2e4, 1e4], loss_factor = [0.1, 0.1, 0.1]},
]
""")
    study = Study.from_dict({
        "model": str(model),
        "parameters": [{"name": "k", "mode": "scale", "values": [0.5, 1.0],
                        "path": "joints.rubber.mounts[*].stiffness"}],
        "metrics": [{"kind": "peak_transmissibility", "response": "box.y", "points": 200}]})
    result = study.run(workers=1)
    for point, factor in enumerate([0.5, 1.0]):
        variant = mstmm.Model(scale_joint(mstmm.load(model).spec, "rubber", stiffness=factor))
        grid = Frequency.from_range(1, 2000, 200, log=True)
        h = np.abs(variant.frf(grid, "base.y", "box.y", method="newton-euler"))
        k = int(np.argmax(h))
        best = minimize_scalar(lambda f, variant=variant: -abs(variant.frf(
                                   [f], "base.y", "box.y", method="newton-euler")[0]),
                               bounds=(grid.hz[k - 1], grid.hz[k + 1]), method="bounded",
                               options={"xatol": 1e-9})
        assert_allclose(result.peak_transmissibility[point], -best.fun, rtol=1e-9)


def test_a_point_that_breaks_the_batch_is_isolated(monkeypatch):
    import mstmm.studies.evaluate as evaluate
    real = evaluate.DesignBatch

    class Fragile(real):  # stands for an unforeseen failure at one design point
        def __init__(self, solvers):
            if any(s.spec.bodies["platform"].mass > 3.0 for s in solvers):
                raise SolverError("cannot handle this design")
            super().__init__(solvers)

    monkeypatch.setattr(evaluate, "DesignBatch", Fragile)
    study = Study.from_dict({
        "model": str(EXAMPLE),
        "parameters": [{"name": "m", "mode": "value", "values": [2.0, 3.5, 2.5],
                        "path": "bodies.platform.mass"}],
        "metrics": [{"kind": "natural_frequencies", "first": 2}]})
    result = study.run(workers=1)
    assert result.error.values.tolist() == ["", "SolverError: cannot handle this design", ""]
    spec = mstmm.load(EXAMPLE).spec
    for point, mass in ((0, 2.0), (2, 2.5)):
        bodies = {**spec.bodies,
                  "platform": dataclasses.replace(spec.bodies["platform"], mass=mass)}
        hz, _ = NewtonEulerModel(dataclasses.replace(spec, bodies=bodies)).natural_frequencies()
        assert_allclose(result.natural_frequency_hz[point], hz[:2], rtol=1e-9)


def test_a_programming_error_is_not_turned_into_a_point_failure(monkeypatch):
    import mstmm.studies.evaluate as evaluate

    class Broken(evaluate.DesignBatch):
        def __init__(self, solvers):
            raise TypeError("a bug")

    monkeypatch.setattr(evaluate, "DesignBatch", Broken)
    study = Study.from_dict({
        "model": str(EXAMPLE),
        "parameters": [{"name": "m", "mode": "value", "values": [2.0, 2.5],
                        "path": "bodies.platform.mass"}],
        "metrics": [{"kind": "natural_frequencies", "first": 2}]})
    with pytest.raises(TypeError, match="a bug"):
        study.run(workers=1)


def test_adaptive_random_metric_on_tabulated_joints_equals_the_direct_analysis(tmp_path):
    model = tmp_path / "rubber.toml"
    model.write_text("""
[bodies.box]
mass = 2.0
centroid = [0, 0.05, 0]
inertia = [0.01, 0.012, 0.011]
[joints.rubber]
connects = ["box", "base"]
mounts = [
  {at = [0.05, 0, 0.05], stiffness = {frequency_hz = [1, 1000], values = [[1e4, 2e4, 1e4], [3e4, 6e4, 3e4]]}, loss_factor = [0.1, 0.1, 0.1]},
  {at = [-0.05, 0, 0.05], stiffness = [1e4, 2e4, 1e4], loss_factor = [0.1, 0.1, 0.1]},
  {at = [0, 0, -0.06], stiffness = [1e4, 2e4, 1e4], loss_factor = [0.1, 0.1, 0.1]},
]
""")
    study = Study.from_dict({
        "model": str(model),
        "parameters": [{"name": "k", "mode": "scale", "values": [0.5, 1.0],
                        "path": "joints.rubber.mounts[*].stiffness"}],
        "metrics": [{"kind": "random", "response": "box.y", "psd": PSD}]})
    result = study.run(workers=1)
    psd = mstmm.RandomSpectrum.read(PSD)
    for point, factor in enumerate([0.5, 1.0]):
        variant = mstmm.Model(scale_joint(mstmm.load(model).spec, "rubber", stiffness=factor))
        direct = mstmm.random_response(variant, {"base.y": psd}, "box.y")
        assert float(result.grms[point]) == float(direct.rms[0])  # the same arithmetic: exact
