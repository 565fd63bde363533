"""mstmm: linear vibration of multibody trees by the transfer matrix method (MSTMM).

>>> import mstmm
>>> model = mstmm.load(mstmm.example_path())
>>> len(model.natural_frequencies(200)) > 0
True
"""

from importlib import resources
from pathlib import Path

from .analyses.attitude import attitude_error_random, attitude_error_sine
from .analyses.random import random_response
from .analyses.sine import sine_response
from .api import METHODS, Model, load
from .environments import PRESETS, RandomSpectrum, SineInput
from .errors import MstmmError, ModelError, SelectionError, SolverError
from .frequency import Frequency
from .results import FrequencyResponse

__all__ = ["METHODS", "PRESETS", "Frequency", "FrequencyResponse", "Model", "ModelError",
           "MstmmError", "RandomSpectrum", "SelectionError", "SineInput", "SolverError",
           "attitude_error_random", "attitude_error_sine", "example_path", "load",
           "random_response", "sine_response"]

__version__ = "0.1.0"


def example_path(name: str = "lgsimu.toml") -> Path:
    """Path of a bundled example file (``lgsimu.toml`` by default)."""
    installed = Path(str(resources.files("mstmm"))) / "examples" / name
    if installed.exists():
        return installed
    # An editable install or a source checkout keeps the examples at the repository root.
    return Path(__file__).resolve().parents[2] / "examples" / name
