"""Static stiffness of each isolator group about the centre of mass it carries.

A joint between bodies A and B carries the bodies on its far side from the base
(the rule of :mod:`mstmm.model.damping`).  Its mounts, each a point spring at p_i
with global stiffness K_i = L_iᵀ diag(k_i) L_i (L_i the mount's ``local_map``), act
on a rigid motion (u, θ) of the carried side about a point c through the
deflection u + θ × (c → p_i), so that about c

    K(c) = Σ_i T_iᵀ K_i T_i,   T_i = [[I, −[p_i − c]×], [0, I]],

written [[K_tt, K_tr], [K_trᵀ, K_rr]] (forces per translation, forces per rotation,
moments per rotation).  The static stiffness is used (``Mount.stiffness``: the first
row of a stiffness table).  Moving the point changes only the coupling and the
rotations: K_tr(c') = K_tr(c) + K_tt [c' − c]×.

Elastic centre
--------------
The point e where the coupling block K_tr(e) is symmetric (Lipkin & Patterson's
centre of stiffness).  With K_tr(c) − K_tr(c)ᵀ = [w]× and the identity
A [d]× + [d]× A = [(tr A · I − A) d]× for symmetric A,

    (tr K_tt · I − K_tt) (e − c) = −w,

one linear solve, unique whenever K_tt has rank at least 2.  Translation and
rotation decouple at a point exactly when K_tr vanishes there; such a point, when
it exists, is the elastic centre (zero is symmetric), so ``decoupled`` says whether
K_tr(e) = 0.  The coupling measure ‖K_tr‖₂ / √(‖K_tt‖₂ ‖K_rr‖₂) (dimensionless,
0 when decoupled) is given at the centre of mass and at the elastic centre.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .damping import RatioPlan, _carried_by_search, beam_masses, load_tensor
from .spec import BASE, ModelSpec
from ..errors import ModelError

__all__ = ["GroupStiffness", "isolator_stiffness", "stiffness_about"]

#: Coupling measure below which a group counts as decoupled at its elastic centre.
DECOUPLED = 1e-9


@dataclass(frozen=True)
class GroupStiffness:
    """One isolator group's static stiffness about the centre of mass it carries.

    Attributes
    ----------
    joint : str
    connects : tuple of str
    carried_mass_kg : float or None
        None when the carried side is not unique (it also reaches the base another way).
    centre_of_mass_m : ndarray, shape (3,)
        Of the carried bodies; the joint's reference point when the side is not unique.
    inertia_kg_m2 : ndarray, shape (3, 3) or None
        The carried bodies' inertia about their centre of mass, global axes.
    stiffness : ndarray, shape (6, 6)
        About ``centre_of_mass_m``, global axes, DOFs x y z rx ry rz (N/m, N/rad, N m/rad).
    elastic_centre_m : ndarray, shape (3,) or None
        Where the coupling block is symmetric (module notes); None when K_tt has rank < 2.
    coupling_at_centre_of_mass, coupling_at_elastic_centre : float
        ‖K_tr‖₂ / √(‖K_tt‖₂ ‖K_rr‖₂) there (NaN where undefined).
    """

    joint: str
    connects: tuple[str, str]
    carried_mass_kg: float | None
    centre_of_mass_m: np.ndarray
    inertia_kg_m2: np.ndarray | None
    stiffness: np.ndarray
    elastic_centre_m: np.ndarray | None
    coupling_at_centre_of_mass: float
    coupling_at_elastic_centre: float

    @property
    def offset_m(self) -> np.ndarray | None:
        """Elastic centre minus centre of mass (None without an elastic centre)."""
        if self.elastic_centre_m is None:
            return None
        return self.elastic_centre_m - self.centre_of_mass_m

    @property
    def decoupled(self) -> bool:
        """Whether translation and rotation decouple at the elastic centre (K_tr(e) = 0)."""
        return bool(self.coupling_at_elastic_centre < DECOUPLED)

    def to_dict(self) -> dict:
        """JSON-ready dictionary (SI units in the key names)."""
        def listed(value):
            return None if value is None else np.asarray(value).tolist()
        return {"joint": self.joint, "connects": list(self.connects),
                "carried_mass_kg": self.carried_mass_kg,
                "centre_of_mass_m": listed(self.centre_of_mass_m),
                "about": "centre of mass of the carried bodies" if self.carried_mass_kg
                is not None else "joint reference point (no unique carried side)",
                "inertia_about_centre_of_mass_kg_m2": listed(self.inertia_kg_m2),
                "stiffness_6x6": listed(self.stiffness),
                "stiffness_units": "rows/cols x y z [N/m, N/rad], rx ry rz [N*m/m, N*m/rad]",
                "elastic_centre_m": listed(self.elastic_centre_m),
                "elastic_centre_offset_m": listed(self.offset_m),
                "elastic_centre_definition": "point where the translation-rotation coupling "
                                             "block is symmetric; decoupled if it is zero there",
                "coupling_at_centre_of_mass": _finite(self.coupling_at_centre_of_mass),
                "coupling_at_elastic_centre": _finite(self.coupling_at_elastic_centre),
                "decoupled": self.decoupled}


def skew(r: np.ndarray) -> np.ndarray:
    """[r]×: skew(r) @ v = r × v, for r of shape (..., 3)."""
    r = np.asarray(r, dtype=float)
    out = np.zeros((*r.shape[:-1], 3, 3))
    out[..., 0, 1], out[..., 0, 2], out[..., 1, 2] = -r[..., 2], r[..., 1], -r[..., 0]
    out[..., 1, 0], out[..., 2, 0], out[..., 2, 1] = r[..., 2], -r[..., 1], r[..., 0]
    return out


def stiffness_about(mounts, point: np.ndarray) -> np.ndarray:
    """6x6 static stiffness of parallel point mounts about ``point`` (module formula).

    Examples
    --------
    One spring k_x at (0, 0, -h): about the origin it couples x with ry by -k h.

    >>> from mstmm.model.spec import Mount
    >>> import numpy as np
    >>> m = Mount(np.array([0, 0, -0.5]), np.array([2.0, 0, 0, 0, 0, 0]), np.zeros(6))
    >>> float(stiffness_about([m], np.zeros(3))[0, 4])
    -1.0
    """
    total = np.zeros((6, 6))
    for mount in mounts:
        local = mount.local_map
        k = local.T @ (mount.stiffness[:, None] * local)
        t = np.eye(6)
        t[:3, 3:] = -skew(np.asarray(mount.at, dtype=float) - point)
        total += t.T @ k @ t
    return total


def elastic_centre(stiffness: np.ndarray, point: np.ndarray) -> np.ndarray | None:
    """The elastic centre from the stiffness about ``point`` (module notes), or None."""
    ktt, ktr = stiffness[:3, :3], stiffness[:3, 3:]
    d = ktr - ktr.T
    w = np.array([d[2, 1], d[0, 2], d[1, 0]])
    a = np.trace(ktt) * np.eye(3) - ktt
    scale = np.linalg.norm(ktt, 2)
    if scale == 0 or np.linalg.cond(a) > 1e12:
        return None
    return point + np.linalg.solve(a, -w)


def coupling(stiffness: np.ndarray) -> float:
    """‖K_tr‖₂ / √(‖K_tt‖₂ ‖K_rr‖₂): 0 when translation and rotation decouple."""
    scale = np.sqrt(np.linalg.norm(stiffness[:3, :3], 2) * np.linalg.norm(stiffness[3:, 3:], 2))
    return float(np.linalg.norm(stiffness[:3, 3:], 2) / scale) if scale > 0 else float("nan")


def isolator_stiffness(spec: ModelSpec, joints: list[str] | None = None
                       ) -> dict[str, GroupStiffness]:
    """Stiffness about the carried centre of mass, and elastic centre, of each joint.

    Parameters
    ----------
    spec : ModelSpec
    joints : list of str, optional
        Joint names; every joint by default.

    Returns
    -------
    dict of str to GroupStiffness, in model order.

    Raises
    ------
    ModelError
        For an unknown joint name.
    """
    names = [j.name for j in spec.joints]
    wanted = names if joints is None else list(joints)
    unknown = [n for n in wanted if n not in names]
    if unknown:
        raise ModelError(f"unknown joint {unknown[0]!r}; the model's joints are "
                         f"{', '.join(names)}", "joints")
    carried = _carried(spec)
    out = {}
    for joint in spec.joints:
        if joint.name not in wanted:
            continue
        moments = carried.get(frozenset(joint.connects))
        if moments is None or moments[0] <= 0:
            mass, centre, inertia = None, np.asarray(joint.reference, dtype=float), None
        else:
            mass = float(moments[0])
            centre = moments[1:4] / mass
            inertia = load_tensor(moments, centre)[1]
        k = stiffness_about(joint.mounts, centre)
        e = elastic_centre(k, centre)
        at_e = float("nan") if e is None else coupling(stiffness_about(joint.mounts, e))
        out[joint.name] = GroupStiffness(joint.name, joint.connects, mass, centre, inertia, k,
                                         e, coupling(k), at_e)
    return out


def _carried(spec: ModelSpec) -> dict[frozenset, np.ndarray | None]:
    """Carried moments (22,) of every joined pair; None where the side is not unique."""
    if not spec.joints:
        return {}
    rods, links = beam_masses(spec.beams)
    every_body = {**spec.bodies, **rods}
    bodies = list(every_body.values())
    arrays = (np.array([[b.mass for b in bodies]]), np.array([[b.centroid for b in bodies]]),
              np.array([[b.inertia for b in bodies]]))
    try:
        plan = RatioPlan.of(every_body, spec.joints, every=True, links=links)
        assert plan is not None
        pairs = [frozenset(spec.joints[plan.mounts[s][0]].connects) for s in plan.starts]
        return dict(zip(pairs, plan.carried_moments(*arrays)[0]))
    except ModelError:  # some pair has no unique side: search each pair on its own
        index = {name: k for k, name in enumerate(every_body)}
        neighbours: dict[str, list[str]] = {n: [] for n in (BASE, *index)}
        for pair in [*(frozenset(j.connects) for j in spec.joints), *links]:
            a, b = sorted(pair)
            neighbours[a].append(b)
            neighbours[b].append(a)
        per_body = RatioPlan((), (), np.zeros(0, int), np.zeros(0, bool), sets=tuple(
            np.array([k]) for k in range(len(bodies)))).carried_moments(*arrays)[0]
        out: dict[frozenset, np.ndarray | None] = {}
        for joint in spec.joints:
            pair = frozenset(joint.connects)
            if pair not in out:
                try:
                    side = _carried_by_search(pair, neighbours, index, spec.joints)
                    out[pair] = per_body[side].sum(axis=0)
                except ModelError:
                    out[pair] = None
        return out


def _finite(value: float) -> float | None:
    return float(value) if np.isfinite(value) else None
