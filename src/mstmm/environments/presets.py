"""Public-domain random vibration profiles, with the Grms their documents publish."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ModelError
from .spectrum import RandomSpectrum

__all__ = ["PRESETS", "Preset", "spectrum_from"]


@dataclass(frozen=True)
class Preset:
    spectrum: RandomSpectrum
    published_grms: float
    reference: str


def _preset(name, points, grms, reference) -> Preset:
    f, p = zip(*points)
    return Preset(RandomSpectrum(np.array(f, float), np.array(p, float), name), grms, reference)


#: Test-standard random spectra by name (the ``--psd`` presets), each with its Grms.
PRESETS: dict[str, Preset] = {p.spectrum.name: p for p in (
    _preset("gevs-qualification", [(20, 0.026), (50, 0.16), (800, 0.16), (2000, 0.026)], 14.1,
            "NASA GSFC-STD-7000 (GEVS), generalized random vibration test levels, "
            "components of 22.7 kg or less, qualification"),
    _preset("gevs-acceptance", [(20, 0.013), (50, 0.08), (800, 0.08), (2000, 0.013)], 10.0,
            "NASA GSFC-STD-7000 (GEVS), components of 22.7 kg or less, acceptance"),
    _preset("gevs-workmanship", [(20, 0.01), (80, 0.04), (500, 0.04), (2000, 0.01)], 6.8,
            "NASA GSFC-STD-7000 (GEVS), component minimum workmanship"),
    _preset("navmat-p9492", [(20, 0.01), (80, 0.04), (350, 0.04), (2000, 0.007)], 6.0,
            "NAVMAT P-9492 (1979) random vibration screening spectrum: +3 dB/oct 20-80 Hz, "
            "0.04 g²/Hz 80-350 Hz, -3 dB/oct 350-2000 Hz (published as about 6 Grms)"),
    _preset("mil-std-810-514-general-minimum-integrity",
            [(20, 0.04), (1000, 0.04), (2000, 0.01)], 7.7,
            "MIL-STD-810 Method 514, Category 24 general minimum integrity exposure: "
            "0.04 g²/Hz 20-1000 Hz, -6 dB/oct 1000-2000 Hz"),
)}


def spectrum_from(name_or_path: str) -> RandomSpectrum:
    """A preset by name, or a PSD file (CSV or TOML) by path.

    Examples
    --------
    >>> round(spectrum_from("gevs-qualification").grms, 1)
    14.1
    """
    if name_or_path in PRESETS:
        return PRESETS[name_or_path].spectrum
    path = Path(name_or_path)
    try:
        exists = path.exists()
    except (OSError, ValueError):  # e.g. an embedded NUL byte or a name too long
        exists = False
    if not exists:
        raise ModelError(f"{name_or_path!r} is neither a PSD file nor a preset; presets: "
                         f"{', '.join(PRESETS)}")
    return RandomSpectrum.read(path)
