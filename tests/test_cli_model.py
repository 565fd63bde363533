"""`mstmm check --plot` and `mstmm modes --shapes/--csv/--json/--html/--png-dir`."""

import csv
import json

import numpy as np
import pytest
from numpy.testing import assert_allclose
from typer.testing import CliRunner

import mstmm
from mstmm.cli import app
from mstmm.model.spec import DOFS

EXAMPLE = str(mstmm.example_path())
runner = CliRunner()


def invoke(args):
    result = runner.invoke(app, args, catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return result


@pytest.fixture(scope="module")
def example():
    return mstmm.load(EXAMPLE)


def test_modes_json_tables_agree_with_newton_euler(example):
    out = json.loads(invoke(["modes", EXAMPLE, "--max-hz", "2000", "--shapes",
                             "--json"]).stdout)
    # The existing keys stay.
    assert {"frequencies_hz", "count", "max_hz", "method", "shapes"} <= set(out)
    assert len(out["modes"]) == out["count"] == 30      # 5 bodies x 6: every mode
    # Reference: the tables of the Newton–Euler eigenvectors (scipy.linalg.eigh of K, M).
    from mstmm.analyses.modal.tables import modal_tables
    ref = modal_tables(example.spec, example.mode_shapes(2000, method="newton-euler"))
    got = np.array([[m["effective_mass_fraction"][d] for d in DOFS] for m in out["modes"]])
    # MSTMM inverse-iteration shapes vs eigh: 1e-7 on shares of order 1 (the shapes are
    # converged to ~1e-9 relative; the shares are quadratic in them).
    assert_allclose(got, ref.effective_mass_fraction, rtol=0, atol=1e-7)
    assert_allclose(got.sum(axis=0), 1.0, rtol=1e-9)   # a fully captured band
    kinetic = np.array([[m["kinetic_energy_share"][b] for b in example.spec.bodies]
                        for m in out["modes"]])
    assert_allclose(kinetic, ref.kinetic_energy_by_body, rtol=0, atol=1e-7)
    assert_allclose(kinetic.sum(axis=1), 1.0, rtol=1e-12)
    strain = np.array([list(m["strain_energy_share"].values()) for m in out["modes"]])
    assert list(out["modes"][0]["strain_energy_share"]) == list(ref.elements)
    assert_allclose(strain, ref.strain_energy_by_element, rtol=0, atol=1e-7)
    assert_allclose(strain.sum(axis=1), 1.0, rtol=1e-12)
    assert [m["dominant"] for m in out["modes"]] == list(ref.dominant)
    assert "centroid" in out["shapes_refer_to"]


def test_modes_prints_every_table_and_writes_csv_html_and_pngs(tmp_path, example):
    table, page, folder = tmp_path / "modes.csv", tmp_path / "modes.html", tmp_path / "png"
    text = invoke(["modes", EXAMPLE, "--max-hz", "30", "--shapes", "--csv", str(table),
                   "--html", str(page), "--png-dir", str(folder)]).output
    for title in ("dominant motion", "effective mass", "kinetic-energy share",
                  "strain-energy share", "mass-normalised"):
        assert title in text
    rows = list(csv.DictReader(table.read_text().splitlines()))
    hz = example.natural_frequencies(30, method="newton-euler")
    assert len(rows) == len(hz) == 3
    assert_allclose([float(r["frequency [Hz]"]) for r in rows], hz, rtol=1e-9)
    shares = np.array([[float(r[f"kinetic_energy_share.{b} [1]"]) for b in example.spec.bodies]
                       for r in rows])
    assert_allclose(shares.sum(axis=1), 1.0, rtol=1e-9)
    from plotly.offline import get_plotlyjs
    assert page.read_text().count(get_plotlyjs()[:200]) == 1
    pngs = sorted(folder.glob("mode-*.png"))
    assert [p.name for p in pngs] == ["mode-1.png", "mode-2.png", "mode-3.png"]
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in pngs)


def test_modes_refuses_an_html_name_without_html_suffix(tmp_path):
    result = runner.invoke(app, ["modes", EXAMPLE, "--max-hz", "30", "--html",
                                 str(tmp_path / "m.png")])
    assert result.exit_code == 1 and "--html" in result.output
    assert not (tmp_path / "m.png").exists()


def test_check_plot_writes_the_3d_view(tmp_path):
    invoke(["check", EXAMPLE, "--plot", str(tmp_path / "model.html")])
    text = (tmp_path / "model.html").read_text()
    assert "<script src=" not in text and "LGSIMU" in text
    invoke(["check", EXAMPLE, "--plot", str(tmp_path / "model.png")])
    assert (tmp_path / "model.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    result = runner.invoke(app, ["check", EXAMPLE, "--plot", str(tmp_path / "model.svg")])
    assert result.exit_code == 1 and "--plot" in result.output and ".html" in result.output
