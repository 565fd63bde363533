"""Correlation between two random base inputs, as a file of coherence and phase.

Two base DOFs driven by random inputs are uncorrelated unless a cross-spectrum
is given.  Here it is written as the *coherence amplitude* γ(f) = |G_ab| /
√(G_aa G_bb) (0 ≤ γ ≤ 1, the square root of the ordinary coherence) and the
phase φ(f) of b relative to a, so that

    G_ab(f) = γ(f) e^{iφ(f)} √(G_aa(f) G_bb(f))

is a valid (positive semi-definite) cross-spectral matrix by construction,
whatever the two auto-spectra are.  γ and φ are interpolated linearly in
ln f between the file's rows and held constant outside them.

The file is a CSV with the header ``frequency_hz,coherence,phase_deg``.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from ..errors import ModelError
from ..io import read_input_text
from .spectrum import RandomSpectrum

__all__ = ["Coherence", "cross_spectrum"]

_HEADER = ["frequency_hz", "coherence", "phase_deg"]


@dataclass(frozen=True)
class Coherence:
    """Coherence amplitude and phase (deg) of input b relative to input a, against f."""

    frequency_hz: np.ndarray
    coherence: np.ndarray
    phase_deg: np.ndarray
    source: str = ""

    @classmethod
    def read(cls, path: str | Path) -> "Coherence":
        """Read ``frequency_hz,coherence,phase_deg`` rows; errors name the file and row."""
        path = Path(path)
        # A regular file of bounded size, never a FIFO or device; a byte-order mark is dropped.
        text = read_input_text(path, "cross-PSD file", form=f"CSV text with the header "
                               f"{','.join(_HEADER)}")
        rows = list(csv.reader(io.StringIO(text)))
        rows = [r for r in rows if r and not r[0].lstrip().startswith("#")]
        if not rows or [c.strip() for c in rows[0]] != _HEADER:
            raise ModelError(f"the first row must be the header {','.join(_HEADER)}", "row 1",
                             str(path))
        values = []
        for i, row in enumerate(rows[1:], 2):
            try:
                if len(row) != 3:
                    raise ValueError
                values.append([float(v) for v in row])
            except ValueError:
                raise ModelError(f"expected three numbers, got {row!r}", f"row {i}",
                                 str(path)) from None
        data = np.array(values, dtype=float).reshape(-1, 3)
        if len(data) < 1 or not np.all(np.isfinite(data)):
            raise ModelError("give at least one row of finite numbers", "rows", str(path))
        f, gamma, phase = data.T
        if np.any(f <= 0) or np.any(np.diff(f) <= 0):
            raise ModelError("frequencies must be > 0 Hz and strictly increasing",
                             "frequency_hz", str(path))
        bad = np.flatnonzero((gamma < 0) | (gamma > 1))
        if bad.size:
            raise ModelError(f"coherence {gamma[bad[0]]:g} is outside [0, 1] (a cross-spectrum "
                             "cannot exceed √(G_aa G_bb))", f"row {bad[0] + 2}", str(path))
        return cls(f, gamma, phase, str(path))

    def __call__(self, freq_hz) -> np.ndarray:
        """γ e^{iφ} at ``freq_hz``."""
        x = np.log(np.asarray(freq_hz, dtype=float).clip(min=1e-300))
        knots = np.log(self.frequency_hz)
        gamma = np.interp(x, knots, self.coherence)
        phase = np.radians(np.interp(x, knots, self.phase_deg))
        return gamma * np.exp(1j * phase)


def cross_spectrum(a: RandomSpectrum, b: RandomSpectrum, coherence: Coherence
                   ) -> Callable[[np.ndarray], np.ndarray]:
    """G_ab(f) = γ e^{iφ} √(G_aa G_bb), in the inputs' PSD units.

    >>> import numpy as np
    >>> s = RandomSpectrum(np.array([10.0, 100.0]), np.array([0.01, 0.01]))
    >>> full = Coherence(np.array([1.0]), np.array([1.0]), np.array([0.0]))
    >>> g = complex(cross_spectrum(s, s, full)(np.array([50.0]))[0])
    >>> round(g.real, 12), g.imag
    (0.01, 0.0)
    """
    return lambda f: coherence(f) * np.sqrt(a(f) * b(f))
