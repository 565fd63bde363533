"""Small-motion kinematics shared by every element.

Sign convention (used across the package)::

    state z = [r(3), Θ(3), m(3), q(3)]   at a connection point P
    r, Θ : displacement and small rotation of P
    q, m : force and moment that the tip-side element exerts on the
           root-side element at P (transfer runs from tips to root)

A point p of a rigid body whose reference point R moves by (r_R, Θ) moves by
r_p = r_R + Θ × (p − R) = r_R − skew(p − R) Θ, i.e. by ``point_map(p − R)``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["skew", "point_map", "inverse_point_map"]


def skew(r: np.ndarray) -> np.ndarray:
    """Cross-product matrix: ``skew(r) @ v == np.cross(r, v)``.

    Examples
    --------
    >>> import numpy as np
    >>> r, v = np.array([1., 2, 3]), np.array([-1., 0.5, 2])
    >>> bool(np.allclose(skew(r) @ v, np.cross(r, v)))
    True
    """
    r = np.asarray(r, dtype=float)
    out = np.zeros(r.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2] = -r[..., 2], r[..., 1]
    out[..., 1, 0], out[..., 1, 2] = r[..., 2], -r[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -r[..., 1], r[..., 0]
    return out


def point_map(offset: np.ndarray) -> np.ndarray:
    """6x6 map from the motion [r; Θ] of a reference point to that of a point at ``offset``.

    ``L = [[I, -skew(offset)], [0, I]]``.  Its transpose maps a wrench
    [force; moment] applied at the point to the equivalent wrench at the reference.
    """
    out = np.eye(6)
    out[:3, 3:] = -skew(offset)
    return out


def inverse_point_map(offset: np.ndarray) -> np.ndarray:
    """Inverse of :func:`point_map` (the same map with the offset reversed)."""
    return point_map(-np.asarray(offset, dtype=float))
