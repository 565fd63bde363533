"""The transient's own choices: the solver step and the end time, in O(N) per sweep.

Notes
-----
**Which modes matter.**  The input's bandwidth Ω_in is what it holds:
the Nyquist frequency π/Δ of a sampled record (Δ its sample step), or
2π · ``BANDWIDTH_CYCLES`` / L for a pulse (L its shortest part between
breakpoints; a half-sine's spectrum is down by 400 at 10 cycles per
duration).  Modes above it respond quasi-statically, and Newmark, which is
unconditionally stable, follows a quasi-static response at any ω h.  The
modes below Ω_in are found with the Sturm-count search of
:mod:`.mode_search` (exact count, O(N) per sweep); the lowest mode is always
kept, so a model whose every mode lies above the input still has one.

**Step.**  ω_top h ≤ ``OMEGA_STEP`` for the highest of those modes ω_top, at
least ``STEPS_PER_PART`` steps per part of a pulse and per record sample;
the step is then a divisor of the output step.

**End time.**  The decay rate of mode i is σ_i = φᵢᵀ C φᵢ / (2 φᵢᵀ M φᵢ)
= π Δfᵢ (the Rayleigh quotient of C on its undamped shape, Δf the half-power
bandwidth; exact for proportional damping and first-order accurate
otherwise), with φᵢ from the batched inverse iteration of MSTMM load solves
at shifts next to the ωᵢ (:mod:`..modal.damping`).  The response left
after the input ends decays at least as the slowest mode, so the end is the
input's end plus ln(1/tol)/σ_min.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import SolverError, TransientError
from ...model.spec import ModelSpec
from ..modal.damping import half_power_bandwidths
from ..modal.modes import mode_shapes_by_inverse_iteration
from ..modal.search import find_natural_frequencies

__all__ = ["BANDWIDTH_CYCLES", "MEMORY_LIMIT", "ModalRates", "OMEGA_STEP", "STEPS_PER_PART",
           "StepPlan", "WORK_LIMIT", "check_cost", "input_bandwidth", "modal_rates",
           "modes_in_band", "plan_step"]

#: Cycles per shortest pulse part that the input's bandwidth holds.
BANDWIDTH_CYCLES = 10.0
#: ω h for the highest mode below the input's bandwidth.
OMEGA_STEP = 0.5
#: Solver steps per pulse part and per record sample, at least.
STEPS_PER_PART = 4
#: Memory the histories may use, bytes.
MEMORY_LIMIT = 2**30
#: Body-steps (bodies x Newmark steps over the first two levels) an automatic end time may
#: ask for: 0.2-0.3 us each, so one or two minutes of stepping.  Above it the run is refused
#: with the end time it would need, instead of running for an hour.
WORK_LIMIT = 5e8


@dataclass(frozen=True)
class ModalRates:
    """The modes a transient must resolve.

    Attributes
    ----------
    band : float
        The input's bandwidth, rad/s.
    omega : ndarray
        Undamped natural frequencies below ``band`` (at least the lowest), rad/s.
    decay : ndarray
        Their decay rates σ = ζ ω, 1/s.
    """

    band: float
    omega: np.ndarray
    decay: np.ndarray

    @property
    def omega_top(self) -> float:
        return float(self.omega.max()) if self.omega.size else 0.0

    @property
    def slowest_decay(self) -> float:
        return float(self.decay.min()) if self.decay.size else np.inf


def input_bandwidth(sample_step: float | None, shortest_part: float | None,
                    output_step: float) -> float:
    """The input's bandwidth, rad/s (see the module notes)."""
    bands = []
    if sample_step is not None:
        bands.append(np.pi / sample_step)
    if shortest_part is not None:
        bands.append(2 * np.pi * BANDWIDTH_CYCLES / shortest_part)
    return max(bands) if bands else np.pi / output_step


def modes_in_band(solver, band: float) -> np.ndarray:
    """Natural frequencies below ``band`` (rad/s), or the lowest one if none is: the modes
    whose decay sets a transient's length."""
    top = float(band)
    omega = find_natural_frequencies(solver, top)
    while omega.size == 0:                 # every mode above the input: keep the lowest
        top *= 4.0
        if not np.isfinite(top) or top > 1e12:
            raise SolverError("the model has no natural frequency below 1e12 rad/s; check "
                              "its masses and stiffnesses")
        omega = find_natural_frequencies(solver, top)[:1]
    return omega


def modal_rates(spec: ModelSpec, band: float, solver=None) -> ModalRates:
    """Natural frequencies below ``band`` (rad/s; at least the lowest) and their decay rates.

    O(N) per sweep: the Sturm-count search, the batched inverse iteration of
    :func:`~mstmm.analyses.modal.modes.mode_shapes_by_inverse_iteration`, and the
    Rayleigh quotient of C (σ = π Δf, Δf the half-power bandwidth of
    :func:`~mstmm.analyses.modal.damping.half_power_bandwidths`).

    Examples
    --------
    >>> import numpy as np, mstmm
    >>> spec = mstmm.Model.from_dict({
    ...     "bodies": {"m": {"mass": 1.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
    ...     "joints": {"k": {"connects": ["base", "m"], "at": [0, 0, 0],
    ...                      "stiffness": [4e4] * 6, "damping": [20] * 6}}}).spec
    >>> rates = modal_rates(spec, 1e3)
    >>> rates.omega.round(6).tolist(), rates.decay.round(9).tolist()   # sqrt(k/m), c/(2m)
    ([200.0, 200.0, 200.0, 200.0, 200.0, 200.0], [10.0, 10.0, 10.0, 10.0, 10.0, 10.0])
    """
    if solver is None:
        from ...solvers import RiccatiSolver
        solver = RiccatiSolver(spec)
    omega = modes_in_band(solver, band)
    mass = np.array([b.mass_matrix for b in spec.bodies.values()])
    shapes = mode_shapes_by_inverse_iteration(solver, omega, mass)
    return ModalRates(float(band), omega, np.pi * half_power_bandwidths(spec, omega, shapes))


@dataclass(frozen=True)
class StepPlan:
    """Solver steps per output step, output samples, end time and whether it was chosen."""

    every: int
    nout: int
    end_s: float
    automatic_end: bool


def plan_step(rates: ModalRates | None, output_step: float, duration: float,
              input_end: float, shortest_part: float | None, sampled: bool,
              tolerance: float, step_s: float | None, end_s: float | None) -> StepPlan:
    """Solver steps per output step and the end, from the modes and the input.

    ``end_s`` None means the end is chosen (``rates`` needed); ``step_s`` None
    likewise for the step.  ``duration`` is the output axis' own length.
    """
    if (end_s is None or step_s is None) and rates is None:
        raise SolverError("plan_step needs the modal rates to choose the step or the end")
    if end_s is None:
        assert rates is not None
        decay = rates.slowest_decay
        if decay <= 1e-12 * max(rates.omega_top, 1.0):
            raise SolverError("a mode of the model is undamped, so its response never decays: "
                              "give end_s (--end on the command line)")
        end_s = max(duration, input_end + np.log(1 / tolerance) / decay)
        automatic = True
    else:
        automatic = False
    nout = int(np.ceil(round(end_s / output_step, 9))) + 1
    first = step_s if step_s is not None else OMEGA_STEP / max(
        rates.omega_top if rates is not None else 0.0, 1e-300)
    if shortest_part is not None:
        first = min(first, shortest_part / STEPS_PER_PART)
    every = max(1, int(np.ceil(output_step / first - 1e-9)))
    if sampled and step_s is None:
        # A record is linear between samples: every sample is a kink of ẅ.  Four steps per
        # sample let the peak search interpolate inside each smooth piece.
        every = max(every, STEPS_PER_PART)
    return StepPlan(every, nout, float(end_s), automatic)


def check_cost(plan: StepPlan, nbodies: int, nhistories: int, nsignals: int,
               slowest_decay: float) -> None:
    """Refuse an automatic end that would step for hours, and histories beyond memory."""
    if plan.automatic_end:
        work = nbodies * (plan.nout - 1) * plan.every * 3  # levels h and h/2
        if work > WORK_LIMIT:
            raise TransientError(
                f"the response takes {plan.end_s:.4g} s to decay to the tolerance (its slowest "
                f"mode decays as exp(-{slowest_decay:.3g} t)), about {work:.1e} body-steps of "
                "Newmark (minutes to hours); give an end time (end_s, --end on the command "
                "line), e.g. a few periods of the modes the input excites, or add damping")
    need = 8 * plan.nout * nhistories * 5 + 8 * nsignals * 64
    if need > MEMORY_LIMIT:
        raise TransientError(
            f"the request needs about {need / 2**20:.0f} MiB for {plan.nout} output samples of "
            f"{nhistories} histories (limit {MEMORY_LIMIT / 2**20:.0f} MiB); ask fewer "
            "responses, a coarser output step" + (
                f" or an earlier end (the automatic end, {plan.end_s:.4g} s, waits for the "
                "slowest mode to decay; end_s, --end on the command line)"
                if plan.automatic_end else " or an earlier end"))
