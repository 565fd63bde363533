"""Which parameter drives a result: sensitivity of study metrics to the sampled parameters.

After a Monte Carlo (``random``) or Latin-hypercube (``lhs``) study, every
metric element is ranked against the parameters by two measures computed on
the given samples (no extra model evaluations):

* Spearman's rank correlation ρ (``scipy.stats.spearmanr``): the sign and
  strength of a monotone trend;
* the first-order variance-based index S1 by RBD-FAST
  (``SALib.analyze.rbd_fast``), which works on any sample: the share of the
  metric's variance explained by that parameter alone, monotone or not.

Notes
-----
RBD-FAST [Plischke 2010, Tarantola et al. 2006] sorts the samples by one
parameter x_i and reorders them into a "zig-zag" (odd ranks up, even ranks
down), so that y becomes a periodic function of a single pseudo-frequency.
The power of the first M harmonics of the reordered y over its total power
estimates S1_i = Var(E[y | x_i]) / Var(y); SALib applies the Tissot–Prieur
bias correction S1 − λ/(1 − λ)(1 − S1), λ = 2M/N.  M is chosen as
min(10, (N − 1)//8) so that the half-size bootstrap samples of the
confidence interval keep λ < 1; below 9 points S1 is not estimated (NaN).
A metric that depends on one parameter only has S1 ≈ 1 for it and ≈ 0
(within the bias of the estimator, of order 1/N) for the others.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..errors import SelectionError

__all__ = ["SensitivityRanking", "metric_elements", "select_element", "sensitivity",
           "sensitivities"]

#: Points below which the first-order index is not estimated.
MIN_POINTS = 9


@dataclass(frozen=True)
class SensitivityRanking:
    """The parameters of a study, most influential first, for one metric element.

    Attributes
    ----------
    variable : str
        The element, e.g. ``natural_frequency_hz[2]``.
    units : str
    parameters : tuple of str
        Most influential first (by ``first_order``, then ``|spearman|``).
    spearman : ndarray, shape (nparams,)
        Rank correlation of the metric with each parameter, in ``parameters`` order.
    first_order : ndarray, shape (nparams,)
        RBD-FAST first-order index S1 (NaN below 9 points or for a constant metric).
    first_order_confidence : ndarray, shape (nparams,)
        Half-width of the 95% bootstrap interval of S1.
    points : int
        Points used (failed and non-finite ones dropped).
    """

    variable: str
    units: str
    parameters: tuple[str, ...]
    spearman: np.ndarray
    first_order: np.ndarray
    first_order_confidence: np.ndarray
    points: int

    def to_dict(self) -> dict:
        """JSON-ready: ``{"variable", "units", "points", "ranking": [{parameter ...}]}``."""
        return {"variable": self.variable, "units": self.units, "points": self.points,
                "method": "spearman rank correlation; first-order index by RBD-FAST (SALib)",
                "ranking": [{"parameter": p, "spearman": float(r), "first_order": float(s),
                             "first_order_confidence": float(c)}
                            for p, r, s, c in zip(self.parameters, self.spearman,
                                                  self.first_order,
                                                  self.first_order_confidence)]}

    def plot(self, ax=None):
        """Bar chart of the ranking; returns the figure."""
        from ..results._base import plot_with  # plots sit above studies: one door, by name
        return plot_with("sensitivity.plot_sensitivity", self, ax=ax)


def metric_elements(dataset: xr.Dataset, name: str) -> list[tuple[str, dict]]:
    """Label and selection of every element of a study variable.

    A scalar metric has one element labelled by its name; a metric with one
    extra dim is labelled ``name[value]``, with several ``name[dim=value,...]``.
    """
    var = dataset[name]
    extra = [d for d in var.dims if d != "point"]
    if not extra:
        return [(name, {})]
    grids = np.meshgrid(*(dataset[d].values for d in extra), indexing="ij")
    out = []
    for values in zip(*(g.ravel() for g in grids)):
        pick = dict(zip(extra, (v.item() if hasattr(v, "item") else v for v in values)))
        inner = (str(values[0]) if len(extra) == 1
                 else ",".join(f"{d}={v}" for d, v in pick.items()))
        out.append((f"{name}[{inner}]", pick))
    return out


def select_element(dataset: xr.Dataset, text: str) -> tuple[str, dict]:
    """Parse ``NAME``, ``NAME[VALUE]`` or ``NAME[DIM=VALUE,...]`` into (NAME, selection).

    Examples
    --------
    >>> ds = xr.Dataset({"f": (("point", "mode"), np.ones((2, 3))),
    ...                  "error": ("point", ["", ""])}, {"mode": [1, 2, 3]})
    >>> select_element(ds, "f[2]")
    ('f', {'mode': 2})
    """
    match = re.fullmatch(r"\s*([A-Za-z_][\w.]*)\s*(?:\[(.*)\])?\s*", text)
    names = [str(n) for n in dataset.data_vars if n != "error"]
    if match is None or match.group(1) not in names:
        raise SelectionError(f"--variable {text!r}: unknown variable; the study has "
                             f"{', '.join(names)} (pick an element as NAME[VALUE])")
    name, inner = match.groups()
    labels = metric_elements(dataset, name)
    if inner is None:
        if len(labels) > 1:
            raise SelectionError(f"--variable {name} has {len(labels)} elements; pick one, "
                                 f"e.g. {labels[0][0]}")
        return labels[0][0].split("[")[0], labels[0][1]
    wanted = f"{name}[{inner.replace(' ', '')}]"
    for label, pick in labels:
        if label.replace(" ", "") == wanted:
            return name, pick
    raise SelectionError(f"--variable {text!r}: no such element; use one of "
                         f"{', '.join(label for label, _ in labels[:8])}"
                         + (" ..." if len(labels) > 8 else ""))


def sensitivity(dataset: xr.Dataset, variable: str, seed: int = 0) -> SensitivityRanking:
    """Rank the parameters of a random or LHS study by their influence on one element.

    Parameters
    ----------
    dataset : xarray.Dataset
        From :func:`mstmm.studies.run_study`.
    variable : str
        ``NAME``, ``NAME[VALUE]`` or ``NAME[DIM=VALUE,...]`` (see :func:`select_element`).
    seed : int
        Seed of the bootstrap confidence intervals (the indices do not depend on it).

    Examples
    --------
    >>> rng = np.random.default_rng(1)
    >>> a, b = rng.uniform(size=(2, 200))
    >>> ds = xr.Dataset({"y": ("point", np.sin(3 * a)), "error": ("point", [""] * 200)},
    ...                 {"a": ("point", a), "b": ("point", b)},
    ...                 attrs={"parameters": ["a", "b"], "sampling": "random"})
    >>> r = sensitivity(ds, "y")
    >>> r.parameters, bool(r.first_order[0] > 0.9), bool(abs(r.first_order[1]) < 0.1)
    (('a', 'b'), True, True)
    """
    from scipy.stats import spearmanr
    sampling = dataset.attrs.get("sampling", "grid")
    if sampling not in ("random", "lhs"):
        raise SelectionError(f"sensitivity needs a random or lhs study (sampling.method); "
                             f"this one is {sampling!r}")
    name, pick = select_element(dataset, variable)
    label = next(lab for lab, p in metric_elements(dataset, name) if p == pick)
    params = [str(p) for p in np.atleast_1d(dataset.attrs["parameters"])]
    y = np.asarray(dataset[name].sel(pick).values, dtype=float)
    x = np.column_stack([np.asarray(dataset[p].values, dtype=float) for p in params])
    keep = (np.asarray(dataset["error"].values) == "") & np.isfinite(y) \
        & np.all(np.isfinite(x), axis=1)
    x, y = x[keep], y[keep]
    n = len(y)
    rho = np.full(len(params), np.nan)
    s1, conf = np.full(len(params), np.nan), np.full(len(params), np.nan)
    varies = n >= 3 and np.ptp(y) > 0
    for i in range(len(params)):
        if varies and np.ptp(x[:, i]) > 0:
            rho[i] = spearmanr(x[:, i], y).statistic
    if varies and n >= MIN_POINTS:
        from SALib.analyze import rbd_fast
        problem = {"num_vars": len(params), "names": params,
                   "bounds": [[float(lo), float(hi) if hi > lo else float(lo) + 1.0]
                              for lo, hi in zip(x.min(axis=0), x.max(axis=0))]}
        with np.errstate(divide="ignore", invalid="ignore"):   # constant bootstrap resamples
            result = rbd_fast.analyze(problem, x, y, M=max(1, min(10, (n - 1) // 8)),
                                      num_resamples=100, seed=seed)
        s1 = np.asarray(result["S1"], dtype=float)
        conf = np.asarray(result["S1_conf"], dtype=float)
        s1[np.ptp(x, axis=0) == 0] = np.nan
    order = np.lexsort((-np.nan_to_num(np.abs(rho), nan=-1.0),
                        -np.nan_to_num(s1, nan=-np.inf)))
    return SensitivityRanking(label, str(dataset[name].attrs.get("units", "")),
                              tuple(params[i] for i in order), rho[order], s1[order],
                              conf[order], int(n))


def sensitivities(dataset: xr.Dataset, name: str, seed: int = 0) -> list[SensitivityRanking]:
    """:func:`sensitivity` of every element of variable ``name``."""
    return [sensitivity(dataset, label, seed) for label, _ in metric_elements(dataset, name)]
