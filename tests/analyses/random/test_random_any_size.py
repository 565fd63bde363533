"""Random RMS adaptively at any model size (issue 18, item 5): above the dense-pole size
the panels are placed from the Sturm-count modes with Rayleigh-quotient bandwidths, the
estimate is reported, and the result and the CLI say which method ran."""

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose
from typer.testing import CliRunner

import mstmm
from mstmm.analyses.modal.damping import half_power_bandwidths
from mstmm.analyses.random import rms
from mstmm.analyses.random.grid import integrate_on_grid
from mstmm.cli import app
from mstmm.environments import RandomSpectrum

PSD = RandomSpectrum.from_slopes(20.0, 0.01, [(80.0, 3.0), (300.0, 0.0), (500.0, -6.0)])


def stiffness_damped_chain(n: int, beta: float = 6e-5, seed: int = 3) -> dict:
    """``n`` bodies in a line on 6-DOF springs with c = β k: classical damping, C = β K,
    so each mode has ζ = β Ω / 2 exactly (its half-power bandwidth is β Ω² / 2π)."""
    rng = np.random.default_rng(seed)
    bodies, joints = {}, {}
    for i in range(n):
        c = [0.05 * i, 0.01 * np.sin(i), 0.01 * np.cos(1.3 * i)]
        a, b = rng.uniform(0.6, 1.0, 2)
        bodies[f"b{i}"] = {"mass": float(rng.uniform(0.5, 1.5)), "centroid": c,
                           "inertia": (1e-3 * np.array([a, b, rng.uniform(abs(a - b) + 0.1,
                                                                         a + b - 0.1)])).tolist()}
        k = np.r_[rng.uniform(2e7, 8e7, 3), rng.uniform(2e4, 8e4, 3)]
        joints[f"j{i}"] = {"connects": [f"b{i}", f"b{i - 1}" if i else "base"],
                           "at": [c[0] - 0.025, c[1], c[2]], "stiffness": k.tolist(),
                           "damping": (beta * k).tolist()}
    return {"bodies": bodies, "joints": joints}


def test_rayleigh_bandwidths_are_exact_for_classical_damping():
    # C = βK: every mode's damped pole has 2ζΩ = βΩ² exactly; the dense damped pencil of a
    # small chain is the independent reference.
    model = mstmm.Model.from_dict(stiffness_damped_chain(6))
    modes = model.mode_shapes(3000.0)
    omega = 2 * np.pi * modes.frequencies_hz
    width = half_power_bandwidths(model.spec, omega, modes.shapes)
    assert_allclose(width, 6e-5 * omega**2 / (2 * np.pi), rtol=1e-9)
    dense_hz, dense_width = rms.modal_poles(model.spec, 6000.0)
    # the dense pole is Ω(−ζ + i√(1 − ζ²)): |pole| = Ω and 2|Im| = 2ζΩ = βΩ²
    undamped = np.hypot(dense_hz, dense_width / 2)
    keep = undamped < 3000.0
    # (the damped pencil's eigenvalues, of order 12 x bodies, are good to ~1e-8 here)
    assert_allclose(undamped[keep], modes.frequencies_hz, rtol=2e-8)
    assert_allclose(dense_width[keep], width, rtol=2e-8)


def test_rayleigh_bandwidths_are_first_order_for_non_classical_damping():
    data = stiffness_damped_chain(6)
    rng = np.random.default_rng(8)
    for joint in data["joints"].values():   # break proportionality: each DOF its own ratio
        joint["damping"] = (np.array(joint["damping"]) * rng.uniform(0.3, 3.0, 6)).tolist()
    model = mstmm.Model.from_dict(data)
    modes = model.mode_shapes(600.0)          # the lightly damped modes (ζ < 10 %)
    width = half_power_bandwidths(model.spec, 2 * np.pi * modes.frequencies_hz, modes.shapes)
    _, dense_width = rms.modal_poles(model.spec, 3000.0)
    dense_width = dense_width[:width.size]     # same order: ζ is small below 600 Hz
    zeta = dense_width / (2 * modes.frequencies_hz)
    assert zeta.max() < 0.1
    # error O(ζ) relative: a few percent at these ratios
    assert np.all(np.abs(width - dense_width) <= 10 * zeta.max() * dense_width + 1e-12)


@pytest.fixture(scope="module")
def large():
    model = mstmm.Model.from_dict(stiffness_damped_chain(101))   # 606 DOF > 600
    assert 6 * len(model.spec.bodies) > rms.DENSE_POLE_DOF
    return model


def test_a_large_model_integrates_adaptively_to_a_brute_force_grid(large):
    names = ["b100.y", "b3.y"]
    result = large.random_rms({"base.y": PSD}, names)
    assert "Sturm-count" in result.method
    assert np.all(np.isfinite(result.rms_error_estimate))
    # Brute force: Simpson in ln f on 6,000 and 12,000 points of the same integrand; the
    # two agree to 1e-8, so the finer one is good to better than that.
    evaluate, _ = rms.random_integrand(large, {"base.y": PSD}, names)
    fine = []
    for n in (6_000, 12_000):
        f = np.geomspace(20.0, 500.0, n + 1)
        fine.append(np.sqrt(integrate_on_grid(f, evaluate(f))))
    assert_allclose(fine[0], fine[1], rtol=1e-8)
    assert np.all(np.abs(result.rms - fine[1]) <= result.rms_error_estimate + 1e-8 * fine[1])
    assert_allclose(result.rms, fine[1], rtol=1e-6)


def test_the_cli_runs_adaptively_on_a_large_model_and_says_how(large, tmp_path):
    import tomlkit
    path = tmp_path / "chain.toml"
    path.write_text(tomlkit.dumps(stiffness_damped_chain(101)))
    psd = tmp_path / "psd.csv"
    psd.write_text("frequency_hz,g2_per_hz\n" + "\n".join(
        f"{float(f)!r},{float(g)!r}" for f, g in zip(PSD.frequency_hz, PSD.level)) + "\n")
    done = CliRunner().invoke(app, ["random", str(path), "--psd", str(psd), "--response",
                                    "b100.y", "--json"])
    assert done.exit_code == 0, done.output
    out = json.loads(done.output)
    assert out["responses"]["b100.y"]["rms_error_estimate"] is not None
    assert "Sturm-count" in out["rms_method"]
    said = CliRunner().invoke(app, ["random", str(path), "--psd", str(psd), "--response",
                                    "b100.y"])
    assert said.exit_code == 0, said.output
    method_lines = [line for line in said.output.splitlines() if "Sturm-count" in line]
    assert len(method_lines) == 1
