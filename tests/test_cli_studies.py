"""`mstmm sweep` and `mstmm tune` as a user runs them."""

import json

import numpy as np
import xarray as xr
from typer.testing import CliRunner

import mstmm
from mstmm.cli import app
from mstmm.solvers import NewtonEulerModel

runner = CliRunner()


def _write_study(tmp_path, sampling="grid", extra=""):
    study = tmp_path / "study.toml"
    study.write_text(f"""
title = "cli study"
model = {str(mstmm.example_path())!r}
batch_size = 2
[sampling]
method = "{sampling}"
samples = 12
seed = 5
[[parameters]]
name = "damping"
mode = "scale"
path = "joints.platform_isolators.mounts[*].damping"
values = [0.5, 1.0, 2.0]
distribution = {{kind = "uniform", low = 0.5, high = 2.0}}
{extra}
[[metrics]]
kind = "natural_frequencies"
first = 4
[[metrics]]
kind = "random"
response = "platform.y"
psd = {str(mstmm.example_path("lgsimu-psd.csv"))!r}
""")
    return study


def test_sweep_writes_netcdf_a_plot_and_json(tmp_path):
    out, fig = tmp_path / "out.nc", tmp_path / "fig.png"
    result = runner.invoke(app, ["sweep", str(_write_study(tmp_path)), "-o", str(out),
                                 "--workers", "1", "--plot", str(fig), "--variable", "grms",
                                 "--json"])
    assert result.exit_code == 0, result.output
    report = json.loads(result.stdout)
    assert report["points"] == 3 and report["failed_points"] == 0
    data = xr.load_dataset(out)
    assert data.grms.attrs["units"] == "g" and data.damping.attrs["mode"] == "scale"
    assert data.natural_frequency_hz.dims == ("point", "mode")
    assert report["summary"]["grms"]["max"] == float(data.grms.max())
    assert fig.stat().st_size > 10_000
    # A finished study run again is read back, not recomputed; another study is refused.
    written = out.stat().st_mtime_ns
    again = runner.invoke(app, ["sweep", str(_write_study(tmp_path)), "-o", str(out),
                                "--workers", "1"])
    assert again.exit_code == 0 and "3 points (0 failed)" in again.output
    assert out.stat().st_mtime_ns == written
    other = _write_study(tmp_path)
    other.write_text(other.read_text().replace("first = 4", "first = 5"))
    refused = runner.invoke(app, ["sweep", str(other), "-o", str(out), "--workers", "1"])
    assert refused.exit_code == 1 and "different study" in refused.output
    assert out.stat().st_mtime_ns == written


def test_two_parameter_map_and_monte_carlo_histogram(tmp_path):
    two = _write_study(tmp_path, extra="""
[[parameters]]
name = "mass"
mode = "scale"
path = "bodies.platform.mass"
values = [0.9, 1.1]
distribution = {kind = "normal", mean = 1.0, std = 0.02}
""")
    for sampling in ("grid", "lhs"):
        two.write_text(two.read_text().replace('method = "grid"', f'method = "{sampling}"'))
        fig = tmp_path / f"{sampling}.png"
        result = runner.invoke(app, ["sweep", str(two), "-o", str(tmp_path / f"{sampling}.nc"),
                                     "--workers", "1", "--plot", str(fig)])
        assert result.exit_code == 0, result.output
        assert fig.stat().st_size > 10_000


def test_bad_study_is_one_clear_line_and_writes_nothing(tmp_path):
    study = _write_study(tmp_path)
    study.write_text(study.read_text().replace("values = [0.5, 1.0, 2.0]",
                                               'values = [0.5, "1 kg", 2.0]'))
    out = tmp_path / "out.nc"
    result = runner.invoke(app, ["sweep", str(study), "-o", str(out)])
    assert result.exit_code == 1
    assert f"error: {study}: parameters[0].values[1]: '1 kg' has dimension" in \
        " ".join(result.output.split())
    assert not out.exists() and not (tmp_path / "out.nc.parts").exists()


def test_tune_writes_a_model_that_loads_and_meets_the_targets(tmp_path):
    out = tmp_path / "tuned.toml"
    result = runner.invoke(app, ["tune", str(mstmm.example_path("lgsimu-tune.toml")), "-o",
                                 str(out), "--json"])
    assert result.exit_code == 0, result.output
    report = json.loads(result.stdout)
    assert report["success"] and (tmp_path / "tuned.report.md").exists()
    hz, _ = NewtonEulerModel(mstmm.load(out).spec).natural_frequencies()
    assert np.allclose(hz[[2, 4, 8]], [25, 46, 85], rtol=1e-3)
    # The user's own file, edited in place: its comments and layout survive (issue 10, item 11).
    original = mstmm.example_path().read_text().splitlines()
    tuned = out.read_text().splitlines()
    assert len(tuned) == len(original)
    assert ([line for line in tuned if line.startswith("#")]
            == [line for line in original if line.startswith("#")])
