"""The command line with beams: the analyses that take them, one-line refusals of the rest."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from mstmm.cli import app

runner = CliRunner()

MODEL = '''
title = "cantilever bracket with an IMU"

[bodies.imu]
mass = "150 g"
centroid = ["100 mm", 0, 0]
inertia = ["1 kg*cm^2", "1 kg*cm^2", "1 kg*cm^2"]

[beams.bracket]
connects = ["base", "imu"]
from = [0, 0, 0]
to = ["100 mm", 0, 0]
E = "70 GPa"
nu = 0.33
density = "2700 kg/m^3"
loss_factor = 0.01
section = {shape = "rectangle", width = "12 mm", height = "4 mm"}

[beams.whip]
connects = ["imu", "free"]
from = ["100 mm", 0, 0]
to = ["100 mm", 0, "60 mm"]
E = "200 GPa"
nu = 0.3
density = "7850 kg/m^3"
section = {shape = "circle", diameter = "2 mm"}
'''


@pytest.fixture(scope="module")
def model_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("beams") / "bracket.toml"
    path.write_text(MODEL)
    return str(path)


def test_modes_and_frf_take_beams(model_file):
    result = runner.invoke(app, ["modes", model_file, "--max-hz", "2000", "--json"])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    assert out["count"] == len(out["frequencies_hz"]) > 0
    assert out["damping_method"] == "rayleigh quotient"   # the beams' loss factors
    result = runner.invoke(app, ["frf", model_file, "--excite", "base.z", "--response",
                                 "imu.z", "--response", "beams.bracket[0.5].z", "--response",
                                 "whip:to.x", "--freq", "10:1000:40", "--json"])
    assert result.exit_code == 0, result.output


@pytest.mark.parametrize("args", [
    ["modes", "{m}", "--max-hz", "500", "--method", "newton-euler"],
])
def test_what_does_not_take_beams_says_so_in_one_line(model_file, args):
    result = runner.invoke(app, [a.format(m=model_file) for a in args])
    assert result.exit_code == 1
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1 and "flexible beams (bracket, whip)" in lines[0], result.output


def test_a_response_inside_a_beam_is_checked(model_file):
    for bad, words in (("beams.bracket[1.5].z", "from 0"), ("beams.brace[0.5].z",
                                                              "unknown beam"),
                       ("beams.bracket[0.5].q", "unknown DOF"),
                       ("bracket[0.5].z", "write a point inside it as beams.bracket[0.5].z")):
        result = runner.invoke(app, ["frf", model_file, "--response", bad, "--freq", "100"])
        assert result.exit_code == 1 and words in result.output, result.output


def test_modes_with_shapes_and_tables_take_beams(model_file, tmp_path):
    csv = tmp_path / "modes.csv"
    result = runner.invoke(app, ["modes", model_file, "--max-hz", "500", "--shapes",
                                 "--csv", str(csv), "--json"])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    mode = out["modes"][0]
    shares = mode["kinetic_energy_share"]
    assert set(shares) == {"imu", "whip:to", "beams.bracket", "beams.whip"}
    assert abs(sum(shares.values()) - 1) < 1e-12
    assert abs(sum(mode["strain_energy_share"].values()) - 1) < 1e-12
    assert set(mode["beam_strain_energy_share"]["beams.bracket"]) == {
        "axial", "torsion", "bending_xy", "bending_xz"}
    assert "strain_energy_share.beams.whip.bending_xz [1]" in csv.read_text().splitlines()[0]


def test_shock_and_overload_take_beams(tmp_path):
    path = tmp_path / "damped.toml"   # the whip damped too: its modes decay in the window
    path.write_text(MODEL.replace('section = {shape = "circle", diameter = "2 mm"}',
                                  'section = {shape = "circle", diameter = "2 mm"}\n'
                                  'loss_factor = 0.01'))
    result = runner.invoke(app, ["shock", str(path), "--pulse", "half-sine", "--peak", "30 g",
                                 "--duration-ms", "11", "--excite", "base.z", "--response",
                                 "imu.z", "--response", "beams.bracket[0.5].z", "--response",
                                 "whip:to.x", "--end", "60 ms", "--srs", "--json",
                                 # (the CLI's plumbing: a coarse output step keeps the FFT
                                 # window small; the values are checked against FE elsewhere)
                                 "--dt", "0.55 ms"])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    assert out["method"] == "fft"
    result = runner.invoke(app, ["overload", str(path), "--accel", "5 g", "--axis", "z",
                                 "--response", "beams.bracket[0.5].z", "--json"])
    assert result.exit_code == 0, result.output
    values = json.loads(result.stdout)["responses"]
    assert values["beams.bracket[0.5].z"] < 0       # the bracket sags against +z


def test_an_undamped_beam_in_a_shock_says_what_to_do(model_file):
    result = runner.invoke(app, ["shock", model_file, "--pulse", "half-sine", "--peak", "30 g",
                                 "--duration-ms", "11", "--response", "imu.z", "--end",
                                 "60 ms"])
    assert result.exit_code == 1 and "loss_factor" in result.output, result.output


def test_check_shows_the_beams_also_without_joints(model_file):
    # (a new-user trial: check crashed on a model of beams without [joints])
    result = runner.invoke(app, ["check", model_file, "--json"])
    assert result.exit_code == 0, result.output
    beams = json.loads(result.stdout)["beams"]
    bracket = beams["bracket"]
    assert bracket["connects"] == ["base", "imu"] and beams["whip"]["connects"][1] == "free"
    # first clamped–clamped frequency: bending across the 4 mm height, cos β cosh β = 1
    E, rho, h, L = 70e9, 2700.0, 0.004, 0.1
    expected = 4.730040744862704**2 / L**2 * np.sqrt(E * h**2 / (12 * rho)) / (2 * np.pi)
    assert bracket["first_clamped_hz"] == pytest.approx(expected, rel=1e-8)
    assert bracket["mass_kg"] == pytest.approx(rho * 0.012 * h * L, rel=1e-14)
    result = runner.invoke(app, ["check", model_file])
    assert result.exit_code == 0, result.output
    assert "first clamped [Hz]" in result.output and "whip" in result.output


def test_shock_takes_the_method_and_random_names_an_undamped_beam(model_file, tmp_path):
    result = runner.invoke(app, ["shock", model_file, "--pulse", "half-sine", "--peak", "30 g",
                                 "--duration-ms", "11", "--response", "imu.z",
                                 "--method", "step"])
    assert result.exit_code == 1 and "method='fft'" in result.output, result.output
    # (the whip's undamped modes are not seen in imu.z below 2 kHz: that RMS is finite)
    undamped = tmp_path / "undamped.toml"
    undamped.write_text(MODEL.replace("loss_factor = 0.01\n", ""))
    result = runner.invoke(app, ["random", str(undamped), "--psd", "navmat-p9492",
                                 "--excite", "base.z", "--response", "imu.z"])
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert result.exit_code == 1 and len(lines) == 1, result.output
    assert "undamped.toml: beams.bracket.loss_factor" in lines[0], result.output


def test_modes_json_gives_the_shapes_along_each_beam(model_file):
    result = runner.invoke(app, ["modes", model_file, "--max-hz", "500", "--shapes", "--json",
                                 "--beam-points", "3"])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    assert out["beam_xi"] == [0.0, 0.5, 1.0]
    first = out["beam_shapes"][0]
    assert set(first) == {"beams.bracket", "beams.whip"}
    assert np.shape(first["beams.bracket"]) == (3, 6)
    assert np.allclose(first["beams.bracket"][0], 0.0)        # welded to the base
    result = runner.invoke(app, ["modes", model_file, "--max-hz", "500", "--shapes",
                                 "--beam-points", "1"])
    assert result.exit_code == 1 and "--beam-points 1" in result.output


def test_check_names_a_beam_to_the_base_as_a_base_end(tmp_path):
    path = tmp_path / "post.toml"
    path.write_text("""
[bodies.imu]
mass = 0.8
centroid = [0.0, 0.0, 0.1]
inertia = [1e-3, 1e-3, 1e-3]
[beams.post]
connects = ["base", "imu"]
from = [0, 0, 0]
to = [0, 0, 0.1]
E = "200 GPa"
nu = 0.3
density = "7850 kg/m^3"
section = {shape = "circle", diameter = "8 mm"}
y_axis = [1, 0, 0]
""")
    (tree,) = json.loads(runner.invoke(app, ["check", str(path), "--json"]).stdout)["trees"]
    assert tree["base_ends"] == ["beams.post"]
    assert "base ['beams.post']" in runner.invoke(app, ["check", str(path)]).output
