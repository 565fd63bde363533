"""The metric contract: typed settings, the grids a metric needs, its variables."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, ClassVar, Mapping, Sequence

import numpy as np

from ...errors import ModelError
from ...frequency import Frequency

__all__ = ["MAX_METRIC_POINTS", "REQUIRED", "Metric", "Variable", "check_points"]

#: Marks a setting the study file must give.
REQUIRED: Any = dataclasses.MISSING
#: Most frequency points of a metric: a batch of points is solved on them together.
MAX_METRIC_POINTS = 100_000


def check_points(value: Any, least: int) -> int:
    """``points`` of a metric: an integer from ``least`` to :data:`MAX_METRIC_POINTS`."""
    if not (isinstance(value, int) and not isinstance(value, bool)
            and least <= value <= MAX_METRIC_POINTS):
        shown = f"{value:.6g}" if isinstance(value, (int, float)) else repr(value)[:40]
        raise ModelError(f"points must be an integer from {least} to {MAX_METRIC_POINTS:,} "
                         f"(the points of a batch are solved together), got {shown}", "points")
    return value


@dataclass(frozen=True)
class Variable:
    """One result variable: extra dimensions beyond ``point``, their coordinates, units."""

    name: str
    dims: tuple[str, ...] = ()
    coords: Mapping[str, Sequence] = field(default_factory=dict)
    units: str = ""
    description: str = ""

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(self.coords[d]) for d in self.dims)


@dataclass(frozen=True, kw_only=True)
class Metric:
    """Base class: one metric kind, its settings as typed dataclass fields.

    Subclasses set ``kind`` and declare their settings as fields whose
    defaults are the defaults of the analysis they call, so that a study
    point and the direct analysis with the same settings agree exactly.
    """

    kind: ClassVar[str]
    name: str = ""

    @classmethod
    def options(cls) -> dict[str, Any]:
        """Setting -> default (``REQUIRED`` when the study must give it)."""
        out = {}
        for f in dataclasses.fields(cls):
            default = f.default if f.default is not dataclasses.MISSING else (
                f.default_factory() if f.default_factory is not dataclasses.MISSING
                else REQUIRED)
            out[f.name] = default
        return out

    @property
    def settings(self) -> dict[str, Any]:
        """The settings as written in a study file (for fingerprints)."""
        return {f.name: _plain(getattr(self, f.name)) for f in dataclasses.fields(self)}

    def grids(self) -> list[tuple[Frequency, int, list[str]]]:
        """Frequency responses it needs: (frequencies, base DOF, bodies)."""
        return []

    def variables(self) -> list[Variable]:
        raise NotImplementedError

    def check(self, spec) -> None:
        """Raise a clear error now if the metric cannot be evaluated on the model ``spec``."""

    def evaluate(self, model) -> dict[str, np.ndarray]:
        """Values at one design point; ``model`` answers ``frf`` (a `SolverFrf`)."""
        raise NotImplementedError

    def evaluate_batch(self, batch, models) -> dict[str, np.ndarray] | None:
        """Values for every point at once, or None to use :meth:`evaluate` per point."""
        return None

    def _prefixed(self, name: str) -> str:
        return f"{self.name}_{name}" if self.name else name


def _plain(value):
    if hasattr(value, "frequency_hz") and hasattr(value, "level"):  # a RandomSpectrum
        return {"frequency_hz": list(map(float, value.frequency_hz)),
                "level": list(map(float, value.level))}
    if isinstance(value, tuple):
        return list(value)
    return value
