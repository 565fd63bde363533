"""Transient response to base acceleration: Newmark on the tree, with accuracy control.

Notes
-----
Average-acceleration Newmark has an error expansion in even powers of the
step, c₂h² + c₄h⁴ + ..., for an input that is smooth between breakpoints on
the step grid.  Runs at h, h/2 (then h/4) sharing the output samples are
combined by Romberg extrapolation (O(h⁴), then O(h⁶)); the difference to the
value one order lower is the reported error estimate (conservative: it is
about the error of the lower-order value).  Peaks are refined between
samples on each run (:mod:`._peaks`) and extrapolated the same way.  While
the estimate exceeds the tolerance, a level is added: h/4, then h/8 with h
dropped, and so on (at most three runs are kept).

The first step is chosen from the model (ω_max h ≤ 0.5 for the highest
undamped natural frequency) and the input (4 steps per breakpoint interval,
and per sample of a record), and divides the output step.  The end time, unless given, is the input's end
plus ln(1/tol)/σ, σ the slowest modal decay rate, so that the response left
after it is below the tolerance.

It is a little longer than 400 lines because the step and end-time choice, the Richardson levels and the peak refinement share one set of private helpers; the FFT route is already its own module.
"""

from __future__ import annotations

from typing import Callable, Mapping, Sequence

import numpy as np
import scipy.linalg

from ...elements import point_map
from ...errors import SolverError, TransientError  # TransientError re-exported
from ...model.spec import BASE, DOFS, ModelSpec
from ...results.transient import MountTable, TransientResponse
from ...solvers import NewtonEulerModel
from ...solvers.transient import SignalSet, TreeStepper
from ...time_axis import Time
from ...units import STANDARD_GRAVITY
from .sample_peaks import refine_peaks, richardson
from ..selection import parse_excitation, parse_response

__all__ = ["QUANTITIES", "TransientError", "mount_signals", "response_signals",
           "transient_response"]

#: Quantity -> (order of the time derivative, absolute?)
QUANTITIES = {"displacement": (0, True), "velocity": (1, True), "acceleration": (2, True),
              "relative_displacement": (0, False), "relative_velocity": (1, False),
              "relative_acceleration": (2, False)}
#: Largest number of Richardson levels tried (h ... h/2^(n-1)).
MAX_LEVELS = 6
#: Memory the histories may use, bytes.
MEMORY_LIMIT = 2**30
#: Body-steps (bodies x Newmark steps over the first two levels) an automatic end time may
#: ask for: 0.2-0.3 us each, so one or two minutes of stepping.  Above it the run is refused
#: with the end time it would need, instead of running for an hour.
WORK_LIMIT = 5e8
#: Largest model (DOFs) whose modes are found by a dense eigensolution for the step choice.
DENSE_MODES_LIMIT = 600


Acceleration = np.ndarray | Callable[[np.ndarray], np.ndarray]


def response_signals(spec: ModelSpec, stepper: TreeStepper, names: Sequence[str],
                     quantity: str) -> tuple[SignalSet, tuple[str, ...]]:
    """Signals of ``BODY[.POINT].DOF`` responses and their units (acceleration in g)."""
    if quantity not in QUANTITIES:
        raise TransientError(f"quantity: unknown {quantity!r}; use one of "
                             f"{', '.join(QUANTITIES)}")
    order, absolute = QUANTITIES[quantity]
    points = [parse_response(n, spec) for n in names]
    body = np.array([[stepper.position(p.body), -1] for p in points], dtype=np.int64)
    selector = np.zeros((len(points), 2, 6))
    base = np.zeros((len(points), 6))
    units = []
    for i, p in enumerate(points):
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
                        s[t] = sign * point_map(mount.at - spec.bodies[name].centroid)[axis]
                body.append(b)
                selector.append(s)
    n = len(names)
    return SignalSet(tuple(names), np.array(body, dtype=np.int64).reshape(n, 2),
                     np.array(selector).reshape(n, 2, 6), np.zeros(n, dtype=np.int64),
                     np.zeros((n, 6))), mounts


def _join(a: SignalSet, b: SignalSet) -> SignalSet:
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


class BaseInput:
    """Base acceleration per excited DOF: sampled records or callables, SI.

    Arrays are samples on the output axis, linear between samples (so every
    sample is a breakpoint) and zero after the last one.  A callable
    ``f(t_seconds) -> ndarray`` is evaluated at the solver's steps; it may
    carry ``breakpoints`` (times where it or its slope jumps, s), and its
    input is taken to end at the last breakpoint.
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
        knots = np.unique(np.round(np.asarray(knots, dtype=float) / time.step, 6))
        off = np.abs(knots - np.round(knots)) > 1e-6
        if np.any(off):
            raise TransientError(
                f"breakpoint at {knots[off][0] * time.step + time.start:.9g} s is not on the "
                f"time axis (step {time.step:.6g} s); choose a step that divides the pulse's "
                "times")
        self.knots_out = np.round(knots).astype(np.int64)   # in output steps
        if self.knots_out.size > 1 and np.min(np.diff(self.knots_out)) < 2:
            raise TransientError(
                f"the time step {time.step:.6g} s is too coarse for the input: a part of it "
                "is shorter than 2 steps; use a step of at most half its shortest part")

    def knots(self, every: int) -> np.ndarray:
        """Breakpoints in solver steps."""
        k = self.knots_out * every
        if self.sampled:
            k = np.union1d(k, np.arange(self.time.n) * every)
        return k.astype(float)

    def forcing(self, h: float, every: int):
        """The ``forcing(start, stop)`` callback of :meth:`TreeStepper.run` for step ``h``."""
        n = self.time.n
        knots = self.knots_out * every
        last = (n - 1) * every

        def forcing(start: int, stop: int):
            steps = np.arange(start, stop)
            accel = np.zeros((len(steps), len(self.items)))
            jumps = np.zeros_like(accel)
            t = self.time.start + steps * h
            for j, item in enumerate(self.items):
                if callable(item):
                    values = np.asarray(item(t), dtype=float)
                    if values.shape != t.shape or not np.all(np.isfinite(values)):
                        raise TransientError(
                            f"base_acceleration[{self.names[j]!r}]: the callable must return "
                            f"finite values, one per time, got shape {values.shape}")
                    accel[:, j] = values
                    here = np.flatnonzero(np.isin(steps, knots) & (steps > 0))
                    if here.size:
                        eps = 1e-10 * max(h, float(np.max(np.abs(t[here]))))
                        left = np.asarray(item(t[here] - eps), dtype=float)
                        jump = values[here] - left
                        scale = max(float(np.max(np.abs(values))), 1e-300)
                        jumps[here, j] = np.where(np.abs(jump) > 1e-8 * scale, jump, 0.0)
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


def model_rates(spec: ModelSpec) -> tuple[float, float]:
    """(highest undamped natural frequency, slowest modal decay rate), rad/s and 1/s.

    From the Newton–Euler matrices: undamped eigenvalues of (K, M) and the
    eigenvalues of the damped state matrix.  Dense, so limited to
    ``DENSE_MODES_LIMIT`` DOFs.
    """
    ne = NewtonEulerModel(spec)
    n = ne.mass.shape[0]
    if n > DENSE_MODES_LIMIT:
        raise TransientError(f"the model has {n} DOFs; give step_s and end_s explicitly for "
                             f"more than {DENSE_MODES_LIMIT} (the automatic choice solves its "
                             "modes densely)")
    omega2 = scipy.linalg.eigvalsh(ne.stiffness, ne.mass)
    minv = np.linalg.inv(ne.mass)
    state = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ ne.stiffness, -minv @ ne.damping]])
    decay = -np.linalg.eigvals(state).real
    return float(np.sqrt(max(omega2.max(), 0.0))), float(decay.min())


def transient_response(spec: ModelSpec, time_s: Time | np.ndarray,
                       base_acceleration: Mapping[str, Acceleration],
                       responses: Sequence[str], quantity: str = "acceleration",
                       tolerance: float = 1e-4, method: str = "auto",
                       step_s: float | None = None, end_s: float | None = None,
                       levels: int | None = None, mounts: bool = True) -> TransientResponse:
    """Response histories to base acceleration, starting from rest.

    Parameters
    ----------
    spec : ModelSpec
    time_s : Time or array_like
        Uniform output axis; arrays in ``base_acceleration`` are sampled on it.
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
        ``fft``: frequency-domain route (any joints); ``auto`` picks ``step``
        when it can.
    step_s, end_s : float, optional
        Fix the first solver step (a divisor of the output step is used) or
        the end time instead of choosing them.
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
    >>> result = transient_response(spec, time, {"base.y": a}, ["m.y"], end_s=0.04)
    >>> result.units[0], bool(result.error_estimate[0] < 1e-4 * abs(result.peak[0]))
    ('g', True)
    """
    time = time_s if isinstance(time_s, Time) else _time_axis(time_s)
    if not (np.isfinite(tolerance) and 1e-12 < tolerance < 1):
        raise TransientError(f"tolerance: expected a number in (1e-12, 1), got {tolerance!r}")
    if method not in ("auto", "step", "fft"):
        raise TransientError(f"method: unknown {method!r}; use 'auto', 'step' or 'fft'")
    frequency_dependent = any(m.frequency_dependent or np.any(m.loss_factor)
                              for j in spec.joints for m in j.mounts)
    if method == "fft" or (method == "auto" and frequency_dependent):
        from .transient_fft import fft_transient_response
        return fft_transient_response(spec, time, base_acceleration, responses, quantity,
                                      tolerance, end_s, mounts)
    source = BaseInput(time, base_acceleration)
    stepper = TreeStepper(spec)
    wanted, units = response_signals(spec, stepper, responses, quantity)
    deflections, mounts = mount_signals(spec, stepper, mounts)
    signals = tracked = _join(wanted, deflections)   # the stepper tracks y and −y
    if step_s is None or end_s is None:
        omega_max, decay = model_rates(spec)
    if end_s is None:
        if decay <= 1e-12 * max(omega_max, 1.0):
            raise SolverError("a mode of the model is undamped, so its response never decays: "
                              "give end_s")
        end_s = source.end + np.log(1 / tolerance) / decay
        automatic_end = True
    else:
        automatic_end = False
    end_s = max(float(end_s), time.duration)
    nout = int(np.ceil(round(end_s / time.step, 9))) + 1
    first = step_s if step_s is not None else 0.5 / omega_max
    if source.knots_out.size > 1:
        first = min(first, np.min(np.diff(source.knots_out)) * time.step / 4)
    if step_s is not None and not (np.isfinite(step_s) and step_s > 0):
        raise TransientError(f"step_s: expected a positive time step, got {step_s!r}")
    every = max(1, int(np.ceil(time.step / first - 1e-9)))
    if source.sampled and step_s is None:
        # A record is linear between samples: every sample is a kink of ẅ.  Four steps per
        # sample let the peak search interpolate inside each smooth piece.
        every = max(every, 4)
    nlevels = levels if levels is not None else 2
    if automatic_end:
        work = len(spec.bodies) * (nout - 1) * every * 3  # levels h and h/2
        if work > WORK_LIMIT:
            raise TransientError(
                f"the response takes {end_s:.4g} s to decay to the tolerance (its slowest mode "
                f"decays as exp(-{decay:.3g} t)), about {work:.1e} body-steps of Newmark "
                f"(minutes to hours); give an end time (end_s, --end on the command line), "
                "e.g. a few periods of the modes the input excites, or add damping")
    need = 8 * nout * len(responses) * 5 + 8 * len(signals) * 64
    if need > MEMORY_LIMIT:
        raise TransientError(f"the request needs about {need / 2**20:.0f} MiB for {nout} output "
                             f"samples of {len(responses)} histories (limit "
                             f"{MEMORY_LIMIT / 2**20:.0f} MiB); ask fewer responses, a "
                             "coarser output step" + (
                                 f" or an earlier end (the automatic end, {end_s:.4g} s, waits "
                                 "for the slowest mode to decay; end_s, --end on the command "
                                 "line)" if automatic_end else ""))
    runs = []
    record = np.arange(len(responses))
    refinements = 0
    while True:
        while len(runs) < nlevels:
            m = every * 2 ** len(runs)
            runs.append(stepper.run(time.step / m, (nout - 1) * m, source.columns,
                                    source.forcing(time.step / m, m), signals, record, m))
        peaks = np.array([_peaks_of(run, source.knots(run.every)) for run in runs])
        value, error = richardson(peaks[..., 0])
        value, error, peak_time = signed_peaks(value, error, peaks[-1, :, 1] * runs[-1].step_s,
                                               len(tracked))
        nr = len(responses)
        scale = np.r_[np.abs(value[:nr]), np.full(len(value) - nr, np.abs(value[nr:]).max(
            initial=0.0))]
        done = levels is not None or np.all(error <= tolerance * scale)
        if done or refinements >= MAX_LEVELS - 2:
            break
        refinements += 1
        if nlevels < 3:
            nlevels += 1           # one more Romberg column: O(h⁶)
        else:
            runs = runs[1:]        # drop the coarsest level, add a finer one
            every *= 2
    history, _ = richardson(np.array([r.history for r in runs]))
    scale = np.array([STANDARD_GRAVITY if u == "g" else 1.0 for u in units])
    table = MountTable(tuple(name for name, _ in mounts),
                       np.abs(value[len(responses):]).reshape(-1, 3),
                       peak_time[len(responses):].reshape(-1, 3) + time.start,
                       tuple(getattr(mount, "travel", None) for _, mount in mounts))
    out_time = Time(time.step, nout, time.start)
    inputs = source.forcing(time.step, 1)(0, nout)[0]
    return TransientResponse(out_time, tuple(responses), quantity, units, history / scale,
                             value[:len(responses)] / scale,
                             peak_time[:len(responses)] + time.start,
                             error[:len(responses)] / scale, source.names, inputs, table,
                             "step", runs[-1].step_s)


def _peaks_of(run, knots: np.ndarray) -> np.ndarray:
    """(nsignals, 2): refined maximum of every signal of a run and its position in steps."""
    values, at = refine_peaks(run.window, run.best_index.astype(np.int64),
                              np.sort(knots.astype(float)))
    jump = (run.jump_index >= 0) & (np.nan_to_num(run.jump_value, nan=-np.inf) > values)
    return np.stack([np.where(jump, run.jump_value, values),
                     np.where(jump, run.jump_index, at)], axis=1)


def _time_axis(time_s) -> Time:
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
