"""Transient response to base acceleration: Newmark on the tree, with accuracy control.

Notes
-----
Average-acceleration Newmark has an error expansion in even powers of the
step, c₂h² + c₄h⁴ + ..., for an input that is smooth between breakpoints on
the step grid.  Every breakpoint, a jump included, is on the output axis and
so on a step boundary at every level: the state is carried across it, the
step that ends there uses the input's left limit and the next its right
limit (:mod:`.transient_input`).  Runs at h, h/2 (then h/4) sharing the
output samples are combined by Romberg extrapolation (O(h⁴), then O(h⁶));
three times the difference to the value one order lower is the reported error
estimate (the difference is about the error of the lower-order value; it was
measured up to 1.9x below the best value's error on the bundled example), at
least the rounding of the finest run (16ε per step, and 2e-10).  After contact
events (snubbers) only the h² term is removed (:func:`.sample_peaks.richardson`).  Peaks are
refined between samples on each run (:mod:`._peaks`) and extrapolated the
same way.  While the estimate exceeds the tolerance, a level is added: h/4,
then h/8 with h dropped, and so on (at most three runs are kept).

The output axis is the one given; given none, the analysis fits it to the
pulse (:func:`.transient_input.pulse_time_axis`) and chooses the end.  The
first step and the automatic end come from the modes below the input's
bandwidth, found in O(N) (:mod:`.transient_plan`).
"""

from __future__ import annotations

from typing import Mapping, Sequence, cast

import numpy as np

from ...environments import RecordChannel
from ...errors import TransientError  # re-exported
from ...model.spec import ModelSpec
from ...results.transient import MountTable, TransientResponse
from ...solvers.contact import ContactStepper
from ...solvers.transient import SignalSet, StepRun, TreeStepper
from ...time_axis import Time
from ...units import STANDARD_GRAVITY
from .sample_peaks import refine_peaks, richardson
from .contacts import contact_table
from .transient_fft import fft_transient_response
from .transient_input import Acceleration, BaseInput, pulse_time_axis, time_axis_of
from .transient_plan import (ModalRates, StepPlan, check_cost, input_bandwidth, modal_rates,
                             plan_step)
from .transient_signals import (QUANTITIES, join_signals, mount_signals, response_signals,
                                signed_peaks)

__all__ = ["QUANTITIES", "TransientError", "mount_signals", "response_signals",
           "transient_response"]

#: Largest number of Richardson levels tried (h ... h/2^(n-1)).
MAX_LEVELS = 6
#: Rounding per Newmark step, relative, and the smallest relative error an estimate claims:
#: floors of the estimate, which cannot see errors below the rounding of its runs (measured:
#: 1e-11 to 1e-10 of the peak over 1e4-1e5 steps, where the extrapolation stops shrinking).
ROUNDING = 16 * np.finfo(float).eps
RESOLUTION = 2e-10
#: Factor on the Romberg difference of a run without contact events.  The difference is the
#: error of the value one order lower, which usually exceeds the best value's; on the
#: inclined, temperature-tabulated LGSIMU it was measured up to 1.9x below the actual error
#: of the best value (pulses at 1e-4 and 1e-7), so it is tripled.
ROMBERG_SAFETY = 3.0


def transient_response(spec: ModelSpec, time_s: Time | np.ndarray | None,
                       base_acceleration: Mapping[str, Acceleration],
                       responses: Sequence[str], quantity: str = "acceleration",
                       tolerance: float = 1e-4, method: str = "auto",
                       step_s: float | None = None, end_s: float | str | None = None,
                       levels: int | None = None, mounts: bool = True) -> TransientResponse:
    """Response histories to base acceleration, starting from rest.

    Parameters
    ----------
    spec : ModelSpec
    time_s : Time, array_like, float or None
        Uniform output axis; arrays in ``base_acceleration`` are sampled on
        it.  The result has exactly this axis unless ``end_s`` is given.
        None: the analysis fits the axis to the pulses given (callables with
        breakpoints) and chooses the end; a number: the output step of that
        axis, from 0 to the pulses' end (the end is chosen too).
    base_acceleration : mapping
        ``{"base.y": a}`` with ``a`` an array (m/s², rad/s² for rotations; the
        API converts g) or a callable of time in seconds (see :class:`BaseInput`).
    responses : sequence of str
        ``BODY.DOF`` or ``BODY.POINT.DOF``.
    quantity : str
        ``acceleration`` (absolute, default), ``velocity``, ``displacement``
        or ``relative_...``.
    tolerance : float
        Target relative error of the peaks (1e-4 default; down to 1e-7).
    method : {"auto", "step", "fft"}
        ``step``: Newmark on the tree (constant-coefficient joints);
        ``fft``: frequency-domain route (any joints, flexible beams); ``auto``
        picks ``step`` when it can (not with beams or frequency-dependent joints).
    step_s : float, optional
        Fix the first solver step (a divisor of the output step is used).
    end_s : float or "auto", optional
        End of the output, s after its first sample: a number (> 0), or
        ``"auto"`` for the time the response takes to decay below the
        tolerance after the input ends.  Default: the end of ``time_s``
        (automatic when ``time_s`` is None).
    levels : int, optional
        Fix the number of Richardson levels (1: plain Newmark, no estimate).
    mounts : bool
        Track every mount's peak deflection (default); False skips them
        (faster on large models; the mount table is then empty).

    Returns
    -------
    TransientResponse

    Examples
    --------
    >>> import numpy as np, mstmm
    >>> spec = mstmm.Model.from_dict({
    ...     "bodies": {"m": {"mass": 1.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
    ...     "joints": {"k": {"connects": ["base", "m"], "at": [0, 0, 0],
    ...                      "stiffness": [4e4] * 6, "damping": [20] * 6}}}).spec
    >>> time = mstmm.time_axis.Time(1e-4, 401)
    >>> a = 9.81 * np.where(time.seconds < 0.01, np.sin(np.pi * time.seconds / 0.01), 0.0)
    >>> result = transient_response(spec, time, {"base.y": a}, ["m.y"])
    >>> result.units[0], result.time.n, bool(result.error_estimate[0] < 1e-4 * abs(result.peak[0]))
    ('g', 401, True)
    """
    _check_options(tolerance, method, step_s, levels)
    time, base_acceleration, note = _output_axis(time_s, base_acceleration)
    end = _end_request(end_s, time, automatic=time_s is None or np.isscalar(time_s))
    frequency_dependent = any(m.frequency_dependent or np.any(m.loss_factor)
                              for j in spec.joints for m in j.mounts)
    if method == "auto" and frequency_dependent and spec.has_snubbers:
        raise TransientError(
            "the model has snubbers, which need time stepping, and mounts with a loss factor "
            "or a stiffness table, which time stepping cannot model; give method='fft' "
            "(--method fft) to run the linear model with the snubbers open, or give those "
            "mounts viscous damping")
    if spec.beams and spec.has_snubbers and method != "fft":
        names = ", ".join(b.name for b in spec.beams)
        raise TransientError(
            f"the model has snubbers, which need time stepping, and flexible beams ({names}), "
            "which only the FFT route solves, and it is linear; give method='fft' to run the "
            "linear model with the snubbers open (--method fft), or remove the snubbers")
    if method == "fft" or (method == "auto" and (frequency_dependent or spec.beams)):
        if spec.has_snubbers:
            note = "; ".join(filter(None, [note, "the FFT route is linear: the snubbers stay "
                                                 "open"]))
        return fft_transient_response(spec, time, base_acceleration, responses, quantity,
                                      tolerance, end, mounts, note)
    source = BaseInput(time, base_acceleration)
    stepper = ContactStepper(spec) if spec.has_snubbers else TreeStepper(spec)
    wanted, units = response_signals(spec, stepper, responses, quantity)
    deflections, mount_list = mount_signals(spec, stepper, mounts)
    signals = join_signals(wanted, deflections)      # the stepper tracks y and −y
    rates = _rates(spec, source) if step_s is None or end is None else None
    plan = plan_step(rates, time.step, time.duration, source.end, source.shortest_part_s,
                     source.sampled, tolerance, step_s, end)
    check_cost(plan, len(spec.bodies), len(responses), len(signals),
               rates.slowest_decay if rates is not None else np.inf)
    runs, value, error, peak_time, two_sided = _extrapolate(
        stepper, source, signals, len(responses), plan, tolerance, levels)
    contacts = contact_table(stepper.contacts, stepper.events, time.start) if isinstance(
        stepper, ContactStepper) else None
    return _result(time, plan, responses, quantity, units, source, runs, value, error,
                   peak_time, two_sided, mount_list, note, contacts, _orders(stepper))


def _check_options(tolerance, method, step_s, levels) -> None:
    if isinstance(tolerance, bool) or not (isinstance(tolerance, (int, float, np.floating))
                                           and np.isfinite(tolerance) and 1e-12 < tolerance < 1):
        raise TransientError(f"tolerance: expected a number in (1e-12, 1), got {tolerance!r}")
    if method not in ("auto", "step", "fft"):
        raise TransientError(f"method: unknown {method!r}; use 'auto', 'step' or 'fft'")
    if step_s is not None and (isinstance(step_s, bool) or not (
            isinstance(step_s, (int, float, np.floating)) and np.isfinite(step_s)
            and step_s > 0)):
        raise TransientError(f"step_s: expected a positive time step, got {step_s!r}")
    if levels is not None and (isinstance(levels, bool) or not isinstance(
            levels, (int, np.integer)) or not 1 <= levels <= MAX_LEVELS):
        raise TransientError(f"levels: expected an integer from 1 to {MAX_LEVELS}, got "
                             f"{levels!r}")


def _output_axis(time_s, base_acceleration) -> tuple[Time, Mapping, str]:
    """The output axis given, or the one fitted to the pulses, with the inputs and a note."""
    if time_s is None or np.isscalar(time_s):
        # a scalar is the output step, validated there (a bool or a string is refused)
        return pulse_time_axis(base_acceleration, cast("float | None", time_s))
    return time_axis_of(time_s), base_acceleration, ""


def _end_request(end_s, time: Time, automatic: bool) -> float | None:
    """The end asked for, s after the first sample, or None for the automatic end."""
    if isinstance(end_s, str):
        if end_s != "auto":
            raise TransientError(f"end_s: expected a time in s or 'auto', got {end_s!r}")
        return None
    if end_s is None:
        return None if automatic else time.duration
    if isinstance(end_s, bool) or not (isinstance(end_s, (int, float, np.floating))
                                       and np.isfinite(end_s) and end_s > 0):
        raise TransientError(f"end_s: expected a finite end time > 0 s after the first "
                             f"sample, got {end_s!r}; or 'auto' to wait until the response "
                             "has decayed")
    return float(end_s)


def _rates(spec: ModelSpec, source: BaseInput) -> ModalRates:
    band = input_bandwidth(source.time.step if source.sampled else None,
                           source.shortest_part_s, source.time.step)
    return modal_rates(spec, band)


def _extrapolate(stepper: TreeStepper, source: BaseInput, signals: SignalSet, nresp: int,
                 plan: StepPlan, tolerance: float, levels: int | None):
    """Runs at h, h/2, ... until the extrapolated peaks meet the tolerance.

    Returns the runs kept, and per tracked signal (maxima, then maxima of the
    negation) the signed extrapolated peak, its error estimate and time (s
    after the first sample).
    """
    every, nlevels = plan.every, levels if levels is not None else 2
    runs: list[StepRun] = []
    record = np.arange(nresp)
    for refinement in range(MAX_LEVELS - 1):
        while len(runs) < nlevels:
            m = every * 2 ** len(runs)
            h = source.time.step / m
            runs.append(stepper.run(h, (plan.nout - 1) * m, source.columns,
                                    source.forcing(h, m), signals, record, m))
        peaks = np.array([_peaks_of(run, source.knots(run.every)) for run in runs])
        orders = _orders(stepper)
        value, error = richardson(peaks[..., 0], orders)
        if orders is None:
            error = ROMBERG_SAFETY * error
        # Rounding: the finest run's values carry about one unit of rounding per step.
        error = np.maximum(error, max(ROUNDING * runs[-1].nsteps, RESOLUTION) * np.abs(value))
        if source.kinks_between_samples and len(runs) > 1:
            # A kink inside a step adds an O(h²) error whose factor varies with where it falls,
            # level by level: extrapolation does not remove it.  Twice the spread of the two
            # finest runs and of the extrapolated value bounds it (measured: 1.1x suffices).
            raw = peaks[-2:, :, 0]
            error = np.maximum(error, 2 * np.maximum(np.abs(value - raw[1]),
                                                     np.abs(raw[1] - raw[0])))
        two_sided = value
        value, error, peak_time = signed_peaks(value, error, peaks[-1, :, 1] * runs[-1].step_s,
                                               len(signals))
        scale = np.r_[np.abs(value[:nresp]), np.full(len(value) - nresp, np.abs(
            value[nresp:]).max(initial=0.0))]
        if levels is not None or np.all(error <= tolerance * scale) \
                or refinement == MAX_LEVELS - 2:
            break
        if nlevels < 3:
            nlevels += 1           # one more Romberg column: O(h⁶)
        else:
            runs = runs[1:]        # drop the coarsest level, add a finer one
            every *= 2
    return runs, value, error, peak_time, two_sided


def _orders(stepper: TreeStepper) -> int | None:
    """Romberg columns: all, unless contact events occurred (their location inside a step
    leaves an h³ term: only the h² term is removed, :func:`.sample_peaks.richardson`)."""
    events = getattr(stepper, "events", None)
    return 1 if events and any(events) else None


def _result(time: Time, plan: StepPlan, responses, quantity, units, source: BaseInput, runs,
            value, error, peak_time, two_sided, mounts, note: str, contacts, orders
            ) -> TransientResponse:
    history, _ = richardson(np.array([r.history for r in runs]), orders)
    nr = len(responses)
    scale = np.array([STANDARD_GRAVITY if u == "g" else 1.0 for u in units])
    n = len(value)
    table = MountTable(tuple(name for name, _ in mounts), np.abs(value[nr:]).reshape(-1, 3),
                       peak_time[nr:].reshape(-1, 3) + time.start,
                       tuple(getattr(mount, "travel", None) for _, mount in mounts),
                       tuple(bool(getattr(mount, "oriented", False)) for _, mount in mounts),
                       np.maximum(two_sided[nr:n], 0.0).reshape(-1, 3),
                       np.maximum(two_sided[n + nr:], 0.0).reshape(-1, 3),
                       tuple(getattr(mount, "travel_negative", None) for _, mount in mounts))
    inputs = source.forcing(time.step, 1)(0, plan.nout)[0]
    return TransientResponse(Time(time.step, plan.nout, time.start), tuple(responses), quantity,
                             units, history / scale, value[:nr] / scale,
                             peak_time[:nr] + time.start, error[:nr] / scale, source.names,
                             inputs, table, "step", runs[-1].step_s, note,
                             _input_functions(source), contacts)


def _input_functions(source: BaseInput) -> tuple:
    """Every input as a callable (samples as a record channel on the axis), for an exact
    input SRS."""
    return tuple(item if callable(item) else RecordChannel(source.time, np.asarray(item, float))
                 for item in source.items)


def _peaks_of(run: StepRun, knots: np.ndarray) -> np.ndarray:
    """(nsignals, 2): refined maximum of every signal of a run and its position in steps."""
    values, at = refine_peaks(run.window, run.best_index.astype(np.int64),
                              np.sort(knots.astype(float)))
    jump = (run.jump_index >= 0) & (np.nan_to_num(run.jump_value, nan=-np.inf) > values)
    return np.stack([np.where(jump, run.jump_value, values),
                     np.where(jump, run.jump_index, at)], axis=1)

