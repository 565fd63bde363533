"""`frf`, `sine` and `random` with mount responses and `--mounts`, as a user runs them."""

import json

import numpy as np
from numpy.testing import assert_allclose
from typer.testing import CliRunner

import mstmm
from mstmm.analyses.frequency.mount_response import mount_names
from mstmm.cli import app

runner = CliRunner()
EXAMPLE = str(mstmm.example_path())
MOUNT = "joints.platform_isolators.mounts[1].y"


def _json(args):
    result = runner.invoke(app, args + ["--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_frf_of_a_mount_deflection_and_force_with_units():
    data = _json(["frf", EXAMPLE, "--response", MOUNT, "--freq", "10:100:50", "--compare"])
    model = mstmm.load(EXAMPLE)
    expected = model.frf(np.array(data["frequency_hz"]), "base.y", MOUNT)
    assert_allclose(np.array(data["re"]) + 1j * np.array(data["im"]), expected[:, None]
                    if np.ndim(data["re"]) == 2 else expected, rtol=1e-12)
    assert data["max_relative_difference_vs_newton_euler"] < 1e-9
    force = _json(["frf", EXAMPLE, "--response", MOUNT, "--quantity", "force",
                   "--freq", "10:100:50"])
    assert "N/m" in json.dumps(force["units"])


def test_sine_mounts_table_matches_the_mount_responses():
    args = ["sine", EXAMPLE, "--response", "platform.y", "--freq", "5:200:80",
            "--amplitude", "1 g", "--mounts"]
    data = _json(args)
    rows = {r["name"]: r for r in data["mounts"]}
    assert list(rows) == mount_names(mstmm.load(EXAMPLE).spec)
    one = _json(["sine", EXAMPLE, "--response", MOUNT, "--quantity", "displacement",
                 "--freq", "5:200:80", "--amplitude", "1 g"])
    amplitude = np.array(one["responses"][MOUNT]["amplitude"]) if "responses" in one \
        else np.array(one["amplitude"])
    assert_allclose(rows[MOUNT]["deflection"], amplitude.max(), rtol=1e-12)
    assert rows[MOUNT]["deflection_units"] == "m" and rows[MOUNT]["force_units"] == "N"
    assert_allclose(rows[MOUNT]["travel_used"], rows[MOUNT]["deflection"] / 4e-3, rtol=1e-12)
    text = runner.invoke(app, args)
    assert text.exit_code == 0
    # (an oriented mount, as the example's inclined isolators, is marked "*": local axes)
    line = next(t for t in text.output.splitlines() if t.startswith((MOUNT + " ", MOUNT + "*")))
    assert f"{rows[MOUNT]['deflection']:.4g} m" in line and "%" in line


def test_random_mounts_rms_and_three_sigma():
    data = _json(["random", EXAMPLE, "--psd", "gevs-qualification", "--response", MOUNT,
                  "--quantity", "displacement", "--mounts"])
    rows = {r["name"]: r for r in data["mounts"]}
    rms = data["responses"][MOUNT]["rms"]
    assert_allclose(rows[MOUNT]["deflection"], rms, rtol=1e-12)
    assert_allclose(rows[MOUNT]["three_sigma_deflection"], 3 * rms, rtol=1e-12)
    force = _json(["random", EXAMPLE, "--psd", "gevs-qualification", "--response", MOUNT,
                   "--quantity", "force"])
    assert_allclose(force["responses"][MOUNT]["rms"], rows[MOUNT]["force"], rtol=1e-12)
    assert force["responses"][MOUNT]["units"] == "N"


def test_force_on_a_body_and_limit_on_force_are_refused():
    result = runner.invoke(app, ["frf", EXAMPLE, "--response", "platform.y", "--quantity",
                                 "force"])
    assert result.exit_code == 1 and "mount responses" in result.output
    result = runner.invoke(app, ["random", EXAMPLE, "--psd", "gevs-qualification", "--response", MOUNT,
                                 "--quantity", "force", "--limit", "10 N"])
    assert result.exit_code == 1 and "--limit" in result.output
    result = runner.invoke(app, ["frf", EXAMPLE, "--response",
                                 "joints.platform_isolators.y"])
    assert result.exit_code == 1 and "has 4 mounts" in " ".join(result.output.split())
