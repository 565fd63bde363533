"""Design tables: full grids, lists of cases, random and Latin-hypercube samples.

Every function returns an array of shape (npoints, nparameters) and is
reproducible: random designs depend only on the seed.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import scipy.stats
import scipy.stats.qmc

from ..errors import ModelError

#: Largest number of design points in one study (a 1000³ grid would exhaust memory).
MAX_POINTS = 1_000_000

__all__ = ["DISTRIBUTIONS", "METHODS", "Distribution", "full_grid", "list_of_cases",
           "random_design"]

#: Sampling methods of a study.
METHODS = ("grid", "list", "random", "lhs")
#: Tolerance distributions.
DISTRIBUTIONS = ("normal", "uniform")


@dataclass(frozen=True)
class Distribution:
    """A parameter's tolerance distribution (SI values or factors).

    ``normal`` uses ``mean`` and ``std``; ``uniform`` uses ``low`` and ``high``.
    """

    kind: str
    mean: float = 0.0
    std: float = 0.0
    low: float = 0.0
    high: float = 0.0

    def ppf(self, u: np.ndarray) -> np.ndarray:
        """Inverse CDF: turns uniform [0, 1) numbers into samples."""
        if self.kind == "normal":
            return scipy.stats.norm.ppf(u, loc=self.mean, scale=self.std)
        return self.low + u * (self.high - self.low)


def full_grid(values: Sequence[Sequence[float]]) -> np.ndarray:
    """Every combination, the last parameter varying fastest.

    Examples
    --------
    >>> full_grid([[1, 2], [10, 20, 30]]).tolist()[:3]
    [[1.0, 10.0], [1.0, 20.0], [1.0, 30.0]]
    """
    size = math.prod(len(v) for v in values)
    if size > MAX_POINTS:
        raise ModelError(f"the grid has {size:,} points ({' x '.join(str(len(v)) for v in values)}"
                         f"); at most {MAX_POINTS:,} are allowed: use fewer values, or sampling "
                         "= 'lhs' with a number of samples", "parameters")
    return np.array(list(itertools.product(*values)), dtype=float).reshape(-1, len(values))


def list_of_cases(values: Sequence[Sequence[float]]) -> np.ndarray:
    """Point i takes entry i of every parameter's list (the lists have equal length)."""
    return np.column_stack([np.asarray(v, dtype=float) for v in values])


def random_design(distributions: Sequence[Distribution], samples: int, seed: int,
                  latin_hypercube: bool = False) -> np.ndarray:
    """Independent samples of each distribution.

    Parameters
    ----------
    distributions : sequence of Distribution
    samples : int
    seed : int
        Same seed, same design.
    latin_hypercube : bool
        Stratify each parameter into ``samples`` equal-probability bins, one
        sample per bin (scipy.stats.qmc.LatinHypercube), instead of plain
        Monte Carlo.

    Examples
    --------
    >>> d = [Distribution("uniform", low=0.0, high=1.0)]
    >>> x = random_design(d, 4, seed=1, latin_hypercube=True)
    >>> sorted(np.floor(x[:, 0] * 4).astype(int).tolist())   # one sample per quarter
    [0, 1, 2, 3]
    """
    if not (isinstance(samples, int) and 0 < samples <= MAX_POINTS):
        raise ModelError(f"samples must be a whole number from 1 to {MAX_POINTS:,}, got "
                         f"{samples!r}", "sampling.samples")
    if latin_hypercube:
        u = scipy.stats.qmc.LatinHypercube(d=len(distributions), seed=seed).random(samples)
    else:
        u = np.random.default_rng(seed).random((samples, len(distributions)))
    return np.column_stack([d.ppf(u[:, k]) for k, d in enumerate(distributions)])
