"""Transient response by the frequency-domain route (any joints, e.g. tabulated rubber).

Notes
-----
The base acceleration is taken linear between the output samples u_n (the
ramp-invariant assumption of the stepping route).  Its Fourier transform is
h sinc²(f h) Ũ(f), Ũ the h-periodic transform of the samples, so the exact
response sampled at t_m = m h is, with a window of N samples (period T = N h)::

    y_m = IDFT[ H_eff(f_k) DFT(u)_k ],   H_eff(f) = Σ_l H(f + l/h) sinc²(f h + l)

summed over aliases |l| ≤ 2.  H comes from the Riccati solver's load
response: relative centroid motion per unit base acceleration solves
(K(Ω) − Ω² M + iΩ C) x = −M R (no H − R cancellation, finite at 0 Hz).  Only
transforms that decay with f are summed (relative displacement and velocity,
absolute acceleration); the base's own motion is added or removed in time,
integrated exactly for piecewise-linear ẅ.

Errors: the periodic response wraps the tail of the response after T onto
the window's start; its size is estimated by the largest |y| in the last 2 %
of the window, and the window doubles until that is below the tolerance
(or stops shrinking: a hysteretic loss factor makes the response non-causal,
with tails like 1/t, and the reported estimate then exceeds the tolerance).
The alias sum's truncation is estimated by the size of its outermost terms.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from ...environments import RecordChannel
from ...errors import SolverError, TransientError
from ...model.beams import undamped_beam_error
from ...model.spec import BASE, ModelSpec
from ...results.transient import MountTable, TransientResponse
from ...solvers import RiccatiSolver
from ...solvers.transient import TreeStepper
from ...time_axis import Time
from ...units import STANDARD_GRAVITY
from ..beam_loads import beam_inertial_loads, interior_particular
from ..beam_points import BeamPoint
from ..selection import parse_response
from .beam_decay import beam_model_decay
from .sample_peaks import refine_peak
from .transient_input import Acceleration, BaseInput
from .transient_plan import MEMORY_LIMIT, modal_rates
from .transient_signals import join_signals, mount_signals, response_signals

__all__ = ["fft_transient_response"]

#: Alias terms on each side in the ramp-invariant sum.
ALIASES = 2
#: Largest window, samples.
MAX_WINDOW = 2**22
#: Largest window of a model with beams (their exact D at every frequency and alias:
#: measured 0.3 ms a sample for two bodies and a beam, so about 40 s here).
MAX_BEAM_WINDOW = 2**17


def _signal_frf(solver, stepper, signals, rigid, columns, freq_hz, orders, inside):
    """(nf, nsignals, ncol) transforms of the signals per unit base acceleration.

    ``orders[s]`` is 0 (relative displacement), 1 (relative velocity) or 2
    (absolute acceleration, adding ``rigid[s]`` times the base acceleration);
    ``inside`` maps the rows that are points inside beams to their `BeamPoint`.
    """
    d = stepper.data
    spec = stepper.spec
    nb = len(d.names)
    loads = np.zeros((nb, 6, len(columns)))
    loads[d.index] = -np.einsum("bij,bjk->bik", d.mass, d.rigid_map[:, :, columns])
    out = np.empty((len(freq_hz), len(signals), len(columns)), complex)
    chunk = 4096
    for start in range(0, len(freq_hz), chunk):
        f = freq_hz[start:start + chunk]
        omega = 2 * np.pi * np.abs(f)
        load = np.broadcast_to(loads, (len(f),) + loads.shape)
        if spec.beams:   # the beams' distributed inertia (`beam_loads`)
            load = load + beam_inertial_loads(spec, omega, columns)
        positive = solver.load_response(omega, load)             # file order, at |f|
        x = positive[:, d.index]                                 # processing order
        iw = 2j * np.pi * f
        for s in range(len(signals)):
            h = np.zeros((len(f), len(columns)), complex)
            if s in inside:
                h += _beam_point(spec, inside[s], positive, omega, columns)
            for t in range(2):
                b = signals.body[s, t]
                if b >= 0:
                    h += np.einsum("i,fik->fk", signals.selector[s, t], x[:, b])
            h = np.where((f < 0)[:, None], np.conj(h), h)      # real signals: H(−f) = H(f)*
            if orders[s] == 1:
                h = h * iw[:, None]
            elif orders[s] == 2:
                h = h * (iw**2)[:, None] + rigid[s, columns][None, :]
            out[start:start + chunk, s] = h
    return out


def _alias_terms(solver, stepper, signals, rigid, columns, fk, h, orders, inside):
    """The ramp-invariant alias sum Σ_l H(f + l/h) sinc²(f h + l) at the bins ``fk``, and
    its two outermost terms (l = ±`ALIASES`, the truncation estimate)."""
    total = np.zeros((len(fk), len(signals), len(columns)), complex)
    edges = []
    for alias in range(-ALIASES, ALIASES + 1):
        f = fk + alias / h
        term = _signal_frf(solver, stepper, signals, rigid, columns, f, orders, inside) * (
            np.sinc(f * h) ** 2)[:, None, None]
        total += term
        if abs(alias) == ALIASES:
            edges.append(term)
    return total, np.stack(edges)


def _interleave(even: np.ndarray, odd: np.ndarray, axis: int = 0) -> np.ndarray:
    """The bins of a doubled window from the last window's (even) and the new (odd) ones."""
    even, odd = np.moveaxis(even, axis, 0), np.moveaxis(odd, axis, 0)
    out = np.empty((len(even) + len(odd),) + even.shape[1:], even.dtype)
    out[0::2], out[1::2] = even, odd
    return np.moveaxis(out, 0, axis)


def _beam_point(spec: ModelSpec, point: BeamPoint, motion: np.ndarray, omega: np.ndarray,
                columns) -> np.ndarray:
    """(nf, ncol) relative motion at a point inside a beam per unit base acceleration, from
    the bodies' relative ``motion`` (nf, nbodies, 6, ncol), file order: the beam's field
    between its ends plus its own inertia's particular solution (`beam_loads`)."""
    index = {name: i for i, name in enumerate(spec.bodies)}
    ends = np.zeros((len(omega), 12, len(columns)), complex)
    for i, side in enumerate(point.sides):
        if side != BASE:
            ends[:, 6 * i:6 * i + 6] = point.levers[i] @ motion[:, index[side]]
    field = point.element.interior_map(point.xi, omega)[:, point.dof]         # (nf, 12)
    local = interior_particular(point.element, point.xi, omega)[:, point.dof][:, columns]
    return np.einsum("fj,fjk->fk", field, ends) + local


def fft_transient_response(spec: ModelSpec, time: Time,
                           base_acceleration: Mapping[str, Acceleration],
                           responses: Sequence[str], quantity: str = "acceleration",
                           tolerance: float = 1e-4, end_s: float | None = None,
                           mounts: bool = True, note: str = "") -> TransientResponse:
    """Transient response by FFT; the arguments are those of :func:`transient_response`
    (``end_s`` None: until the response is below the tolerance; ``note`` is passed on to
    the result).

    Callables are sampled on the output step and taken linear between
    samples, so the output step must resolve the input (for a pulse the
    difference to the stepping route is O(h²)).
    """
    source = BaseInput(time, base_acceleration)
    stepper = TreeStepper(spec, static=True)
    wanted, units = response_signals(spec, stepper, responses, quantity, beam_points=True)
    inside = {i: p for i, p in enumerate(parse_response(n, spec) for n in responses)
              if isinstance(p, BeamPoint)}
    deflections, mount_list = mount_signals(spec, stepper, mounts)
    signals = join_signals(wanted, deflections)
    nr = len(responses)
    order = int(wanted.quantity[0]) if nr else 0
    absolute = not quantity.startswith("relative_")
    rigid = response_signals(spec, stepper, responses, quantity.removeprefix("relative_"),
                             beam_points=True)[0].base
    rigid = np.concatenate([rigid, np.zeros((len(signals) - nr, 6))])
    orders = np.r_[np.full(nr, order), np.zeros(len(signals) - nr, int)]
    solver = RiccatiSolver(spec)
    h = time.step
    nin = int(np.ceil(round(source.end / h, 9))) + 1
    decay = _decay_rate(spec, np.pi / h)
    _refuse_undamped_beams(spec, decay)
    window = source.end + (np.log(1 / tolerance) / decay if decay > 0 else 3 * source.end)
    asked = 2 * (end_s / h + 1) if end_s is not None else 0   # the end asked for, wrap-free
    previous = np.inf
    levels = None    # the alias-summed transforms of the last window (reused on doubling)
    n = first = 1 << int(np.ceil(np.log2(max(window / h, 2 * nin, 2 * time.n, asked, 64))))
    while True:
        # bytes: the alias sum and its two outer terms, kept for the next window (n/2 bins
        # each, complex), the doubling's copies, and the histories
        need = 8 * n * len(signals) * (6 * len(source.columns) + 1)
        if spec.beams and n > MAX_BEAM_WINDOW:   # each sample's frequencies: exact beams
            losses = ", ".join(f"beams.{b.name}.loss_factor = {b.loss_factor:g}"
                               for b in spec.beams)
            raise TransientError(
                f"the slowest mode decays at {decay:.3g}/s, so the FFT window would need {n} "
                f"samples ({n * h:.3g} s) for the response to die out (more than "
                f"{MAX_BEAM_WINDOW} with beams: minutes of solving); the window is set by "
                f"that decay, not by the end time: give a coarser output step (dt, now "
                f"{h:.3g} s; --dt) or more damping (now {losses}; the joints' damping "
                "counts too)")
        if need > 4 * MEMORY_LIMIT or n > MAX_WINDOW:
            advice = ("give the beams a loss_factor (metals: 1e-4 to 1e-3), or a coarser "
                      "time step" if spec.beams else "give a coarser time step, or use "
                      "method='step'")
            raise TransientError(f"the FFT window would need {n} samples (about "
                                 f"{need / 2**20:.0f} MiB) for the response to decay; "
                                 + advice)
        u = source.forcing(h, 1)(0, n)[0]
        spectrum = np.fft.rfft(u, axis=0)                     # (nk, ncol)
        fk = np.fft.rfftfreq(n, h)

        def terms(bins):
            return _alias_terms(solver, stepper, signals, rigid, source.columns, bins, h,
                                orders, inside)
        if levels is None:
            levels = terms(fk)
        else:   # the doubled window's even bins are the last window's: only the odd are new
            fresh = terms(fk[1::2])
            levels = (_interleave(levels[0], fresh[0]), _interleave(levels[1], fresh[1], 1))
        total, edges = levels
        outer = sum(np.abs(np.einsum("ksc,kc->s", edge, spectrum)) for edge in edges) * 2 / n
        y = np.fft.irfft(np.einsum("ksc,kc->ks", total, spectrum), n, axis=0)   # (n, ns)
        peak_index = np.argmax(np.abs(y), axis=0)
        peak = np.abs(y[peak_index, np.arange(len(signals))])
        tail = np.abs(y[-max(n // 50, 1):]).max(axis=0)
        ratio = np.max(tail / np.maximum(peak, 1e-300))
        if ratio <= tolerance or n >= 16 * first or ratio > 0.9 * previous:
            # Met, or 16x the decay window did not meet it, or doubling the window did not
            # shrink it (a hysteretic loss factor is non-causal: its precursor before t = 0,
            # about η/π of the peak, wraps onto the window's end whatever its length); the
            # estimate says what is left.
            break
        previous = ratio
        n *= 2
    # Add or remove the base's own motion in time (exact for piecewise-linear ẅ).
    if nr and (absolute ^ (order == 2)):
        w, wd = _base_motion(u, h)
        base_q = {0: w, 1: wd, 2: u}[order]
        sign = 1.0 if absolute else -1.0
        y[:, :nr] += sign * base_q @ rigid[:nr, source.columns].T
    knots = source.knots(1)
    if end_s is None:
        values, _ = _refined_peaks(y, knots)
        above = np.flatnonzero(np.any(np.abs(y[:, :nr]) > tolerance * np.abs(values[:nr]), 1))
        end_s = max(time.duration, (above.max() if above.size else 0) * h)
    nout = min(n, int(np.ceil(round(end_s / h, 9))) + 1)
    values, times = _refined_peaks(y[:nout], knots)      # the peaks on the output axis
    times = times * h
    error = tail + outer
    scale = np.array([STANDARD_GRAVITY if unit == "g" else 1.0 for unit in units])
    table = MountTable(tuple(name for name, _ in mount_list), np.abs(values[nr:]).reshape(-1, 3),
                       times[nr:].reshape(-1, 3) + time.start,
                       tuple(getattr(m, "travel", None) for _, m in mount_list),
                       tuple(bool(getattr(m, "oriented", False)) for _, m in mount_list))
    functions = tuple(item if callable(item) else RecordChannel(time, np.asarray(item, float))
                      for item in source.items)
    return TransientResponse(Time(h, nout, time.start), tuple(responses), quantity, units,
                             y[:nout, :nr] / scale, values[:nr] / scale, times[:nr] + time.start,
                             error[:nr] / scale, source.names, u[:nout], table, "fft", h, note,
                             functions)


def _refined_peaks(y: np.ndarray, knots: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Signed largest-magnitude value of every column of y, refined between samples, and
    its position in samples."""
    n = len(y)
    values, times = [], []
    for s in range(y.shape[1]):
        k = int(np.argmax(np.abs(y[:, s])))
        sign = 1.0 if y[k, s] >= 0 else -1.0
        window = np.full(7, np.nan)
        lo, hi = max(k - 3, 0), min(k + 4, n)
        window[lo - k + 3:hi - k + 3] = sign * y[lo:hi, s]
        v, at = refine_peak(window, k, knots)
        values.append(sign * v)
        times.append(at)
    return np.array(values), np.array(times)


def _refuse_undamped_beams(spec: ModelSpec, decay: float) -> None:
    """A mode without damping in the band, from a beam without a loss factor: it rings for
    ever, so no window holds the response and no peak is final (one line, the key path)."""
    lossy = any(np.any(m.loss_factor) or m.frequency_dependent
                for j in spec.joints for m in j.mounts)   # (left out of the decay rates)
    error = undamped_beam_error(spec, "a mode of the model has no damping at all (an "
                                "undamped beam rings for ever), so the shock response "
                                "neither decays nor has a final peak")
    if error is not None and decay <= 0 and not lossy:
        raise error


def _decay_rate(spec: ModelSpec, band: float) -> float:
    """Slowest decay rate (1/s) of the modes below ``band`` (rad/s) with the reference
    stiffness and the viscous damping (loss factors left out); 0 if it cannot be formed."""
    from dataclasses import replace
    joints = tuple(replace(j, mounts=tuple(replace(m, stiffness_table=None,
                                                   loss_factor_table=None,
                                                   loss_factor=np.zeros(6))
                                           for m in j.mounts)) for j in spec.joints)
    try:
        if spec.beams:
            return beam_model_decay(replace(spec, joints=joints), band)
        return modal_rates(replace(spec, joints=joints), band).slowest_decay
    except (SolverError, TransientError):
        return 0.0


def _base_motion(u: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Base velocity and displacement from acceleration samples, exact for linear pieces."""
    wd = np.concatenate([np.zeros((1, u.shape[1])), np.cumsum(h * (u[1:] + u[:-1]) / 2, 0)])
    dw = h * wd[:-1] + h * h * (u[:-1] / 3 + u[1:] / 6)
    w = np.concatenate([np.zeros((1, u.shape[1])), np.cumsum(dw, 0)])
    return w, wd
