"""Oriented mounts: reading ``axes`` / ``axis`` and rotating a mount's axes.

Keys (see :mod:`mstmm.model.mounts`)::

    axes = [[1, 0, 0], [0, 0.6, 0.8], [0, -0.8, 0.6]]   # rows: local x, y, z in global axes
    axis = [0, 1, 1]                                    # local z only (any length)
    stiffness = {axial = "2e5 N/m", radial = "5e4 N/m"} # with axis: k = [radial, radial, axial]

``axes`` must be orthonormal and right-handed to 1e-6 (so that six typed
digits suffice); the rows are then made exactly orthonormal (the nearest
rotation, by polar decomposition), so the model never carries a slightly
non-rigid map.  With ``axis`` only the local z is fixed: the mount must be
axisymmetric (equal x and y values), and the orientation of its radial plane
then does not change any result, so the one :func:`axes_from_axis` picks is as
good as any.
"""

from __future__ import annotations

import numbers
from typing import Any, Mapping

import numpy as np

from ..errors import ModelError
from ..units import to_si
from ._checks import describe

__all__ = ["AXIAL_KEYS", "ORTHONORMAL_TOLERANCE", "axes_from_axis", "axisymmetric_form",
           "check_axisymmetric", "parse_axes", "parse_axis", "rotate_axes"]

#: max |A Aᵀ − I| accepted for ``axes`` before the rows are made exactly orthonormal.
ORTHONORMAL_TOLERANCE = 1e-6
#: Keys of the axisymmetric form {axial = ..., radial = ...}.
AXIAL_KEYS = {"axial", "radial"}


def parse_axes(value: Any, path: str) -> np.ndarray:
    """3 orthonormal right-handed rows (local x, y, z in global axes), shape (3, 3)."""
    if (not isinstance(value, list) or len(value) != 3
            or not all(isinstance(row, list) and len(row) == 3 for row in value)):
        raise ModelError("expected three rows [[xx, xy, xz], [yx, yy, yz], [zx, zy, zz]]: "
                         f"the mount's local x, y and z in global axes, got {describe(value)}",
                         path)
    a = np.array([[to_si(v, "dimensionless", f"{path}[{i}][{j}]") for j, v in enumerate(row)]
                  for i, row in enumerate(value)])
    error = float(np.max(np.abs(a @ a.T - np.eye(3))))
    det = float(np.linalg.det(a))
    if not error <= ORTHONORMAL_TOLERANCE:
        raise ModelError(f"the rows are not orthonormal: max |A Aᵀ − I| = {error:.3g} "
                         f"(tolerance {ORTHONORMAL_TOLERANCE:g}); give unit rows at right "
                         "angles (write more digits), or axis = [...] for an axisymmetric "
                         "mount", path)
    if det < 0:
        raise ModelError(f"the rows are left-handed (det = {det:.6g}); local z must be "
                         "x × y: negate one row or swap two", path)
    # Nearest rotation: the polar factor U Vᵀ (exact to rounding, det +1 here).
    u, _, vt = np.linalg.svd(a)
    return u @ vt


def parse_axis(value: Any, path: str) -> np.ndarray:
    """The local axes of an axisymmetric mount whose local z is ``value`` (normalised)."""
    if not isinstance(value, list) or len(value) != 3:
        raise ModelError(f"expected a direction [ax, ay, az] (any length), got "
                         f"{describe(value)}", path)
    n = np.array([to_si(v, "dimensionless", f"{path}[{i}]") for i, v in enumerate(value)])
    norm = float(np.linalg.norm(n))
    if not (np.isfinite(norm) and norm > 0):
        raise ModelError(f"the axis {n.tolist()} has no direction (zero length); give the "
                         "mount's axial direction, e.g. [0, 0, 1]", path)
    return axes_from_axis(n / norm)


def axes_from_axis(axis: np.ndarray) -> np.ndarray:
    """A right-handed frame with local z along the unit ``axis``.

    Local x is the global axis least aligned with ``axis``, made normal to it;
    y = z × x.  For an axisymmetric mount any such frame gives the same results.

    >>> a = axes_from_axis(np.array([0.0, 0.0, 1.0]))
    >>> a.tolist()
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    """
    z = np.asarray(axis, dtype=float)
    e = np.eye(3)[int(np.argmin(np.abs(z)))]
    x = e - (e @ z) * z
    x /= np.linalg.norm(x)
    return np.array([x, np.cross(z, x), z])


def axisymmetric_form(value: Any, path: str, has_axis: bool) -> Any:
    """``{axial = a, radial = r}`` as the list [r, r, a]; other values unchanged."""
    if not (isinstance(value, Mapping) and AXIAL_KEYS & set(value)):
        return value
    if not has_axis:
        raise ModelError("{axial = ..., radial = ...} needs the mount's axis: add "
                         "axis = [ax, ay, az]", path)
    unknown = set(value) - AXIAL_KEYS
    missing = AXIAL_KEYS - set(value)
    if unknown or missing:
        what = (f"unknown key {sorted(unknown)[0]!r}" if unknown
                else f"missing key {sorted(missing)[0]!r}")
        raise ModelError(f"{what}; the axisymmetric form is {{axial = ..., radial = ...}}",
                         path)
    for key in ("axial", "radial"):
        if isinstance(value[key], bool) or not isinstance(value[key], (numbers.Real, str)):
            raise ModelError(f"expected one value, got {describe(value[key])}",
                             f"{path}.{key}")
    return [value["radial"], value["radial"], value["axial"]]


def check_axisymmetric(values: np.ndarray, path: str, key: str) -> None:
    """With ``axis`` only local z is fixed: x and y (and rx and ry) values must agree."""
    values = np.atleast_2d(values)
    for a, b in ((0, 1), (3, 4)):
        if b < values.shape[1] and not np.allclose(values[:, a], values[:, b], rtol=1e-12,
                                                    atol=0):
            raise ModelError(
                f"with axis = [...] only the local z is fixed, so the mount must be "
                f"axisymmetric, but its {key} differs along local x and y "
                f"({values[0, a]:g} and {values[0, b]:g}); give {key} = {{axial = ..., "
                "radial = ...}, or axes = [[...], [...], [...]] for a mount whose radial "
                "values differ", path)


def rotate_axes(axes: np.ndarray | None, angles: np.ndarray) -> np.ndarray:
    """Axes turned by ``angles`` (rad, ..., 3) about the mount's own x, then y, then z.

    With A the rows of ``axes`` (the identity for a mount along global axes) and
    R = Rx(θx) Ry(θy) Rz(θz) the rotation in the mount's frame, the new rows are
    Rᵀ A: the mount turns rigidly about its own axes through its point.

    >>> a = rotate_axes(None, np.array([0.0, 0.0, np.pi / 2]))
    >>> np.round(a, 12).tolist()[0]   # local x turned to global y
    [0.0, 1.0, 0.0]
    """
    angles = np.asarray(angles, dtype=float)
    base = np.eye(3) if axes is None else np.asarray(axes, dtype=float)
    c, s = np.cos(angles), np.sin(angles)

    def turn(i: int) -> np.ndarray:  # right-handed rotation about axis i
        j, k = (i + 1) % 3, (i + 2) % 3
        r = np.zeros((*angles.shape[:-1], 3, 3))
        r[..., i, i] = 1.0
        r[..., j, j] = r[..., k, k] = c[..., i]
        r[..., j, k], r[..., k, j] = -s[..., i], s[..., i]
        return r

    rotation = turn(0) @ turn(1) @ turn(2)
    return np.swapaxes(rotation, -1, -2) @ base
