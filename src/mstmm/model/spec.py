"""Validated, immutable model objects in SI units.

These classes hold data only.  They are built by :mod:`mstmm.model.schema`
from a TOML file or a dictionary; every later layer reads them and none
writes them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Mapping

import numpy as np

__all__ = ["BASE", "DOFS", "Body", "Mount", "Joint", "ModelSpec"]

#: Reserved name of the vehicle: a rigid body whose motion is prescribed at the origin.
BASE = "base"
#: Degree-of-freedom names, in the order used by every 6-vector in the package.
DOFS = ("x", "y", "z", "rx", "ry", "rz")


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.array(array, dtype=float)
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class Body:
    """A rigid body.

    Attributes
    ----------
    name : str
    mass : float
        kg, positive.
    centroid : ndarray, shape (3,)
        Mass centre in the global frame, m.
    inertia : ndarray, shape (3, 3)
        Inertia tensor about the centroid in global axes, kg m^2 (SPD).
    points : mapping of str to ndarray, shape (3,)
        Named global points used as response locations.
    """

    name: str
    mass: float
    centroid: np.ndarray
    inertia: np.ndarray
    points: Mapping[str, np.ndarray] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "centroid", _frozen(self.centroid))
        object.__setattr__(self, "inertia", _frozen(self.inertia))
        object.__setattr__(self, "points",
                           MappingProxyType({k: _frozen(v) for k, v in self.points.items()}))

    @property
    def mass_matrix(self) -> np.ndarray:
        """6x6 mass matrix at the centroid, DOF order (x, y, z, rx, ry, rz)."""
        m = np.zeros((6, 6))
        m[:3, :3] = self.mass * np.eye(3)
        m[3:, 3:] = self.inertia
        return m


@dataclass(frozen=True)
class Mount:
    """One zero-length point spring-damper.

    Attributes
    ----------
    at : ndarray, shape (3,)
        Global position, m.
    stiffness, damping : ndarray, shape (6,)
        Diagonal translational (N/m, N s/m) then rotational (N m/rad,
        N m s/rad) coefficients in global axes.  A mount given with three
        values has zero rotational coefficients.
    """

    at: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray

    def __post_init__(self) -> None:
        for name in ("at", "stiffness", "damping"):
            object.__setattr__(self, name, _frozen(getattr(self, name)))


@dataclass(frozen=True)
class Joint:
    """An elastic connection between two bodies (either may be ``base``).

    A single spring-damper is a joint with one six-value mount; an isolator
    group has several.  ``reference`` is the point at which the joint's
    equivalent 6x6 stiffness is expressed (the spring's position, or the
    mean of the mount positions).
    """

    name: str
    connects: tuple[str, str]
    mounts: tuple[Mount, ...]
    reference: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "reference", _frozen(self.reference))

    def other(self, body: str) -> str:
        """Return the body at the other end of this joint from ``body``."""
        a, b = self.connects
        return b if body == a else a

    @property
    def to_base(self) -> bool:
        return BASE in self.connects


@dataclass(frozen=True)
class ModelSpec:
    """A validated model: bodies and joints in SI units, global frame."""

    bodies: Mapping[str, Body]
    joints: tuple[Joint, ...]
    title: str = ""
    source: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "bodies", MappingProxyType(dict(self.bodies)))
