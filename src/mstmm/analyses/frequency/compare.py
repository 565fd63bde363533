"""One definition of how far two solutions of the same quantity are apart."""

from __future__ import annotations

import numpy as np

__all__ = ["max_relative_difference"]


def max_relative_difference(values: np.ndarray, reference: np.ndarray) -> float:
    """max |values − reference| / |reference|, with each column's floor at 1e-12 of its
    largest |reference| (so a zero of the reference does not divide by zero).

    >>> d = max_relative_difference(np.array([[1.0, 2.0]]), np.array([[1.0, 2.0 + 2e-9]]))
    >>> bool(abs(d - 1e-9) < 1e-15)
    True
    """
    values, reference = np.asarray(values), np.asarray(reference)
    if values.ndim == 1:
        values, reference = values[:, None], reference[:, None]
    scale = np.abs(reference).max(axis=0, keepdims=True)
    floor = np.maximum(np.abs(reference), 1e-12 * scale)
    return float(np.max(np.abs(values - reference) / np.where(floor > 0, floor, 1.0)))
