"""File input and output: inputs are read through one guard, outputs by an atomic replace.

Every input file (model, PSD, cross-PSD, record, required SRS, study) is read by
:func:`read_input_bytes` / :func:`read_input_text`: symbolic links are followed,
anything that is not a regular file (a FIFO, a device such as ``/dev/zero``, a
socket, a directory) is refused without being opened for reading, so nothing
blocks or reads without end, and a file above a stated size is refused before it
is read (:data:`MAX_INPUT_BYTES`, 256 MiB, unless the reader states its own cap,
e.g. :data:`MAX_TOML_BYTES` for TOML files, whose parser needs some 35 bytes of
memory per byte of text).  Text is UTF-8; a leading byte-order mark is dropped.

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

from .errors import ModelError, OutputError

__all__ = ["MAX_INPUT_BYTES", "MAX_TOML_BYTES", "OutputError", "atomic_write_bytes",
           "atomic_write_text", "file_in_the_way", "json_dumps", "read_input_bytes",
           "read_input_text", "write_csv"]

#: Largest input file read, bytes (256 MiB): a measured record of ten million samples
#: fits; /dev/zero or a mistyped path to a disk image does not get read into memory.
MAX_INPUT_BYTES = 256 * 2**20
#: Largest TOML input (model, PSD, study), bytes (32 MiB, about 130,000 bodies): Python's
#: TOML parser holds about 35 bytes per byte of text, so this bounds it near 1.1 GB.
MAX_TOML_BYTES = 32 * 2**20


def read_input_bytes(path: str | Path, what: str, max_bytes: int = MAX_INPUT_BYTES,
                     error: type[ModelError] = ModelError) -> bytes:
    """The bytes of the regular file ``path``, refusing anything that could block or not end.

    Parameters
    ----------
    path : str or Path
        Input file; a symbolic link is followed.
    what : str
        What the file holds, for messages ("model file", "PSD file" ...).
    max_bytes : int
        Refuse files larger than this (the message states the cap).
    error : ModelError subclass
        Class of the error raised (``InputError`` for time-domain inputs).

    Raises
    ------
    ModelError (or ``error``)
        With ``source`` = ``path``: no such file, a directory, a FIFO, device or
        socket, a file above ``max_bytes``, or an unreadable file.

    Notes
    -----
    The path is checked with ``stat`` before it is opened, and opened with
    ``O_NONBLOCK`` and checked again on the open descriptor, so a FIFO put in
    its place in between cannot block the read either.  At most
    ``max_bytes + 1`` bytes are read, so a file that grows meanwhile is refused too.

    Examples
    --------
    >>> try:
    ...     read_input_bytes("/dev/zero", "model file")
    ... except ModelError as exc:
    ...     print(exc)
    /dev/zero: is a character device, not a regular file; give the path of a model file (a \
device or pipe is not read: it could block or never end)
    """
    shown = str(path)
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise error("no such file; check the path", source=shown) from None
    except OSError as exc:
        raise error(f"cannot read the file ({exc.strerror or exc})", source=shown) from None
    _check_input_kind(info, shown, what, max_bytes, error)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(path, flags)
    except OSError as exc:
        raise error(f"cannot read the file ({exc.strerror or exc})", source=shown) from None
    try:
        _check_input_kind(os.fstat(fd), shown, what, max_bytes, error)
        chunks, total = [], 0
        while total <= max_bytes:
            chunk = os.read(fd, min(1 << 20, max_bytes + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
    except OSError as exc:
        raise error(f"cannot read the file ({exc.strerror or exc})", source=shown) from None
    finally:
        os.close(fd)
    if total > max_bytes:
        raise error(_too_large(total, what, max_bytes, grew=True), source=shown)
    return b"".join(chunks)


def read_input_text(path: str | Path, what: str, max_bytes: int = MAX_INPUT_BYTES,
                    error: type[ModelError] = ModelError, form: str = "text") -> str:
    """:func:`read_input_bytes` decoded as UTF-8, a leading byte-order mark dropped.

    ``form`` names the expected text in the message for a binary file
    ("TOML text", "CSV text" ...).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "psd.csv"
    >>> _ = path.write_bytes(b"\\xef\\xbb\\xbffrequency_hz,g2_per_hz\\n")
    >>> read_input_text(path, "PSD file")
    'frequency_hz,g2_per_hz\\n'
    """
    data = read_input_bytes(path, what, max_bytes, error)
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise error(f"not a UTF-8 text file (byte {exc.start}); a {what} is {form}",
                    source=str(path)) from None


def _check_input_kind(info: os.stat_result, shown: str, what: str, max_bytes: int,
                      error: type[ModelError]) -> None:
    mode = info.st_mode
    if stat.S_ISDIR(mode):
        raise error(f"is a directory; give the path of a {what}", source=shown)
    if not stat.S_ISREG(mode):
        raise error(f"is {_kind(mode)}, not a regular file; give the path of a {what} (a "
                    "device or pipe is not read: it could block or never end)", source=shown)
    if info.st_size > max_bytes:
        raise error(_too_large(info.st_size, what, max_bytes), source=shown)


def _too_large(size: int, what: str, max_bytes: int, grew: bool = False) -> str:
    now = "grew beyond" if grew else f"is {_mib(size)}, above"
    return (f"{now} the {_mib(max_bytes)} limit on a {what}; check the path (a {what} is "
            "normally far smaller)")


def _mib(size: int) -> str:
    return f"{size / 2**20:.3g} MiB"


def _kind(mode: int) -> str:
    return ("a FIFO (named pipe)" if stat.S_ISFIFO(mode) else
            "a socket" if stat.S_ISSOCK(mode) else
            "a character device" if stat.S_ISCHR(mode) else
            "a block device" if stat.S_ISBLK(mode) else "not a regular file")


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


def file_in_the_way(path: str | Path) -> Path | None:
    """The first existing ancestor of ``path`` that is not a directory, if any.

    A file named as a directory of an output path ("out.csv/x.png") makes ``mkdir``
    fail with "File exists"; the message names this file instead.
    """
    for parent in reversed(Path(os.path.abspath(path)).parents):
        if parent.exists() and not parent.is_dir():
            return parent
        if not parent.exists():
            return None
    return None


def _error(shown: str, exc: OSError, what: str) -> OutputError:
    reason = exc.strerror or type(exc).__name__
    directory = os.path.dirname(os.path.abspath(shown))
    blocker = (file_in_the_way(shown) if isinstance(exc, (FileExistsError, NotADirectoryError))
               else None)
    if blocker is not None:
        error = OutputError(f"{shown}: {what}: {blocker} is a file, not a directory; give an "
                            "output path whose parent is a directory")
        error.errno = exc.errno
        return error
    hint = ""
    if isinstance(exc, PermissionError):
        hint = f"; check that the directory {directory} is writable"
    elif isinstance(exc, (FileNotFoundError, NotADirectoryError)):
        hint = f"; check that the directory {directory} exists (or can be created)"
    error = OutputError(f"{shown}: {what} ({reason}){hint}")
    error.errno = exc.errno  # (not .filename: OSError.__str__ would then drop the message)
    return error
