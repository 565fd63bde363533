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

from ..errors import ModelError

__all__ = ["BASE", "DOFS", "Body", "Joint", "ModelSpec", "Mount", "Snubber", "Table",
           "TemperatureTable"]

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

    def __reduce__(self):  # mappingproxy does not pickle; rebuild from a dict
        return (Body, (self.name, self.mass, self.centroid, self.inertia, dict(self.points)))

    @property
    def mass_matrix(self) -> np.ndarray:
        """6x6 mass matrix at the centroid, DOF order (x, y, z, rx, ry, rz)."""
        m = np.zeros((6, 6))
        m[:3, :3] = self.mass * np.eye(3)
        m[3:, 3:] = self.inertia
        return m


@dataclass(frozen=True)
class Table:
    """Coefficients tabulated against frequency (rubber isolators).

    ``values[i]`` holds the 6 coefficients at ``frequency_hz[i]``.  Between
    points stiffness is interpolated log-log and loss factor linearly in
    log f; outside the table the end values hold.

    Notes
    -----
    Log-log interpolation of column d between rows i and i + 1 is
    k(f) = k_i (k_{i+1}/k_i)^t with t = ln(f/f_i)/ln(f_{i+1}/f_i): it needs every
    row of the column positive.  A column that is zero in every row (a DOF
    without stiffness, as in a 3-value table) stays zero.

    Examples
    --------
    >>> table = Table([10.0, 1000.0], [[1e5] * 6, [4e5] * 6])
    >>> round(float(table(np.array([100.0]), log_values=True)[0, 0]), 6)  # halfway in log f
    200000.0
    """

    frequency_hz: np.ndarray
    values: np.ndarray  # (npoints, 6)

    def __post_init__(self) -> None:
        object.__setattr__(self, "frequency_hz", _frozen(self.frequency_hz))
        object.__setattr__(self, "values", _frozen(self.values))

    def __call__(self, freq_hz: np.ndarray, log_values: bool) -> np.ndarray:
        """(nf, 6) interpolated coefficients.

        Raises
        ------
        ModelError
            With ``log_values``, for a column mixing positive and non-positive rows.
        """
        x = np.log(np.clip(freq_hz, self.frequency_hz[0], self.frequency_hz[-1]))
        xp = np.log(self.frequency_hz)
        if not log_values:
            return np.stack([np.interp(x, xp, self.values[:, d]) for d in range(6)], axis=-1)
        positive = self.values > 0
        absent = np.all(self.values == 0, axis=0)
        mixed = ~(np.all(positive, axis=0) | absent)
        if np.any(mixed):
            d = int(np.argmax(mixed))
            raise ModelError(f"column {d} of a stiffness table has non-positive rows "
                             f"{np.nonzero(~positive[:, d])[0].tolist()}; log-log interpolation "
                             "needs every row > 0 (or 0 in every row for a DOF without "
                             "stiffness)", "stiffness_table")
        logs = np.log(np.where(positive, self.values, 1.0))
        out = np.exp(np.stack([np.interp(x, xp, logs[:, d]) for d in range(6)], axis=-1))
        return np.where(absent, 0.0, out)


@dataclass(frozen=True)
class TemperatureTable:
    """Coefficients tabulated against temperature, optionally against frequency too.

    ``values[i]`` holds the 6 coefficients at ``temperature_c[i]`` (shape (nT, 6)), or,
    with ``frequency_hz``, a frequency table per temperature (shape (nT, nf, 6), indexed
    [temperature][frequency][dof]).  Between temperatures every value is interpolated
    linearly in temperature (:func:`mstmm.model.temperature.mount_at_temperature`); a
    temperature outside the table is refused unless ``hold`` (the end values hold).
    """

    temperature_c: np.ndarray
    values: np.ndarray
    frequency_hz: np.ndarray | None = None
    hold: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "temperature_c", _frozen(self.temperature_c))
        object.__setattr__(self, "values", _frozen(self.values))
        if self.frequency_hz is not None:
            object.__setattr__(self, "frequency_hz", _frozen(self.frequency_hz))

    def at(self, temperature_c: float) -> np.ndarray:
        """Values at one temperature, (6,) or (nf, 6); the caller checks the range."""
        t = np.clip(temperature_c, self.temperature_c[0], self.temperature_c[-1])
        i = int(np.clip(np.searchsorted(self.temperature_c, t, side="right") - 1, 0,
                        max(len(self.temperature_c) - 2, 0)))
        if len(self.temperature_c) == 1:
            return np.array(self.values[0])
        t0, t1 = self.temperature_c[i], self.temperature_c[i + 1]
        w = (t - t0) / (t1 - t0)
        return (1 - w) * self.values[i] + w * self.values[i + 1]


@dataclass(frozen=True)
class Snubber:
    """The stop a mount meets beyond its travel, per local translation axis x, y, z.

    Beyond the travel g on either side of an axis (penetration p = δ − g⁺ > 0 or
    p = δ + g⁻ < 0), the contact force along the axis is
    ``stiffness p + hardening p³ + damping δ̇``, added to the mount's own force, on the
    axes whose ``stiffness`` or ``hardening`` is positive (theory notes §8).  Used by
    time stepping and static overload; frequency-domain analyses keep the stop open.

    Attributes
    ----------
    stiffness : ndarray, shape (3,)
        Contact stiffness, N/m.
    damping : ndarray, shape (3,)
        Contact damping, N s/m (acts only while the stop is engaged).
    hardening : ndarray, shape (3,)
        Cubic term, N/m³.
    """

    stiffness: np.ndarray
    damping: np.ndarray
    hardening: np.ndarray

    def __post_init__(self) -> None:
        for name in ("stiffness", "damping", "hardening"):
            object.__setattr__(self, name, _frozen(getattr(self, name)))

    @property
    def axes(self) -> np.ndarray:
        """Whether each local axis x, y, z has a stop (a positive stiffness or hardening)."""
        return (self.stiffness > 0) | (self.hardening > 0)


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
        values has zero rotational coefficients.  With a stiffness table,
        ``stiffness`` holds its first row (used for static checks).
    loss_factor : ndarray, shape (6,)
        Hysteretic loss factor η: the dynamic stiffness is k (1 + iη) + iΩc.
    stiffness_table, loss_factor_table : Table, optional
        Frequency-dependent values replacing ``stiffness`` / ``loss_factor``.
    travel : ndarray, shape (3,), optional
        Free travel (sway space) along the mount's x, y, z, m, positive; None if not given.
        With ``travel_negative`` it is the travel on the positive side only.
    travel_negative : ndarray, shape (3,), optional
        Free travel on the negative side (deflection down to −travel_negative), m, when the
        model gives ``travel = {positive = ..., negative = ...}``; None: the same as
        ``travel``.
    snubber : Snubber, optional
        The stop met beyond the travel (time domain and overload only).
    damping_ratio : ndarray, shape (6,), optional
        The damping ratios ``damping`` was converted from (see
        :func:`mstmm.model.damping.damping_from_ratio`); None when ``damping`` was given.
    temperature_tables : mapping of str to TemperatureTable
        ``stiffness``, ``damping`` or ``loss_factor`` tabulated against temperature; the
        other fields hold their values at the model's temperature
        (``ModelSpec.temperature_c``).
    axes : ndarray, shape (3, 3), optional
        An oriented mount's local x, y, z (the rows, orthonormal and right-handed) in
        global axes; None for a mount along the global axes.  Every coefficient, table
        and ``travel`` then acts along the local axes: with A = ``axes`` the global
        stiffness of the translations is Aᵀ diag(k[:3]) A, and of the rotations
        Aᵀ diag(k[3:]) A (theory notes §8).

    Notes
    -----
    The mount's local deflection is ``local_map @ δ`` for a global relative motion δ
    (6-vector), so its global dynamic stiffness is ``local_mapᵀ diag(k̂) local_map``:
    the coefficients stay diagonal in local axes.
    """

    at: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    loss_factor: np.ndarray = field(default_factory=lambda: np.zeros(6))
    stiffness_table: Table | None = None
    loss_factor_table: Table | None = None
    travel: np.ndarray | None = None
    damping_ratio: np.ndarray | None = None
    axes: np.ndarray | None = None
    temperature_tables: Mapping[str, TemperatureTable] = field(default_factory=dict)
    travel_negative: np.ndarray | None = None
    snubber: Snubber | None = None

    def __post_init__(self) -> None:
        # a plain dict (a mappingproxy would not pickle to study workers)
        object.__setattr__(self, "temperature_tables", dict(self.temperature_tables))
        for name in ("at", "stiffness", "damping", "loss_factor"):
            object.__setattr__(self, name, _frozen(getattr(self, name)))
        for name in ("travel", "damping_ratio", "axes", "travel_negative"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, _frozen(getattr(self, name)))

    @property
    def frequency_dependent(self) -> bool:
        return self.stiffness_table is not None or self.loss_factor_table is not None

    @property
    def travel_sides(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(positive, negative) free travel per axis, m, both positive; None without travel."""
        if self.travel is None:
            return None
        negative = self.travel if self.travel_negative is None else self.travel_negative
        return self.travel, negative

    @property
    def oriented(self) -> bool:
        """Whether the mount has its own axes (``axes`` given)."""
        return self.axes is not None

    @property
    def local_map(self) -> np.ndarray:
        """6x6 map of a global relative motion [δr; δΘ] to the mount's local axes:
        blockdiag(A, A) with A = ``axes`` (the identity for a mount along global axes)."""
        out = np.eye(6)
        if self.axes is not None:
            out[:3, :3] = out[3:, 3:] = self.axes
        return out

    def dynamic_stiffness(self, omega: np.ndarray) -> np.ndarray:
        """Complex coefficients k(Ω)(1 + iη(Ω)) + iΩc, shape (nf, 6)."""
        omega = np.asarray(omega, dtype=float)
        hz = omega / (2 * np.pi)
        k = self.stiffness_table(hz, True) if self.stiffness_table else self.stiffness[None, :]
        eta = (self.loss_factor_table(hz, False) if self.loss_factor_table
               else self.loss_factor[None, :])
        return k * (1 + 1j * eta) + 1j * omega[:, None] * self.damping[None, :]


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
    """A validated model: bodies and joints in SI units, global frame.

    ``temperature_c`` is the temperature its mounts' values are evaluated at (None for a
    model without temperature tables, unless one was asked for); ``reference_temperature_c``
    the file's ``reference_temperature`` (the temperature used when none is given);
    ``operating_temperatures_c`` its ``operating_temperatures`` (increasing; where the
    report judges, :mod:`mstmm.model.operating`).
    """

    bodies: Mapping[str, Body]
    joints: tuple[Joint, ...]
    title: str = ""
    source: str = ""
    temperature_c: float | None = None
    reference_temperature_c: float | None = None
    #: Flexible beams (`mstmm.model.beams.BeamSpec`); their free ends are massless bodies.
    beams: tuple = ()
    operating_temperatures_c: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "bodies", MappingProxyType(dict(self.bodies)))
        object.__setattr__(self, "operating_temperatures_c",
                           tuple(float(t) for t in self.operating_temperatures_c))

    def __reduce__(self):  # mappingproxy does not pickle; rebuild from a dict
        return (ModelSpec, (dict(self.bodies), self.joints, self.title, self.source,
                            self.temperature_c, self.reference_temperature_c, self.beams,
                            self.operating_temperatures_c))

    @property
    def temperature_dependent(self) -> bool:
        """Whether any mount has a table against temperature."""
        return any(m.temperature_tables for j in self.joints for m in j.mounts)

    @property
    def has_snubbers(self) -> bool:
        """Whether any mount declares a snubber (a stop beyond its travel)."""
        return any(m.snubber is not None for j in self.joints for m in j.mounts)


def dof_is_rotation(name: str) -> bool:
    """Whether the DOF that ends a name (``base.rx``, ``BODY[.POINT].DOF``) is a rotation.

    >>> dof_is_rotation("platform.acc1.rz"), dof_is_rotation("base.y")
    (True, False)
    """
    from ..errors import SelectionError
    dof = name.rsplit(".", 1)[-1]
    if dof not in DOFS:
        raise SelectionError(f"cannot read the DOF of {name!r}; end it with one of "
                             f"{', '.join(DOFS)}")
    return DOFS.index(dof) >= 3
