"""Vibration environments: random PSD specifications and sine inputs."""

from .presets import PRESETS, Preset, spectrum_from
from .sine import SineInput, parse_amplitude
from .spectrum import RandomSpectrum

__all__ = ["PRESETS", "Preset", "RandomSpectrum", "SineInput", "parse_amplitude",
           "spectrum_from"]
