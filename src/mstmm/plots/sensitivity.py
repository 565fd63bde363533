"""Bar chart of a sensitivity ranking (:class:`mstmm.studies.sensitivity.SensitivityRanking`)."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_sensitivity"]


def plot_sensitivity(ranking, ax=None):
    """First-order index and rank correlation of each parameter, most influential on top.

    Parameters
    ----------
    ranking : SensitivityRanking
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from mstmm.studies.sensitivity import SensitivityRanking
    >>> r = SensitivityRanking("grms", "g", ("a", "b"), np.array([0.9, 0.1]),
    ...                        np.array([0.8, 0.0]), np.array([0.05, 0.05]), 100)
    >>> plot_sensitivity(r).axes[0].get_xlabel()
    'first-order index S1, rank correlation ρ [1]'
    """
    from . import new_figure
    n = len(ranking.parameters)
    if ax is None:
        _, ax = new_figure(figsize=(7, 1.2 + 0.45 * max(n, 2)))
    y = np.arange(n)[::-1]
    s1 = np.nan_to_num(ranking.first_order, nan=0.0)
    ax.barh(y + 0.18, s1, height=0.36, xerr=np.nan_to_num(ranking.first_order_confidence),
            color="C0", label="first-order index S1 (RBD-FAST)", error_kw={"lw": 0.8})
    ax.barh(y - 0.18, np.nan_to_num(ranking.spearman), height=0.36, color="C1",
            label="Spearman ρ")
    ax.axvline(0, color="k", lw=0.6)
    ax.set_yticks(y, ranking.parameters)
    ax.set_xlim(-1.05, 1.05)
    ax.set_xlabel("first-order index S1, rank correlation ρ [1]")
    units = f" [{ranking.units}]" if ranking.units else ""
    ax.set_title(f"what drives {ranking.variable}{units} ({ranking.points} points)",
                 fontsize=10)
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    return ax.figure
