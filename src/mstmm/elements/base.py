"""Base class of the element library."""

from __future__ import annotations

import abc

import numpy as np

__all__ = ["Element"]


class Element(abc.ABC):
    """An MSTMM element: maps the state at its input end(s) to its output end.

    Every element returns its transfer matrices as stacks with frequency on
    axis 0, shape ``(nf, 12, 12)``, for angular frequencies ``omega`` in rad/s.
    """

    @abc.abstractmethod
    def transfer_matrix(self, omega: np.ndarray) -> np.ndarray:
        """Transfer matrix from the (main) input to the output, shape (nf, 12, 12)."""
