"""Solvers: MSTMM (Riccati and plain forms) and the Newton–Euler reference."""

from .newton_euler import NewtonEulerModel
from .plain import PlainSolver
from .riccati import DesignBatch, RiccatiSolver

__all__ = ["DesignBatch", "NewtonEulerModel", "PlainSolver", "RiccatiSolver"]
