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
    """The attributes of :class:`mstmm.studies.Study` the runner and the store use
    (read-only: a study is frozen)."""

    @property
    def model(self) -> ModelSpec: ...

    @property
    def parameters(self) -> tuple[Parameter, ...]: ...

    @property
    def design(self) -> np.ndarray: ...

    @property
    def metrics(self) -> tuple[Metric, ...]: ...

    @property
    def sampling(self) -> str: ...

    @property
    def title(self) -> str: ...

    @property
    def batch_size(self) -> int: ...

    @property
    def grid_shape(self) -> tuple[int, ...]: ...

    @property
    def tune(self) -> Mapping[str, Any]: ...

    @property
    def source(self) -> str: ...

    def __len__(self) -> int: ...

    def batches(self) -> list[slice]: ...

    def fingerprint(self) -> str: ...
