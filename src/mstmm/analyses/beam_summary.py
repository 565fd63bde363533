"""What `mstmm check` says about each beam: its member data and first clamped frequency."""

from __future__ import annotations

import numpy as np

from ..elements.beam import BeamElement
from ..model.spec import ModelSpec

__all__ = ["beam_summary", "first_clamped_hz"]


def first_clamped_hz(beam: BeamElement, rtol: float = 1e-9) -> float:
    """The member's lowest natural frequency with both ends clamped, Hz: where its own
    dynamics begin (the lowest pole of its dynamic stiffness), bisected on the
    Wittrick–Williams count J₀ of every family.

    Examples
    --------
    >>> import numpy as np
    >>> from mstmm.model.beams import BeamSpec
    >>> spec = BeamSpec("b", ("base", "tip"), np.zeros(3), np.array([0.5, 0, 0]),
    ...                 E=70e9, G=26e9, density=2700.0, area=1e-4, Iy=1e-9, Iz=2e-9,
    ...                 J=2e-9, axes=np.eye(3))
    >>> beta = 4.730040744862704              # cos β cosh β = 1, bending in the xz plane
    >>> expected = beta**2 / 0.5**2 * np.sqrt(70e9 * 1e-9 / (2700 * 1e-4)) / (2 * np.pi)
    >>> bool(abs(first_clamped_hz(BeamElement(spec)) / expected - 1) < 1e-9)
    True
    """
    s = beam.spec
    high = np.sqrt(s.E * min(s.Iy, s.Iz) / (s.density * s.area)) / beam.length**2
    while beam.clamped_count(np.array([high]))[0] == 0:
        high *= 2
    low = high / 2
    while high - low > rtol * high:
        middle = 0.5 * (low + high)
        if beam.clamped_count(np.array([middle]))[0] == 0:
            low = middle
        else:
            high = middle
    return float(0.5 * (low + high) / (2 * np.pi))


def beam_summary(spec: ModelSpec) -> dict:
    """Each beam's member data, JSON-ready (SI; ``slenderness`` is L over the least radius
    of gyration √(I/A): Euler–Bernoulli needs it above about 35, i.e. L/h above 10)."""
    out = {}
    for s in spec.beams:
        beam = BeamElement(s)
        out[s.name] = {
            "connects": ["free" if free else end for end, free in zip(s.connects, s.free)],
            "theory": s.theory, "length_m": beam.length, "mass_kg": s.mass,
            "area_m2": s.area, "Iy_m4": s.Iy, "Iz_m4": s.Iz, "J_m4": s.J,
            "shear_coefficient": s.shear_coefficient, "loss_factor": s.loss_factor,
            "slenderness": beam.length / np.sqrt(min(s.Iy, s.Iz) / s.area),
            "first_clamped_hz": first_clamped_hz(beam)}
    return out
