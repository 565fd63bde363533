"""The CLI contract: commands, flags and JSON keys that scripts rely on."""

import csv
import json

import numpy as np
from numpy.testing import assert_allclose
from typer.testing import CliRunner

import mstmm
from mstmm.cli import app

EXAMPLE = str(mstmm.example_path())
runner = CliRunner()


def run_json(args):
    result = runner.invoke(app, [*args, "--json"], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_check_summarises_the_deduced_tree():
    summary = run_json(["check", EXAMPLE])
    (tree,) = summary["trees"]
    assert tree["root"] == "platform"
    assert sorted(tree["free_ends"]) == ["gyro_x", "gyro_y", "gyro_z"]
    assert tree["base_ends"] == ["foundation_isolators"]
    # 12 for the root plus 6 per auxiliary input of the platform (4 inputs, 3 auxiliary).
    assert tree["transfer_equation_order"] == 30
    assert summary["newton_euler_dof"] == 30


def test_check_prints_both_couplings_and_says_decoupled_is_at_the_elastic_centre():
    result = runner.invoke(app, ["check", EXAMPLE])
    summary = run_json(["check", EXAMPLE])["isolator_stiffness"]["foundation_isolators"]
    row = [r for r in result.output.splitlines() if r.startswith("│ foundation_isolators")][-1]
    cells = [c.strip() for c in row.strip("│").split("│")]
    assert cells[-3:] == [f"{summary['coupling_at_centre_of_mass']:.3g}",
                          f"{summary['coupling_at_elastic_centre']:.3g}", "yes"]
    assert "decoupled at e.c." in result.output


def test_modes_shows_the_example_targets():
    out = run_json(["modes", EXAMPLE, "--max-hz", "200"])
    f = np.array(out["frequencies_hz"])
    for target in (25, 46, 85):
        assert np.min(np.abs(f - target)) < 0.01 * target
    model = mstmm.load(EXAMPLE)
    assert_allclose(f, model.natural_frequencies(200, method="newton-euler"), rtol=1e-9)


def test_modes_with_shapes():
    out = run_json(["modes", EXAMPLE, "--max-hz", "30", "--shapes"])
    assert len(out["shapes"]) == len(out["frequencies_hz"])
    assert set(out["shapes"][0]) == set(mstmm.load(EXAMPLE).spec.bodies)


def test_frf_json_contract_and_outputs(tmp_path):
    png, table = tmp_path / "frf.png", tmp_path / "frf.csv"
    out = run_json(["frf", EXAMPLE, "--excite", "base.y", "--response", "platform.y",
                    "--freq", "10:1000:50", "--log", "--csv", str(table), "--plot", str(png),
                    "--compare"])
    f = np.array(out["frequency_hz"])
    assert_allclose(f, np.geomspace(10, 1000, 50))
    h = np.array(out["re"]) + 1j * np.array(out["im"])
    assert_allclose(h, mstmm.load(EXAMPLE).frf(f, "base.y", "platform.y",
                                               method="newton-euler"), rtol=1e-9)
    assert out["max_relative_difference_vs_newton_euler"] < 1e-9
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = list(csv.reader(table.read_text().splitlines()))
    # Every column carries its unit (issue 10, item 12).
    assert out["units"] == "1"   # displacement per unit base displacement
    assert rows[0][:4] == ["frequency_hz", "platform.y.re_ratio", "platform.y.im_ratio",
                           "platform.y.abs_ratio"]
    assert len(rows) == 51


def test_frf_plain_method_and_acceleration():
    out = run_json(["frf", EXAMPLE, "--response", "platform.accelerometer_x.y", "--freq",
                    "5:50:10", "--method", "mstmm-plain", "--quantity", "acceleration"])
    # Acceleration per unit base acceleration by default: the transmissibility.
    assert out["units"] == "1" and out["per"] == "acceleration"
    assert out["method"] == "mstmm-plain"
    per_displacement = run_json(["frf", EXAMPLE, "--response", "platform.accelerometer_x.y",
                                 "--freq", "5:50:10", "--quantity", "acceleration",
                                 "--per", "displacement"])
    assert per_displacement["units"] == "(m/s^2)/m"
    omega = 2 * np.pi * np.array(out["frequency_hz"])
    assert_allclose(np.array(per_displacement["re"]), -omega**2 * np.array(out["re"]),
                    rtol=1e-9)


def test_human_output():
    result = runner.invoke(app, ["modes", EXAMPLE, "--max-hz", "100"])
    assert result.exit_code == 0 and "46.0000" in result.output
    result = runner.invoke(app, ["check", EXAMPLE])
    assert result.exit_code == 0 and "platform" in result.output


def test_frf_compares_with_newton_euler_only_when_asked():
    out = run_json(["frf", EXAMPLE, "--response", "platform.y", "--freq", "10:100:5"])
    assert out["max_relative_difference_vs_newton_euler"] is None


def test_modes_with_none_in_range_says_so():
    result = runner.invoke(app, ["modes", EXAMPLE, "--max-hz", "1"])
    assert result.exit_code == 0
    assert "no natural frequency below 1 Hz; raise --max-hz" in result.stdout
    assert "┏" not in result.stdout                     # no empty table
