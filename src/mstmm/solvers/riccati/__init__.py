"""MSTMM in Riccati (impedance) form: the stable default solver (see `solver`)."""

from .design_batch import BatchMember, DesignBatch
from .plan import Plan
from .solver import PlanSet, RiccatiSolver

__all__ = ["BatchMember", "DesignBatch", "Plan", "PlanSet", "RiccatiSolver"]
