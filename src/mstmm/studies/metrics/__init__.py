"""Study metrics: what is computed at every design point.

Each metric is a frozen dataclass of its settings; it says which frequency
responses it needs (:meth:`Metric.grids`), so that a batch of design points
is solved once, with a leading design axis, for all of them; it then reads
its numbers with the same analysis functions the single-model API uses,
with the same defaults, so a study point and a direct analysis of the same
model agree exactly.  Natural frequencies are found for the whole batch at
once (:func:`~mstmm.analyses.modal.modes.bisect_design_natural_frequencies`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

from ...errors import ModelError, MstmmError
from .base import REQUIRED, Metric, Variable
from .modal import NaturalFrequencies
from .random import AttitudeRandom, RandomRms, ReductionIndex, SineAttitude
from .response import PeakTransmissibility, SineAmplitude

__all__ = ["METRICS", "AttitudeRandom", "Metric", "NaturalFrequencies", "PeakTransmissibility",
           "RandomRms", "ReductionIndex", "SineAmplitude", "SineAttitude", "Variable",
           "parse_metric"]

#: Metric kinds by name.
METRICS: dict[str, type[Metric]] = {cls.kind: cls for cls in (
    NaturalFrequencies, PeakTransmissibility, SineAmplitude, RandomRms, ReductionIndex,
    AttitudeRandom, SineAttitude)}

_SEQUENCES = ("band_hz", "frequencies_hz")


def parse_metric(data: Mapping[str, Any], where: str, model, base_dir=None) -> Metric:
    """A metric from its study-file table, checked against ``model`` now (not per point).

    Raises
    ------
    ModelError
        Naming ``where`` (e.g. ``metrics[2].psd``) for unknown kinds or keys,
        missing keys, values of the wrong type and settings the model cannot
        satisfy.
    """
    if not isinstance(data, Mapping) or "kind" not in data:
        raise ModelError(f"each metric is a table with kind = one of {', '.join(METRICS)}",
                         where)
    kind = data["kind"]
    if kind not in METRICS:
        raise ModelError(f"unknown metric kind {kind!r}; use one of {', '.join(METRICS)}",
                         f"{where}.kind")
    cls = METRICS[kind]
    options = cls.options()
    extra = set(data) - set(options) - {"kind"}
    if extra:
        raise ModelError(f"unknown key {sorted(extra)[0]!r} for a {kind} metric; allowed: "
                         f"{', '.join(options)}", f"{where}.{sorted(extra)[0]}")
    settings = {}
    for key, default in options.items():
        if key not in data:
            if default is REQUIRED:
                raise ModelError(f"missing key {key!r}; a {kind} metric needs it", where)
            continue
        value = data[key]
        if key in _SEQUENCES:
            if not isinstance(value, (list, tuple)) or not all(
                    isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
                raise ModelError(f"{key} must be a list of numbers, got {value!r}",
                                 f"{where}.{key}")
            value = tuple(float(v) for v in value)
        settings[key] = value
    for key in ("response", "body", "excite", "name", "algorithm", "quantity"):
        if key in settings and not isinstance(settings[key], str):
            raise ModelError(f"{key} must be a string, got {settings[key]!r}", f"{where}.{key}")
    if isinstance(settings.get("psd"), str) and base_dir is not None:
        path = Path(base_dir) / settings["psd"]
        if path.exists():
            settings["psd"] = str(path)
    metric = cls(**settings)
    try:
        metric.check(model.spec if hasattr(model, "spec") else model)
    except ModelError as exc:
        raise ModelError(exc.message, f"{where}.{exc.path}" if exc.path else where) from None
    except MstmmError as exc:
        raise ModelError(str(exc), where) from None
    return metric
