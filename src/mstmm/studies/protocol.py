"""What running and storing a study read from it: a protocol, so that the study
(which runs itself, :meth:`mstmm.studies.Study.run`) and the runner do not import
each other."""

from __future__ import annotations

from typing import Any, Mapping, Protocol

import numpy as np

from ..model import ModelSpec
from .metrics import Metric
from .parameters import Parameter

__all__ = ["StudyLike"]


class StudyLike(Protocol):
    """The attributes of :class:`mstmm.studies.Study` the runner and the store use."""

    model: ModelSpec
    parameters: tuple[Parameter, ...]
    design: np.ndarray
    metrics: tuple[Metric, ...]
    sampling: str
    title: str
    batch_size: int
    grid_shape: tuple[int, ...]
    tune: Mapping[str, Any]
    source: str

    def __len__(self) -> int: ...

    def batches(self) -> list[slice]: ...

    def fingerprint(self) -> str: ...
