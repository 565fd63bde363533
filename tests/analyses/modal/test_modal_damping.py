"""Modal damping ratios and damped frequencies against independent eigenproblems."""

from __future__ import annotations

import numpy as np
import scipy.linalg

import mstmm
from mstmm.analyses.modal.damping import modal_damping

A, B, H, M = 0.12, 0.08, 0.05, 4.0
INERTIA = np.array([0.03, 0.05, 0.06])


def _skew(r):
    return np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])


def _model(damping, loss=None):
    rng = np.random.default_rng(3)
    mounts, k, c = [], np.zeros((6, 6)), np.zeros((6, 6))
    for sx, sy in [(-1, -1), (-1, 1), (1, -1), (1, 1)]:
        at = np.array([sx * A, sy * B, -H])
        stiff = rng.uniform(2e4, 9e4, 3)
        damp = damping * rng.uniform(0.5, 2.0, 3)         # not proportional to stiffness
        mount = {"at": at.tolist(), "stiffness": stiff.tolist(), "damping": damp.tolist()}
        if loss is not None:
            mount["loss_factor"] = loss
        mounts.append(mount)
        t = np.hstack([np.eye(3), -_skew(at)])            # deflection per rigid motion at CoM
        k += t.T @ np.diag(stiff) @ t
        c += t.T @ np.diag(damp) @ t
    model = mstmm.Model.from_dict({
        "bodies": {"imu": {"mass": M, "centroid": [0, 0, 0], "inertia": INERTIA.tolist()}},
        "joints": {"iso": {"connects": ["base", "imu"], "mounts": mounts}}})
    return model, np.diag(np.r_[[M] * 3, INERTIA]), k, c


def test_dense_pencil_matches_scipy_quadratic_eigenproblem():
    model, mass, k, c = _model(damping=40.0)
    modes = model.mode_shapes(1e4)
    zeta, damped, method = modal_damping(model.spec, modes.frequencies_hz, modes.shapes)
    assert method == "damped pencil"
    # first-order form of M x'' + C x' + K x = 0 written with M^-1 (a different pencil)
    minv = np.linalg.inv(mass)
    lam = scipy.linalg.eigvals(np.block([[np.zeros((6, 6)), np.eye(6)],
                                         [-minv @ k, -minv @ c]]))
    lam = lam[lam.imag > 0]
    lam = lam[np.argsort(np.abs(lam))]
    np.testing.assert_allclose(zeta, -lam.real / np.abs(lam), rtol=1e-9)
    np.testing.assert_allclose(damped, lam.imag / (2 * np.pi), rtol=1e-9)
    assert 0.005 < zeta.min() and zeta.max() < 0.5          # damping that matters


def test_rayleigh_quotient_with_a_uniform_loss_factor_is_half_eta():
    """Hysteretic damping η on every mount: Im D = η K, so ζ = η/2 exactly."""
    model, *_ = _model(damping=0.0, loss=[0.08] * 3)
    modes = model.mode_shapes(1e4)
    zeta, damped, method = modal_damping(model.spec, modes.frequencies_hz, modes.shapes)
    assert method == "rayleigh quotient"
    np.testing.assert_allclose(zeta, 0.04, rtol=1e-9)
    np.testing.assert_allclose(damped, modes.frequencies_hz * np.sqrt(1 - 0.04**2), rtol=1e-12)


def test_modes_cli_tables_and_api_carry_the_damping(tmp_path):
    import csv
    import json

    from typer.testing import CliRunner

    from mstmm.cli import app
    model, mass, k, c = _model(damping=40.0)
    lam = scipy.linalg.eigvals(np.block([[np.zeros((6, 6)), np.eye(6)],
                                         [-np.linalg.solve(mass, k), -np.linalg.solve(mass, c)]]))
    lam = lam[lam.imag > 0]
    zeta = -lam.real / np.abs(lam)
    zeta = zeta[np.argsort(np.abs(lam))]
    api = model.modal_damping(1e4)
    np.testing.assert_allclose(api["damping_ratio"], zeta, rtol=1e-9)
    assert api["method"] == "damped pencil"
    tables = model.modal_tables(1e4)
    np.testing.assert_allclose(tables.damping_ratio, zeta, rtol=1e-9)
    described = tables.to_dict()
    assert described["damping_method"] == "damped pencil"
    assert [m["damping_ratio"] for m in described["modes"]] == tables.damping_ratio.tolist()
    tables.to_csv(tmp_path / "t.csv")
    with open(tmp_path / "t.csv") as f:
        header = next(csv.reader(f))
    assert header[2:4] == ["damping_ratio [1]", "damped_frequency [Hz]"]
    path = tmp_path / "m.toml"
    from mstmm.model.writer import model_to_toml
    path.write_text(model_to_toml(model.spec))
    for extra in ([], ["--shapes"]):
        out = CliRunner().invoke(app, ["modes", str(path), "--max-hz", "1e4", "--json", *extra])
        assert out.exit_code == 0, out.output
        data = json.loads(out.output)
        np.testing.assert_allclose(data["damping_ratio"], zeta, rtol=1e-9)
        assert data["damping_method"] == "damped pencil"
