"""A study over ``temperature`` equals direct analyses of the model loaded at each
temperature (``mstmm.load(path, temperature=...)``), never the study code path."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest

import mstmm
from mstmm.errors import ModelError
from mstmm.environments import spectrum_from
from mstmm.studies import read_study
from mstmm.studies.parameters import Parameter
from mstmm.analyses.frequency.peaks import refine_frf_peaks

MODEL = textwrap.dedent("""\
    title = "rubber mounts"
    [bodies.m]
    mass = 2.0
    centroid = [0, 0, 0.01]
    inertia = [0.01, 0.012, 0.015]
    [joints.iso]
    connects = ["base", "m"]
    mounts = [
      {at = [0.05, 0, 0], damping_ratio = 0.05, stiffness = {temperature_c = [-40, 20, 70], values = [[4e5, 3e5, 5e5], [2e5, 1.5e5, 2.5e5], [1e5, 0.8e5, 1.2e5]]}},
      {at = [-0.05, 0.01, 0], damping_ratio = 0.05, stiffness = [2e5, 1e5, 3e5]},
      {at = [0, 0.05, 0.01], stiffness = [2e5, 2e5, 2e5], loss_factor = {temperature_c = [-40, 70], frequency_hz = [10, 1000], values = [[[0.3, 0.3, 0.3], [0.4, 0.4, 0.4]], [[0.1, 0.1, 0.1], [0.15, 0.15, 0.15]]]}},
    ]
    """)
TEMPERATURES = ["-40 degC", "-15 degC", "20 degC", 45, "343.15 K"]
PSD = str(mstmm.example_path("lgsimu-psd.csv"))


def _study(tmp_path, values, extra=""):
    (tmp_path / "rubber.toml").write_text(MODEL)
    (tmp_path / "study.toml").write_text(textwrap.dedent(f"""\
        model = "rubber.toml"
        temperature = "20 degC"
        {extra}
        [[parameters]]
        path = "temperature"
        values = {values}
        [[metrics]]
        kind = "natural_frequencies"
        first = 6
        [[metrics]]
        kind = "peak_transmissibility"
        response = "m.z"
        excite = "base.z"
        band_hz = [5.0, 500.0]
        points = 400
        [[metrics]]
        kind = "random"
        response = "m.z"
        excite = "base.z"
        psd = {PSD!r}
        """))
    return read_study(tmp_path / "study.toml")


def test_a_temperature_sweep_equals_direct_analyses(tmp_path):
    study = _study(tmp_path, '["-40 degC", "-15 degC", "20 degC", 45, "343.15 K"]')
    result = study.run(workers=1)
    path = tmp_path / "rubber.toml"
    for p, t in enumerate(TEMPERATURES):
        model = mstmm.load(path, temperature=t if isinstance(t, str) else f"{t} degC")
        f = model.natural_frequencies(1e4)[:6]
        assert np.allclose(result.natural_frequency_hz.values[p], f, rtol=1e-9, atol=0)
        hz = np.geomspace(5.0, 500.0, 400)
        h = np.abs(model.frf(hz, "base.z", "m.z"))
        peak = refine_frf_peaks(lambda x, m=model: np.abs(m.frf(x, "base.z", "m.z")), hz, h)[0]
        assert abs(result.peak_transmissibility.values[p] - peak.magnitude) <= \
            1e-9 * peak.magnitude
        grms = float(model.random_response({"base.z": spectrum_from(PSD)}, "m.z").rms[0])
        assert abs(result.grms.values[p] - grms) <= 1e-9 * grms
    # the rubber softens as it warms: the first mode falls
    first = result.natural_frequency_hz.values[:, 0]
    assert np.all(np.diff(first) < 0)


def test_out_of_range_temperatures_are_refused_before_anything_runs(tmp_path):
    with pytest.raises(ModelError, match=r"parameters\[0\].*outside this table.*hold"):
        _study(tmp_path, '["-40 degC", "90 degC"]')


def test_scaling_a_temperature_or_setting_a_tabulated_value_is_refused(tmp_path):
    (tmp_path / "rubber.toml").write_text(MODEL)
    spec = mstmm.load(tmp_path / "rubber.toml", temperature="0 degC").spec
    with pytest.raises(ModelError, match="cannot be scaled"):
        Parameter("t", "temperature", "scale").resolve(spec, "p")
    assert len(_study(tmp_path, '["0 degC"]').parameters) == 1     # fine alone
    (tmp_path / "s2.toml").write_text((tmp_path / "study.toml").read_text() + textwrap.dedent("""
        [[parameters]]
        path = "joints.iso.mounts[0].stiffness[2]"
        mode = "value"
        values = [1e5]
        """))
    # a tabulated coefficient is changed by a scale of its table only
    # (tests/studies/test_scaled_tables.py)
    with pytest.raises(ModelError, match=r"parameters\[1\].mode.*tabulated against "
                                         r"temperature_c; only mode = 'scale'"):
        read_study(tmp_path / "s2.toml")


def test_a_model_without_tables_cannot_sweep_temperature():
    from small_models import TWO_BODIES      # the bundled example has tables since issue 19
    spec = mstmm.Model.from_dict(TWO_BODIES).spec
    with pytest.raises(ModelError, match="no temperature tables"):
        Parameter("t", "temperature").resolve(spec, "p")
