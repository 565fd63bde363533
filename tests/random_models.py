"""Random tree models for property-based tests, built from one integer seed."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation


def random_inertia(rng: np.random.Generator, scale: float) -> list[list[float]]:
    """A full SPD tensor whose principal moments satisfy the triangle inequality."""
    a, b = rng.uniform(0.3, 1.0, 2)
    moments = scale * np.array([a, b, rng.uniform(abs(a - b) + 0.05, a + b - 0.05)])
    rot = Rotation.random(random_state=rng).as_matrix()
    tensor = rot @ np.diag(moments) @ rot.T
    return (0.5 * (tensor + tensor.T)).tolist()


def random_joint(rng: np.random.Generator, a: str, b: str, near: np.ndarray,
                 undamped: bool) -> dict:
    if rng.random() < 0.5:
        stiffness = np.r_[rng.uniform(1e5, 1e7, 3), rng.uniform(1e2, 1e4, 3)]
        damping = np.r_[rng.uniform(10, 300, 3), rng.uniform(1e-3, 0.1, 3)]
        joint = {"connects": [a, b], "at": (near + rng.uniform(-0.03, 0.03, 3)).tolist(),
                 "stiffness": stiffness.tolist()}
        if not undamped:
            joint["damping"] = damping.tolist()
        return joint
    mounts = []
    for _ in range(int(rng.integers(3, 5))):
        mount = {"at": (near + rng.uniform(-0.06, 0.06, 3)).tolist(),
                 "stiffness": rng.uniform(2e4, 2e6, 3).tolist()}
        if not undamped:
            mount["damping"] = rng.uniform(5, 200, 3).tolist()
        mounts.append(mount)
    return {"connects": [a, b], "mounts": mounts}


def random_tree(seed: int, nbodies: int | None = None, chain: bool | None = None,
                undamped: bool | None = None, base_connections: int | None = None) -> dict:
    """A random tree of 3-8 rigid bodies as a model dictionary.

    Bodies attach to a random earlier body (or to the previous one for a
    chain, up to 8 deep); body 0 sits on the base, and optionally one more
    body too.  Joints mix 6-value spring-dampers and 3-4 mount isolator
    groups; damping is random and sometimes absent.
    """
    rng = np.random.default_rng(seed)
    n = nbodies if nbodies is not None else int(rng.integers(3, 9))
    chain = bool(rng.random() < 0.3) if chain is None else chain
    undamped_joints = rng.random(n + 2) < 0.25 if undamped is None else np.full(n + 2, undamped)
    names = [f"b{i}" for i in range(n)]
    bodies, joints, centroids = {}, {}, []
    for i, name in enumerate(names):
        parent = i - 1 if chain else (int(rng.integers(0, i)) if i else -1)
        origin = centroids[parent] if parent >= 0 else np.zeros(3)
        c = origin + rng.uniform(-0.1, 0.1, 3)
        centroids.append(c)
        bodies[name] = {"mass": float(rng.uniform(0.1, 5.0)), "centroid": c.tolist(),
                        "inertia": random_inertia(rng, float(rng.uniform(1e-4, 2e-2)))}
        other = names[parent] if parent >= 0 else "base"
        joints[f"j{i}"] = random_joint(rng, name, other, 0.5 * (c + origin), undamped_joints[i])
    extra = base_connections - 1 if base_connections is not None else int(rng.random() < 0.5)
    for k in range(extra):
        i = int(rng.integers(1, n))
        joints[f"ground{k}"] = random_joint(rng, "base", names[i], centroids[i],
                                            undamped_joints[n + k])
    return {"title": f"random tree {seed}", "bodies": bodies, "joints": joints}
