"""File output: everything mstmm writes goes through an atomic replace.

A file is written under a temporary name in the directory of its target and
renamed over it, so a reader sees the old file or the whole new one.  The new
file gets the permissions a plain ``open()`` would give it (``0o666`` less the
umask), or keeps those of the file it replaces.  A symbolic link is followed:
its target is replaced, the link stays.  FIFOs, devices, sockets and
directories are refused, since a rename would replace them by a regular file.
Every error names the user's path, never the temporary one.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import stat
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from .errors import OutputError

__all__ = ["OutputError", "atomic_write_bytes", "atomic_write_text", "json_dumps", "write_csv"]


def atomic_write_bytes(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` so that readers see the old file or the whole new one.

    Parameters
    ----------
    path : str or Path
        Target file.  Missing parent directories are created.  A symbolic link
        is followed and its target replaced.
    data : bytes

    Raises
    ------
    OutputError
        If ``path`` is a FIFO, device, socket or directory, or the file system
        refuses the write; the message names ``path``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "out.txt"
    >>> atomic_write_bytes(target, b"42\\n")
    >>> target.read_bytes()
    b'42\\n'
    """
    shown = str(path)
    target = Path(os.path.realpath(path))  # write through symbolic links
    mode = _mode_for(target, shown)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    except OSError as exc:
        raise _error(shown, exc, "cannot create the file") from None
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fchmod(handle.fileno(), mode)
            os.fsync(handle.fileno())
        os.replace(tmp, target)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise _error(shown, exc, "cannot write the file") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def atomic_write_text(path: str | Path, text: str) -> None:
    """Text version of :func:`atomic_write_bytes` (UTF-8)."""
    atomic_write_bytes(path, text.encode("utf-8"))


def write_csv(path: str | Path, header: list[str], columns) -> None:
    """Write columns (1-D or 2-D arrays, stacked side by side) as CSV, atomically.

    Floats are written with ``repr`` so that they read back bit for bit.  Header
    fields containing a comma, a quote or a line break are quoted (RFC 4180,
    the :mod:`csv` module's rules), so no name can add or split a column.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "out.csv"
    >>> write_csv(target, ["frequency_hz", "a,b.y_amplitude_g"], [[1.0, 2.0], [0.5, 0.25]])
    >>> print(target.read_text(), end="")
    frequency_hz,"a,b.y_amplitude_g"
    1.0,0.5
    2.0,0.25
    """
    rows = np.column_stack(columns)
    if rows.shape[1] != len(header):
        raise ValueError(f"{len(header)} header fields for {rows.shape[1]} columns")
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerow(header)
    lines = [buffer.getvalue().rstrip("\n")]
    lines += [",".join(repr(float(v)) for v in row) for row in rows]
    atomic_write_text(path, "\n".join(lines) + "\n")


def json_dumps(data: Any, **kwargs: Any) -> str:
    """JSON text of ``data`` in which every NaN or infinity is written as ``null``.

    Python's :func:`json.dumps` writes bare ``NaN`` and ``Infinity``, which are not
    JSON.  numpy arrays and scalars are converted to lists and numbers.

    Examples
    --------
    >>> json_dumps({"peak": float("nan"), "values": [1.0, float("inf")]})
    '{"peak": null, "values": [1.0, null]}'
    """
    try:
        return json.dumps(data, allow_nan=False, default=_plain, **kwargs)
    except ValueError:  # a non-finite float somewhere: rewrite it as null
        return json.dumps(_finite(data), allow_nan=False, default=_plain, **kwargs)


def _plain(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


def _finite(value: Any) -> Any:
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    if isinstance(value, (np.ndarray, np.generic)):
        return _finite(_plain(value))
    return value


def _mode_for(target: Path, shown: str) -> int:
    """Permission bits for the new file: the old file's, or 0o666 less the umask."""
    try:
        info = target.stat()
    except (FileNotFoundError, NotADirectoryError):  # a new file (mkdir reports the rest)
        return 0o666 & ~_umask()
    except OSError as exc:
        raise _error(shown, exc, "cannot inspect the path") from None
    if stat.S_ISDIR(info.st_mode):
        raise OutputError(f"{shown}: is a directory; give a file name for the output")
    if not stat.S_ISREG(info.st_mode):
        kind = ("a FIFO (named pipe)" if stat.S_ISFIFO(info.st_mode) else
                "a socket" if stat.S_ISSOCK(info.st_mode) else "a device")
        raise OutputError(f"{shown}: is {kind}, not a regular file; mstmm writes outputs "
                          "atomically (a new file renamed over the old one), which would "
                          "replace it; give the path of a regular file")
    return stat.S_IMODE(info.st_mode)


def _umask() -> int:
    """The process umask, read without changing it where the system allows."""
    try:
        with open("/proc/self/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)  # elsewhere: read by setting, then restore at once
    os.umask(mask)
    return mask


def _error(shown: str, exc: OSError, what: str) -> OutputError:
    reason = exc.strerror or type(exc).__name__
    directory = os.path.dirname(os.path.abspath(shown))
    hint = ""
    if isinstance(exc, PermissionError):
        hint = f"; check that the directory {directory} is writable"
    elif isinstance(exc, (FileNotFoundError, NotADirectoryError)):
        hint = f"; check that the directory {directory} exists (or can be created)"
    error = OutputError(f"{shown}: {what} ({reason}){hint}")
    error.errno = exc.errno  # (not .filename: OSError.__str__ would then drop the message)
    return error
