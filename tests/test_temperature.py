"""Mount tables against temperature: a model evaluated at a temperature equals the same
model with the interpolated values written in (computed here, independently)."""

from __future__ import annotations

import copy

import numpy as np
import pytest

import mstmm
from mstmm.errors import ModelError

T = [-40.0, 20.0, 70.0]
K = [[4e5, 3e5, 5e5], [2e5, 1.5e5, 2.5e5], [1e5, 0.8e5, 1.2e5]]
ETA = [[0.3] * 3, [0.15] * 3, [0.1] * 3]
F = np.geomspace(5.0, 800.0, 57)


def _model(first: dict, extra: dict | None = None) -> dict:
    return {**(extra or {}), "bodies": {"m": {"mass": 2.0, "centroid": [0, 0, 0.01],
                                             "inertia": [0.01, 0.012, 0.015]}},
            "joints": {"iso": {"connects": ["base", "m"], "mounts": [
                {"at": [0.05, 0, 0], **first},
                {"at": [-0.05, 0.01, 0], "stiffness": [2e5, 1e5, 3e5], "damping": [10.0] * 3},
                {"at": [0, 0.05, 0.01], "stiffness": [2e5, 2e5, 2e5], "loss_factor": [0.1] * 3}]}}}


def _lin(t: float, ts: list[float], rows) -> list:
    """Linear interpolation in temperature, by hand."""
    rows = np.asarray(rows, dtype=float)
    i = 0 if t <= ts[1] else 1
    w = (t - ts[i]) / (ts[i + 1] - ts[i])
    return ((1 - w) * rows[i] + w * rows[i + 1]).tolist()


def _close(a, b, tol=1e-12):
    a, b = np.asarray(a), np.asarray(b)
    assert np.max(np.abs(a - b)) <= tol * np.max(np.abs(b))


@pytest.mark.parametrize("t", [-40.0, -13.7, 20.0, 55.5, 70.0])
def test_a_temperature_table_equals_the_values_written_in(t):
    tabled = mstmm.Model.from_dict(_model({
        "stiffness": {"temperature_c": T, "values": K},
        "loss_factor": {"temperature_c": T, "values": ETA},
        "damping": {"temperature_c": [-40, 70], "values": [[30.0] * 3, [5.0] * 3]}}),
        temperature=f"{t} degC")
    written = mstmm.Model.from_dict(_model({
        "stiffness": _lin(t, T, K), "loss_factor": _lin(t, T, ETA),
        "damping": _lin(t, [-40, 70, 1e9], [[30.0] * 3, [5.0] * 3, [5.0] * 3])}))
    _close(tabled.frf(F, "base.z", ["m.z", "m.rx"]), written.frf(F, "base.z", ["m.z", "m.rx"]))
    _close(tabled.natural_frequencies(1e4), written.natural_frequencies(1e4))
    assert tabled.temperature_c == t


def test_a_two_dimensional_table_equals_its_frequency_table_at_that_temperature():
    hz = [10.0, 100.0, 1000.0]
    # [temperature][frequency][dof]: stiffer when cold and at high frequency
    values = [[[k * (1 + 0.3 * j) for k in row] for j in range(3)] for row in K]
    eta = [[[e * (1 + 0.1 * j) for e in row] for j in range(3)] for row in ETA]
    t = 41.0
    tabled = mstmm.Model.from_dict(_model({
        "stiffness": {"temperature_c": T, "frequency_hz": hz, "values": values},
        "loss_factor": {"temperature_c": T, "frequency_hz": hz, "values": eta}}),
        temperature="41 degC")
    written = mstmm.Model.from_dict(_model({
        "stiffness": {"frequency_hz": hz, "values": [_lin(t, T, [v[j] for v in values])
                                                     for j in range(3)]},
        "loss_factor": {"frequency_hz": hz, "values": [_lin(t, T, [v[j] for v in eta])
                                                       for j in range(3)]}}))
    _close(tabled.frf(F, "base.x", ["m.x", "m.ry"]), written.frf(F, "base.x", ["m.x", "m.ry"]))


def test_at_temperature_equals_loading_at_that_temperature_and_kelvin_and_fahrenheit_agree():
    data = _model({"stiffness": {"temperature_c": T, "values": K}})
    cold = mstmm.Model.from_dict(data, temperature="20 degC").at_temperature("-40 degF")
    direct = mstmm.Model.from_dict(data, temperature="233.15 K")
    _close(cold.frf(F, "base.y", "m.y"), direct.frf(F, "base.y", "m.y"))
    _close(cold.spec.joints[0].mounts[0].stiffness[:3], K[0], 1e-12)


def test_damping_ratio_is_derived_from_the_stiffness_at_that_temperature():
    t = 0.0
    tabled = mstmm.Model.from_dict(_model({"stiffness": {"temperature_c": T, "values": K},
                                           "damping_ratio": 0.05}), temperature="0 degC")
    written = mstmm.Model.from_dict(_model({"stiffness": _lin(t, T, K), "damping_ratio": 0.05}))
    _close(tabled.spec.joints[0].mounts[0].damping, written.spec.joints[0].mounts[0].damping)
    hot = tabled.at_temperature("70 degC")
    again = mstmm.Model.from_dict(_model({"stiffness": K[2], "damping_ratio": 0.05}))
    _close(hot.spec.joints[0].mounts[0].damping, again.spec.joints[0].mounts[0].damping)


def test_out_of_range_is_refused_and_hold_keeps_the_end_values():
    data = _model({"stiffness": {"temperature_c": T, "values": K}})
    with pytest.raises(ModelError, match=r"joints.iso.mounts\[0\].stiffness.*outside.*hold"):
        mstmm.Model.from_dict(data, temperature="85 degC")
    held = copy.deepcopy(data)
    held["joints"]["iso"]["mounts"][0]["stiffness"]["hold"] = True
    hot = mstmm.Model.from_dict(held, temperature="85 degC")
    end = mstmm.Model.from_dict(_model({"stiffness": K[2]}))
    _close(hot.frf(F, "base.z", "m.z"), end.frf(F, "base.z", "m.z"))


def test_a_temperature_is_needed_or_the_reference_temperature_is_used():
    data = _model({"stiffness": {"temperature_c": T, "values": K}})
    with pytest.raises(ModelError, match="needs a temperature.*reference_temperature"):
        mstmm.Model.from_dict(data)
    ref = mstmm.Model.from_dict({**data, "reference_temperature": "-40 degC"})
    assert ref.temperature_c == -40.0 and ref.spec.reference_temperature_c == -40.0
    _close(ref.spec.joints[0].mounts[0].stiffness[:3], K[0])


@pytest.mark.parametrize("value, match", [("-40", "no unit"), (-40, "no unit"),
                                          ("3 mm", "not a temperature"),
                                          ("-300 degC", "absolute zero")])
def test_bad_temperatures_are_refused_in_one_line(value, match):
    data = _model({"stiffness": {"temperature_c": T, "values": K}})
    with pytest.raises(ModelError, match=match):
        mstmm.Model.from_dict(data, temperature=value)


def test_bad_tables_are_refused_naming_the_key():
    bad = _model({"stiffness": {"temperature_c": [20, -40], "values": K[:2]}})
    with pytest.raises(ModelError, match=r"mounts\[0\].stiffness.temperature_c.*increase"):
        mstmm.Model.from_dict(bad, temperature="0 degC")
    bad = _model({"stiffness": [1e5] * 3,
                  "damping": {"temperature_c": T, "frequency_hz": [1, 2], "values": K}})
    with pytest.raises(ModelError, match=r"damping.frequency_hz"):
        mstmm.Model.from_dict(bad, temperature="0 degC")


def test_a_model_without_tables_is_unchanged_by_a_temperature():
    plain = mstmm.Model.from_dict(_model({"stiffness": K[1]}))
    warm = plain.at_temperature("50 degC")
    assert warm.temperature_c == 50.0
    assert np.array_equal(plain.frf(F, "base.z", "m.z"), warm.frf(F, "base.z", "m.z"))


def test_the_time_domain_and_the_static_overload_see_the_temperature():
    t = -25.0

    def viscous(first):  # time stepping takes viscous damping only (no loss factor)
        data = _model(first)
        data["joints"]["iso"]["mounts"][2] = {"at": [0, 0.05, 0.01], "stiffness": [2e5] * 3,
                                              "damping": [15.0] * 3}
        return data
    tabled = mstmm.Model.from_dict(viscous({"stiffness": {"temperature_c": T, "values": K},
                                            "damping": [20.0] * 3}), temperature="-25 degC")
    written = mstmm.Model.from_dict(viscous({"stiffness": _lin(t, T, K), "damping": [20.0] * 3}))
    time = np.arange(0, 0.02, 1e-4)
    pulse = {"base.z": np.where(time < 0.011, 30 * np.sin(np.pi * time / 0.011), 0.0)}
    a = tabled.transient_response(time, pulse, ["m.z", "m.rx"], end_s=0.05, method="step")
    b = written.transient_response(time, pulse, ["m.z", "m.rx"], end_s=0.05, method="step")
    _close(a.history, b.history)
    a, b = tabled.static_overload(15.0, "z"), written.static_overload(15.0, "z")
    _close(a.displacement, b.displacement)


def test_check_reports_the_temperature():
    data = _model({"stiffness": {"temperature_c": T, "values": K}})
    summary = mstmm.Model.from_dict(data, temperature="5 degC").summary()
    assert summary["temperature_c"] == 5.0 and summary["temperature_dependent"] is True


def test_an_axisymmetric_mount_is_checked_at_every_temperature():
    rows = [[1e5, 1e5, 3e5], [2e5, 1e5, 3e5], [1e5, 1e5, 3e5]]   # x != y at 20 degC
    data = _model({"axis": [0, 0, 1], "stiffness": {"temperature_c": T, "values": rows}})
    with pytest.raises(ModelError, match="axisymmetric"):
        mstmm.Model.from_dict(data, temperature="-40 degC")


def test_an_integer_beyond_any_float_is_refused_as_not_finite():
    """Found by the example's mutation test once the example had temperature tables."""
    from mstmm.units.temperature import temperature_c
    with pytest.raises(ModelError, match=r"temperature_c\[0\]: temperature 1000.* is not finite"):
        temperature_c(10 ** 400, "temperature_c[0]", bare="degC")
