"""`mstmm sweep` of an LHS study: the parameter ranking per metric element, --variable
selecting an element, and --sensitivity-plot."""

import json

import mstmm
from typer.testing import CliRunner

from mstmm.cli import app

runner = CliRunner()


def _study(tmp_path, method="lhs"):
    study = tmp_path / "study.toml"
    # Platform mass and an unrelated damping factor: the undamped natural frequencies
    # cannot depend on damping, so mass must rank first and damping's index be ~0.
    study.write_text(f"""
title = "sensitivity"
model = {str(mstmm.example_path())!r}
batch_size = 16
[sampling]
method = "{method}"
samples = 48
seed = 2
[[parameters]]
name = "damping"
mode = "scale"
path = "joints.platform_isolators.mounts[*].damping"
values = [0.5, 2.0]
distribution = {{kind = "uniform", low = 0.5, high = 2.0}}
[[parameters]]
name = "mass"
mode = "scale"
path = "bodies.platform.mass"
values = [0.8, 1.2]
distribution = {{kind = "uniform", low = 0.8, high = 1.2}}
[[metrics]]
kind = "natural_frequencies"
first = 3
""")
    return study


def test_lhs_sweep_ranks_mass_over_damping_for_natural_frequencies(tmp_path):
    fig = tmp_path / "ranking.png"
    result = runner.invoke(app, ["sweep", str(_study(tmp_path)), "-o", str(tmp_path / "o.nc"),
                                 "--workers", "1", "--variable", "natural_frequency_hz[2]",
                                 "--sensitivity-plot", str(fig), "--json"])
    assert result.exit_code == 0, result.output
    ranking = json.loads(result.stdout)["summary"]["natural_frequency_hz"]["sensitivity"]
    assert list(ranking) == [f"natural_frequency_hz[{k}]" for k in (1, 2, 3)]
    for element in ranking.values():
        first, second = element["ranking"]
        assert first["parameter"] == "mass" and abs(first["spearman"]) > 0.9
        assert second["parameter"] == "damping"
        # Undamped frequencies do not depend on damping: its index is the estimator's noise
        # only (48 points, M = 5 harmonics: bias-corrected noise of order 0.1).
        assert abs(second["first_order"]) < 0.3
    assert fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    human = runner.invoke(app, ["sweep", str(_study(tmp_path)), "-o", str(tmp_path / "o.nc"),
                                "--workers", "1", "--variable", "natural_frequency_hz[2]"])
    assert human.exit_code == 0 and "which parameter drives" in human.output
    assert "natural_frequency_hz[2]" in human.output
    assert "natural_frequency_hz[1]" not in human.output


def test_sensitivity_plot_of_a_grid_study_is_refused_before_work(tmp_path):
    result = runner.invoke(app, ["sweep", str(_study(tmp_path, "grid")), "-o",
                                 str(tmp_path / "o.nc"), "--sensitivity-plot",
                                 str(tmp_path / "r.png")])
    assert result.exit_code == 1 and "random or lhs" in result.output
    assert not (tmp_path / "o.nc").exists()
    bad = runner.invoke(app, ["sweep", str(_study(tmp_path)), "-o", str(tmp_path / "p.nc"),
                              "--workers", "1", "--variable", "natural_frequency_hz[9]"])
    assert bad.exit_code == 1 and "no such element" in bad.output
