"""Vibration and shock environments: random PSD specifications, sine inputs, classical
shock pulses, sustained acceleration, measured records and shock response spectra."""

from .presets import PRESETS, Preset, spectrum_from
from .pulses import (PULSES, HalfSine, Haversine, InitialPeakSawtooth, Pulse, Square,
                     SustainedAcceleration, TerminalPeakSawtooth, Trapezoid, pulse_from_name)
from .records import Record, RecordChannel, read_record
from .sine import SineInput, parse_amplitude
from .spectrum import RandomSpectrum
from .srs import RequiredSRS, SRSCheck, octave_frequencies, shock_response_spectrum

__all__ = ["PRESETS", "PULSES", "HalfSine", "Haversine", "InitialPeakSawtooth", "Preset",
           "Pulse", "RandomSpectrum", "Record", "RecordChannel", "RequiredSRS", "SRSCheck",
           "SineInput", "Square", "SustainedAcceleration", "TerminalPeakSawtooth", "Trapezoid",
           "octave_frequencies", "parse_amplitude", "pulse_from_name", "read_record",
           "shock_response_spectrum", "spectrum_from"]
