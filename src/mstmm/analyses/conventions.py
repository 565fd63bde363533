"""The facade's two conventions: what an FRF is per, and when a response axis is dropped."""

from __future__ import annotations

from typing import Sequence

import numpy as np

__all__ = ["default_per", "squeeze_responses"]


def default_per(quantity: str, per: str | None) -> str:
    """``per`` as given, else acceleration per acceleration for ``quantity="acceleration"``
    (the transmissibility, as the CLI's ``frf --quantity acceleration``), else displacement.

    >>> default_per("acceleration", None), default_per("displacement", None)
    ('acceleration', 'displacement')
    >>> default_per("acceleration", "displacement")
    'displacement'
    """
    if per is not None:
        return per
    return "acceleration" if quantity == "acceleration" else "displacement"


def squeeze_responses(values: np.ndarray, response: str | Sequence[str],
                      squeeze: bool | None) -> np.ndarray:
    """Drop the response axis (axis 1) by the one rule of the API.

    ``squeeze=None``: drop it when ``response`` is a string; ``True``: drop it when it has
    length one; ``False``: keep it.

    >>> v = np.zeros((4, 1))
    >>> squeeze_responses(v, "a.y", None).shape, squeeze_responses(v, ["a.y"], None).shape
    ((4,), (4, 1))
    >>> squeeze_responses(v, ["a.y"], True).shape, squeeze_responses(v, "a.y", False).shape
    ((4,), (4, 1))
    """
    drop = isinstance(response, str) if squeeze is None else (squeeze and values.shape[1] == 1)
    return values[:, 0] if drop else values
