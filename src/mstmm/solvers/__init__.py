"""Solvers: MSTMM (Riccati and plain forms) and the Newton–Euler reference."""

from .newton_euler import NewtonEulerModel
from .plain import PlainSolver
from .riccati import BatchMember, DesignBatch, RiccatiSolver

__all__ = ["BatchMember", "DesignBatch", "NewtonEulerModel", "PlainSolver", "RiccatiSolver"]
