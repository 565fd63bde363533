"""Time stepping with snubbers: Newmark on the tree with located contact events.

Notes
-----
A snubbing mount axis has the deflection u = G x (first body of the joint's
``connects`` relative to the second, along the mount's local axis, at the mount
point) and, beyond its travel g⁺ (or below −g⁻), the contact force
φ = k_s p + k_h p³ + c_s u̇ with p = u − g⁺ (or u + g⁻): the force the stop
exerts is −Gᵀ φ on the bodies (theory notes §8).

Each Newmark step keeps the engaged set fixed and solves the contact forces by
Newton on the engaged axes only, through their flexibility F = G K_eff⁻¹ Gᵀ
(:mod:`._contact_kernels`): the tree is factored once per step size, and the
Newton iterations cost nothing in N.  A step at whose end an axis would change
state is redone in two parts: the event time θh inside the step comes from the
cubic Hermite of u over the step, then from secant (Illinois) iterations on real
Newmark sub-steps of θh until the axis is at its stop to ``EVENT_TOLERANCE`` of
its travel; the engaged set switches there, the acceleration takes the jump of
the contact force (c_s u̇ at onset), and the step is finished with (1 − θ)h.
Sub-step factors are cached by step size.  Each part is a smooth Newmark step,
so the error expansion in h² that the Richardson levels of the transient
analysis rely on holds up to O(h³) per event.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import TransientError
from ..model.spec import ModelSpec
from . import _contact_kernels as ckernels
from . import _transient_kernels as kernels
from .contact_set import ContactSet
from .transient import SignalSet, StepRun, TreeStepper

__all__ = ["ContactEvent", "ContactSet", "ContactStepper", "EVENT_TOLERANCE",
           "refuse_with_cuts"]

#: An event is located when the axis is at its stop to this fraction of its travel.
EVENT_TOLERANCE = 1e-8
#: Fractions of a step closer than this to its start or end are taken as the start or end.
EDGE = 1e-12
#: Events handled within one solver step before it is refused as chatter.
MAX_EVENTS_PER_STEP = 64
#: Secant iterations locating one event.
MAX_LOCATE = 30


def refuse_with_cuts(stepper: TreeStepper) -> None:
    """Snubbers and closed loops do not combine yet: say so in one line."""
    if stepper.data.cuts:
        joints = ", ".join(j for cut in stepper.data.cuts for j in cut.joints)
        raise TransientError(
            f"snubbers on a model with a closed loop (cut joint {joints}) are not supported "
            "in the time domain yet; give method='fft' (--method fft) to run the linear model "
            "with the snubbers open, or remove the snubbers")


@dataclass
class ContactEvent:
    """One engagement of a stop: when it closed and opened, its largest penetration
    and |force|, and when they occurred (s after the first sample)."""

    axis: int                        # row of the ContactSet
    side: int                        # +1: beyond the positive travel, -1: the negative
    time_in_s: float
    time_out_s: float | None = None  # None: still engaged at the end
    penetration_m: float = 0.0
    penetration_time_s: float = np.nan
    force_n: float = 0.0
    force_time_s: float = np.nan


@dataclass
class _Run:
    """Mutable state of one contact run (engaged sides, open events)."""

    side: np.ndarray
    events: list[ContactEvent] = field(default_factory=list)
    open: dict[int, ContactEvent] = field(default_factory=dict)


class ContactStepper(TreeStepper):
    """A :class:`TreeStepper` whose mounts may meet their snubbers.

    Parameters
    ----------
    spec : ModelSpec
        A model with constant-coefficient joints; mounts with ``snubber`` (and
        ``travel``) have stops.
    """

    def __init__(self, spec: ModelSpec) -> None:
        super().__init__(spec)
        refuse_with_cuts(self)
        self.contacts = ContactSet.from_spec(spec, self)
        self._mass_inverse = np.linalg.inv(self.data.mass)
        self._factors: dict[float, tuple[np.ndarray, np.ndarray]] = {}
        self._columns: dict[tuple, tuple[np.ndarray, np.ndarray]] = {}
        #: The contact events of each run so far (the last is the latest run's).
        self.events: list[list[ContactEvent]] = []

    # -- factors and flexibilities, cached by step size -----------------------------------

    def _factor(self, h: float) -> tuple[np.ndarray, np.ndarray]:
        if h not in self._factors:
            if len(self._factors) > 256:        # sub-steps: keep the grid steps' factors
                self._factors = {k: v for k, v in list(self._factors.items())[:8]}
            self._factors[h] = self.data.factor(4.0 / h**2, 2.0 / h)
        return self._factors[h]

    def _flexibility(self, h: float, active: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
        """W columns (na, nb, 6) and F columns (nc, na) of the engaged axes at step h."""
        key = (h, active)
        if key not in self._columns:
            if len(self._columns) > 256:
                self._columns = {k: v for k, v in list(self._columns.items())[:16]}
            pinv, gain = self._factor(h)
            self._columns[key] = self.contacts.flexibility(self.data.parent, pinv, gain, active)
        return self._columns[key]

    # -- the run -----------------------------------------------------------------------------

    def run(self, step_s: float, nsteps: int, columns: list[int], forcing, signals: SignalSet,
            record: np.ndarray, every: int, chunk: int = 1 << 14) -> StepRun:
        """As :meth:`TreeStepper.run`, with the snubbers; events in :attr:`events`."""
        d, c = self.data, self.contacts
        h = float(step_s)
        cols = list(columns)
        # the run's constant kernel arguments: force map, rigid map, C and K blocks
        self._fixed = (np.ascontiguousarray(d.mass @ d.rigid_map[:, :, cols]),
                       np.ascontiguousarray(d.rigid_map[:, :, cols]), d.c_diag, d.c_coupling,
                       d.k_diag, d.k_coupling)
        ns, nb, ncol = 2 * len(signals), len(d.names), len(cols)
        record = np.asarray(record, dtype=np.int64)
        hist = np.zeros((nsteps // every + 1, len(record)))
        self._track = [hist, np.zeros(ns), np.full(ns, -1, dtype=np.int64),
                       np.full((ns, 7), np.nan), np.full((ns, 3), np.nan),
                       np.zeros(ns, dtype=np.int64), np.full(ns, -np.inf), np.zeros(ns),
                       np.full(ns, -1, dtype=np.int64)]
        self._sig = (signals.body, signals.selector, signals.quantity,
                     np.ascontiguousarray(signals.base[:, cols]), record, every, 0)
        # per axis, rows penetration and |force|: largest sample and when, last sample and
        # when, the samples around the largest and when, whether the one after is due
        nc = len(c)
        self._stats = [np.zeros((2, nc)), np.full((2, nc), np.nan), np.zeros((2, nc)),
                       np.zeros((2, nc)), np.full((2, nc, 3), np.nan),
                       np.full((2, nc, 3), np.nan), np.zeros((2, nc), dtype=np.int64)]
        self._ends = np.zeros((4, len(c)))
        accel0, _ = forcing(0, 1)
        motion = np.zeros((3, ncol))
        motion[2] = accel0[0]
        state = np.zeros((3, nb, 6))
        state[2] = -(d.rigid_map[:, :, cols] @ motion[2])
        hist_, best, best_index, window, ring, pending = self._track[:6]
        kernels.observe(0, state, motion, *self._sig[:5], every, 0, hist_, best, best_index,
                        window, ring, pending)
        run = _Run(np.zeros(len(c), dtype=np.int64))
        done = 0
        while done < nsteps:
            stop = min(done + chunk, nsteps)
            accel, jumps = forcing(done + 1, stop + 1)
            accel = np.ascontiguousarray(accel, float)
            jumps = np.ascontiguousarray(jumps, float)
            k = 0
            while k < len(accel):
                moved = self._steps(done + k, h, accel[k:], jumps[k:], state, motion, run,
                                    observing=True, accept=False, t0=(done + k) * h)
                k += moved
                if k < len(accel):
                    self._event_step(done + k, h, accel[k], jumps[k], state, motion, run)
                    k += 1
            done = stop
        for event in run.open.values():
            self._close(event, None)
        self.events.append(sorted(run.events, key=lambda e: (e.time_in_s, e.axis)))
        return StepRun(h, nsteps, every, hist, best_index, window,
                       np.where(self._track[8] >= 0, self._track[7], np.nan), self._track[8])

    def _steps(self, n0: int, h: float, accel, jumps, state, motion, run: _Run,
               observing: bool, accept: bool, t0: float) -> int:
        """Run the kernel from global step n0 with step h; returns the steps committed."""
        active = tuple(int(j) for j in np.flatnonzero(run.side))
        pinv, gain = self._factor(h)
        wcols, fcols = self._flexibility(h, active)
        f_end = np.zeros(len(active))
        moved = ckernels.contact_chunk(  # type: ignore[call-arg]  # numba's stub: no arity
            n0, h, self.data.parent, pinv, gain, *self._fixed, accel, jumps, state, motion,
            *self._sig[:4], self._sig[4], self._sig[5], self._sig[6], *self._track,
            *self.contacts.kernel_arrays(), run.side,
            np.array(active, dtype=np.int64), wcols, fcols, observing, accept, t0,
            *self._stats, self._ends, f_end)
        if moved < 0:
            raise TransientError(f"the snubber forces did not converge in the step at "
                                 f"t = {t0:.6g} s: the hardening is too strong for the step; "
                                 "give a smaller step_s (--step)")
        return moved

    # -- events --------------------------------------------------------------------------------

    def _event_step(self, n: int, h: float, accel_row, jump_row, state, motion,
                    run: _Run) -> None:
        """Finish grid step n → n + 1 across the contact events inside it."""
        left = accel_row - jump_row          # base acceleration just before the step's end
        done = 0.0                            # fraction of the step done
        for attempt in range(MAX_EVENTS_PER_STEP):
            rest = 1.0 - done
            # the first attempt is the one that found the event (its ends are kept)
            if attempt and self._steps(n, h * rest, accel_row[None], jump_row[None], state,
                                       motion, run, observing=True, accept=False,
                                       t0=(n + done) * h) == 1:
                return
            theta, trial, towards = self._locate(h * rest, left, state, motion, run,
                                                 (n + done) * h)
            if trial is not None:
                state[...], motion[...] = trial[:2]
                self._stats = trial[2]
            self._switch(state, run, towards, (n + done + theta * rest) * h)
            done += theta * rest
            if done >= 1.0 - EDGE:
                self._finish_at_grid(n + 1, accel_row, jump_row, state, motion)
                return
        raise TransientError(f"more than {MAX_EVENTS_PER_STEP} contact events in one step "
                             f"at t = {n * h:.6g} s (a stop chatters); give a smaller step_s "
                             "(--step) or some snubber damping")

    def _residuals(self, u: np.ndarray, side: np.ndarray, towards: np.ndarray) -> np.ndarray:
        """Signed distance past the state change of every axis, as a fraction of its travel:
        > 0 once an open axis is beyond its travel on the side ``towards`` (+1, −1) or an
        engaged axis is back within it."""
        c = self.contacts
        beyond = np.where(towards > 0, u - c.gap_positive, -c.gap_negative - u)
        back = np.where(side > 0, c.gap_positive - u, u + c.gap_negative)
        scale = np.minimum(c.gap_positive, c.gap_negative)
        return np.where(side == 0, beyond, back) / scale

    def _locate(self, h: float, left, state, motion, run: _Run, t0: float):
        """Where in a step of h (started from ``state``) the first axis changes state.

        Returns the fraction θ, the state (x, v, a; base motion) after θh (None for an
        event at the start) and, per axis, the side an open axis is crossing to."""
        u0, ud0, u1, ud1 = self._ends
        towards = np.where(u1 >= 0, 1, -1)
        r0 = self._residuals(u0, run.side, towards)
        r1 = self._residuals(u1, run.side, towards)
        crossing = np.flatnonzero(r1 > 0)
        # First estimate: the cubic Hermite of u over the step, on a fine grid.
        grid = np.linspace(0.0, 1.0, 129)
        basis = np.stack([2 * grid**3 - 3 * grid**2 + 1, (grid**3 - 2 * grid**2 + grid) * h,
                          -2 * grid**3 + 3 * grid**2, (grid**3 - grid**2) * h], axis=1)
        curve = basis @ np.stack([u0, ud0, u1, ud1])                        # (129, nc)
        rc = self._residuals(curve, run.side, towards)[:, crossing]
        first = np.argmax(rc > 0, axis=0)
        pick = int(np.argmin(first))
        axis, i = int(crossing[pick]), int(first[pick])
        if r0[axis] >= 0 or i == 0:
            return 0.0, None, towards
        ra, rb = rc[i - 1, pick], rc[i, pick]
        theta = float(grid[i - 1] + (grid[i] - grid[i - 1]) * ra / (ra - rb))
        lo, hi, rlo, rhi = 0.0, 1.0, float(r0[axis]), float(r1[axis])
        trial, last = None, 0
        for _ in range(MAX_LOCATE):
            trial = self._trial(h, theta, left, state, motion, run, t0)
            r = self._residuals(self.contacts.coordinates(trial[0][0]), run.side, towards)
            if abs(r[axis]) <= EVENT_TOLERANCE:
                others = np.flatnonzero(r > EVENT_TOLERANCE)
                if others.size == 0:
                    break
                # another axis changed state before θ: locate that one inside [0, θ]
                axis = int(others[np.argmax(r[others])])
                lo, hi, rlo, rhi, last = 0.0, theta, float(r0[axis]), float(r[axis]), 0
            elif r[axis] > 0:
                hi, rhi = theta, float(r[axis])
                rlo, last = (rlo / 2 if last > 0 else rlo), 1     # Illinois
            else:
                lo, rlo = theta, float(r[axis])
                rhi, last = (rhi / 2 if last < 0 else rhi), -1
            if hi - lo <= 1e-15:
                break
            theta = lo + (hi - lo) * rlo / (rlo - rhi)
        return theta, trial, towards

    def _trial(self, h: float, theta: float, left, state, motion, run: _Run, t0: float):
        """State after θh from ``state`` with the engaged set unchanged (not committed)."""
        st, mo = state.copy(), motion.copy()
        kept = self._stats
        self._stats = [s.copy() for s in kept]
        if theta > 0:
            a_mid = mo[2] + theta * (left - mo[2])      # ẅ linear over the step
            self._steps(0, h * theta, a_mid[None], np.zeros((1, len(left))), st, mo, run,
                        observing=False, accept=True, t0=t0)
        stats, self._stats = self._stats, kept          # the trial's, if it is kept
        return st, mo, stats

    def _finish_at_grid(self, n: int, accel_row, jump_row, state, motion) -> None:
        """The bookkeeping of a step that an event ended exactly at grid step n: the base
        acceleration's jump there, then the sample."""
        rigid = self._fixed[1]
        body, sel, qty, base, record, every, out0 = self._sig
        hist, best, best_index, window, ring, pending, jbest, jvalue, jindex = self._track
        if np.any(jump_row):
            kernels._jump_peak(n, state, motion, body, sel, qty, base, jbest, jvalue, jindex)
            state[2] -= rigid @ jump_row
        motion[2] = accel_row
        kernels.observe(n, state, motion, body, sel, qty, base, record, every, out0, hist,
                        best, best_index, window, ring, pending)

    def _switch(self, state, run: _Run, towards: np.ndarray, time: float) -> None:
        """Switch every axis at its stop (to the tolerance), with the force's jump."""
        c = self.contacts
        u, ud = self.contacts.coordinates(state[0]), self.contacts.coordinates(state[1])
        r = self._residuals(u, run.side, towards)
        mass_inv = self._mass_inverse
        for j in np.flatnonzero(r >= -EVENT_TOLERANCE).tolist():
            old = int(run.side[j])
            new = 0 if old else int(towards[j])
            force_old = self._law(j, old, u[j], ud[j])
            force_new = self._law(j, new, u[j], ud[j])
            run.side[j] = new
            jump = force_new - force_old
            for t in range(2):
                b = c.body[j, t]
                if b >= 0 and jump:
                    state[2, b] -= mass_inv[b] @ (c.selector[j, t] * jump)
            if old:
                self._close(run.open.pop(int(j)), time, abs(force_old))
            else:
                event = ContactEvent(int(j), new, time)
                run.open[int(j)] = event
                run.events.append(event)
                peak, peak_t, last, last_t, win, win_t, pending = self._stats
                # the engagement starts at its stop: no penetration, the force's right limit
                peak[:, j] = last[:, j] = (0.0, abs(force_new))
                peak_t[:, j] = last_t[:, j] = time
                win[:, j], win_t[:, j], pending[:, j] = np.nan, np.nan, 0

    def _law(self, j: int, side: int, u: float, ud: float) -> float:
        c = self.contacts
        if side == 0:
            return 0.0
        p = u - c.gap_positive[j] if side > 0 else u + c.gap_negative[j]
        return float(c.stiffness[j] * p + c.hardening[j] * p**3 + c.damping[j] * ud)

    def _close(self, event: ContactEvent, time: float | None, force: float = np.nan) -> None:
        """End an engagement at ``time`` (None: still engaged at the end of the run), where
        the force before opening was ``force``: its largest penetration and force, refined
        between the steps by the parabola through the samples around them."""
        j = event.axis
        event.time_out_s = time
        peak, peak_t, _, _, win, win_t, pending = self._stats
        out = []
        for q, at_release in ((0, 0.0), (1, force)):
            values, times = win[q, j].copy(), win_t[q, j].copy()
            if pending[q, j] and time is not None:     # the peak was the last step: the
                values[2], times[2] = at_release, time  # opening is the sample after it
            if np.isnan(values[1]):
                out.append((float(peak[q, j]), float(peak_t[q, j])))
            else:
                out.append(ckernels.refined_peak(values, times))
        (event.penetration_m, event.penetration_time_s), (event.force_n,
                                                          event.force_time_s) = out

