"""`tune` on mounts declared with damping_ratio, from the model as written, with modes chosen
by their dominant DOF (issue 18 §3).  Every check reads the tuned file back and solves it
with the Newton–Euler matrices (scipy eigh), or works the damping rule by hand."""

from __future__ import annotations

import importlib
import json
import textwrap

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose
from typer.testing import CliRunner

import mstmm
from mstmm.cli import app
from mstmm.solvers import NewtonEulerModel
from mstmm.studies import read_study, tune

runner = CliRunner()

# One body on four mounts: z at 78 Hz below x (100 Hz) and y (104 Hz) as written.  Tuning
# z to 120 Hz and x to 90 Hz makes the z mode cross both, so "mode 1" and "mode 2" stop
# naming the z and x modes on the way.
MODEL = textwrap.dedent('''\
    title = "IMU on four mounts"
    [bodies.sensor]
    mass = "1 kg"
    centroid = ["1 mm", "-1 mm", "2 mm"]
    inertia = ["3 kg*cm^2", "3.2 kg*cm^2", "5 kg*cm^2"]

    [joints.mounts]
    connects = ["base", "sensor"]
    mounts = [
      { at = ["30 mm", "30 mm", "0 mm"], stiffness = ["100 N/mm", "110 N/mm", "60 N/mm"], damping_ratio = 0.05 },
      { at = ["-30 mm", "30 mm", "0 mm"], stiffness = ["100 N/mm", "110 N/mm", "60 N/mm"], damping_ratio = 0.05 },
      { at = ["-30 mm", "-30 mm", "0 mm"], stiffness = ["100 N/mm", "110 N/mm", "60 N/mm"], damping_ratio = 0.05 },
      { at = ["30 mm", "-30 mm", "0 mm"], stiffness = ["100 N/mm", "110 N/mm", "60 N/mm"], damping_ratio = 0.05 },
    ]
''')

PARAMETERS = '''
    model = "box.toml"
    [[parameters]]
    name = "kz"
    path = "joints.mounts.mounts[*].stiffness[2]"
    mode = "scale"
    bounds = [0.3, 5.0]
    [[parameters]]
    name = "kx"
    path = "joints.mounts.mounts[*].stiffness[0]"
    mode = "scale"
    bounds = [0.3, 5.0]
    [[metrics]]
    kind = "natural_frequencies"
    first = 6
'''

BY_DOF = '''
    [tune]
    keep = "damping_ratio"
    [[tune.targets]]
    variable = "natural_frequency_hz"
    mode = "sensor.z"
    equals = 120.0
    [[tune.targets]]
    variable = "natural_frequency_hz"
    select = {mode = "sensor.x"}
    equals = 90.0
'''


def _files(tmp_path, tune_table=BY_DOF, parameters=PARAMETERS):
    (tmp_path / "box.toml").write_text(MODEL, encoding="utf-8")
    study = tmp_path / "study.toml"
    study.write_text(textwrap.dedent(parameters) + textwrap.dedent(tune_table),
                     encoding="utf-8")
    return study


def _modes(spec):
    """Frequencies (Hz) and kinetic-energy shares (6n DOFs x modes) by eigh(K, M)."""
    ne = NewtonEulerModel(spec)
    w2, phi = scipy.linalg.eigh(ne.stiffness, ne.mass)
    energy = phi * (ne.mass @ phi)
    return np.sqrt(w2) / (2 * np.pi), energy / energy.sum(axis=0)


def test_modes_chosen_by_dof_follow_the_crossing_and_the_file_keeps_its_ratio(tmp_path):
    study = _files(tmp_path)
    hz0, share0 = _modes(mstmm.load(tmp_path / "box.toml").spec)
    assert np.argmax(share0[2]) == 0 and np.argmax(share0[0]) == 1  # z first, then x
    out = tmp_path / "tuned.toml"
    cli = runner.invoke(app, ["tune", str(study), "-o", str(out), "--json"])
    assert cli.exit_code == 0, cli.output
    data = json.loads(cli.stdout)
    assert data["success"] and data["met"] == [True, True] and data["notes"] == []
    assert data["parameters"]["kz"] > 2 and data["parameters"]["kx"] < 1
    # Independent: the tuned file, read back, by eigh.
    tuned = mstmm.load(out).spec
    hz, share = _modes(tuned)
    z, x = int(np.argmax(share[2])), int(np.argmax(share[0]))
    assert_allclose([hz[z], hz[x]], [120.0, 90.0], rtol=1e-3)
    assert z == 2 and x == 0  # the modes did swap order
    # The ratio stays as written; only the tuned stiffness entries changed.
    text = out.read_text(encoding="utf-8")
    assert text.count("damping_ratio = 0.05") == 4
    before, after = MODEL.splitlines(), text.splitlines()
    changed = [(a, b) for a, b in zip(before, after) if a != b]
    assert len(before) == len(after) and len(changed) == 4
    for a, b in changed:
        assert a.split("stiffness")[0] == b.split("stiffness")[0]
        assert a.split("]")[-1] == b.split("]")[-1] == ", damping_ratio = 0.05 },"
        assert '"110 N/mm"' in b  # y was not tuned
    # The damping the file now gives: c_i = 2 ζ k_i √(M / Σk) per DOF, worked by hand.
    k = np.array([m.stiffness[:3] for m in tuned.joints[0].mounts])
    c = 2 * 0.05 * k * np.sqrt(1.0 / k.sum(axis=0))
    assert_allclose([m.damping[:3] for m in tuned.joints[0].mounts], c, rtol=1e-12)


def test_by_index_the_same_targets_are_not_met(tmp_path):
    """The issue's failure: with indices the two targets chase whichever modes hold them."""
    table = BY_DOF.replace('mode = "sensor.z"', "select = {mode = 1}").replace(
        'select = {mode = "sensor.x"}', "select = {mode = 2}")
    result = tune(read_study(_files(tmp_path, table)))
    assert not result.success and "not met" in result.message


def test_tune_starts_from_the_model_as_written(tmp_path, monkeypatch):
    """No start: scale 1 (and a value parameter at the file's value), not mid-bounds."""
    parameters = PARAMETERS + '''
    [[parameters]]
    name = "mass"
    path = "bodies.sensor.mass"
    bounds = ["0.5 kg", "4 kg"]
    '''
    calls = []
    module = importlib.import_module("mstmm.studies.tune")
    original = module.evaluate_points

    def spy(spec, parameters, samples, metrics, derive_damping=True):
        calls.append(np.array(samples)[:, :3].copy())
        return original(spec, parameters, samples, metrics, derive_damping)
    monkeypatch.setattr(module, "evaluate_points", spy)
    result = tune(read_study(_files(tmp_path, parameters=parameters)))
    assert result.start == {"kz": 1.0, "kx": 1.0, "mass": 1.0}
    assert_allclose(calls[0][0], [1.0, 1.0, 1.0], rtol=0)  # the first point evaluated
    assert result.success
    # A start given in the file wins, and a written value outside the bounds is clipped.
    given = BY_DOF.replace('keep = "damping_ratio"', 'keep = "damping_ratio"\n'
                           "    start = {kz = 2.0}")
    narrow = parameters.replace('bounds = ["0.5 kg", "4 kg"]', 'bounds = ["2 kg", "4 kg"]')
    result = tune(read_study(_files(tmp_path, given, narrow)))
    assert result.start == {"kz": 2.0, "kx": 1.0, "mass": 2.0}


def test_keep_damping_replaces_the_ratio_by_the_damping_as_loaded(tmp_path):
    study = _files(tmp_path, BY_DOF.replace('keep = "damping_ratio"', 'keep = "damping"'))
    out = tmp_path / "tuned.toml"
    cli = runner.invoke(app, ["tune", str(study), "-o", str(out), "--json"])
    assert cli.exit_code == 0, cli.output
    loaded = mstmm.load(tmp_path / "box.toml").spec
    tuned = mstmm.load(out).spec
    assert "damping_ratio" not in out.read_text(encoding="utf-8")
    for a, b in zip(loaded.joints[0].mounts, tuned.joints[0].mounts):
        assert_allclose(b.damping[:3], a.damping[:3], rtol=1e-11)
    assert len(json.loads(cli.stdout)["notes"]) == 4


def test_a_ratio_can_be_tuned_and_is_written_as_a_ratio(tmp_path):
    """The z ratio tuned to a peak transmissibility of 4; the file gets one ratio per
    stiffness value, and the tuned file's peak is checked by Newton–Euler on a fine grid."""
    parameters = '''
    model = "box.toml"
    [[parameters]]
    name = "zeta"
    path = "joints.mounts.mounts[*].damping_ratio[2]"
    bounds = [0.01, 0.3]
    [[metrics]]
    kind = "peak_transmissibility"
    response = "sensor.z"
    excite = "base.z"
    band_hz = [10.0, 500.0]
    '''
    table = '''
    [tune]
    keep = "damping_ratio"
    [[tune.targets]]
    variable = "peak_transmissibility"
    equals = 4.0
    tolerance = 1e-6
    '''
    out = tmp_path / "tuned.toml"
    cli = runner.invoke(app, ["tune", str(_files(tmp_path, table, parameters)), "-o", str(out),
                              "--json"])
    assert cli.exit_code == 0, cli.output
    zeta = json.loads(cli.stdout)["parameters"]["zeta"]
    text = out.read_text(encoding="utf-8")
    # One ratio per mount became three (x and y keep 0.05), in the file's own form.
    assert text.count(f"damping_ratio = [0.05, 0.05, {zeta:.12g}]") == 4
    spec = mstmm.load(out).spec
    ne = NewtonEulerModel(spec)
    f = np.geomspace(10, 500, 20001)
    peak = np.abs(ne.base_response(2 * np.pi * f)[:, 0, 2, 2]).max()
    assert_allclose(peak, 4.0, rtol=1e-5)  # grid max: a little below the refined peak


@pytest.mark.parametrize("select, message", [
    ('mode = "sensor.q"', "is not BODY.DOF"),
    ('mode = "nobody.z"', "is not BODY.DOF"),
    ('select = {mode = "sensor.z"}\n    mode = 1', "without select"),
])
def test_bad_dof_selection_names_the_key(tmp_path, select, message):
    table = f'''
    [tune]
    [[tune.targets]]
    variable = "natural_frequency_hz"
    {select}
    equals = 90.0
    '''
    with pytest.raises(mstmm.ModelError, match=message) as exc:
        tune(read_study(_files(tmp_path, table)))
    assert exc.value.path == "tune.targets[0].mode"
