"""Natural-frequency metrics, found for a whole batch of designs at once."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...analyses.modal.modes import bisect_design_natural_frequencies
from ...errors import ModelError, SolverError
from .base import Metric, Variable

__all__ = ["NaturalFrequencies"]


@dataclass(frozen=True, kw_only=True)
class NaturalFrequencies(Metric):
    """The first ``first`` undamped natural frequencies, or those in ``band_hz``.

    ``first`` is at most the model's 6N degrees of freedom, ``max_modes`` (the
    frequencies kept from a band) at most 6N or 12.  A band reaching above every
    mode counts all 6N modes: its top is taken down to where the Sturm count
    reaches 6N, so that no frequency is evaluated where ω² overflows.
    """

    kind = "natural_frequencies"
    first: int | None = None
    band_hz: tuple[float, float] | None = None
    max_modes: int = 12

    def check(self, spec) -> None:
        first, band = self.first, self.band_hz
        if (first is None) == (band is None):
            raise ModelError("give either first = N or band_hz = [LOW, HIGH]", "first")
        if first is not None and not (isinstance(first, int) and not isinstance(first, bool)
                                      and first > 0):
            raise ModelError(f"first must be a positive integer, got {first!r}", "first")
        if band is not None and not (isinstance(band, (list, tuple)) and len(band) == 2
                                     and all(isinstance(b, (int, float)) for b in band)
                                     and 0 <= band[0] < band[1] < np.inf):
            raise ModelError(f"band_hz must be [LOW, HIGH] with 0 <= LOW < HIGH, got {band!r}",
                             "band_hz")
        if not (isinstance(self.max_modes, int) and self.max_modes > 0):
            raise ModelError(f"max_modes must be a positive integer, got {self.max_modes!r}",
                             "max_modes")
        dof = 6 * len(spec.bodies)
        if first is not None and first > dof:
            raise ModelError(f"first = {first:.6g} asks for more modes than the model has "
                             f"({len(spec.bodies)} bodies, {dof} degrees of freedom); give at "
                             f"most {dof}", "first")
        if self.max_modes > max(dof, 12):
            raise ModelError(f"max_modes = {self.max_modes:.6g} is more than the model's "
                             f"{dof} modes; give at most {max(dof, 12)}", "max_modes")

    @property
    def _size(self) -> int:
        return self.first or self.max_modes

    def variables(self) -> list[Variable]:
        mode = self._prefixed("mode")
        out = [Variable(self._prefixed("natural_frequency_hz"), (mode,),
                        {mode: list(range(1, self._size + 1))}, "Hz",
                        "undamped natural frequency, base fixed")]
        if self.band_hz is not None:
            out.append(Variable(self._prefixed("modes_in_band"), units="1",
                                description=f"number of modes in {list(self.band_hz)} Hz"))
        return out

    def evaluate_batch(self, batch, models) -> dict[str, np.ndarray]:
        n = len(models)
        first, band = self.first, self.band_hz
        owners = np.arange(n)
        # Widen until every design has `first` modes (or all of them) below the limit.
        wanted = first or 6 * len(models[0].spec.bodies)
        top = np.full(n, 2 * np.pi * 100.0)
        for _ in range(40):
            short = batch.mode_count(top, owners) < wanted
            if band is not None:
                short &= top < 2 * np.pi * band[1]
            if not short.any():
                break
            top[short] *= 4
        else:
            raise SolverError(f"the Sturm count found fewer than {wanted} modes below "
                              f"{top.max() / (2 * np.pi):.3g} Hz; please report this model")
        if band is not None:
            top = np.minimum(top, 2 * np.pi * band[1])
        roots, owner = bisect_design_natural_frequencies(
            batch.mode_count, top, determinant=batch.determinant, first=first)
        hz = roots / (2 * np.pi)
        inside = hz >= (0.0 if band is None else band[0])
        hz, owner = hz[inside], owner[inside]
        out = np.full((n, self._size), np.nan)
        counts = np.bincount(owner, minlength=n)
        rank = np.arange(len(owner)) - np.r_[0, np.cumsum(counts)[:-1]][owner]
        fits = rank < self._size
        out[owner[fits], rank[fits]] = hz[fits]
        result = {self._prefixed("natural_frequency_hz"): out}
        if band is not None:
            result[self._prefixed("modes_in_band")] = counts.astype(float)
        return result
