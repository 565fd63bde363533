"""Peak mount deflections against their travel (sway space)."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_mount_deflections"]


def plot_mount_deflections(table, ax=None, title: str = ""):
    """Grouped bars of each mount's peak |deflection| along x, y, z (mm), travel as ticks.

    Parameters
    ----------
    table : MountTable
    ax : matplotlib Axes, optional
    title : str
        Prefix of the title (the load case); the first mount to bottom out follows.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from . import new_figure
    if ax is None:
        _, ax = new_figure(figsize=(8, 4))
    n = len(table.names)
    x = np.arange(n)
    width = 0.27
    for axis in range(3):
        ax.bar(x + (axis - 1) * width, table.peak_deflection[:, axis] * 1e3, width,
               color=f"C{axis}", label=f"peak |deflection| {'xyz'[axis]}")
        travel = [np.nan if t is None else t[axis] * 1e3 for t in table.travel]
        ax.plot(x + (axis - 1) * width, travel, "_", color="k", ms=14, mew=2,
                label="travel" if axis == 0 else None)
    ax.set_xticks(x, [name.replace("joints.", "") for name in table.names], rotation=30,
                  ha="right", fontsize="small")
    ax.set_ylabel("deflection [mm]")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize="small")
    first = table.first_to_bottom_out
    verdicts = [table.passed(k) for k in range(n) if table.passed(k) is not None]
    status = ""
    if first is not None:
        status = (f"{'all within travel' if all(verdicts) else 'BOTTOMS OUT'}; smallest "
                  f"margin: {first.replace('joints.', '')}")
    ax.set_title("; ".join(p for p in (title, status) if p), fontsize="small")
    return ax.figure


def plot_contacts(table, ax=None, title: str = ""):
    """Timeline of snubber contacts: one row per mount axis, a bar per engagement from
    its closing to its opening (ms), labelled with its largest contact force.

    Parameters
    ----------
    table : ContactTable
    ax : matplotlib Axes, optional
    title : str
        Prefix of the title (the load case).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from . import new_figure
    if ax is None:
        _, ax = new_figure(figsize=(8, 1.6 + 0.35 * max(len(set(table.axes)), 1)))
    rows = sorted(set(table.axes))
    end = np.nanmax(np.r_[table.time_out_s, table.time_in_s, 0.0]) * 1e3
    for k, name in enumerate(table.axes):
        start = table.time_in_s[k] * 1e3
        stop = table.time_out_s[k] * 1e3 if np.isfinite(table.time_out_s[k]) else end
        y = rows.index(name)
        ax.barh(y, max(stop - start, 1e-6), left=start, height=0.5,
                color="C3" if table.side[k] > 0 else "C0")
        ax.annotate(f"{table.force_n[k]:.3g} N", (stop, y), xytext=(3, 0),
                    textcoords="offset points", va="center", fontsize="small")
    ax.set_yticks(range(len(rows)), [r.replace("joints.", "") for r in rows],
                  fontsize="small")
    ax.set_xlabel("time [ms]")
    ax.grid(True, axis="x", alpha=0.3)
    if not len(table):
        ax.text(0.5, 0.5, "no snubber contact" if table.snubbers else "no snubbers in the model",
                transform=ax.transAxes, ha="center", va="center")
    status = table.summary().split(";")[0] if len(table) else "no contact"
    ax.set_xlim(left=0.0)
    ax.set_title(f"{title + ': ' if title else ''}snubber contacts (red: positive side, blue: "
                 f"negative)\n{status}", fontsize="medium")
    return ax.figure
