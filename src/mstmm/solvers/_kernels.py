"""Compatibility alias: the compiled kernels live in `mstmm.solvers.riccati._kernels`."""

from .riccati._kernels import condense, count_pivots

__all__ = ["condense", "count_pivots"]
