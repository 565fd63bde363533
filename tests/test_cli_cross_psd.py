"""Correlated random inputs from a coherence file (issue 10, item 15)."""

import json

import numpy as np
import pytest
import scipy.integrate
from typer.testing import CliRunner

import mstmm
from mstmm.cli import app

EXAMPLE = str(mstmm.example_path())
PSD = str(mstmm.example_path("lgsimu-psd.csv"))
runner = CliRunner()


def _rms(args):
    result = runner.invoke(app, [*args, "--json"], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)["responses"]["platform.y"]["rms"]


def _coherence(tmp_path, gamma, phase):
    path = tmp_path / f"coh-{gamma}-{phase}.csv"
    path.write_text(f"frequency_hz,coherence,phase_deg\n1,{gamma},{phase}\n10000,{gamma},{phase}\n")
    return str(path)


@pytest.mark.parametrize("gamma, phase", [(1.0, 0.0), (1.0, 180.0), (0.5, 90.0)])
def test_correlated_inputs_against_the_direct_sum(tmp_path, gamma, phase):
    args = ["random", EXAMPLE, "--response", "platform.y", "--psd", PSD, "--psd", PSD,
            "--excite", "base.y", "--excite", "base.z", "--cross-psd",
            f"base.y,base.z={_coherence(tmp_path, gamma, phase)}"]
    rms = _rms(args)
    # Independent: G_out = G (|H_y|² + |H_z|² + 2 γ Re(H_y conj(H_z) e^{-iφ})) on a fine log
    # grid, the transfer from base acceleration (in g) to platform.y acceleration (in g).
    model = mstmm.load(EXAMPLE)
    spectrum = mstmm.RandomSpectrum.read(PSD)
    f = np.geomspace(spectrum.frequency_hz[0], spectrum.frequency_hz[-1], 200_001)
    hy = model.frf(f, "base.y", "platform.y", quantity="acceleration", per="acceleration")
    hz = model.frf(f, "base.z", "platform.y", quantity="acceleration", per="acceleration")
    cross = gamma * np.exp(1j * np.radians(phase))
    g = spectrum(f) * (abs(hy) ** 2 + abs(hz) ** 2 + 2 * np.real(hy * np.conj(hz) * cross))
    expected = np.sqrt(scipy.integrate.simpson(g * f, x=np.log(f)))
    assert rms == pytest.approx(expected, rel=1e-5)
    uncorrelated = _rms(args[:-2])
    if gamma == 1.0 and phase == 0.0:
        assert rms != pytest.approx(uncorrelated, rel=1e-3)


def test_bad_cross_spectra_get_one_line(tmp_path):
    base = ["random", EXAMPLE, "--response", "platform.y", "--psd", PSD, "--psd", PSD,
            "--excite", "base.y", "--excite", "base.z"]
    for extra, fragment in ((["--cross-psd", "base.y=x.csv"], "write 'base.y,base.z=FILE'"),
                            (["--cross-psd", f"base.y,base.x={_coherence(tmp_path, 1, 0)}"],
                             "base.x has no --psd"),
                            (["--cross-psd", f"base.y,base.z={_coherence(tmp_path, 1.5, 0)}"],
                             "outside [0, 1]")):
        result = runner.invoke(app, [*base, *extra])
        assert result.exit_code == 1 and fragment in result.output, result.output
        assert "Traceback" not in result.output
