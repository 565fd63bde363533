"""What every command shares: one-line errors, strict JSON, outputs checked before work
and written atomically, user text printed literally (never as rich markup)."""

from __future__ import annotations

import contextlib
import io
import json
import sys
from pathlib import Path
from typing import Iterator, Optional, Sequence

import typer
from rich.console import Console
from rich.text import Text

from .._optional import require
from ..errors import MstmmError, SelectionError
from ..results._base import finite_or_none

__all__ = ["FIGURE_FORMATS", "check_outputs", "console", "emit_json", "errors", "needs_plots",
           "print_error", "save_figure", "say", "user_errors", "warn_coarse_grid", "write_outputs",
           "wrote", "xyz_text"]

# markup=False: model titles, body names and messages are printed as written.  Piped output
# (a file, a CI log) gets wide lines rather than rich's 80-column default, which would cut the
# names in tables ("joints.p…"); a terminal keeps its own width.
console = Console(highlight=False, markup=False,
                  width=None if sys.stdout.isatty() else 240)
errors = Console(stderr=True, highlight=False, markup=False)

#: Figure formats matplotlib's Agg canvas writes.
FIGURE_FORMATS = ("png", "svg", "pdf", "eps", "ps", "jpg", "jpeg", "tif", "tiff", "webp")


@contextlib.contextmanager
def user_errors() -> Iterator[None]:
    """Turn every error a user can cause into one clear line and exit status 1.

    Errors mstmm raises on purpose, file-system errors and input that nests
    too deeply or does not fit in memory are the user's; anything else is a
    bug and keeps its traceback.
    """
    try:
        yield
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


def print_error(message: str) -> None:
    errors.print(Text("error: ", style="bold red") + Text(message), soft_wrap=True)
    raise typer.Exit(1)


def say(text: str, style: str | None = None) -> None:
    """Print one line of user-facing text literally."""
    console.print(Text(text, style=style or ""), soft_wrap=True)


def emit_json(data: dict) -> None:
    """One strict JSON object on stdout (non-finite numbers become null)."""
    sys.stdout.write(json.dumps(finite_or_none(data), allow_nan=False) + "\n")


def check_outputs(**paths: Optional[Path]) -> None:
    """Refuse, before any work, outputs that cannot be written as asked.

    ``paths`` maps option names (``csv``, ``plot`` ...) to paths or None.  A
    figure needs a known extension; two options may not name the same file,
    nor a directory.  (Missing parent directories are created when writing.)
    """
    needs_plots(**{option: path for option, path in paths.items()
                   if option in ("plot", "html") or option.endswith("_plot")})
    seen: dict[Path, str] = {}
    for option, path in paths.items():
        if path is None:
            continue
        flag = "--" + option.replace("_", "-")
        if option == "plot" or option.endswith("_plot"):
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
