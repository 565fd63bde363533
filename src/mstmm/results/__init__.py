"""Result objects: small frozen dataclasses that carry their axis (frequency or time),
their labels and units, with thin ``plot()``, ``to_csv()``, ``to_json()`` and
``to_xarray()``.  One module per result kind; a result never imports analyses.

Names load their submodule on first use, so that the CLI's help and `import mstmm`
stay light (tests/test_architecture.py).
"""

from __future__ import annotations

from .._lazy import lazy_exports

#: Public name -> submodule that defines it.
_EXPORTS = {
    "AttitudeRandomResult": "attitude", "AttitudeSineResult": "attitude",
    "AttitudeTimeResult": "attitude_time", "ContactTable": "contact",
    "FrequencyResponse": "frf",
    "IndexVerdict": "random", "ModeShapes": "modes", "MountTable": "transient",
    "OverloadResult": "transient", "RandomResponse": "random", "ShockSpectrum": "srs",
    "SineResponse": "sine", "TransientResponse": "transient", "ModalTables": "modal",
    "RmsResult": "rms",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())
