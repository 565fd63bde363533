"""Measured records: units, resampling, callables, and every malformed file."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from mstmm.errors import InputError
from mstmm.environments.records import read_record
from mstmm.errors import MstmmError

G = 9.80665


def write(tmp_path, text, name="rec.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_units_and_callables(tmp_path):
    path = write(tmp_path, "# measured on the sled\n"
                 "time_s,base.y,base.x [m/s^2],base.rz [deg/s^2],base.z [mm/s^2],base.ry\n"
                 "0.0,0,0,0,0,0\n0.002,1.5,3,180,1000,2\n\n0.004,0,-3,0,0,0\n")
    record = read_record(path)
    assert record.excites == ("base.y", "base.x", "base.rz", "base.z", "base.ry")
    assert not record.resampled and record.note == ""
    assert record.time.step == 0.002 and len(record.time) == 3 and record.time.start == 0.0
    assert record.acceleration["base.y"].tolist() == [0, 1.5 * G, 0]
    assert record.acceleration["base.x"].tolist() == [0, 3, -3]
    assert_allclose(record.acceleration["base.rz"][1], np.pi, rtol=1e-15)
    assert_allclose(record.acceleration["base.z"][1], 1.0, rtol=1e-15)
    assert record.acceleration["base.ry"][1] == 2.0          # rad/s² without a unit
    assert record.units == {"base.y": "g", "base.x": "m/s^2", "base.rz": "deg/s^2",
                            "base.z": "mm/s^2", "base.ry": "rad/s^2"}
    y = record["base.y"]
    assert_allclose(y(np.array([-0.001, 0.001, 0.002, 0.003, 0.004, 0.005])),
                    [0, 0.75 * G, 1.5 * G, 0.75 * G, 0, 0], rtol=1e-15)
    assert y.velocity_change == pytest.approx(1.5 * G * 0.002, rel=1e-15)
    assert y.peak == 1.5 * G and y.end == 0.004
    assert_allclose(y.breakpoints, [0, 0.002, 0.004])
    with pytest.raises(InputError, match="no column 'base.rx'; it has base.y, base.x"):
        record["base.rx"]


def test_non_uniform_step_is_resampled_and_says_so(tmp_path):
    t = np.array([0.0, 0.001, 0.002, 0.0031, 0.004, 0.005, 0.006])
    a = 2 * t - 100 * t**2
    path = write(tmp_path, "time_s,base.y [m/s^2]\n" + "".join(f"{float(u)!r},{float(v)!r}\n"
                                                              for u, v in zip(t, a)))
    record = read_record(path)
    assert record.resampled and "resampled linearly onto 7 samples at the median step 0.001" \
        in record.note
    assert record.time.step == 0.001 and len(record.time) == 7
    assert_allclose(record.acceleration["base.y"], np.interp(np.arange(7) * 1e-3, t, a),
                    rtol=1e-14)
    # A spread below 1e-6 of the step is uniform: not resampled, step from the span.
    jitter = np.arange(5) * 1e-3 * (1 + 1e-8 * np.array([0, 1, -1, 1, 0]))
    record = read_record(write(tmp_path, "time_s,base.x\n" + "".join(
        f"{float(u)!r},1\n" for u in jitter), "ok.csv"))
    assert not record.resampled and record.time.step == pytest.approx(1e-3, rel=1e-15)


@pytest.mark.parametrize("text, match", [
    ("", "rec.csv: the file is empty"),
    ("\n\n# only a comment\n", "rec.csv: the file is empty"),
    ("t,base.y\n0,1\n", "rec.csv: line 1: no time_s column"),
    ("time_s\n0\n1\n", "rec.csv: line 1: no base DOF column"),
    ("time_s,base.y,base.y [g]\n0,1,1\n", "column 3: duplicate column for base.y"),
    ("time_s,time_s,base.y\n0,0,1\n", "column 1: duplicate column 'time_s'"),
    ("time_s,base.w\n0,1\n", "column 2: unknown column 'base.w'; write base.DOF"),
    ("time_s,base.y_g\n0,1\n", "unknown column 'base.y_g'.*'base.y \\[m/s\\^2\\]'"),
    ("time_s,platform.y\n0,1\n", "unknown column 'platform.y'"),
    ("time_s,base.y [mm]\n0,1\n", "column 'base.y \\[mm\\]': unit 'mm' is not an acceleration"),
    ("time_s,base.rx [g]\n0,1\n", "unit 'g' is not an angular acceleration"),
    ("time_s,base.y [furlong/fortnight]\n0,1\n", "unit 'furlong/fortnight' is not an"),
    ("time_s,base.y [bogus!]\n0,1\n", "unit 'bogus!' is not an acceleration"),
    ("time_s,base.y\n0,1\n", "need at least 2 samples, got 1"),
    ("time_s,base.y\n0,1\n0.1\n", "row 3: expected 2 values, got 1"),
    ("time_s,base.y\n0,1\n0.1,abc\n", "row 3, column 'base.y': 'abc' is not a number"),
    ("time_s,base.y\n0,1\n0.1,nan\n", "row 3, column 'base.y': 'nan' is not finite"),
    ("time_s,base.y\n0,1\ninf,1\n", "row 3, column 'time_s': 'inf' is not finite"),
    ("time_s,base.y\n0,1\n0.1,1\n0.1,2\n", "row 4: time_s must increase strictly; 0.1 s "
                                            "follows 0.1 s"),
    ("time_s,base.y\n0,1\n0.2,1\n0.1,2\n", "row 4: time_s must increase strictly"),
])
def test_malformed_files(tmp_path, text, match):
    with pytest.raises(InputError, match=match) as info:
        read_record(write(tmp_path, text))
    message = str(info.value)
    assert "\n" not in message and "rec.csv" in message
    assert isinstance(info.value, MstmmError) and isinstance(info.value, ValueError)


def test_binary_undecodable_and_missing_files(tmp_path):
    (tmp_path / "bin.csv").write_bytes(b"time_s,base.y\n\x00\x01\x02")
    with pytest.raises(InputError, match="bin.csv: this is a binary file"):
        read_record(tmp_path / "bin.csv")
    (tmp_path / "latin.csv").write_bytes("time_s,base.y\n0,1 µ\n".encode("latin-1"))
    with pytest.raises(InputError, match="latin.csv: not UTF-8 text \\(byte 18\\)"):
        read_record(tmp_path / "latin.csv")
    with pytest.raises(InputError, match="missing.csv: no such file; check the path"):
        read_record(tmp_path / "missing.csv")
