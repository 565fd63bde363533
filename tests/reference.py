"""A 30-digit Newton–Euler reference (mpmath) for the few checks where double
precision Newton–Euler is itself not accurate enough to judge MSTMM."""

from __future__ import annotations

import mpmath
import numpy as np


def exact_base_response(model, freq_hz: float, column: int, digits: int = 30) -> np.ndarray:
    """Centroid motion (nbodies, 6) per unit base DOF ``column``, solved in ``digits`` digits."""
    ne = model.newton_euler
    with mpmath.workdps(digits):
        w = 2 * mpmath.pi * mpmath.mpf(freq_hz)
        dynamic = (mpmath.matrix(ne.stiffness.tolist()) - w**2 * mpmath.matrix(ne.mass.tolist())
                   + 1j * w * mpmath.matrix(ne.damping.tolist()))
        rhs = mpmath.matrix((ne.base_stiffness[:, column]
                             + 0j).tolist()) + 1j * w * mpmath.matrix(
            ne.base_damping[:, column].tolist())
        x = mpmath.lu_solve(dynamic, rhs)
        return np.array([complex(v) for v in x]).reshape(-1, 6)
