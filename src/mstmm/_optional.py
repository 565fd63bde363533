"""Optional dependencies: which extra brings each one, and one clear error when it is missing.

The core install (``pip install mstmm``) runs the model checks and every analysis
with text, JSON and CSV output.  Figures and the report need the ``plots`` extra,
design studies (and ``to_xarray``) the ``studies`` extra; ``all`` brings both.  A
feature that needs a missing extra raises :class:`MissingExtraError` naming the
extra and the pip command, so that the CLI prints one line instead of a traceback.

>>> require("plots", "studies", feature="the report")  # installed here: no error
>>> optional_import("numpy", "plots", feature="a figure").__name__
'numpy'
"""

from __future__ import annotations

import importlib
import importlib.util
from types import ModuleType

from .errors import MissingExtraError

__all__ = ["EXTRAS", "MissingExtraError", "missing_modules", "optional_import", "require"]

#: Extra -> the top-level modules it installs that mstmm imports (pyproject.toml's
#: [project.optional-dependencies]; h5py comes with h5netcdf and is never imported).
EXTRAS: dict[str, tuple[str, ...]] = {
    "studies": ("dask", "distributed", "xarray", "h5netcdf", "SALib"),
    "plots": ("matplotlib", "plotly"),
}


def missing_modules(extra: str) -> list[str]:
    """The modules of ``extra`` that cannot be imported here (found, not imported: cheap)."""
    return [name for name in EXTRAS[extra] if importlib.util.find_spec(name) is None]


def _message(feature: str, extras: tuple[str, ...], missing: list[str]) -> str:
    noun = "extra" if len(extras) == 1 else "extras"
    return (f"{feature} needs the {' and '.join(extras)} {noun}: pip install "
            f"'mstmm[{','.join(extras)}]' ({', '.join(missing)} not installed)")


def require(*extras: str, feature: str) -> None:
    """Raise :class:`MissingExtraError` unless every module of ``extras`` is installed.

    Parameters
    ----------
    *extras : str
        Names in :data:`EXTRAS`.
    feature : str
        What needs them, as the user asked for it (``"mstmm sweep"``, ``"--plot"``).
    """
    missing = [name for extra in extras for name in missing_modules(extra)]
    if missing:
        raise MissingExtraError(_message(feature, extras, missing))


def optional_import(module: str, extra: str, feature: str) -> ModuleType:
    """``import module``, or :class:`MissingExtraError` naming ``extra`` if it is missing.

    Only a missing module is the user's to fix; any other import failure keeps
    its traceback.
    """
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as exc:
        raise MissingExtraError(_message(feature, (extra,), [exc.name or module])) from None
