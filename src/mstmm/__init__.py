"""mstmm: linear vibration of multibody trees by the transfer matrix method (MSTMM).

>>> import mstmm
>>> model = mstmm.load(mstmm.example_path())
>>> len(model.natural_frequencies(200)) > 0
True
"""

from importlib import resources
from pathlib import Path

from .api import METHODS, Model, load
from .errors import MstmmError, ModelError, SelectionError, SolverError
from .frequency import Frequency
from .results import FrequencyResponse

__all__ = ["METHODS", "Frequency", "FrequencyResponse", "Model", "ModelError", "MstmmError",
           "SelectionError", "SolverError", "example_path", "load"]

__version__ = "0.1.0"


def example_path(name: str = "lgsimu.toml") -> Path:
    """Path of a bundled example file (``lgsimu.toml`` by default)."""
    installed = Path(str(resources.files("mstmm"))) / "examples" / name
    if installed.exists():
        return installed
    # An editable install or a source checkout keeps the examples at the repository root.
    return Path(__file__).resolve().parents[2] / "examples" / name
