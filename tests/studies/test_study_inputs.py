"""Bad study files and options through the CLI (issue 18 §7): one line naming the file, the
key, the problem and the fix; exit status 1; no traceback; no input touched; no hang."""

from __future__ import annotations

import os
import textwrap
import time

import pytest
from numpy.testing import assert_allclose
from typer.testing import CliRunner

import mstmm
from mstmm.cli import app
from mstmm.solvers import NewtonEulerModel
from mstmm.studies import read_study

runner = CliRunner()

MODEL = textwrap.dedent('''\
    [bodies.frame]
    mass = 2.4
    centroid = [0.0, 0.0, 0.04]
    inertia = [6e-3, 6e-3, 9e-3]
    [bodies.sensor]
    mass = 0.9
    centroid = [0.002, -0.001, 0.07]
    inertia = [9e-4, 1e-3, 1.2e-3]
    [joints.outer]
    connects = ["base", "frame"]
    at = [0.0, 0.0, 0.0]
    stiffness = [3e5, 3e5, 8e5, 900, 900, 1200]
    damping_ratio = 0.05
    [joints.inner]
    connects = ["frame", "sensor"]
    at = [0.0, 0.0, 0.055]
    stiffness = [6e5, 6e5, 1.6e6, 400, 400, 500]
    damping_ratio = 0.04
''')

STUDY = textwrap.dedent('''\
    model = "imu.toml"
    [[parameters]]
    name = "k"
    path = "joints.inner.stiffness[2]"
    mode = "scale"
    values = [0.5, 2.0]
    bounds = [0.2, 5.0]
    [[metrics]]
    kind = "natural_frequencies"
    first = 3
''')

TUNE = textwrap.dedent('''\
    [tune]
    [[tune.targets]]
    variable = "natural_frequency_hz"
    mode = "sensor.z"
    equals = 300.0
''')


def _files(tmp_path, study_text=STUDY):
    (tmp_path / "imu.toml").write_text(MODEL, encoding="utf-8")
    study = tmp_path / "study.toml"
    study.write_text(study_text, encoding="utf-8")
    return study


def _snapshot(tmp_path):
    return {p.name: p.read_bytes() for p in sorted(tmp_path.iterdir()) if p.is_file()}


def _refused(args, tmp_path, *expected, env=None):
    """Run the CLI; assert exit 1, one error line holding every ``expected`` text, no
    traceback, and every file in tmp_path untouched (no new file either)."""
    before = _snapshot(tmp_path)
    result = runner.invoke(app, args, env=env)
    output = result.output
    assert result.exit_code == 1, output
    assert "Traceback" not in output, output
    assert result.exception is None or isinstance(result.exception, SystemExit), output
    line = " ".join(output.split())
    assert line.startswith("error: ") and line.count("error: ") == 1, output
    for text in expected:
        assert text in line, (text, output)
    assert _snapshot(tmp_path) == before
    return line


@pytest.mark.parametrize("head, key, hint", [
    ("sampling = 5", "sampling", "[sampling]"),
    ('sampling = "grid"', "sampling", 'method = "grid"'),
    ('tune = "x"', "tune", "[tune]"),
    ("tune = 5", "tune", "[[tune.targets]]"),
    ("batch_size = " + "9" * 5000, "batch_size (line 1)", "5000 digits"),
    ("title = 1\nbatch_size = 100000", "batch_size", "at most 1024"),
])
@pytest.mark.parametrize("command", ["sweep", "tune"])
def test_malformed_tables_and_numbers(tmp_path, head, key, hint, command):
    tail = TUNE if command == "tune" and not head.startswith("tune") else ""
    study = _files(tmp_path, head + "\n" + STUDY + tail)
    _refused([command, str(study), "-o", str(tmp_path / "out.nc")], tmp_path,
             f"{study}: {key}", hint)


def test_five_thousand_digits_in_a_nested_table(tmp_path):
    study = _files(tmp_path, STUDY.replace("first = 3", "first = " + "1" * 5000))
    _refused(["sweep", str(study), "-o", str(tmp_path / "o.nc")], tmp_path,
             f"{study}: first (line 10)", "shorten it")


@pytest.mark.parametrize("edit, key, hint", [
    (("values = [0.5, 2.0]", "range = {start = 0.5, stop = 2.0, num = 1000000000}"),
     "parameters[0].range.num", "1,000,000 points"),
    (("first = 3", "first = 1000000000"), "metrics[0].first", "at most 12"),
    (("first = 3", "band_hz = [0, 10]\nmax_modes = 1000000000"), "metrics[0].max_modes",
     "at most 12"),
    (("first = 3", 'first = 3\n[[metrics]]\nkind = "peak_transmissibility"\n'
      'response = "sensor.z"\npoints = 1000000000'), "metrics[1].points", "100,000"),
    (("first = 3", 'first = 3\n[[metrics]]\nkind = "peak_transmissibility"\n'
      'response = "sensor.z"\npoints = "many"'), "metrics[1].points", "an integer"),
])
def test_sizes_are_bounded_before_anything_is_allocated(tmp_path, edit, key, hint):
    study = _files(tmp_path, STUDY.replace(*edit))
    started = time.perf_counter()
    _refused(["sweep", str(study), "-o", str(tmp_path / "o.nc")], tmp_path, f"{study}: {key}",
             hint)
    assert time.perf_counter() - started < 20  # refused, not allocated and then refused


def test_band_reaching_past_every_mode_counts_all_of_them(tmp_path):
    """band_hz = [0, 1e300]: every one of the 12 modes, at the frequencies eigh gives."""
    study = read_study(_files(tmp_path, STUDY.replace("first = 3", "band_hz = [0, 1e300]")))
    result = study.run(workers=1)
    assert result.modes_in_band.values.tolist() == [12.0, 12.0]
    for p, factor in enumerate([0.5, 2.0]):
        edited = tmp_path / f"k{p}.toml"
        edited.write_text(MODEL.replace("1.6e6", repr(1.6e6 * factor)), encoding="utf-8")
        hz, _ = NewtonEulerModel(mstmm.load(edited).spec).natural_frequencies()
        assert_allclose(result.natural_frequency_hz.values[p], hz, rtol=1e-9)


@pytest.mark.parametrize("kind", ["fifo", "device", "directory", "huge"])
def test_study_that_is_not_a_regular_bounded_file(tmp_path, kind):
    _files(tmp_path)
    if kind == "fifo":
        study = tmp_path / "study.fifo"
        os.mkfifo(study)
    elif kind == "device":
        study = "/dev/zero"
    elif kind == "directory":
        study = tmp_path / "dir.toml"
        study.mkdir()
    else:
        study = tmp_path / "huge.toml"
        with open(study, "wb") as handle:  # sparse: no disk used
            handle.truncate(65 * 2**20)
    hint = {"fifo": "is a FIFO (named pipe), not a regular file",
            "device": "is a character device, not a regular file",
            "directory": "is a directory", "huge": "above the 64 MiB limit"}[kind]
    started = time.perf_counter()
    _refused(["sweep", str(study), "-o", str(tmp_path / "o.nc")], tmp_path, f"{study}: ", hint)
    assert time.perf_counter() - started < 20


def test_model_that_is_not_a_regular_file(tmp_path):
    study = _files(tmp_path, STUDY.replace('"imu.toml"', '"/dev/zero"'))
    _refused(["sweep", str(study), "-o", str(tmp_path / "o.nc")], tmp_path,
             f"{study}: model", "not a regular file")


@pytest.mark.parametrize("address, origin", [("garbage", "DASK_SCHEDULER_ADDRESS"),
                                             ("tcp://host:notaport", "DASK_SCHEDULER_ADDRESS")])
def test_scheduler_address_from_the_environment(tmp_path, address, origin):
    study = _files(tmp_path)
    line = _refused(["sweep", str(study), "-o", str(tmp_path / "o.nc")], tmp_path,
                    f"{origin} = {address!r} is not a scheduler address", "tcp://HOST:PORT",
                    env={"DASK_SCHEDULER_ADDRESS": address})
    assert "unset DASK_SCHEDULER_ADDRESS" in line
    assert not (tmp_path / "o.nc.parts").exists()


def test_tune_without_a_tune_table_says_how_to_write_one(tmp_path):
    # A tuning-only parameter (no values): without [tune] the study is not a sweep either.
    study = _files(tmp_path, STUDY.replace("values = [0.5, 2.0]\n", ""))
    line = _refused(["tune", str(study), "-o", str(tmp_path / "t.toml")], tmp_path,
                    f"{study}: tune: the study has no [tune] table", "[[tune.targets]]",
                    'variable = "natural_frequency_hz"', "equals = 25.0")
    assert "grid" not in line


@pytest.mark.parametrize("target", ["model", "study", "model link", "report onto model"])
def test_tune_output_onto_its_own_inputs_is_refused(tmp_path, target):
    study = _files(tmp_path, STUDY + TUNE)
    model = tmp_path / "imu.toml"
    args = ["tune", str(study)]
    if target == "model":
        args += ["-o", str(model)]
    elif target == "study":
        args += ["-o", str(study)]
    elif target == "model link":
        (tmp_path / "link.toml").symlink_to(model)
        args += ["-o", str(tmp_path / "link.toml")]
    else:
        args += ["-o", str(tmp_path / "tuned.toml"), "--report", str(model)]
    what = "study file" if target == "study" else "model file"
    _refused(args, tmp_path, "is the " + what, "would overwrite an input", "another file")


def test_sweep_output_onto_its_model_is_refused(tmp_path):
    study = _files(tmp_path)
    _refused(["sweep", str(study), "-o", str(tmp_path / "imu.toml")], tmp_path,
             "--output", "is the model file", "another file")


def test_the_tune_that_is_refused_runs_when_the_output_is_free(tmp_path):
    """The control for the refusals above: the same study tunes and writes its files."""
    study = _files(tmp_path, STUDY.replace("first = 3", "first = 12") + TUNE)
    out = tmp_path / "tuned.toml"
    result = runner.invoke(app, ["tune", str(study), "-o", str(out)])
    assert result.exit_code == 0, result.output
    hz, _ = NewtonEulerModel(mstmm.load(out).spec).natural_frequencies()
    assert_allclose(hz[-1], 300.0, rtol=1e-3)  # the sensor's bounce, the top mode
    # keep = "damping" (the default) holds c: the inner ratio gives way to its damping.
    text = out.read_text(encoding="utf-8")
    assert "damping_ratio = 0.05" in text and "damping_ratio = 0.04" not in text
    loaded, tuned = (mstmm.load(p).spec for p in (tmp_path / "imu.toml", out))
    assert_allclose(tuned.joints[1].mounts[0].damping, loaded.joints[1].mounts[0].damping,
                    rtol=1e-11)
