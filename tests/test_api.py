"""The Model facade: solvers built lazily, by method (issue 11, item 1; issue 10, item 7)."""

import json

import numpy as np
from typer.testing import CliRunner

import mstmm
from mstmm.cli import app

FOUR_SPRINGS = {
    "bodies": {"p": {"mass": 2.0, "centroid": [0, 0, 0], "inertia": [1e-2] * 3}},
    "joints": {"iso": {"connects": ["base", "p"],
                       "mounts": [{"at": [x, y, 0], "stiffness": [1e5] * 3}
                                  for x, y in ((.1, .1), (-.1, .1), (.1, -.1), (-.1, -.1))]}}}


def test_four_three_value_springs_are_a_valid_model_for_every_command(tmp_path):
    model = mstmm.Model.from_dict(FOUR_SPRINGS)
    assert model.summary()["trees"][0]["transfer_equation_order"] == 12
    assert model.base_response([10.0]).shape == (1, 1, 6, 6)
    assert "mstmm-plain" not in model._solvers     # never built unless asked for
    path = tmp_path / "four.toml"
    path.write_text("""
[bodies.p]
mass = 2.0
centroid = [0, 0, 0]
inertia = [1e-2, 1e-2, 1e-2]
[joints.iso]
connects = ["base", "p"]
mounts = [{at = [0.1, 0.1, 0], stiffness = [1e5, 1e5, 1e5]},
          {at = [-0.1, 0.1, 0], stiffness = [1e5, 1e5, 1e5]},
          {at = [0.1, -0.1, 0], stiffness = [1e5, 1e5, 1e5]},
          {at = [-0.1, -0.1, 0], stiffness = [1e5, 1e5, 1e5]}]
""")
    result = CliRunner().invoke(app, ["check", str(path), "--json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.output)["trees"][0]["transfer_equation_order"] == 12


def test_the_order_matches_the_plain_solver_on_the_example():
    model = mstmm.load(mstmm.example_path())
    orders = [t["transfer_equation_order"] for t in model.summary()["trees"]]
    assert orders == model.plain.order() == [30]
    assert np.isfinite(model.frf([10.0], "base.y", "platform.y", method="mstmm-plain")).all()
