"""What the report says and checks instead of Newton–Euler on a model with flexible beams.

Newton–Euler (`mstmm.solvers.newton_euler`) is a lumped rigid-body model: it takes no
beams, so a model with beams has no Newton–Euler column or curve.  The natural
frequencies are checked instead by the Wittrick–Williams count of the dynamic-stiffness
solve (:meth:`mstmm.Model.mode_count`, the number of natural frequencies below a
frequency, beams' clamped modes included): at the top of the table it must equal the
number of frequencies found, and between two consecutive distinct frequencies it must
equal the number found below that point (so no root is missed, doubled or misplaced).
The count is not the same computation as the root refinement (which converges each root
on det D), so a root that converged to the wrong place shows as a mismatch.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..api import Model
from ..model.beams import free_node_name

__all__ = ["CountCheck", "body_label", "count_check", "free_ends", "modes_note", "no_reference",
           "undamped_beams"]

#: Relative gap below which two natural frequencies are one repeated root (no point
#: between them is tested).
REPEATED_RTOL = 1e-9


@dataclass(frozen=True)
class CountCheck:
    """The Wittrick–Williams count against the natural frequencies found."""

    max_hz: float
    found: int                     # natural frequencies in the table
    counted: int                   # Model.mode_count at max_hz
    points_hz: np.ndarray          # between consecutive distinct frequencies
    expected: np.ndarray           # frequencies found below each point
    counts: np.ndarray             # Model.mode_count at each point

    @property
    def passed(self) -> bool:
        return self.counted == self.found and bool(np.all(self.counts == self.expected))

    def sentence(self) -> str:
        between = (f"and between consecutive frequencies it equals the number found below "
                   f"at all {len(self.points_hz)} points" if len(self.points_hz) and
                   np.all(self.counts == self.expected) else
                   f"and between consecutive frequencies it differs from the number found at "
                   f"{int(np.sum(self.counts != self.expected))} of {len(self.points_hz)} "
                   "points" if len(self.points_hz) else "")
        return (f"Wittrick–Williams count below {self.max_hz:g} Hz: {self.counted} natural "
                f"frequencies, {self.found} found{', ' if between else ''}{between} "
                f"({'PASS' if self.passed else 'FAIL'}).")


def count_check(model: Model, frequencies_hz: np.ndarray, max_hz: float) -> CountCheck:
    """Count the modes below ``max_hz`` and between the sorted ``frequencies_hz``."""
    f = np.sort(np.asarray(frequencies_hz, dtype=float))
    distinct = f[1:] - f[:-1] > REPEATED_RTOL * f[1:]
    points = np.r_[0.5 * f[0] if len(f) else [], 0.5 * (f[:-1] + f[1:])[distinct]]
    counts = (np.asarray(model.mode_count(points), dtype=int) if len(points)
              else np.zeros(0, int))
    counted = int(np.asarray(model.mode_count(np.array([float(max_hz)])))[0])
    return CountCheck(float(max_hz), len(f), counted, points,
                      np.asarray(np.searchsorted(f, points)), counts)


def no_reference(model: Model) -> str:
    """Why a model with beams has no Newton–Euler result (empty without beams)."""
    beams = ", ".join(b.name for b in model.spec.beams)
    return f"Newton–Euler takes no flexible beams ({beams})" if beams else ""


def modes_note(model: Model, check: CountCheck) -> str:
    """The sentence under the natural frequencies of a model with beams."""
    return (f"{no_reference(model)}, so there is no Newton–Euler column; the natural "
            f"frequencies are checked by the Wittrick–Williams count instead. "
            + check.sentence())


def undamped_beams(model: Model) -> list[str]:
    """Names of the beams without a loss factor (the FFT shock route needs every one)."""
    return [b.name for b in model.spec.beams if not b.loss_factor]


def free_ends(model: Model) -> dict[str, str]:
    """The massless nodes of the beams' free ends (``whip:to``), each with its beam."""
    return {free_node_name(b.name, end): b.name for b in model.spec.beams
            for end in (0, 1) if b.free[end]}


def body_label(model: Model, name: str) -> str:
    """A body's name, or a free end's with what it is (``whip:to, the free end of whip``)."""
    beam = free_ends(model).get(name)
    return name if beam is None else f"{name} (the free end of beam {beam})"
