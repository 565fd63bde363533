"""Refuse models whose stiffness-to-mass ratios span more than double precision resolves.

For the fixed-base undamped problem K φ = λ M φ, each unit vector e_i of a body DOF
(at its centroid, global axes) gives a Rayleigh quotient R_i = K_ii / M_ii, and
every Rayleigh quotient lies between the extreme eigenvalues, so

    λ_max / λ_min  ≥  max_i R_i / min_i R_i        (over the R_i > 0).

The diagonal of K is summed mount by mount without assembling K: a mount of
stiffness k (global axes) at p on a body with centroid c, r = p − c, adds k_x,
k_y, k_z to the translations and, about x, k_rx + k_y r_z² + k_z r_y² (and
cyclically about y and z).  M_ii is the mass or the diagonal moment of inertia.

When that lower bound exceeds :data:`MAX_STIFFNESS_SPREAD` (1e14: frequencies 1e7
apart) the eigenvalues span more than double precision resolves: an eigenvalue
solver's error is about ε λ_max (ε = 1.1e-16), at least 1 % of the lowest ones.
Measured here: a 1e-30 kg body beside 1 kg ones gave dense Newton–Euler modes
6 % off, and spurious MSTMM modes near 1e14 Hz.  Such a model is a unit slip
(a mass of 1e-30 kg, a stiffness in N/mm written as N/m x 1e9) far more often
than a design, so it is refused with the two DOFs that set the spread.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from ..errors import ModelError
from .spec import BASE, DOFS, Body, Joint

__all__ = ["MAX_STIFFNESS_SPREAD", "check_conditioning", "diagonal_ratios"]

#: Largest ratio of the DOFs' stiffness-to-mass ratios K_ii / M_ii accepted.
MAX_STIFFNESS_SPREAD = 1e14


def diagonal_ratios(bodies: Mapping[str, Body], joints: tuple[Joint, ...]) -> np.ndarray | None:
    """K_ii / M_ii of every body DOF, shape (nbodies, 6), in (rad/s)^2 (module notes);
    None for a model without bodies or mounts.  Entries with K_ii = 0 are 0."""
    names = list(bodies)
    if not names:
        return None
    index = {name: i for i, name in enumerate(names)}
    centroid = np.array([bodies[n].centroid for n in names])
    diagonal_mass = np.array([[bodies[n].mass] * 3 + list(np.diag(bodies[n].inertia))
                              for n in names])
    owners, points, values = [], [], []
    for joint in joints:
        for body in joint.connects:
            if body == BASE:
                continue
            for mount in joint.mounts:
                owners.append(index[body])
                points.append(mount.at)
                values.append(mount.stiffness)
    if not owners:
        return None
    owner, k = np.array(owners), np.array(values)
    r2 = (np.array(points) - centroid[owner]) ** 2
    stiffness = np.zeros_like(diagonal_mass)
    np.add.at(stiffness, owner, np.column_stack([
        k[:, :3],
        k[:, 3] + k[:, 1] * r2[:, 2] + k[:, 2] * r2[:, 1],
        k[:, 4] + k[:, 0] * r2[:, 2] + k[:, 2] * r2[:, 0],
        k[:, 5] + k[:, 0] * r2[:, 1] + k[:, 1] * r2[:, 0]]))
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        return stiffness / diagonal_mass


def check_conditioning(bodies: Mapping[str, Body], joints: tuple[Joint, ...]) -> None:
    """Raise :class:`ModelError` if the model's K_ii / M_ii span more than
    :data:`MAX_STIFFNESS_SPREAD` (module notes).

    Examples
    --------
    >>> from mstmm.model import parse_model
    >>> body = {"centroid": [0, 0, 0], "inertia": [1e-3] * 3}
    >>> spring = {"connects": ["base", "b"], "at": [0, 0, 0], "stiffness": [1e5] * 6}
    >>> _ = parse_model({"bodies": {"b": {"mass": 1.0, **body}}, "joints": {"j": spring}})
    >>> try:
    ...     parse_model({"bodies": {"b": {"mass": 1e-30, **body}}, "joints": {"j": spring}})
    ... except ModelError as exc:
    ...     print(exc.path)
    bodies.b.mass
    """
    names = list(bodies)
    ratio = diagonal_ratios(bodies, joints)
    if ratio is None:
        return
    diagonal_mass = np.array([[bodies[n].mass] * 3 + list(np.diag(bodies[n].inertia))
                              for n in names])
    positive = np.isfinite(ratio) & (ratio > 0)
    if not positive.any():
        return
    values = np.where(positive, ratio, np.nan)
    high = np.unravel_index(np.nanargmax(values), values.shape)
    low = np.unravel_index(np.nanargmin(values), values.shape)
    spread = values[high] / values[low]
    if not spread > MAX_STIFFNESS_SPREAD:
        return
    # Blame the end farther (in decades) from the median DOF, the outlier; in a tie the
    # stiff end, since a light mass is the commoner slip.
    median = np.nanmedian(np.log10(values))
    below, above = median - np.log10(values[low]), np.log10(values[high]) - median
    outlier = low if below > above + 1 else high
    body, dof = names[outlier[0]], DOFS[outlier[1]]
    key = "mass" if outlier[1] < 3 else "inertia"
    given = (f"mass {bodies[body].mass:.3g} kg" if key == "mass" else
             f"moment of inertia {diagonal_mass[outlier]:.3g} kg m^2 about {dof[1]}")

    other = low if outlier == high else high

    def hz(where) -> str:
        return f"{np.sqrt(values[where]) / (2 * np.pi):.3g} Hz"

    raise ModelError(
        f"this body's {given} on its mounts puts its {dof} motion near {hz(outlier)} "
        f"(sqrt(k/m)/2pi), while {names[other[0]]}.{DOFS[other[1]]} is near {hz(other)}: "
        f"stiffness-to-mass ratios {spread:.2g} apart (more than {MAX_STIFFNESS_SPREAD:g}) "
        "are beyond double precision, whose modes would be rounding noise; check the units "
        f"of this {key} and of the stiffness", f"bodies.{body}.{key}")
