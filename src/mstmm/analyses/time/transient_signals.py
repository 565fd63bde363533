"""What the time-domain routes observe: response and mount-deflection signals, signed peaks.

Shared by the stepping route (:mod:`mstmm.analyses.time.transient`), the FFT route
(:mod:`.transient_fft`) and the static overload (:mod:`.overload`), so that
none of them imports another.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ...elements import point_map
from ...errors import TransientError
from ...model.spec import BASE, DOFS, ModelSpec
from ...solvers.transient import SignalSet, TreeStepper
from ..beam_points import BeamPoint
from ..selection import parse_response

__all__ = ["QUANTITIES", "join_signals", "mount_signals", "response_signals", "signed_peaks"]

#: Quantity -> (order of the time derivative, absolute?)
QUANTITIES = {"displacement": (0, True), "velocity": (1, True), "acceleration": (2, True),
              "relative_displacement": (0, False), "relative_velocity": (1, False),
              "relative_acceleration": (2, False)}


def response_signals(spec: ModelSpec, stepper: TreeStepper, names: Sequence[str],
                     quantity: str, beam_points: bool = False
                     ) -> tuple[SignalSet, tuple[str, ...]]:
    """Signals of ``BODY[.POINT].DOF`` responses and their units (acceleration in g).

    ``beam_points``: accept ``beams.NAME[xi].DOF`` (the FFT route), as a row with no body
    term (the caller adds the beam's field) and the point's rigid motion as base term.
    """
    if quantity not in QUANTITIES:
        raise TransientError(f"quantity: unknown {quantity!r}; use one of "
                             f"{', '.join(QUANTITIES)}")
    order, absolute = QUANTITIES[quantity]
    points = [parse_response(n, spec) for n in names]
    inside = [beam_points and isinstance(p, BeamPoint) for p in points]
    body = np.array([[-1 if b else stepper.position(p.body), -1]
                     for p, b in zip(points, inside)], dtype=np.int64)
    selector = np.zeros((len(points), 2, 6))
    base = np.zeros((len(points), 6))
    units = []
    for i, p in enumerate(points):
        if isinstance(p, BeamPoint) and inside[i]:
            if absolute:
                base[i] = point_map(p.element.point(p.xi))[p.dof]
        else:
            selector[i, 0] = p.selector
            if absolute:
                base[i] = p.selector @ point_map(spec.bodies[p.body].centroid)
        unit = "rad" if p.is_rotation else "m"
        units.append({0: unit, 1: unit + "/s", 2: "rad/s^2" if p.is_rotation else "g"}[order])
    signals = SignalSet(tuple(names), body.reshape(-1, 2), selector,
                        np.full(len(points), order, dtype=np.int64), base)
    return signals, tuple(units)


def mount_signals(spec: ModelSpec, stepper: TreeStepper, wanted: bool = True
                  ) -> tuple[SignalSet, list]:
    """Deflection (x, y, z) of every mount: first body of ``connects`` relative to the second.

    Returns the signals (3 per mount) and the mounts, named ``joints.J.mounts[i]``
    (none if not ``wanted``).
    """
    names, body, selector, mounts = [], [], [], []
    for joint in spec.joints if wanted else ():
        for i, mount in enumerate(joint.mounts):
            mounts.append((f"joints.{joint.name}.mounts[{i}]", mount))
            for axis in range(3):
                names.append(f"joints.{joint.name}.mounts[{i}].{DOFS[axis]}")
                b, s = [-1, -1], np.zeros((2, 6))
                for t, (sign, name) in enumerate(zip((1.0, -1.0), joint.connects)):
                    if name != BASE:
                        b[t] = stepper.position(name)
                        # along the mount's own axes (identity for unoriented mounts)
                        s[t] = sign * (mount.local_map @ point_map(
                            mount.at - spec.bodies[name].centroid))[axis]
                body.append(b)
                selector.append(s)
    n = len(names)
    return SignalSet(tuple(names), np.array(body, dtype=np.int64).reshape(n, 2),
                     np.array(selector).reshape(n, 2, 6), np.zeros(n, dtype=np.int64),
                     np.zeros((n, 6))), mounts


def join_signals(a: SignalSet, b: SignalSet) -> SignalSet:
    """The signals of ``a`` followed by those of ``b``."""
    return SignalSet(a.names + b.names, np.concatenate([a.body, b.body]),
                     np.concatenate([a.selector, b.selector]),
                     np.concatenate([a.quantity, b.quantity]),
                     np.concatenate([a.base, b.base]))


def signed_peaks(peaks: np.ndarray, errors: np.ndarray, times: np.ndarray, n: int):
    """Combine the maxima of n signals and of their negations (rows n..2n-1) into the
    signed peak of largest magnitude, its error estimate and time."""
    high, low = peaks[:n], -peaks[n:]
    use_low = np.abs(low) > np.abs(high)
    return (np.where(use_low, low, high), np.where(use_low, errors[n:], errors[:n]),
            np.where(use_low, times[n:], times[:n]))
