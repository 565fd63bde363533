"""Vibration and shock environments: random PSD specifications, sine inputs, classical
shock pulses, sustained acceleration, measured records and shock response spectra.

Names load their submodule on first use, so that the CLI's help and `import mstmm`
stay light (tests/test_architecture.py).
"""

from __future__ import annotations

from .._lazy import lazy_exports

#: Public name -> submodule that defines it.
_EXPORTS = {
    "HalfSine": "pulses", "Haversine": "pulses", "InitialPeakSawtooth": "pulses",
    "PRESETS": "presets", "PULSES": "pulses", "Preset": "presets", "Pulse": "pulses",
    "RandomSpectrum": "spectrum", "Record": "records", "RecordChannel": "records",
    "RequiredSRS": "srs_required", "SRSCheck": "srs_required", "SineInput": "sine",
    "Square": "pulses", "SustainedAcceleration": "pulses", "TerminalPeakSawtooth": "pulses",
    "Trapezoid": "pulses", "octave_frequencies": "srs", "parse_amplitude": "sine",
    "pulse_from_name": "pulses", "read_record": "records", "shock_response_spectrum": "srs",
    "shock_response_spectrum_of": "srs", "spectrum_from": "presets",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())
