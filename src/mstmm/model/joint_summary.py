"""What `check` says about each joint: its mounts, their sway space and their stops."""

from __future__ import annotations

import numpy as np

from .spec import Joint

__all__ = ["joint_summary", "travel_text"]


def joint_summary(joint: Joint) -> dict:
    """A JSON-ready summary of one joint.

    ``travel_m`` and ``travel_negative_m`` hold each mount's free travel along its x, y, z
    (m; None for a mount without travel); ``snubbers`` counts the mounts with a stop.

    >>> from mstmm.model.spec import Joint, Mount
    >>> mount = Mount(at=np.zeros(3), stiffness=np.ones(6), damping=np.zeros(6),
    ...               travel=np.array([4e-3, 4e-3, 3e-3]))
    >>> joint_summary(Joint("j", ("base", "b"), (mount,), np.zeros(3)))["travel_m"]
    [[0.004, 0.004, 0.003]]
    """
    sides = [m.travel_sides for m in joint.mounts]
    return {"connects": list(joint.connects), "mounts": len(joint.mounts),
            "travel_m": [None if s is None else s[0].tolist() for s in sides],
            "travel_negative_m": [None if s is None else s[1].tolist() for s in sides],
            "snubbers": sum(m.snubber is not None and bool(np.any(m.snubber.axes))
                            for m in joint.mounts)}


def travel_text(summary: dict) -> str:
    """The joint's travel in mm, e.g. ``4, 4, 3`` (every mount alike, per axis),
    ``+4/-3, 4, 4`` (two-sided), ``3 to 5`` (mounts differ), ``-`` (none declared).

    >>> travel_text({"travel_m": [[4e-3, 4e-3, 3e-3]] * 2,
    ...              "travel_negative_m": [[3e-3, 4e-3, 3e-3]] * 2})
    '+4/-3, 4, 3'
    >>> travel_text({"travel_m": [None, [5e-3] * 3], "travel_negative_m": [None, [5e-3] * 3]})
    '5, 5, 5 (1 of 2 mounts)'
    """
    given = [(p, n) for p, n in zip(summary["travel_m"], summary["travel_negative_m"])
             if p is not None]
    if not given:
        return "-"
    values = np.array(given) * 1e3                       # (mounts, side, axis), mm
    part = "" if len(given) == len(summary["travel_m"]) else (
        f" ({len(given)} of {len(summary['travel_m'])} mounts)")
    if not np.all(values == values[0]):
        finite = values[np.isfinite(values)]
        if finite.size == 0:
            return "none" + part
        return f"{finite.min():.4g} to {finite.max():.4g}" + part
    axes = [f"{p:.4g}" if p == n else f"+{p:.4g}/-{n:.4g}" for p, n in zip(*values[0])]
    return ", ".join(axes) + part
