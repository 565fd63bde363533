"""A core install (``pip install mstmm``, no extras) runs check, modes and frf, and says in
one line which extra a feature needs (issue 17 §5).

The project is installed for real into a fresh virtual environment without the system's
site-packages; pip's cache makes that take well under a minute once the wheels are cached
(``.ci/run`` has just installed the same ones for the test extra).
"""

import json
import subprocess
import sys
import venv
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

import mstmm

# 90 s (a fresh virtual environment installed for real): `python -m pytest -m thorough`
pytestmark = pytest.mark.thorough

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "lgsimu.toml"
#: What the extras bring; none may be importable in the core environment.
EXTRA_MODULES = ("dask", "distributed", "xarray", "h5netcdf", "h5py", "SALib", "matplotlib",
                 "plotly")


@pytest.fixture(scope="module")
def core(tmp_path_factory):
    """bin/ of a fresh venv holding mstmm and its core dependencies only."""
    env = tmp_path_factory.mktemp("core") / "venv"
    venv.EnvBuilder(with_pip=True, system_site_packages=False).create(env)
    bin_ = env / ("Scripts" if sys.platform == "win32" else "bin")
    done = subprocess.run([bin_ / "python", "-m", "pip", "install", "--quiet",
                           "--disable-pip-version-check", str(ROOT)],
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr[-3000:]
    return bin_


def _run(core, *args):
    return subprocess.run([core / "mstmm", *map(str, args)], capture_output=True, text=True,
                          timeout=600, cwd=core.parent)


def test_the_core_has_no_extra(core):
    probe = ("import importlib.util, json; print(json.dumps([m for m in %r "
             "if importlib.util.find_spec(m) is not None]))" % (EXTRA_MODULES,))
    found = subprocess.run([core / "python", "-c", probe], capture_output=True, text=True,
                           check=True)
    assert json.loads(found.stdout) == []


def test_check_modes_and_frf_run_from_the_core(core):
    # The core install must give the answers of this (full) install, to the last digits.
    model = mstmm.load(EXAMPLE)
    check = _run(core, "check", EXAMPLE)
    assert check.returncode == 0, check.stderr
    assert "overall transfer equation order 30 (the unknowns MSTMM solves for; Newton–Euler: 30 DOF of the bodies)" in check.stdout
    modes = _run(core, "modes", EXAMPLE, "--max-hz", "100", "--json")
    assert modes.returncode == 0, modes.stderr
    assert_allclose(json.loads(modes.stdout)["frequencies_hz"], model.natural_frequencies(100),
                    rtol=1e-12)
    frf = _run(core, "frf", EXAMPLE, "--excite", "base.y", "--response", "platform.y",
               "--freq", "1:200:50", "--json")
    assert frf.returncode == 0, frf.stderr
    out = json.loads(frf.stdout)
    expected = model.frequency_response(np.asarray(out["frequency_hz"]), "base.y", "platform.y")
    assert_allclose(np.asarray(out["re"]) + 1j * np.asarray(out["im"]),
                    expected.values[:, 0], rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize(("args", "needs"), [
    (("sweep", ROOT / "examples" / "lgsimu-damping-study.toml", "-o", "out.nc"),
     "mstmm sweep needs the studies extra: pip install 'mstmm[studies]'"),
    (("tune", ROOT / "examples" / "lgsimu-tune.toml", "-o", "tuned.toml"),
     "mstmm tune needs the studies extra: pip install 'mstmm[studies]'"),
    (("report", EXAMPLE, "-o", "report.html"),
     "mstmm report needs the plots and studies extras: pip install 'mstmm[plots,studies]'"),
    (("frf", EXAMPLE, "--response", "platform.y", "--freq", "1:200:20", "--plot", "frf.png"),
     "--plot needs the plots extra: pip install 'mstmm[plots]'"),
    (("modes", EXAMPLE, "--max-hz", "100", "--html", "modes.html"),
     "--html needs the plots extra: pip install 'mstmm[plots]'"),
])
def test_a_missing_extra_is_one_line(core, args, needs):
    done = _run(core, *args)
    assert done.returncode == 1
    assert done.stderr.startswith(f"error: {needs} (")
    assert len(done.stderr.strip().splitlines()) == 1, done.stderr
    assert not list(core.parent.glob("*.nc")) and not list(core.parent.glob("*.html"))


def test_the_api_names_the_extra(core):
    script = """
import mstmm
from mstmm.errors import MissingExtraError
model = mstmm.load(mstmm.example_path())
result = model.frequency_response([1.0, 10.0, 100.0], "base.y", "platform.y")
for what in (result.to_xarray, result.plot, lambda: __import__("mstmm.studies")):
    try:
        what()
    except MissingExtraError as exc:
        print(exc)
"""
    done = subprocess.run([core / "python", "-c", script], capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == [
        "to_xarray() needs the studies extra: pip install 'mstmm[studies]' (xarray not "
        "installed)",
        "figures (mstmm.plots) needs the plots extra: pip install 'mstmm[plots]' (matplotlib, "
        "plotly not installed)",
        "design studies (mstmm.studies) needs the studies extra: pip install 'mstmm[studies]' "
        "(dask, distributed, xarray, h5netcdf, SALib not installed)"]
