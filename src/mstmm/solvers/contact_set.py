"""The snubbing axes of a model: one row per (mount, local axis) with a stop."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..elements import point_map
from ..model.spec import BASE, DOFS, ModelSpec
from . import _contact_kernels as ckernels

if TYPE_CHECKING:
    from .transient import TreeStepper

__all__ = ["ContactSet"]


@dataclass(frozen=True)
class ContactSet:
    """The snubbing axes of a model: one row per (mount, local axis) with a stop."""

    names: tuple[str, ...]          # joints.J.mounts[i].x
    mount: tuple[str, ...]          # joints.J.mounts[i]
    axis: np.ndarray                # 0, 1, 2
    body: np.ndarray                # (nc, 2) processing positions, -1 for the base
    selector: np.ndarray            # (nc, 2, 6)
    gap_positive: np.ndarray
    gap_negative: np.ndarray
    stiffness: np.ndarray
    hardening: np.ndarray
    damping: np.ndarray

    def __len__(self) -> int:
        return len(self.names)

    @classmethod
    def from_spec(cls, spec: ModelSpec, stepper: TreeStepper) -> "ContactSet":
        rows: list[tuple] = []
        for joint in spec.joints:
            for i, mount in enumerate(joint.mounts):
                if mount.snubber is None or mount.travel_sides is None:
                    continue
                positive, negative = mount.travel_sides
                for axis in np.flatnonzero(mount.snubber.axes):
                    body, sel = [-1, -1], np.zeros((2, 6))
                    for t, (sign, name) in enumerate(zip((1.0, -1.0), joint.connects)):
                        if name != BASE:
                            body[t] = stepper.position(name)
                            sel[t] = sign * (mount.local_map @ point_map(
                                mount.at - spec.bodies[name].centroid))[axis]
                    s = mount.snubber
                    rows.append((f"joints.{joint.name}.mounts[{i}].{DOFS[axis]}",
                                 f"joints.{joint.name}.mounts[{i}]", axis, body, sel,
                                 positive[axis], negative[axis], s.stiffness[axis],
                                 s.hardening[axis], s.damping[axis]))
        columns = list(zip(*rows)) if rows else [()] * 10
        n = len(rows)
        return cls(tuple(columns[0]), tuple(columns[1]), np.array(columns[2], dtype=np.int64),
                   np.array(columns[3], dtype=np.int64).reshape(n, 2),
                   np.array(columns[4], dtype=float).reshape(n, 2, 6),
                   *(np.array(c, dtype=float) for c in columns[5:]))

    def coordinates(self, field: np.ndarray) -> np.ndarray:
        """u = G x of every stop axis for a per-body field (nb, 6) in processing order."""
        return ckernels.coordinates(self.body, self._selector, np.ascontiguousarray(field))

    def flexibility(self, parent: np.ndarray, pinv: np.ndarray, gain: np.ndarray,
                    active: tuple[int, ...] | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """W = K_eff⁻¹ Gᵀ for the ``active`` axes (na, nb, 6), one tree solve each, and
        F = G W (nc, na), from the factors of K_eff."""
        return ckernels.flexibility(parent, pinv, gain, self.body, self._selector,
                                    np.asarray(active, dtype=np.int64))

    @property
    def _selector(self) -> np.ndarray:
        return np.ascontiguousarray(self.selector)

    def kernel_arrays(self) -> tuple:
        return (self.body, np.ascontiguousarray(self.selector), self.gap_positive,
                self.gap_negative, self.stiffness, self.hardening, self.damping)
