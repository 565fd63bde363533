"""Geometry of the 3D views: inertia-equivalent boxes, mounts, springs, the base plate.

Pure numpy, shared by the plotly and matplotlib drawings of the model and of
its mode shapes.  Everything is in metres, global axes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..model.spec import BASE, ModelSpec

#: Smallest box side, as a fraction of the body's largest side (see :func:`inertia_box`).
MIN_SIDE_FRACTION = 0.05
#: Largest displacement of an animated or drawn mode shape, as a fraction of the model size.
MODE_SCALE_FRACTION = 0.10

# Corner k of the unit box has signs (±1, ±1, ±1) from the bits of k.
CORNER_SIGNS = np.array([[1 if k & 1 else -1, 1 if k & 2 else -1, 1 if k & 4 else -1]
                         for k in range(8)], dtype=float)
# Two triangles per face (i, j, k vertex indices), outward order not needed for drawing.
BOX_TRIANGLES = np.array([[0, 1, 3], [0, 3, 2], [4, 5, 7], [4, 7, 6], [0, 1, 5], [0, 5, 4],
                          [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 3, 7], [1, 7, 5]])
BOX_FACES = np.array([[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4],
                      [1, 3, 7, 5]])
BOX_EDGES = np.array([[0, 1], [2, 3], [4, 5], [6, 7], [0, 2], [1, 3], [4, 6], [5, 7],
                      [0, 4], [1, 5], [2, 6], [3, 7]])


@dataclass(frozen=True)
class Box:
    """The homogeneous box with a body's mass and principal moments.

    Attributes
    ----------
    centroid : ndarray, shape (3,)
    axes : ndarray, shape (3, 3)
        Principal axes as columns (right-handed).
    sides : ndarray, shape (3,)
        Side lengths along the principal axes, m.
    moments : ndarray, shape (3,)
        Principal moments, kg m², ascending.
    clipped : bool
        Whether a side was raised to :data:`MIN_SIDE_FRACTION` of the largest.
    """

    centroid: np.ndarray
    axes: np.ndarray
    sides: np.ndarray
    moments: np.ndarray
    clipped: bool


def inertia_box(mass: float, centroid: np.ndarray, inertia: np.ndarray) -> Box:
    """The box a × b × c with the same mass and principal moments as a rigid body.

    Notes
    -----
    A homogeneous box of mass m has I₁ = m(b² + c²)/12, I₂ = m(a² + c²)/12,
    I₃ = m(a² + b²)/12 about its principal axes, so
    a² = 6(I₂ + I₃ − I₁)/m and likewise for b and c.  A physical body has
    I₁ ≤ I₂ + I₃ (the triangle inequality of inertia), so each square is
    ≥ 0; a flat or rod-like body (or a tensor that breaks the inequality)
    would give a side ≤ 0, so every side is raised to at least
    :data:`MIN_SIDE_FRACTION` of the largest one and the box is marked
    ``clipped``: its moments then exceed the body's slightly.

    Examples
    --------
    >>> box = inertia_box(12.0, np.zeros(3), np.diag([5.0, 10.0, 13.0]))
    >>> box.sides.round(12).tolist()
    [3.0, 2.0, 1.0]
    """
    moments, axes = np.linalg.eigh(0.5 * (inertia + inertia.T))
    if np.linalg.det(axes) < 0:
        axes[:, 2] *= -1
    if mass == 0:  # a beam's free end (a massless node): a point
        return Box(np.asarray(centroid, float), axes, np.zeros(3), moments, False)
    squares = 6.0 / mass * (moments.sum() - 2 * moments)
    largest = np.sqrt(max(squares.max(), 0.0))
    floor = (MIN_SIDE_FRACTION * largest) ** 2
    clipped = bool(np.any(squares < floor))
    sides = np.sqrt(np.maximum(squares, floor))
    return Box(np.asarray(centroid, float), axes, sides, moments, clipped)


@dataclass(frozen=True)
class MountGeometry:
    """One mount drawn as a marker at its point and a spring between its two bodies."""

    label: str            # joints.J or joints.J.mounts[i]
    joint: str
    connects: tuple[str, str]
    at: np.ndarray
    stiffness: np.ndarray  # (6,), N/m then N m/rad


@dataclass(frozen=True)
class Geometry:
    """Everything the 3D views draw, undeformed, in metres.

    Attributes
    ----------
    bodies : tuple of str
    boxes : tuple of Box
    corners : ndarray, shape (nbodies, 8, 3)
    mounts : tuple of MountGeometry
    points : tuple of (body, name, ndarray)
        Named points.
    plate : ndarray, shape (4, 3)
        Corners of the base plate.
    normal : ndarray, shape (3,)
        Unit normal of the plate, pointing to the model ("up" in the views).
    size : float
        Diagonal of the bounding box of boxes, mounts, points and beams, m.
    beams : ndarray, shape (nbeams, 2, 3)
        Start and end of each flexible beam's axis (empty without beams).
    """

    bodies: tuple[str, ...]
    boxes: tuple[Box, ...]
    corners: np.ndarray
    mounts: tuple[MountGeometry, ...]
    points: tuple[tuple[str, str, np.ndarray], ...]
    plate: np.ndarray
    normal: np.ndarray
    size: float
    beams: np.ndarray = field(default_factory=lambda: np.zeros((0, 2, 3)))

    def centroids(self) -> np.ndarray:
        return np.array([box.centroid for box in self.boxes])


def model_geometry(spec: ModelSpec) -> Geometry:
    """Boxes, mounts, named points and the base plate of a model.

    The plate lies in the plane of the base mounts when they span one (three
    or more, not collinear); otherwise it is normal to the global axis along
    which the model's centre lies farthest from the base mounts (y if they
    coincide), through the base mount nearest the model.  It covers the
    model's footprint plus 15%.
    """
    names = tuple(spec.bodies)
    boxes = tuple(inertia_box(b.mass, b.centroid, b.inertia) for b in spec.bodies.values())
    corners = np.array([box.centroid + (CORNER_SIGNS * box.sides / 2) @ box.axes.T
                        for box in boxes])
    mounts = tuple(
        MountGeometry(f"joints.{j.name}" if len(j.mounts) == 1 else f"joints.{j.name}.mounts[{i}]",
                      j.name, j.connects, np.asarray(m.at, float), np.asarray(m.stiffness, float))
        for j in spec.joints for i, m in enumerate(j.mounts))
    points = tuple((name, point, np.asarray(at, float))
                   for name, body in spec.bodies.items() for point, at in body.points.items())
    cloud = np.vstack([corners.reshape(-1, 3), np.reshape([m.at for m in mounts], (-1, 3)),
                       np.reshape([p for _, _, p in points], (-1, 3)),
                       np.reshape([[b.start, b.end] for b in spec.beams], (-1, 3))])
    size = float(np.linalg.norm(cloud.max(axis=0) - cloud.min(axis=0)))
    base_points = np.array([m.at for m in mounts if BASE in m.connects])
    plate, normal = _base_plate(base_points, cloud, size)
    beams = np.array([[b.start, b.end] for b in spec.beams], float).reshape(-1, 2, 3)
    return Geometry(names, boxes, corners, mounts, points, plate, normal, size, beams)


def _base_plate(base_points: np.ndarray, cloud: np.ndarray, size: float):
    centre = cloud.mean(axis=0)
    anchor = base_points.mean(axis=0) if len(base_points) else cloud.min(axis=0)
    normal = None
    if len(base_points) >= 3:
        _, s, vt = np.linalg.svd(base_points - anchor)
        if s[1] > 1e-6 * s[0] and s[2] <= 1e-6 * s[0]:
            normal = vt[2]
    if normal is None:
        offset = centre - anchor
        axis = int(np.argmax(np.abs(offset))) if np.abs(offset).max() > 1e-9 * size else 1
        normal = np.eye(3)[axis]
    if normal @ (centre - anchor) < 0:
        normal = -normal
    normal = np.where(np.abs(normal) < 1e-12, 0.0, normal)
    normal = normal / np.linalg.norm(normal)
    height = min(base_points @ normal) if len(base_points) else float(cloud.min(axis=0) @ normal)
    # An in-plane basis and the footprint of everything, projected on the plate.
    u = np.cross(normal, np.eye(3)[int(np.argmin(np.abs(normal)))])
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    cu, cv = cloud @ u, cloud @ v
    margin = 0.15 * max(cu.max() - cu.min(), cv.max() - cv.min(), 1e-3 * size)
    # At least half the model's size across: a model standing on its plate (a cantilever
    # beam from a wall) has no footprint, and the plate would leave the view flat.
    half = 0.25 * size
    mid_u, mid_v = 0.5 * (cu.max() + cu.min()), 0.5 * (cv.max() + cv.min())
    lo_u, hi_u = min(cu.min() - margin, mid_u - half), max(cu.max() + margin, mid_u + half)
    lo_v, hi_v = min(cv.min() - margin, mid_v - half), max(cv.max() + margin, mid_v + half)
    plate = np.array([height * normal + a * u + b * v
                      for a, b in ((lo_u, lo_v), (hi_u, lo_v), (hi_u, hi_v), (lo_u, hi_v))])
    return plate, normal


def displaced(points: np.ndarray, centroid: np.ndarray, motion: np.ndarray) -> np.ndarray:
    """Points of a rigid body moved by a small motion (u, θ) of its centroid.

    p' = p + u + θ × (p − c): the small-rotation kinematics of the shapes.
    ``points`` (..., 3), ``centroid`` (3,) and ``motion`` (6,) broadcast.
    """
    motion = np.asarray(motion, float)
    return points + motion[..., None, :3] + np.cross(motion[..., None, 3:], points - centroid)


def mount_ends(geometry: Geometry, motion: np.ndarray | None = None) -> np.ndarray:
    """Spring polylines: centroid a, point on a, point on b, centroid b.

    A base end is the mount point projected on the base plate (fixed); with
    ``motion`` (..., nbodies, 6), body ends move with their bodies, so the
    middle segment shows the mount's deflection.

    Returns
    -------
    ndarray, shape (..., nmounts, 4, 3)
    """
    index = {name: i for i, name in enumerate(geometry.bodies)}
    nbodies = len(geometry.bodies)
    motion = np.zeros((nbodies, 6)) if motion is None else np.asarray(motion, float)
    at = np.array([m.at for m in geometry.mounts]).reshape(-1, 3)
    height = geometry.plate[0] @ geometry.normal
    foot = at - (at @ geometry.normal - height)[:, None] * geometry.normal
    # Body nbodies is the base: a zero motion and the foot as its "centroid".
    padded = np.concatenate([motion, np.zeros(motion.shape[:-2] + (1, 6))], axis=-2)
    centroids = np.vstack([geometry.centroids(), np.zeros((1, 3))])
    ends = []
    for side in (0, 1):
        body = np.array([index.get(m.connects[side], nbodies) for m in geometry.mounts], int)
        centre = np.where((body == nbodies)[:, None], foot, centroids[body])
        u, theta = padded[..., body, :3], padded[..., body, 3:]
        ends.append((centre + u, at + u + np.cross(theta, at - centre)))
    (c_a, p_a), (c_b, p_b) = ends
    return np.stack([c_a, p_a, p_b, c_b], axis=-2)


def mode_scale(geometry: Geometry, shape: np.ndarray) -> float:
    """Factor making a shape's largest displacement :data:`MODE_SCALE_FRACTION` of the model.

    The largest displacement |u + θ × r| is taken over the box corners and
    the mount points of each body, so a rotation of a large body is as
    visible as a translation of a small one.
    """
    corners = displaced(geometry.corners, geometry.centroids()[:, None], shape)
    ends = mount_ends(geometry, shape) - mount_ends(geometry)
    largest = max(float(np.linalg.norm(corners - geometry.corners, axis=-1).max()),
                  float(np.linalg.norm(ends, axis=-1).max(initial=0.0)))
    return MODE_SCALE_FRACTION * geometry.size / largest if largest > 0 else 0.0


def display_unit(geometry: Geometry) -> tuple[str, float]:
    """("mm", 1e3) for models smaller than 2 m, else ("m", 1.0)."""
    return ("mm", 1e3) if geometry.size < 2.0 else ("m", 1.0)


def stiffness_text(stiffness: np.ndarray) -> str:
    """Hover text of a mount's six stiffnesses, with units."""
    t, r = stiffness[:3], stiffness[3:]
    text = "k = [" + ", ".join(f"{v:.3g}" for v in t) + "] N/m"
    if np.any(r):
        text += "<br>k_rot = [" + ", ".join(f"{v:.3g}" for v in r) + "] N·m/rad"
    return text
