"""Every bad model gets one clear message and a non-zero exit, never a traceback.

Each case writes a model file to disk and runs it through the CLI.
"""

import json
import subprocess
import sys

import numpy as np
import pytest
from typer.testing import CliRunner

import mstmm
from mstmm.cli import app
from mstmm.solvers import NewtonEulerModel
EXAMPLE = str(mstmm.example_path())

VALID = """
title = "two bodies"
[bodies.platform]
mass = "2 kg"
centroid = [0.0, 0.1, 0.0]
inertia = [5e-3, 6e-3, 7e-3]
[bodies.platform.points]
sensor = [0.01, 0.1, 0.0]
[bodies.gyro]
mass = 0.5
centroid = [0.02, 0.13, 0.0]
inertia = [[4e-4, 1e-5, 0], [1e-5, 5e-4, 0], [0, 0, 4.5e-4]]
[joints.hinge]
connects = ["gyro", "platform"]
at = [0.02, 0.12, 0.0]
stiffness = ["1e6 N/m", 2e6, 1e6, 500, 800, 500]
damping = [10, 10, 10, 0.01, 0.01, 0.01]
[joints.isolators]
connects = ["platform", "base"]
mounts = [
  {at = [0.05, 0.06, 0.04], stiffness = ["30 N/mm", 1e5, 3e4]},
  {at = [-0.05, 0.06, 0.04], stiffness = [3e4, 1e5, 3e4]},
  {at = [0.0, 0.06, -0.05], stiffness = [3e4, 1e5, 3e4], damping = [5, 20, 5]},
]
"""

CASES = {
    "negative-stiffness": (('stiffness = ["1e6 N/m", 2e6, 1e6, 500, 800, 500]',
                            'stiffness = ["1e6 N/m", 2e6, 1e6, -500, 800, 500]'),
                           ["stiffness[3]: must be non-negative, got -500 N*m/rad",
                            "takes 0"]),
    "toml-syntax": (("[bodies.platform]", "[bodies.platform"), ["TOML syntax error", "line"]),
    "unknown-body": (('connects = ["gyro", "platform"]', 'connects = ["gyro", "platfrom"]'),
                     ["joints.hinge.connects[1]", "unknown body 'platfrom'",
                      "did you mean 'platform'"]),
    "self-joint": (('connects = ["gyro", "platform"]', 'connects = ["gyro", "gyro"]'),
                   ["joints.hinge.connects", "to itself"]),
    "missing-key": (('mass = 0.5\n', ''), ["bodies.gyro", "missing key 'mass'"]),
    "extra-key": (('damping = [10, 10, 10, 0.01, 0.01, 0.01]',
                   'dampnig = [10, 10, 10, 0.01, 0.01, 0.01]'),
                  ["joints.hinge.dampnig", "unknown key", "did you mean 'damping'"]),
    "wrong-type": (('mass = 0.5', 'mass = [0.5]'), ["bodies.gyro.mass", "expected a number"]),
    "wrong-length": (('stiffness = ["1e6 N/m", 2e6, 1e6, 500, 800, 500]',
                      'stiffness = [1e6, 2e6, 1e6, 500]'),
                     ["joints.hinge.stiffness", "3 values", "6 values", "got a list of 4"]),
    "point-length": (('centroid = [0.02, 0.13, 0.0]', 'centroid = [0.02, 0.13]'),
                     ["bodies.gyro.centroid", "[x, y, z]"]),
    "damping-length": (('damping = [10, 10, 10, 0.01, 0.01, 0.01]', 'damping = [10, 10, 10]'),
                       ["joints.hinge.damping", "same number"]),
    "non-positive-mass": (('mass = 0.5', 'mass = -0.5'), ["bodies.gyro.mass", "positive"]),
    "not-spd": (('inertia = [5e-3, 6e-3, 7e-3]', 'inertia = [5e-3, -6e-3, 7e-3]'),
                ["bodies.platform.inertia", "not positive definite"]),
    "not-symmetric": (('[1e-5, 5e-4, 0]', '[2e-5, 5e-4, 0]'),
                      ["bodies.gyro.inertia", "not symmetric"]),
    "triangle": (('inertia = [5e-3, 6e-3, 7e-3]', 'inertia = [1e-3, 2e-3, 7e-3]'),
                 ["bodies.platform.inertia", "triangle inequality"]),
    "wrong-dimension": (('stiffness = ["1e6 N/m"', 'stiffness = ["250 N"'),
                        ["joints.hinge.stiffness[0]", "'250 N'", "N/mm"]),
    "bad-unit": (('mass = "2 kg"', 'mass = "2 kilogramz"'), ["bodies.platform.mass",
                                                             "cannot read"]),
    "reserved-base": (("[bodies.gyro]", "[bodies.base]"), ["bodies.base", "reserved"]),
    "not-connected": (('connects = ["platform", "base"]', 'connects = ["platform", "gyro"]'),
                      ["no path to 'base'"]),
    "singular-joint": (("{at = [0.0, 0.06, -0.05]", "{at = [0.0, 0.06, 0.04]"),
                       ["joints.isolators", "singular", "collinear"]),
}

LOOP = VALID + """
[bodies.gyro2]
mass = 0.5
centroid = [-0.02, 0.13, 0.0]
inertia = [4e-4, 5e-4, 4.5e-4]
[joints.hinge2]
connects = ["gyro2", "platform"]
at = [-0.02, 0.12, 0.0]
stiffness = [1e6, 2e6, 1e6, 500, 800, 500]
[joints.bridge]
connects = ["gyro", "gyro2"]
at = [0.0, 0.13, 0.0]
stiffness = [1e5, 1e5, 1e5, 50, 50, 50]
"""

runner = CliRunner()


def run(args):
    return runner.invoke(app, args, catch_exceptions=False)


def write(tmp_path, text, name="model.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_valid_model_passes(tmp_path):
    result = run(["check", str(write(tmp_path, VALID))])
    assert result.exit_code == 0, result.output


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_model_gets_one_clear_error(tmp_path, case):
    (old, new), expected = CASES[case]
    assert old in VALID
    path = write(tmp_path, VALID.replace(old, new, 1))
    result = run(["check", str(path)])
    assert result.exit_code == 1
    message = result.output
    assert "Traceback" not in message
    assert str(path) in message
    for fragment in expected:
        assert fragment in message, (fragment, message)


def test_a_loop_is_cut_not_refused(tmp_path):
    """A joint closing a loop among bodies is cut (issue 20 §2): `check` names it."""
    result = run(["check", str(write(tmp_path, LOOP))])
    assert result.exit_code == 0, result.output
    assert "loops closed by bridge (cut" in result.output
    # and its modes are those of the Newton–Euler model, which takes the loop as a joint
    path = write(tmp_path, LOOP)
    result = run(["modes", str(path), "--max-hz", "300", "--json"])
    assert result.exit_code == 0, result.output
    found = json.loads(result.stdout)["frequencies_hz"]
    reference, _ = NewtonEulerModel(mstmm.load(path).spec).natural_frequencies()
    np.testing.assert_allclose(found, reference[reference < 300], rtol=1e-9)


def test_missing_file(tmp_path):
    result = run(["modes", str(tmp_path / "nope.toml"), "--max-hz", "100"])
    assert result.exit_code == 1 and "no such file" in result.output


@pytest.mark.parametrize("args, fragment", [
    (["--response", "platform.yy"], "unknown DOF 'yy'"),
    (["--response", "plat.y"], "unknown body 'plat'"),
    (["--response", "platform.nowhere.y"], "its points: sensor"),
    (["--response", "platform.y", "--excite", "base.q"], "unknown excitation 'base.q'"),
    (["--response", "platform.y", "--excite", "gyro.y"], "the input is a base DOF"),
    (["--response", "platform.y", "--method", "fem"], "--method 'fem': unknown; use one of"),
    (["--response", "platform.y", "--freq", "1:x:3"], "--freq: cannot read frequencies"),
    (["--response", "platform.y", "--quantity", "accel"], "--quantity: unknown quantity"),
])
def test_unknown_response_or_excitation(tmp_path, args, fragment):
    result = run(["frf", str(write(tmp_path, VALID)), *args])
    assert result.exit_code == 1
    assert fragment in result.output and "Traceback" not in result.output


def test_installed_command_prints_no_traceback(tmp_path):
    path = write(tmp_path, VALID.replace("mass = 0.5", "mass = 0"))
    proc = subprocess.run([sys.executable, "-m", "mstmm.cli", "check", str(path)],
                          capture_output=True, text=True)
    assert proc.returncode == 1
    assert "Traceback" not in proc.stderr and "bodies.gyro.mass" in proc.stderr


def test_parallel_three_value_springs_are_a_valid_isolator_set(tmp_path):
    """Each 3-value spring alone is singular; four of them in parallel restrain the body."""
    springs = "".join(
        f'\n[joints.iso{i}]\nconnects = ["platform", "base"]\nat = [{x}, 0.06, {z}]\n'
        f"stiffness = [3e4, 1e5, 3e4]\n" for i, (x, z) in enumerate(
            ((0.05, 0.04), (-0.05, 0.04), (0.0, -0.05), (0.04, -0.05))))
    text = VALID[:VALID.index("[joints.isolators]")] + springs
    result = run(["modes", str(write(tmp_path, text)), "--max-hz", "1000", "--json"])
    assert result.exit_code == 0, result.output
    result = run(["frf", str(write(tmp_path, text)), "--response", "platform.y", "--freq",
                  "1:500:20", "--method", "mstmm-plain"])
    assert result.exit_code == 1 and "use method='mstmm'" in result.output


@pytest.mark.parametrize("args, expected", [
    # A new user's cases: the message offered a plain number and then refused it.
    (["attitude", "--body", "platform", "--psd", "navmat-p9492", "--interval", "0.02"],
     ["--interval", "'0.02' has no units", "'20 ms'"]),
    (["random", "--psd", "navmat-p9492", "--response", "platform.y", "--limit", "2"],
     ["--limit '2' has no unit; write it like '2 g'"]),
    (["random", "--psd", "navmat-p9492", "--response", "platform.y",
      "--quantity", "acceleration", "--limit", "2 mm"],
     ["is not an acceleration limit for platform.y"]),
])
def test_option_values_get_one_consistent_message(tmp_path, args, expected):
    result = run([args[0], str(write(tmp_path, VALID)), *args[1:]])
    assert result.exit_code != 0
    assert "Traceback" not in result.output and "plain number (SI)" not in result.output
    for fragment in expected:
        assert fragment in " ".join(result.output.split()), (fragment, result.output)


@pytest.mark.parametrize("args, line", [
    (["modes", EXAMPLE, "--fmax", "3"],
     "error: mstmm modes: no such option: --fmax (Possible options: --max-hz); "
     "see 'mstmm modes --help'"),
    (["modes", EXAMPLE, "--max-hz", "abc"],
     "error: mstmm modes: invalid value for '--max-hz': "),
    (["modes"], "error: mstmm modes: missing argument 'model'; see 'mstmm modes --help'"),
    (["frobnicate"], "error: mstmm: no such command 'frobnicate'; see 'mstmm --help'"),
])
def test_a_usage_error_is_one_line_with_status_2(args, line):
    """click's usage errors read like mstmm's own: one line, no usage block or box."""
    result = runner.invoke(app, [str(a) for a in args], prog_name="mstmm")
    assert result.exit_code == 2
    assert result.output.startswith(line), result.output
    assert result.output.count("\n") == 1 and "╭" not in result.output, result.output


def test_mstmm_alone_shows_the_help():
    result = runner.invoke(app, [], prog_name="mstmm")
    assert result.exit_code == 2 and "Usage: mstmm [OPTIONS] COMMAND" in result.output, result


def test_random_strict_exits_3_on_a_failed_index_and_needs_a_limit():
    psd = str(mstmm.example_path("lgsimu-psd.csv"))
    base = ["random", EXAMPLE, "--psd", psd, "--response", "platform.y"]
    assert run([*base, "--limit", "1 g", "--strict"]).exit_code == 3     # 1.55 Grms
    assert run([*base, "--limit", "3 g", "--strict", "--json"]).exit_code == 0
    assert run([*base, "--limit", "1 g"]).exit_code == 0
    refused = run([*base, "--strict"])
    assert refused.exit_code == 1 and "--strict needs a verdict" in refused.output


def test_a_bad_axis_or_shock_quantity_names_its_option(tmp_path):
    path = str(write(tmp_path, VALID))
    result = run(["overload", path, "--accel", "3", "--axis", "w"])
    assert result.exit_code == 1 and "--axis 'w': give one of x, y, z, rx, ry, rz" in result.output
    result = run(["shock", path, "--pulse", "half-sine", "--peak", "3", "--duration-ms", "11",
                  "--response", "platform.y", "--quantity", "jerk"])
    assert result.exit_code == 1 and "--quantity: unknown quantity 'jerk'" in result.output
