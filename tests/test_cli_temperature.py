"""``--temperature`` on the analysis commands equals ``mstmm.load(path, temperature=...)``."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import mstmm
from mstmm.cli import app

runner = CliRunner()
MODEL = """title = "temperature test"
[bodies.m]
mass = 2.0
centroid = [0, 0, 0.01]
inertia = [0.01, 0.012, 0.015]
[joints.iso]
connects = ["base", "m"]
mounts = [
  {at = [0.05, 0, 0], damping_ratio = 0.05, travel = "4 mm", stiffness = {temperature_c = [-40, 20, 70], values = [[4e5, 3e5, 5e5], [2e5, 1.5e5, 2.5e5], [1e5, 0.8e5, 1.2e5]]}},
  {at = [-0.05, 0.01, 0], stiffness = [2e5, 1e5, 3e5], damping = [10, 10, 10]},
  {at = [0, 0.05, 0.01], stiffness = [2e5, 2e5, 2e5], damping = [20, 20, 20]},
]
"""


@pytest.fixture(scope="module")
def path(tmp_path_factory):
    out = tmp_path_factory.mktemp("t") / "rubber.toml"
    out.write_text(MODEL)
    return str(out)


def run(args, code=0):
    result = runner.invoke(app, args, catch_exceptions=False)
    assert result.exit_code == code, result.output
    return result


@pytest.mark.parametrize("temperature", ["-40 degC", "-10 degC", "293.15 K", "158 degF"])
def test_modes_and_frf_at_a_temperature_equal_the_api(path, temperature):
    model = mstmm.load(path, temperature=temperature)
    out = json.loads(run(["modes", path, "--max-hz", "1000", "--json", "--temperature",
                          temperature]).stdout)
    assert np.allclose(out["frequencies_hz"], model.natural_frequencies(1000.0), rtol=1e-12,
                       atol=0)
    out = json.loads(run(["frf", path, "--response", "m.z", "--freq", "10:200:7", "--json",
                          "--temperature", temperature]).stdout)
    h = model.frf(out["frequency_hz"], "base.y", "m.z")
    got = np.array(out["responses"]["m.z"]["re"]) + 1j * np.array(out["responses"]["m.z"]["im"])
    assert np.max(np.abs(got - h)) <= 1e-12 * np.max(np.abs(h))


def test_the_cold_model_is_stiffer(path):
    cold = json.loads(run(["modes", path, "--max-hz", "1000", "--json", "--temperature",
                           "-40 degC"]).stdout)["frequencies_hz"]
    hot = json.loads(run(["modes", path, "--max-hz", "1000", "--json", "--temperature",
                          "70 degC"]).stdout)["frequencies_hz"]
    assert cold[0] > hot[0]


@pytest.mark.parametrize("command", [["overload", "--accel", "15"],
                                     ["shock", "--pulse", "half-sine", "--peak", "30",
                                      "--duration-ms", "11", "--response", "m.z", "--end", "0.05"]])
def test_static_and_time_domain_commands_take_the_temperature(path, command):
    def out(temperature):
        return json.loads(run([command[0], path, *command[1:], "--json", "--temperature",
                               temperature]).stdout)
    cold = out("-40 degC")
    assert cold == out("-40 degF")          # the same temperature in Fahrenheit (exact)
    assert cold != out("70 degC")           # the rubber softens


@pytest.mark.parametrize("args, message", [
    (["--temperature", "-40"], "--temperature: '-40' has no unit"),
    (["--temperature", "90 degC"], "outside this table's -40 .. 70 degC"),
    ([], "needs a temperature"),
])
def test_bad_temperatures_are_one_line_errors(path, args, message):
    result = run(["modes", path, "--max-hz", "100", *args], code=1)
    assert message in result.output and "Traceback" not in result.output
    assert len(result.output.strip().splitlines()) <= 3


def test_a_model_without_tables_notes_that_the_temperature_changes_nothing(tmp_path):
    import tomlkit
    from small_models import TWO_BODIES      # the bundled example has tables since issue 19
    example = str(tmp_path / "plain.toml")
    (tmp_path / "plain.toml").write_text(tomlkit.dumps(TWO_BODIES))
    plain = json.loads(run(["modes", example, "--max-hz", "100", "--json"]).stdout)
    result = run(["modes", example, "--max-hz", "100", "--json", "--temperature", "70 degC"])
    assert json.loads(result.stdout) == plain
    assert "--temperature 70 degC has no effect" in result.stderr
