"""The contact events of a transient with snubbers, as a result.

Notes
-----
**Step.**  The step is planned on the model with every stop open, exactly as
without snubbers, so that a model whose stops are never reached gives today's
result bit for bit.  Engaged stops stiffen the model; the Richardson levels of
:func:`.transient.transient_response` add finer steps while the error estimate
says the contact phases need them.

**Events.**  The contact events are those of the finest Newmark run.  An event's
closing and opening times are located to the run's own accuracy, O(h²), and are
extrapolated with the same event of the next coarser run (h twice as large):
t = t_h + (t_h − t_2h)/3.  The error estimate of each largest penetration and
force is its difference to that coarser event (NaN where that run has no such
event); both are the largest values at the solver's steps (not refined between
them).
"""

from __future__ import annotations

import numpy as np

from ...results.contact import ContactTable
from ...solvers.contact import ContactEvent, ContactSet

__all__ = ["contact_table"]

def contact_table(contacts: ContactSet, runs: list[list[ContactEvent]], start: float = 0.0
                  ) -> ContactTable:
    """The events of the finest run, with their difference to the coarser run's; times
    from ``start`` (the output axis' first sample)."""
    if not runs or not runs[-1]:
        return ContactTable.empty(len(contacts))
    fine = runs[-1]
    coarse = runs[-2] if len(runs) > 1 else []

    def key(events):
        seen: dict = {}
        out = {}
        for e in events:
            n = seen.get((e.axis, e.side), 0)
            seen[(e.axis, e.side)] = n + 1
            out[(e.axis, e.side, n)] = e
        return out

    matched = key(coarse)
    rows = []
    for k, e in key(fine).items():
        other = matched.get(k)
        rows.append((e, np.nan if other is None else abs(e.penetration_m - other.penetration_m),
                     np.nan if other is None else abs(e.force_n - other.force_n), other))
    rows.sort(key=lambda r: (r[0].time_in_s, r[0].axis))
    gaps = np.where(np.array([r[0].side for r in rows]) > 0,
                    contacts.gap_positive[[r[0].axis for r in rows]],
                    contacts.gap_negative[[r[0].axis for r in rows]])

    def column(name):
        return start + np.array([np.nan if getattr(r[0], name) is None else getattr(r[0], name)
                                 for r in rows], dtype=float)

    def extrapolated(name):
        fine_t = column(name)
        coarse_t = start + np.array([np.nan if r[3] is None or getattr(r[3], name) is None
                                     else getattr(r[3], name) for r in rows], dtype=float)
        return np.where(np.isfinite(coarse_t), fine_t + (fine_t - coarse_t) / 3, fine_t)

    def value(name):
        return np.array([getattr(r[0], name) for r in rows], dtype=float)

    return ContactTable(tuple(contacts.names[r[0].axis] for r in rows),
                        np.array([r[0].side for r in rows], dtype=int), gaps,
                        extrapolated("time_in_s"), extrapolated("time_out_s"),
                        value("penetration_m"),
                        column("penetration_time_s"), value("force_n"),
                        column("force_time_s"), len(contacts),
                        np.array([r[1] for r in rows]), np.array([r[2] for r in rows]))
