"""The ``--mounts`` table of ``frf``, ``sine`` and ``random``: every mount's deflection and
force (computed by `analyses.mount_response`), printed as plain aligned text."""

from __future__ import annotations

import numpy as np

from ._output import say

__all__ = ["frf_mounts", "print_mounts", "random_mounts", "sine_mounts"]


def frf_mounts(m, frequency, excite, method, per) -> list[dict]:
    """Grid maxima of every mount's deflection and force FRF, per unit base input."""
    from ..analyses.frequency.mount_response import mount_names, mount_summary
    names = mount_names(m.spec)
    deflection = m.frequency_response(frequency, excite, names, method, "displacement", per)
    force = m.frequency_response(frequency, excite, names, method, "force", per)
    rows = mount_summary(m.spec, names, np.abs(deflection.values), np.abs(force.values),
                         frequency.hz)
    for row, du, fu in zip(rows, deflection.units, force.units):
        row.update(deflection_units=du, force_units=fu, travel_used=None)
    return rows


def sine_mounts(m, sine_input, method) -> list[dict]:
    """Largest deflection and force amplitude of every mount over the sweep."""
    from ..analyses.frequency.mount_response import mount_names, mount_summary
    from ..analyses.frequency.sine import sine_response
    names = mount_names(m.spec)
    deflection = sine_response(m, sine_input, names, "displacement", method)
    force = sine_response(m, sine_input, names, "force", method)
    return mount_summary(m.spec, names, deflection.amplitude, force.amplitude,
                         sine_input.frequency.hz)


def random_mounts(m, inputs, method, points) -> list[dict]:
    """RMS and 3σ deflection and force of every mount."""
    from ..analyses.frequency.mount_response import mount_names, mount_summary
    from ..analyses.random.response import random_response
    names = mount_names(m.spec)
    deflection = random_response(m, inputs, names, "displacement", method, points)
    force = random_response(m, inputs, names, "force", method, points)
    return mount_summary(m.spec, names, deflection.rms, force.rms, spread=3.0)


def print_mounts(rows: list[dict], statistic: str) -> None:
    """The --mounts table as plain aligned text (names printed literally, never cut)."""
    rms = bool(rows) and "three_sigma_deflection" in rows[0]
    header = ["mount DOF", "deflection", "force"]
    header += ["3σ deflection", "3σ force"] if rms else ["at Hz"]
    header.append("travel used")
    lines = []
    for r in rows:
        du, fu = (("" if u == "1" else f" {u}") for u in (r["deflection_units"],
                                                           r["force_units"]))
        local = "*" if r.get("axes") == "local" else ""
        cells = [r["name"] + local, f"{r['deflection']:.4g}{du}", f"{r['force']:.4g}{fu}"]
        if rms:
            cells += [f"{r['three_sigma_deflection']:.4g}{du}",
                      f"{r['three_sigma_force']:.4g}{fu}"]
        else:
            cells.append(f"{r['frequency_hz']:.5g}")
        cells.append("-" if r["travel_used"] is None else f"{100 * r['travel_used']:.1f} %")
        lines.append(cells)
    widths = [max(len(row[k]) for row in [header, *lines]) for k in range(len(header))]
    say(f"mounts: {statistic}")
    for row in [header, *lines]:
        say("  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip())
    if any(r.get("axes") == "local" for r in rows):
        say("* oriented mount: x, y, z (and its travel) are the mount's own local axes")
