"""Scalable test models for the benchmark and the scale tests: chains and branched trees."""

from __future__ import annotations

import numpy as np


def _body(rng, centroid):
    a, b = rng.uniform(0.6, 1.0, 2)
    c = rng.uniform(abs(a - b) + 0.1, a + b - 0.1)
    return {"mass": float(rng.uniform(0.5, 1.5)), "centroid": list(map(float, centroid)),
            "inertia": (1e-3 * np.array([a, b, c])).tolist()}


def _spring(rng, a, b, at, damped=True, scale=1.0):
    joint = {"connects": [a, b], "at": list(map(float, at)),
             "stiffness": (scale * np.r_[rng.uniform(5e6, 2e7, 3),
                                         rng.uniform(2e3, 8e3, 3)]).tolist()}
    if damped:
        joint["damping"] = np.r_[rng.uniform(20, 80, 3), rng.uniform(2e-3, 8e-3, 3)].tolist()
    return joint


def chain(n: int, seed: int = 0, damped: bool = True, stiffness_scale: float = 1.0) -> dict:
    """``n`` rigid bodies in a line on 6-DOF spring-dampers, the first on the base.

    ``stiffness_scale`` stiffens every spring (with 100, about a sixth of the
    6n modes lie below 2 kHz)."""
    rng = np.random.default_rng(seed)
    bodies, joints = {}, {}
    for i in range(n):
        c = np.array([0.05 * i, 0.01 * np.sin(i), 0.01 * np.cos(1.3 * i)])
        bodies[f"b{i}"] = _body(rng, c)
        joints[f"j{i}"] = _spring(rng, f"b{i}", f"b{i - 1}" if i else "base",
                                  c - [0.025, 0, 0], damped, stiffness_scale)
    return {"title": f"chain of {n}", "bodies": bodies, "joints": joints}


def branched(n: int, seed: int = 0, branching: int = 3, damped: bool = True) -> dict:
    """``n`` bodies in a wide tree: body i hangs from body (i - 1) // branching."""
    rng = np.random.default_rng(seed)
    bodies, joints, centroids = {}, {}, []
    for i in range(n):
        parent = (i - 1) // branching if i else -1
        origin = centroids[parent] if parent >= 0 else np.zeros(3)
        c = origin + rng.uniform(-0.05, 0.05, 3)
        centroids.append(c)
        bodies[f"b{i}"] = _body(rng, c)
        joints[f"j{i}"] = _spring(rng, f"b{i}", f"b{parent}" if parent >= 0 else "base",
                                  0.5 * (c + origin), damped)
    return {"title": f"branched tree of {n}", "bodies": bodies, "joints": joints}
