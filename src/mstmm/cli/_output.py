"""What every command shares: one-line errors, strict JSON, outputs checked before work
and written atomically, user text printed literally (never as rich markup) and with its
control characters escaped (a title holding ESC or U+202E cannot drive the terminal)."""

from __future__ import annotations

import contextlib
import io
import json
import os
import sys
from pathlib import Path
from typing import Iterator, Optional, Sequence

import typer
from rich.console import Console
from rich.segment import Segment
from rich.text import Text

from .._optional import require
from ..errors import MstmmError, SelectionError
from ..results._base import finite_or_none

__all__ = ["FIGURE_FORMATS", "check_outputs", "console", "emit_json", "errors", "needs_plots",
           "print_error", "printable", "usage_error_line", "save_figure", "say", "user_errors", "warn_coarse_grid",
           "write_outputs", "wrote", "xyz_text"]


def printable(text: str) -> str:
    """``text`` with every control or format character written as an escape (``\\x1b``,
    ``\\u202e``); line breaks stay.  User text (titles, names, paths) goes through it, so
    it can neither move the cursor, retitle the window nor reverse the line.

    >>> printable("a\\x1b[2Jb \\u202ec\\n")
    'a\\\\x1b[2Jb \\\\u202ec\\n'
    """
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() or c == "\n" else _escape(c) for c in text)


def _escape(c: str) -> str:
    code = ord(c)
    return f"\\x{code:02x}" if code < 0x100 else (f"\\u{code:04x}" if code < 0x10000
                                                  else f"\\U{code:08x}")


class _Console(Console):
    """A rich Console that escapes control characters in the text it is given.

    The escape is applied to each text segment before rich adds its own style codes,
    so colours still work while a user's ESC, BEL or U+202E is printed as ``\\x1b`` ...
    Control segments (rich's own cursor moves, e.g. progress bars) pass unchanged.
    """

    def _render_buffer(self, buffer):  # (rich's one place that turns segments into text)
        return super()._render_buffer(
            segment if segment.control or segment.text.isprintable()
            else Segment(printable(segment.text), segment.style, segment.control)
            for segment in buffer)


# markup=False: model titles, body names and messages are printed as written.  Piped output
# (a file, a CI log) gets wide lines rather than rich's 80-column default, which would cut the
# names in tables ("joints.p…"); a terminal keeps its own width.
console = _Console(highlight=False, markup=False,
                   width=None if sys.stdout.isatty() else 240)
errors = _Console(stderr=True, highlight=False, markup=False)

#: Figure formats matplotlib's Agg canvas writes.
FIGURE_FORMATS = ("png", "svg", "pdf", "eps", "ps", "jpg", "jpeg", "tif", "tiff", "webp")


def note_after(text: str) -> None:
    """A note for stderr once the command has succeeded (a refusal stays one line)."""
    _PENDING_NOTES.append(text)


_PENDING_NOTES: list[str] = []


@contextlib.contextmanager
def user_errors() -> Iterator[None]:
    """Turn every error a user can cause into one clear line and exit status 1.

    Errors mstmm raises on purpose, file-system errors and input that nests
    too deeply or does not fit in memory are the user's; anything else is a
    bug and keeps its traceback.  Notes left by :func:`note_after` are printed
    when the block succeeds.
    """
    try:
        yield
        for text in _PENDING_NOTES:
            errors.print(f"note: {text}", soft_wrap=True)
    except MstmmError as exc:
        print_error(str(exc))
    except UnicodeDecodeError as exc:
        print_error(f"cannot read the file: it is not UTF-8 text ({exc.reason} at byte "
                    f"{exc.start}); give a text file")
    except OSError as exc:
        name = exc.filename or ""
        print_error(f"{name}: {exc.strerror or exc}" if name else str(exc))
    except RecursionError:
        print_error("the input is nested too deeply to read; flatten it")
    except MemoryError:
        print_error("the request does not fit in memory; ask for fewer frequencies, samples "
                    "or modes")
    finally:
        _PENDING_NOTES.clear()


def print_error(message: str) -> None:
    errors.print(Text("error: ", style="bold red") + Text(printable(message)), soft_wrap=True)
    raise typer.Exit(1)


def usage_error_line(exc: Exception) -> str:
    """One line for a usage error click found: the command, what is wrong, where to look.

    >>> usage_error_line(typer.BadParameter("not a number"))
    "error: mstmm: invalid value: not a number; see 'mstmm --help'"
    """
    context = getattr(exc, "ctx", None)
    command = context.command_path if context is not None else "mstmm"
    message = " ".join(exc.format_message().split())  # type: ignore[attr-defined]      # click wraps some messages
    message = message[:1].lower() + message[1:].rstrip(".")
    return printable(f"error: {command}: {message}; see '{command} --help'")


def say(text: str, style: str | None = None) -> None:
    """Print one line of user-facing text literally (control characters escaped)."""
    console.print(Text(printable(text), style=style or ""), soft_wrap=True)


def emit_json(data: dict) -> None:
    """One strict JSON object on stdout (non-finite numbers become null)."""
    sys.stdout.write(json.dumps(finite_or_none(data), allow_nan=False) + "\n")


def check_outputs(inputs: Sequence = (), free_format: Sequence[str] = (),
                  **paths: Optional[Path]) -> None:
    """Refuse, before any work, outputs that cannot be written as asked.

    ``paths`` maps option names (``csv``, ``plot`` ...) to paths or None.  A
    figure needs a known extension (unless its option is in ``free_format``, checked
    by the caller); two options may not name the same file,
    nor a directory, nor a path below a file; and no output may be one of the
    ``inputs`` (the model, PSD, record ... files the command reads), also through
    a symbolic or hard link.  (Missing parent directories are created when writing.)
    """
    needs_plots(**{option: path for option, path in paths.items()
                   if option in ("plot", "html") or option.endswith("_plot")})
    from ..io import file_in_the_way
    read = [(Path(p), _identity(p)) for p in inputs if p is not None and _identity(p)]
    seen: dict[Path, str] = {}
    for option, path in paths.items():
        if path is None:
            continue
        flag = "--" + option.replace("_", "-")
        if (option == "plot" or option.endswith("_plot")) and option not in free_format:
            suffix = path.suffix.lower().lstrip(".")
            if suffix not in FIGURE_FORMATS:
                raise SelectionError(f"{flag} {path}: unknown figure format "
                                     f"{path.suffix or '(none)'!r}; use one of "
                                     f"{', '.join('.' + f for f in FIGURE_FORMATS)}")
        resolved = path.resolve()
        if resolved in seen:
            raise SelectionError(f"{flag} and --{seen[resolved]} both write {path}; give "
                                 "different files")
        seen[resolved] = option.replace("_", "-")
        if resolved.is_dir():
            raise SelectionError(f"{flag} {path} is a directory; give a file name")
        blocker = file_in_the_way(path)
        if blocker is not None:
            raise SelectionError(f"{flag} {path}: {blocker} is a file, not a directory; give "
                                 "an output path whose parent is a directory")
        target = _identity(path)
        for source, identity in read:
            if target is not None and target == identity:
                same = os.path.abspath(path) == os.path.abspath(source)
                raise SelectionError(f"{flag} {path} is {'' if same else 'a link to '}the "
                                     f"input {source} of this command; writing it would "
                                     "replace the input: give another file name for the "
                                     "output")


def _identity(path) -> tuple[int, int] | None:
    """(device, inode) of an existing file, links followed; None if it does not exist."""
    try:
        info = os.stat(path)
    except (OSError, ValueError):
        return None
    return info.st_dev, info.st_ino


def needs_plots(**options: object) -> None:
    """Before any work: a figure option given without the plots extra is one clear error."""
    for option, value in options.items():
        if value is not None:
            require("plots", feature="--" + option.replace("_", "-"))


def save_figure(fig, path: Path) -> None:
    """Write a matplotlib Figure atomically (no pyplot state is touched)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from ..io import atomic_write_bytes
    FigureCanvasAgg(fig)
    buffer = io.BytesIO()
    fig.savefig(buffer, format=path.suffix.lower().lstrip("."), dpi=120, bbox_inches="tight")
    atomic_write_bytes(path, buffer.getvalue())


def write_outputs(result, csv: Optional[Path], plot: Optional[Path], **plot_options) -> None:
    if csv:
        result.to_csv(csv)
    if plot:
        save_figure(result.plot(**plot_options), plot)


def wrote(paths: Sequence[Optional[Path]]) -> None:
    for path in paths:
        if path:
            say(f"wrote {path}")


def warn_coarse_grid(name: str, peaks) -> None:
    """Say where the user's grid is coarser than a resonance it crosses."""
    for p in peaks:
        if p.grid_too_coarse:
            say(f"warning: {name}: the grid step {p.grid_spacing_hz:.4g} Hz at "
                f"{p.frequency_hz:.6g} Hz is wider than that resonance's half-power bandwidth "
                f"{p.half_power_bandwidth_hz:.3g} Hz; the curve between grid points is not "
                "resolved (the peak below is refined)", style="yellow")


def xyz_text(values) -> str:
    """A vector with 6 significant digits each: small components must not print as "-0."."""
    import numpy as np
    return "[" + ", ".join(f"{v:.6g}" for v in np.asarray(values, float)) + "]"
