"""Matplotlib figure of the modal effective masses (which modes a base input excites)."""

from __future__ import annotations

import numpy as np

from ..model.spec import DOFS

__all__ = ["plot_effective_mass"]


def plot_effective_mass(tables, ax=None):
    """Effective mass fraction of each mode per base direction, and its cumulative sum.

    Parameters
    ----------
    tables : ModalTables
    ax : pair of matplotlib Axes, optional
        (bars, cumulative); a new Figure (no pyplot state) is made if omitted.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import mstmm
    >>> from mstmm.analyses.modal.tables import modal_tables
    >>> model = mstmm.load(mstmm.example_path())
    >>> fig = plot_effective_mass(modal_tables(model.spec, model.mode_shapes(100)))
    >>> fig.axes[1].get_ylabel()
    'cumulative [%]'
    """
    if ax is None:
        from matplotlib.figure import Figure
        fig = Figure(figsize=(9, 6), layout="constrained")
        ax = fig.subplots(2, 1, sharex=True)
    bars, cumulative = ax
    fig = bars.figure
    n = len(tables.frequencies_hz)
    modes = np.arange(1, n + 1)
    width = 0.8 / len(DOFS)
    for d, name in enumerate(DOFS):
        offset = (d - (len(DOFS) - 1) / 2) * width
        bars.bar(modes + offset, 100 * tables.effective_mass_fraction[:, d], width,
                 label=f"base {name}", color=f"C{d}")
        cumulative.step(modes, 100 * tables.cumulative_effective_mass_fraction[:, d],
                        where="mid", color=f"C{d}", label=f"base {name}")
    bars.set_ylabel("effective mass [%]")
    bars.set_title("Modal effective mass per base direction, as a share of the total mass "
                   "(rotations: inertia about the origin)", fontsize=9, loc="left")
    cumulative.set_ylabel("cumulative [%]")
    cumulative.set_ylim(0, 105)
    cumulative.set_xticks(modes, [f"{k}\n{f:.3g} Hz" for k, f in zip(modes,
                                                                     tables.frequencies_hz)],
                          fontsize=7)
    cumulative.set_xlabel("mode and natural frequency")
    for a in ax:
        a.grid(True, axis="y", alpha=0.3)
    fig.legend(*bars.get_legend_handles_labels(), loc="outside right upper", fontsize=8,
               frameon=False)
    return fig
