"""Output files (issue 10 item 18): permissions, links, FIFOs, quoting, JSON, error paths."""

import csv
import json
import os
from pathlib import Path
import stat

import numpy as np
import pytest

from mstmm.errors import MstmmError
from mstmm.io import OutputError, atomic_write_text, json_dumps, write_csv


@pytest.fixture
def umask_027():
    old = os.umask(0o027)
    yield
    os.umask(old)


def test_new_files_follow_the_umask(tmp_path, umask_027):
    path = tmp_path / "out.csv"
    atomic_write_text(path, "x\n")
    assert stat.S_IMODE(path.stat().st_mode) == 0o640  # 0o666 & ~0o027, as open() gives


def test_a_replaced_file_keeps_its_permissions(tmp_path):
    path = tmp_path / "out.csv"
    path.write_text("old\n")
    path.chmod(0o604)
    atomic_write_text(path, "new\n")
    assert path.read_text() == "new\n"
    assert stat.S_IMODE(path.stat().st_mode) == 0o604


def test_a_symlink_is_written_through_and_kept(tmp_path):
    target = tmp_path / "data" / "real.csv"
    target.parent.mkdir()
    target.write_text("old\n")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    atomic_write_text(link, "new\n")
    assert link.is_symlink()
    assert target.read_text() == "new\n"
    assert sorted(p.name for p in target.parent.iterdir()) == ["real.csv"]  # no temporary left


def test_a_dangling_symlink_creates_its_target(tmp_path):
    link = tmp_path / "link.csv"
    link.symlink_to(tmp_path / "later.csv")
    atomic_write_text(link, "x\n")
    assert link.is_symlink() and (tmp_path / "later.csv").read_text() == "x\n"


def test_a_fifo_is_refused_not_replaced(tmp_path):
    fifo = tmp_path / "out.csv"
    os.mkfifo(fifo)
    with pytest.raises(OutputError, match=r"out\.csv: is a FIFO \(named pipe\), not a regular "
                                          r"file"):
        atomic_write_text(fifo, "x\n")
    assert stat.S_ISFIFO(fifo.stat().st_mode)


def test_a_symlink_to_a_fifo_is_refused(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    link = tmp_path / "out.csv"
    link.symlink_to(fifo)
    with pytest.raises(OutputError, match=r"out\.csv: is a FIFO"):
        atomic_write_text(link, "x\n")
    assert link.is_symlink() and stat.S_ISFIFO(fifo.stat().st_mode)


def test_a_device_and_a_directory_are_refused(tmp_path):
    with pytest.raises(OutputError, match=r"^/dev/null: is a device"):
        atomic_write_text("/dev/null", "x\n")
    with pytest.raises(OutputError, match="is a directory"):
        atomic_write_text(tmp_path, "x\n")


def test_errors_name_the_users_path_not_the_temporary_file(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    user_path = blocker / "sub" / "out.csv"  # a parent is a regular file
    with pytest.raises(OutputError) as info:
        atomic_write_text(user_path, "x\n")
    message = str(info.value)
    assert message.startswith(f"{user_path}: cannot create the file")
    # Issue 18 §7: not "File exists": the message names the file in the way.
    assert ".tmp" not in message and "File exists" not in message
    assert f"{blocker} is a file, not a directory" in message
    assert isinstance(info.value, MstmmError) and isinstance(info.value, OSError)


def test_an_unwritable_directory_names_the_users_path(tmp_path):
    # A directory without write permission; root may write anywhere but into sysfs, so the
    # test uses /sys there (Permission denied for every user) instead of being skipped.
    if os.geteuid() == 0:
        locked = Path("/sys")
        if not locked.is_dir():
            pytest.fail("root without /sys: no unwritable directory to test with")
    else:
        locked = tmp_path / "locked"
        locked.mkdir()
        locked.chmod(0o500)
    try:
        with pytest.raises(OutputError, match=r"out\.csv: cannot create the file "
                                              r"\(Permission denied\); check that the "
                                              r"directory .* is writable") as info:
            atomic_write_text(locked / "out.csv", "x\n")
        assert str(info.value).startswith(str(locked / "out.csv"))
        assert ".tmp" not in str(info.value)
    finally:
        if locked != Path("/sys"):
            locked.chmod(0o700)


@pytest.mark.parametrize("name", ["imu, rev B", 'say "hi"', "two\nlines"])
def test_csv_headers_with_commas_quotes_or_newlines_stay_one_column(tmp_path, name):
    path = tmp_path / "out.csv"
    write_csv(path, ["frequency_hz", f"{name}.y_amplitude_g"], [np.array([1.0, 2.0]),
                                                                 np.array([0.5, 0.25])])
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle))
    assert rows[0] == ["frequency_hz", f"{name}.y_amplitude_g"]
    assert [[float(v) for v in row] for row in rows[1:]] == [[1.0, 0.5], [2.0, 0.25]]


def test_csv_floats_read_back_bit_for_bit(tmp_path):
    values = np.array([0.1, 1 / 3, 1e-300, 2.5e15])
    path = tmp_path / "out.csv"
    write_csv(path, ["a"], [values])
    assert np.array_equal(np.loadtxt(path, skiprows=1), values)


def test_json_never_contains_bare_nan_or_infinity():
    data = {"a": float("nan"), "b": [1.0, float("inf"), -float("inf")],
            "c": np.array([np.nan, 2.0]), "d": np.float64("nan"), "e": (np.int64(3), True)}
    text = json_dumps(data)
    assert "NaN" not in text and "Infinity" not in text
    assert json.loads(text) == {"a": None, "b": [1.0, None, None], "c": [None, 2.0], "d": None,
                                "e": [3, True]}


def test_json_of_finite_data_equals_json_dumps():
    data = {"frequency_hz": [1.0, 2.5], "name": "platform.y", "n": 3}
    assert json_dumps(data) == json.dumps(data)
    assert json_dumps(data, indent=2) == json.dumps(data, indent=2)


def test_a_refused_temporary_file_is_reported_under_the_users_name(tmp_path, monkeypatch):
    # What an unwritable directory does (this also runs as root, which may write anywhere).
    def refuse(dir, prefix, suffix):
        raise PermissionError(13, "Permission denied", os.path.join(dir, prefix + "dnp4m9uf" +
                                                                     suffix))
    monkeypatch.setattr("mstmm.io.tempfile.mkstemp", refuse)
    with pytest.raises(OutputError) as info:
        atomic_write_text(tmp_path / "out.csv", "x\n")
    assert str(info.value) == (f"{tmp_path / 'out.csv'}: cannot create the file (Permission "
                               f"denied); check that the directory {tmp_path} is writable")


def test_a_failed_rename_leaves_no_temporary_file(tmp_path, monkeypatch):
    def refuse(src, dst):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr("mstmm.io.os.replace", refuse)
    with pytest.raises(OutputError, match=r"out\.csv: cannot write the file \(No space left"):
        atomic_write_text(tmp_path / "out.csv", "x\n")
    assert list(tmp_path.iterdir()) == []


# -- the input guard (issue 18 §7) ---------------------------------------------------------

def test_inputs_read_whole_regular_files_with_a_bom_dropped(tmp_path):
    from mstmm.io import read_input_bytes, read_input_text
    path = tmp_path / "in.csv"
    path.write_bytes(b"\xef\xbb\xbfa,b\n1,2\n")
    assert read_input_text(path, "PSD file") == "a,b\n1,2\n"
    assert read_input_bytes(path, "PSD file") == b"\xef\xbb\xbfa,b\n1,2\n"


@pytest.mark.parametrize("make, kind", [
    (lambda p: os.mkfifo(p), "a FIFO (named pipe)"),
    (lambda p: p.symlink_to("/dev/zero"), "a character device"),
    (lambda p: p.mkdir(), None),
])
def test_inputs_that_are_not_regular_files_are_refused_unopened(tmp_path, make, kind):
    from mstmm.errors import ModelError
    from mstmm.io import read_input_text
    import threading
    path = tmp_path / "in.toml"
    make(path)
    caught = []

    def read():  # in a thread: a FIFO opened for reading would block without the guard
        try:
            read_input_text(path, "model file")
        except ModelError as exc:
            caught.append(exc)
    worker = threading.Thread(target=read, daemon=True)
    worker.start()
    worker.join(10)
    assert not worker.is_alive() and len(caught) == 1
    expected = (f"is {kind}, not a regular file; give the path of a model file" if kind
                else "is a directory; give the path of a model file")
    assert str(caught[0]) == f"{path}: {expected}" + (
        " (a device or pipe is not read: it could block or never end)" if kind else "")


def test_inputs_above_the_cap_are_refused_before_reading(tmp_path):
    from mstmm.errors import InputError
    from mstmm.io import read_input_bytes
    path = tmp_path / "big.csv"
    path.write_bytes(b"x" * 2049)
    with pytest.raises(InputError, match=r"big\.csv: is 0\.00195 MiB, above the 0\.00195 MiB "
                                         r"limit on a record"):
        read_input_bytes(path, "record", max_bytes=2048, error=InputError)
    assert read_input_bytes(path, "record", max_bytes=2049) == b"x" * 2049


def test_a_missing_or_unreadable_input_names_the_path(tmp_path):
    from mstmm.errors import ModelError
    from mstmm.io import read_input_text
    with pytest.raises(ModelError, match=r"nope\.toml: no such file; check the path"):
        read_input_text(tmp_path / "nope.toml", "model file")
    path = tmp_path / "binary.toml"
    path.write_bytes(b"ok\xff")
    with pytest.raises(ModelError, match=r"binary\.toml: not a UTF-8 text file \(byte 2\); a "
                                         r"model file is TOML text"):
        read_input_text(path, "model file", form="TOML text")
