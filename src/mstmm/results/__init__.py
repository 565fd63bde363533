"""Result objects: small frozen dataclasses that carry their axis (frequency or time),
their labels and units, with thin ``plot()``, ``to_csv()``, ``to_json()`` and
``to_xarray()``.  One module per result kind; a result never imports analyses.
"""

from .attitude import AttitudeRandomResult, AttitudeSineResult
from .attitude_time import AttitudeTimeResult
from .frf import FrequencyResponse
from .modes import ModeShapes
from .random import IndexVerdict, RandomResponse
from .sine import SineResponse
from .srs import ShockSpectrum
from .transient import MountTable, OverloadResult, TransientResponse

__all__ = ["AttitudeRandomResult", "AttitudeSineResult", "AttitudeTimeResult",
           "FrequencyResponse", "IndexVerdict", "ModeShapes", "MountTable", "OverloadResult",
           "RandomResponse", "ShockSpectrum", "SineResponse", "TransientResponse"]
