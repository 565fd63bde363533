"""mstmm: linear vibration of multibody trees by the transfer matrix method (MSTMM).

>>> import mstmm
>>> model = mstmm.load(mstmm.example_path())
>>> len(model.natural_frequencies(200)) > 0
True

Every name in ``__all__`` is importable from here; heavy parts (the compiled
kernels, dask, matplotlib, plotly) load only when first used.
"""

from __future__ import annotations

from importlib import metadata, resources
from pathlib import Path

from ._lazy import lazy_exports

#: Public name -> module that defines it.
_EXPORTS = {
    "METHODS": "api", "Model": "api", "load": "api",
    "Frequency": "frequency", "Time": "time_axis",
    "MstmmError": "errors", "ModelError": "errors", "SelectionError": "errors",
    "SolverError": "errors", "OutputError": "errors",
    "PRESETS": "environments", "RandomSpectrum": "environments", "SineInput": "environments",
    "FrequencyResponse": "results", "SineResponse": "results", "RandomResponse": "results",
    "IndexVerdict": "results", "AttitudeSineResult": "results",
    "AttitudeRandomResult": "results", "ModeShapes": "results", "RmsResult": "results",
    "TransientResponse": "results", "OverloadResult": "results", "ShockSpectrum": "results",
    "ModalTables": "results",
    **{name: "api.functions" for name in (
        "attitude_error_random", "attitude_error_sine", "frequency_response", "frf",
        "isolator_stiffness", "modal_damping", "modal_tables", "mode_count", "mode_shapes", "natural_frequencies", "random_response",
        "random_rms", "sine_response", "static_overload", "transient_response")},
}

__all__ = sorted([*_EXPORTS, "example_path", "__version__"])


def _version() -> str:
    # importlib.metadata scans the installed distributions: 70 ms, so only when asked.
    try:
        return metadata.version("mstmm")
    except metadata.PackageNotFoundError:  # a source tree that was never installed
        return "0+unknown"


_exported, __dir__ = lazy_exports(__name__, _EXPORTS, globals(),
                                 extra=("example_path", "__version__"))


def __getattr__(name: str):
    if name == "__version__":
        globals()[name] = value = _version()
        return value
    return _exported(name)


def example_path(name: str = "lgsimu.toml") -> Path:
    """Path of a bundled example file (``lgsimu.toml`` by default)."""
    installed = Path(str(resources.files("mstmm"))) / "examples" / name
    if installed.exists():
        return installed
    # An editable install or a source checkout keeps the examples at the repository root.
    return Path(__file__).resolve().parents[2] / "examples" / name
