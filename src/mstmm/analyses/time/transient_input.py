"""The base input of a transient: its output axis, breakpoints, jumps and values per step.

Notes
-----
**Jumps.**  A pulse edge that jumps (the sawtooth's, the square's) is a
breakpoint, and every breakpoint lies on the output axis, hence on a solver
step at every Richardson level (a level divides the step by 2).  There the
solver is given both limits: the step that ends at the jump integrates with
the left limit, the next step starts from the right limit, and the state
(x, ẋ) is carried across.  An input that knows its limits (``limits(t) ->
(left, right)``, as the pulses of :mod:`mstmm.environments.pulses` do) gives
them exactly; for any other callable they are read just beside the
breakpoint.

**Output axis of a pulse** (:func:`pulse_time_axis`).  The coarsest step
T/N, N = 100 ... 3999, on which every breakpoint falls on a sample (T the
main pulse's duration).  When none does (a compensated sawtooth's pre-pulse
lasts an irrational multiple of T), the axis is aligned on the jumps instead:
it starts just before 0 so that every jump is a sample, and the kinks left
between samples (the pre-pulse's start, the post-pulse's end, where the
input is continuous) are integrated across; their O(h²) error varies with
where they fall in a step, so the error estimate then also covers the spread
of the finest runs (:mod:`mstmm.analyses.time.transient`).  Only when no step
holds the jumps is the pulse sampled at T/2000.  The result's ``note`` says which.
"""

from __future__ import annotations

from typing import Callable, Mapping, cast

import numpy as np

from ...errors import TransientError
from ...time_axis import Time
from ..selection import parse_excitation

__all__ = ["Acceleration", "BaseInput", "SAMPLED_STEPS_PER_PULSE", "STEPS_PER_PULSE",
           "pulse_time_axis", "time_axis_of"]

Acceleration = np.ndarray | Callable[[np.ndarray], np.ndarray]

#: Smallest and largest number of output steps per pulse duration tried for the output step.
STEPS_PER_PULSE = (100, 4000)
#: Output steps per pulse duration when the pulse must be sampled (no step fits its times).
SAMPLED_STEPS_PER_PULSE = 2000
#: Relative size (to the input's largest value) below which a difference of the two
#: limits of a plain callable is rounding, not a jump.
JUMP_RTOL = 1e-8


class BaseInput:
    """Base acceleration per excited DOF: sampled records or callables, SI.

    Arrays are samples on the output axis, linear between samples (so every
    sample is a breakpoint) and zero after the last one.  A callable
    ``f(t_seconds) -> ndarray`` is evaluated at the solver's steps; it may
    carry ``breakpoints`` (times where it or its slope jumps, s) and
    ``limits(t) -> (left, right)``, and its input is taken to end at the last
    breakpoint.
    """

    def __init__(self, time: Time, base_acceleration: Mapping[str, Acceleration]) -> None:
        if not base_acceleration:
            raise TransientError("base_acceleration: give at least one base DOF, e.g. "
                                 "{'base.y': a}")
        self.time = time
        self.names = tuple(sorted(base_acceleration, key=parse_excitation))
        self.columns = [parse_excitation(n) for n in self.names]
        self.items = [base_acceleration[n] for n in self.names]
        knots: list[float] = []
        self.end = 0.0
        for name, item in zip(self.names, self.items):
            if callable(item):
                points = np.asarray(getattr(item, "breakpoints", ()), dtype=float)
                knots += list(points - time.start)
                self.end = max(self.end, float(points.max() - time.start) if points.size
                               else time.duration)
                continue
            samples = np.asarray(item, dtype=float)
            if samples.shape != (time.n,):
                raise TransientError(f"base_acceleration[{name!r}]: expected {time.n} samples "
                                     f"(one per time step), got shape {samples.shape}")
            if not np.all(np.isfinite(samples)):
                bad = int(np.flatnonzero(~np.isfinite(samples))[0])
                raise TransientError(f"base_acceleration[{name!r}]: sample {bad} (t = "
                                     f"{time.seconds[bad]:.6g} s) is not finite; remove NaN/inf")
            self.end = max(self.end, time.duration)
        self.sampled = any(not callable(i) for i in self.items)
        #: Kinks between samples (a pulse on an axis shifted to its jumps): the error is then
        #: not a clean series in h², and the estimate is taken against the finest run itself.
        self.kinks_between_samples = any(isinstance(i, _OnAxis) and i.hidden
                                         for i in self.items)
        steps_at = np.unique(np.round(np.asarray(knots, dtype=float) / time.step, 6))
        off = np.abs(steps_at - np.round(steps_at)) > 1e-6
        if np.any(off):
            raise TransientError(
                f"breakpoint at {steps_at[off][0] * time.step + time.start:.9g} s is not on the "
                f"time axis (step {time.step:.6g} s); choose a step that divides the pulse's "
                "times (or leave the axis to the analysis: time_s=None)")
        self.knots_out = np.round(steps_at).astype(np.int64)   # in output steps
        if self.knots_out.size > 1 and np.min(np.diff(self.knots_out)) < 2:
            raise TransientError(
                f"the time step {time.step:.6g} s is too coarse for the input: a part of it "
                "is shorter than 2 steps; use a step of at most half its shortest part")

    @property
    def shortest_part_s(self) -> float | None:
        """Shortest time between two breakpoints of the callables, s (None if < 2)."""
        if self.knots_out.size < 2:
            return None
        return float(np.min(np.diff(self.knots_out))) * self.time.step

    def knots(self, every: int) -> np.ndarray:
        """Breakpoints in solver steps."""
        k = self.knots_out * every
        if self.sampled:
            k = np.union1d(k, np.arange(self.time.n) * every)
        return k.astype(float)

    def forcing(self, h: float, every: int):
        """The ``forcing(start, stop)`` callback of :meth:`TreeStepper.run` for step ``h``:
        the right limit of the input at each step and the jump there (right − left)."""
        n = self.time.n
        knots = self.knots_out * every
        last = (n - 1) * every

        def forcing(start: int, stop: int):
            steps = np.arange(start, stop)
            accel = np.zeros((len(steps), len(self.items)))
            jumps = np.zeros_like(accel)
            t = self.time.start + steps * h
            at_knot = np.flatnonzero(np.isin(steps, knots))
            for j, item in enumerate(self.items):
                if callable(item):
                    values = _finite(item(t), t, self.names[j])
                    if at_knot.size:
                        left, right = _limits(item, t[at_knot], values[at_knot], h,
                                              self.names[j])
                        values[at_knot] = right
                        # From rest at the first step: only the right limit matters there.
                        jumps[at_knot, j] = np.where(steps[at_knot] > 0, right - left, 0.0)
                    accel[:, j] = values
                else:
                    samples = np.asarray(item, dtype=float)
                    index = np.minimum(steps // every, n - 1)
                    frac = (steps - index * every) / every
                    nxt = np.minimum(index + 1, n - 1)
                    value = samples[index] * (1 - frac) + samples[nxt] * frac
                    accel[:, j] = np.where(steps <= last, value, 0.0)
                    at_end = steps == last
                    if np.any(at_end) and samples[-1] != 0.0 and last > 0:
                        accel[at_end, j] = 0.0          # the record ends: the base stops
                        jumps[at_end, j] = -samples[-1]
            return accel, jumps
        return forcing


def _finite(values, t: np.ndarray, name: str) -> np.ndarray:
    values = np.array(values, dtype=float)
    if values.shape != t.shape or not np.all(np.isfinite(values)):
        raise TransientError(f"base_acceleration[{name!r}]: the callable must return finite "
                             f"values, one per time, got shape {values.shape}")
    return values


def _limits(item, t: np.ndarray, values: np.ndarray, h: float, name: str
            ) -> tuple[np.ndarray, np.ndarray]:
    """Left and right limits of a callable at breakpoints ``t``."""
    if hasattr(item, "limits"):
        left, right = item.limits(t)
        return _finite(left, t, name), _finite(right, t, name)
    # A plain callable: read it just beside the breakpoint.  Where the two sides differ by
    # more than rounding it jumps; elsewhere its own value is both limits.
    eps = 1e-10 * max(h, float(np.max(np.abs(t))))
    left, right = _finite(item(t - eps), t, name), _finite(item(t + eps), t, name)
    scale = max(float(np.max(np.abs(values))), float(np.max(np.abs(right))), 1e-300)
    jumped = np.abs(right - left) > JUMP_RTOL * scale
    return np.where(jumped, left, values), np.where(jumped, right, values)


def time_axis_of(time_s) -> Time:
    """A :class:`Time` from a Time or an array of uniformly spaced times."""
    if isinstance(time_s, Time):
        return time_s
    t = np.asarray(time_s, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise TransientError("time_s: expected a Time or at least 2 uniformly spaced times")
    if not np.all(np.isfinite(t)):
        raise TransientError("time_s: the times must be finite")
    step = np.diff(t)
    if np.any(step <= 0):
        raise TransientError(f"time_s: times must increase; step {int(np.argmin(step))} is "
                             f"{step.min():.6g} s")
    if np.ptp(step) > 1e-6 * step.mean():
        raise TransientError(f"time_s: the step varies from {step.min():.6g} to "
                             f"{step.max():.6g} s; resample the record on a uniform step")
    return Time(float(step.mean()), len(t), float(t[0]))


def pulse_time_axis(base_acceleration: Mapping[str, Acceleration],
                    step_s: float | None = None) -> tuple[Time, dict, str]:
    """The output axis the analysis chooses for inputs that are pulses (callables with
    breakpoints), from t = 0 to the end of the input.

    Parameters
    ----------
    base_acceleration : mapping
        ``{"base.y": pulse}``; every value a callable with ``breakpoints``.
    step_s : float, optional
        The output step to use instead of the fitted one.

    Returns
    -------
    time : Time
    inputs : dict
        The inputs, unchanged, or their samples on the axis (linear between
        samples) when no step fits their breakpoints.
    note : str
        What was done, for the user ("" when the inputs are exact on the axis).

    Examples
    --------
    >>> from mstmm.environments import pulse_from_name
    >>> time, _, note = pulse_time_axis({"base.y": pulse_from_name("half-sine", 30, 0.011)})
    >>> round(time.step * 1e6, 6), time.n, note
    (110.0, 101, '')
    """
    points, durations = [], []
    for name, item in base_acceleration.items():
        knots = np.asarray(getattr(item, "breakpoints", ()), dtype=float) if callable(item) \
            else np.zeros(0)
        if knots.size < 2:
            raise TransientError(f"base_acceleration[{name!r}]: the output axis can be chosen "
                                 "only for pulses (callables with breakpoints); give time_s")
        points.append(knots)
        durations.append(float(getattr(item, "duration", np.ptp(knots))))
    knots = np.unique(np.concatenate(points))
    if knots.min() < 0:
        raise TransientError(f"the input starts at {knots.min():.6g} s, before t = 0; give "
                             "time_s starting there")
    end = float(knots.max())
    duration = min(durations)
    if step_s is not None:
        if isinstance(step_s, bool) or not (isinstance(step_s, (int, float, np.floating))
                                            and np.isfinite(step_s) and step_s > 0):
            raise TransientError(f"time_s: expected a finite output step > 0 s, got "
                                 f"{step_s!r}")
        return Time(float(step_s), int(np.ceil(round(end / step_s, 9))) + 1), \
            dict(base_acceleration), ""
    steps = duration / np.arange(*STEPS_PER_PULSE)
    ratio = knots[None, :] / steps[:, None]
    on_grid = np.all(np.abs(ratio - np.round(ratio)) < 1e-6, axis=1)
    if np.any(on_grid):
        step = float(steps[np.argmax(on_grid)])
        return Time(step, int(round(end / step)) + 1), dict(base_acceleration), ""
    shifted = _axis_on_the_jumps(base_acceleration, knots, duration, end)
    if shifted is not None:
        return shifted
    step = duration / SAMPLED_STEPS_PER_PULSE
    time = Time(step, int(np.ceil(end / step)) + 2)
    note = (f"no output step fits all of the input's jumps {knots.round(9)} s, so it is "
            f"sampled at T/{SAMPLED_STEPS_PER_PULSE} = {step:.3g} s and taken as linear "
            "between samples (an error of about one step's share of the pulse at each jump)")
    # every input here is a pulse (callable): arrays were given with their own axis
    sampled = {name: _finite(cast(Callable, item)(time.seconds), time.seconds, name)
               for name, item in base_acceleration.items()}
    return time, sampled, note


def _axis_on_the_jumps(base_acceleration, knots, duration, end):
    """An axis whose samples hold every jump, its start shifted below 0, when no axis from
    t = 0 holds every breakpoint (a compensated pulse whose pre-pulse lasts an irrational
    multiple of T).  The breakpoints left between samples are kinks (the input continuous
    there), which the solver integrates across; None if no step holds the jumps."""
    found: list[float] = []
    for name, item in base_acceleration.items():
        points = np.asarray(item.breakpoints, dtype=float)
        left, right = _limits(item, points, _finite(item(points), points, name), duration, name)
        found += list(points[np.abs(right - left) > JUMP_RTOL * max(
            float(np.max(np.abs(np.r_[left, right]))), 1e-300)])
    starts = [float(getattr(item, "main_start", 0.0)) for item in base_acceleration.values()]
    anchor = min(found) if found else min(starts)
    jumps = np.asarray(found, dtype=float)
    for n in range(*STEPS_PER_PULSE):
        step = duration / n
        ratio = (jumps - anchor) / step
        if np.all(np.abs(ratio - np.round(ratio)) < 1e-6):
            break
    else:
        return None
    start = anchor - np.ceil(anchor / step - 1e-9) * step
    time = Time(step, int(np.ceil(round((end - start) / step, 9))) + 1, start)
    offset = (knots - start) / step
    on = np.abs(offset - np.round(offset)) < 1e-6
    kept = {name: _OnAxis(item, np.asarray(item.breakpoints, float)[np.isin(
        item.breakpoints, knots[on])]) for name, item in base_acceleration.items()}
    note = (f"no output step from t = 0 fits all of the input's times, so the axis starts at "
            f"{start:.6g} s, where every jump falls on a sample; its kinks at "
            f"{knots[~on].round(9)} s lie between samples and are integrated across")
    return time, kept, note


class _OnAxis:
    """A pulse that shows only the breakpoints on the output axis (its kinks between
    samples are left to the solver's steps)."""

    def __init__(self, pulse, breakpoints: np.ndarray) -> None:
        self.pulse = pulse
        self.breakpoints = breakpoints
        self.duration = getattr(pulse, "duration", None)
        self.hidden = len(breakpoints) < len(np.asarray(pulse.breakpoints))

    def __call__(self, t):
        return self.pulse(t)

    def limits(self, t):
        return _limits(self.pulse, np.asarray(t, float), self.pulse(np.asarray(t, float)),
                       1.0, "input")
