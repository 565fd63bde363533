"""What an analysis needs from a model, as protocols (so studies need not use the facade)."""

from __future__ import annotations

from typing import Protocol, Sequence

import numpy as np

__all__ = ["SupportsBaseResponse", "SupportsFrf"]


class SupportsBaseResponse(Protocol):
    """A solver of centroid motions per unit base motion (`RiccatiSolver`, `BatchMember`)."""

    def base_response(self, omega: np.ndarray, damped: bool = True,
                      bodies: Sequence[str] | None = None,
                      columns: Sequence[int] = ...) -> np.ndarray:
        """(nf, nbodies, 6, ncolumns) centroid motion per unit base DOF motion."""


class SupportsFrf(Protocol):
    """Anything with the `Model.frf` signature."""

    def frf(self, freq_hz, excite: str, response, method: str = ...,
            quantity: str = ..., per: str | None = ...,
            squeeze: bool | None = ...) -> np.ndarray:
        """Complex FRFs, (nf,) for a string response, (nf, nresp) for a sequence."""
