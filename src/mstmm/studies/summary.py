"""Statistics of study results (Monte Carlo tolerances) and which parameter drives them."""

from __future__ import annotations

import xarray as xr

__all__ = ["study_summary"]


def study_summary(dataset: xr.Dataset, variable: str, sensitivity: bool = True) -> dict:
    """Mean, standard deviation, extremes and percentiles of a variable over the points
    that did not fail, per entry of its extra dims; for a random or LHS study also the
    parameters ranked by their influence on each element.

    Parameters
    ----------
    dataset : xarray.Dataset
        From :func:`mstmm.studies.run_study`.
    variable : str
    sensitivity : bool
        Add ``"sensitivity"``: ``{element: SensitivityRanking.to_dict()}`` (random and
        lhs studies only; see :mod:`mstmm.studies.sensitivity`).

    Examples
    --------
    >>> ds = xr.Dataset({"grms": ("point", [1.0, 2.0, 3.0, float("nan")]),
    ...                  "error": ("point", ["", "", "", "singular"])})
    >>> s = study_summary(ds, "grms")
    >>> s["mean"], s["failed"], s["p50"]
    (2.0, 1, 2.0)
    """
    ok = dataset["error"] == ""
    values = dataset[variable].where(ok, drop=True)

    def number(array):
        return float(array) if array.ndim == 0 else array.values.tolist()

    out = {"variable": variable, "units": dataset[variable].attrs.get("units", ""),
           "points": int(ok.sum()), "failed": int((~ok).sum()),
           "mean": number(values.mean("point")), "std": number(values.std("point", ddof=1)),
           "min": number(values.min("point")), "max": number(values.max("point"))}
    for q in (5, 50, 95):
        out[f"p{q}"] = number(values.quantile(q / 100, dim="point").drop_vars("quantile"))
    if sensitivity and dataset.attrs.get("sampling") in ("random", "lhs"):
        from .sensitivity import sensitivities
        out["sensitivity"] = {r.variable: r.to_dict() for r in sensitivities(dataset, variable)}
    return out
