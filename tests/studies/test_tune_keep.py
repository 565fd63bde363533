"""`tune` on the user's own file: keep = "damping_ratio", success semantics, file edits."""

from __future__ import annotations

import json
import re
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

# A user's file: comments everywhere, units of their choice, inline mounts, a damping ratio.
MODEL = textwrap.dedent('''\
    # My IMU on four corner mounts.   Units as the datasheet gives them.
    title = "corner-mounted IMU"

    [bodies.imu]            # the sensor block
    mass = "3012.5 g"       # weighed, with cables
    centroid = ["1 mm", "2 mm", "30 mm"]
    inertia = ["95 kg*cm^2", "110 kg*cm^2", '80 kg*cm^2']   # principal, CAD

    [joints.corners]
    connects = ["imu", "base"]
    mounts = [
      # datasheet: 250 N/mm axial, shear 0.4x
      { at = ["40 mm", "40 mm", "0 mm"],   stiffness = ["100 N/mm", "100 N/mm",   "250 N/mm"], damping = ["40 N*s/m", "40 N*s/m", "60 N*s/m"] },
      { at = ["-40 mm", "40 mm", "0 mm"],  stiffness = ["100 N/mm", "100 N/mm",   "250 N/mm"], damping = ["40 N*s/m", "40 N*s/m", "60 N*s/m"] },
      { at = ["-40 mm", "-40 mm", "0 mm"], stiffness = [1.0e5, 1.0e5, 2.5e5],                  damping = [40.0, 40.0, 60.0] },
      { at = ["40 mm", "-40 mm", "0 mm"],  stiffness = ["100 N/mm", "100 N/mm",   "250 N/mm"], damping = ["40 N*s/m", "40 N*s/m", "60 N*s/m"] },
    ]

    [joints.cable]          # the harness: a weak spring with a ratio from a ring-down test
    connects = ["imu", "base"]
    at = ["0 mm", "50 mm", "30 mm"]
    stiffness = ["2 N/mm", "2 N/mm", "2 N/mm"]
    damping_ratio = 0.05
''')


def _study(tmp_path, tune_table: str, name="study.toml"):
    (tmp_path / "imu.toml").write_text(MODEL, encoding="utf-8")
    return _study_on(tmp_path, tune_table, name)


def _study_on(tmp_path, tune_table: str, name="study.toml"):
    """A study of the model file already in tmp_path / imu.toml."""
    study = tmp_path / name
    study.write_text(textwrap.dedent('''\
        model = "imu.toml"
        [[parameters]]
        name = "corners"
        path = "joints.corners.mounts[*].stiffness"
        mode = "scale"
        bounds = [0.2, 5.0]
        [[metrics]]
        kind = "natural_frequencies"
        first = 6
    ''') + textwrap.dedent(tune_table), encoding="utf-8")
    return study


def _modal_damping(spec):
    """ζ = −Re λ / |λ| of the complex eigenvalues of M ẍ + C ẋ + K x = 0, by frequency."""
    ne = NewtonEulerModel(spec)
    m, c, k = ne.mass, ne.damping, ne.stiffness
    n = len(m)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])
    lam = scipy.linalg.eigvals(a)
    lam = lam[lam.imag > 0]
    lam = lam[np.argsort(np.abs(lam))]
    return np.abs(lam) / (2 * np.pi), -lam.real / np.abs(lam)


TARGET = '''
    [tune]
    keep = "{keep}"
    [[tune.targets]]
    variable = "natural_frequency_hz"
    select = {{mode = 3}}
    equals = 90.0
'''


def test_keep_damping_ratio_exact_on_a_body_carried_by_one_group(tmp_path):
    text = re.sub(r"\n\[joints\.cable\].*", "\n", MODEL, flags=re.S)
    assert "joints.cable" not in text
    (tmp_path / "imu.toml").write_text(text, encoding="utf-8")
    study = read_study(_study_on(tmp_path, TARGET.format(keep="damping_ratio")))
    assert abs(_modal_damping(study.model)[0][2] / 90 - 1) > 0.2  # a real change
    hz0, zeta0 = _modal_damping(study.model)
    result = tune(study)
    assert result.success, result.message
    hz1, zeta1 = _modal_damping(result.model)
    s = result.parameters["corners"]
    assert_allclose(hz1, np.sqrt(s) * hz0, rtol=1e-9)  # every frequency scales by √s
    assert_allclose(zeta1, zeta0, rtol=1e-9)          # and every damping ratio is kept
    # The same after writing the user's file and reading it back.
    from mstmm.model.writer import edit_model_text
    edited = edit_model_text(text, result.model, result.moved, "imu.toml")
    (tmp_path / "tuned.toml").write_text(edited, encoding="utf-8")
    _, zeta2 = _modal_damping(mstmm.load(tmp_path / "tuned.toml").spec)
    assert_allclose(zeta2, zeta0, rtol=1e-9)
    # Without keep the same tuning keeps c, and the ratios drift (about 1/√s).
    (tmp_path / "imu.toml").write_text(text, encoding="utf-8")
    plain = tune(read_study(_study_on(tmp_path, TARGET.format(keep="damping"), "plain.toml")))
    _, zeta_plain = _modal_damping(plain.model)
    assert np.all(np.abs(zeta_plain / zeta0 - 1) > 0.2)


def test_cli_edits_the_users_file_in_place_and_keeps_everything_else(tmp_path):
    study = _study(tmp_path, TARGET.format(keep="damping_ratio"))
    out = tmp_path / "tuned.toml"
    result = runner.invoke(app, ["tune", str(study), "-o", str(out), "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["success"] and data["met"] == [True] and data["keep"] == "damping_ratio"
    s = data["parameters"]["corners"]
    r = np.sqrt(s)

    def g(x):
        return f"{x:.12g}"

    # The expected file, built by hand: every stiffness × s and every corner damping × √s,
    # in the unit the user wrote; nothing else changes.
    expected = MODEL
    for old, new in [('"100 N/mm"', f'"{g(100 * s)} N/mm"'), ('"250 N/mm"', f'"{g(250 * s)} N/mm"'),
                     ('"40 N*s/m"', f'"{g(40 * r)} N*s/m"'), ('"60 N*s/m"', f'"{g(60 * r)} N*s/m"'),
                     ("[1.0e5, 1.0e5, 2.5e5]", f"[{g(1e5 * s)}, {g(1e5 * s)}, {g(2.5e5 * s)}]"),
                     ("[40.0, 40.0, 60.0]", f"[{g(40 * r)}, {g(40 * r)}, {g(60 * r)}]")]:
        assert old in expected
        expected = expected.replace(old, new)
    # The cable's ratio is converted with the load share of every joint between imu and
    # base: with keep = "damping_ratio" the tuning converted it again at every trial
    # stiffness, so the file keeps "damping_ratio = 0.05" as written (issue 18 §3).
    got = out.read_text(encoding="utf-8")
    assert got == expected
    assert data["notes"] == []
    assert (tmp_path / "imu.toml").read_text(encoding="utf-8") == MODEL  # input untouched
    hz, _ = NewtonEulerModel(mstmm.load(out).spec).natural_frequencies()
    assert_allclose(hz[2], 90.0, rtol=1e-3)


def test_success_only_when_every_target_is_met(tmp_path):
    unreachable = '''
        [tune]
        [[tune.targets]]
        variable = "natural_frequency_hz"
        select = {mode = 1}
        equals = 5000.0
    '''
    study = _study(tmp_path, unreachable)
    result = tune(read_study(study))
    assert not result.success
    assert "not met" in result.message and "5000" in result.message
    out = tmp_path / "tuned.toml"
    cli = runner.invoke(app, ["tune", str(study), "-o", str(out), "--json"])
    assert cli.exit_code == 2
    data = json.loads(cli.stdout)
    assert data["success"] is False and data["met"] == [False]
    # A loose one-sided target is met; one with a tight tolerance close by is not.
    reached = tune(read_study(_study(tmp_path, '''
        [tune]
        [[tune.targets]]
        variable = "natural_frequency_hz"
        select = {mode = 1}
        at_least = 1.0
    ''')))
    assert reached.success
    hz = reached.achieved[0]
    assert reached.targets[0].met(hz) and not reached.targets[0].met(np.nan)


@pytest.mark.parametrize("value", ["inf", "-inf", "nan"])
def test_non_finite_target_is_an_error_naming_the_key_and_file(tmp_path, value):
    study = _study(tmp_path, f'''
        [tune]
        [[tune.targets]]
        variable = "natural_frequency_hz"
        select = {{mode = 1}}
        equals = {value}
    ''')
    with pytest.raises(mstmm.ModelError, match="finite") as exc:
        tune(read_study(study))
    assert exc.value.path == "tune.targets[0].equals" and exc.value.source == str(study)
    cli = runner.invoke(app, ["tune", str(study), "-o", str(tmp_path / "t.toml")])
    assert cli.exit_code == 1
    assert f"{study}: tune.targets[0].equals" in " ".join(cli.output.split())


@pytest.mark.parametrize("table, key", [
    ('keep = "ratio"', "tune.keep"),
    ("targets = 5", "tune.targets"),
    ("start = 5", "tune.start"),
    ("minimize = 5", "tune.minimize"),
])
def test_wrong_types_name_the_key(tmp_path, table, key):
    study = _study(tmp_path, f"[tune]\n{table}\n")
    with pytest.raises(mstmm.ModelError) as exc:
        tune(read_study(study))
    assert exc.value.path == key and exc.value.source == str(study)


def test_keep_refuses_a_damping_that_is_also_a_parameter(tmp_path):
    study = _study(tmp_path, TARGET.format(keep="damping_ratio"))
    text = study.read_text().replace("[[metrics]]", '''[[parameters]]
name = "c"
path = "joints.corners.mounts[0].damping[2]"
mode = "scale"
bounds = [0.5, 2.0]
[[metrics]]''')
    study.write_text(text)
    with pytest.raises(mstmm.ModelError, match="moves it too") as exc:
        tune(read_study(study))
    assert exc.value.path == "tune.keep"


def test_help_keeps_the_tune_table_name():
    result = runner.invoke(app, ["tune", "--help"], env={"COLUMNS": "200"})
    assert result.exit_code == 0
    assert "[tune]" in result.output


def test_bundled_demo_keeps_its_lines_and_changes_only_stiffness(tmp_path):
    """The issue's case: the tuned example used to be regenerated (53 -> 393 lines)."""
    out = tmp_path / "tuned.toml"
    result = runner.invoke(app, ["tune", str(mstmm.example_path("lgsimu-tune.toml")), "-o",
                                 str(out), "--json"])
    assert result.exit_code == 0, result.output
    before = mstmm.example_path().read_text(encoding="utf-8").splitlines()
    after = out.read_text(encoding="utf-8").splitlines()
    assert len(after) == len(before)
    changed = [i for i, (a, b) in enumerate(zip(before, after)) if a != b]
    # The lines of a stiffness value: a list on its line, or (the isolators' tables against
    # temperature, issue 19) every row of the table up to its closing "] }".
    stiffness, inside = set(), False
    for i, line in enumerate(before):
        inside = inside or line.lstrip().startswith("stiffness =")
        if inside:
            stiffness.add(i)
            inside = not (line.startswith("stiffness = [") or line.rstrip().endswith("] }"))
    assert changed and set(changed) <= stiffness
    # Outside its numbers each changed line is unchanged, byte for byte.
    strip = re.compile(r"[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?")
    assert all(strip.sub("#", before[i]) == strip.sub("#", after[i]) for i in changed)
