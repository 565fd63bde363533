"""Every natural frequency below a limit: Sturm counts to isolate, Hermite–Newton steps
to converge, for sweeps that also give the slope of log|det D|.

The Wittrick–Williams count N(Ω) cuts [0, Ω_max] into brackets holding known
numbers of roots, as in `.search`; it is what guarantees that no mode is
missed.  Inside a bracket of k roots the search then steps on the smooth
function G(λ) = log|det D(λ)| / k, λ = Ω², whose slope G' the compiled
sweep gives at about 0.9x the cost of the count (`mstmm.solvers._mode_derivative`).

Notes
-----
det D = C ∏(λ_i − λ), so across a bracket (a, b) holding one root r::

    G(λ) = log|r − λ| + R(λ)

with R smooth: the nearest roots outside the bracket are divided out
(as in `.search`: each neighbour's estimate μ_j, when good to 10 % of its
distance, takes log|μ_j − λ| off G and 1/(λ − μ_j) off G'), and the rest
acts across the bracket like α + βλ + γλ².  The step is the root of that
model fitted to what is known at the bracket's two ends: with G and G' at
both ends (Hermite), with t = (r − a)/(b − a) and w = b − a::

    log(t/(1 − t)) + 1/(2(1 − t)) − 1/(2t) = G(a) − G(b) + w (G'(a) + G'(b))/2

(γ = 0 and one slope: the same with 1/(1 − t) or −1/t alone; no slope:
false position on the model).  The left side increases monotonically from
−∞ to ∞ on (0, 1), so the fitted root is unique and inside the bracket; it is
found by safeguarded Newton in t.  The trial at the fitted root gives a
count (which side of r it lies on: the bracket shrinks to it), G and G'.
One end of every later bracket is a trial next to the root, and the fit's
error vanishes doubly there (Hermite interpolation), so the steps converge
at least quadratically.

A single root is taken, without the bracket-closing evaluation, when two
steps in a row contract and the error they predict for the next estimate,
|s_n|³/|s_(n−1)|² (quadratic convergence), is below a hundredth of the
tolerance, or when the step itself is below a quarter of it.  A bracket of
k ≥ 2 roots that a trial could not split (a cluster, or exact multiplicity
from symmetric branches, where |det|^(1/k) ∝ |r − λ| is again the model)
steps the same way and is closed by two trials at r(1 ± rtol/2): it returns
its k roots there only if their counts enclose all k.  A step that does not
halve the previous one is replaced by bisection of the bracket (in Ω), and
a bracket narrower than ``rtol`` times its upper end returns its k roots at
its midpoint, as in `.search`.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from ...errors import SolverError
from ._search_steps import _monotone, _pieces

__all__ = ["newton_search"]

#: Iterations before the search gives up (a safeguard; bisection alone needs ~45).
_MAX_ITERATIONS = 400
#: Bracket fields: ω ends (rad/s), λ ends, log|det| and its slope at the ends, the last
#: fitted root and step (λ), and the bisection flag.
_FLOATS = ("lo", "hi", "l_lo", "l_hi", "d_lo", "d_hi", "root", "step")
_INTS = ("n_lo", "n_hi", "newton", "slow")


def newton_search(evaluate: Callable, omega_max: float, rtol: float,
                  fit: Callable | None = None) -> np.ndarray:
    """Sorted roots below ``omega_max`` with multiplicity (see the module notes).

    Parameters
    ----------
    evaluate : callable
        ``evaluate(omega, slope) -> (count, sign, logdet, slope)`` for an array of
        trial frequencies: roots below each, det D as ``sign * exp(logdet)``
        and d logdet / dΩ² (NaN where unknown; None, or anything, if the bool
        ``slope`` was False).
    omega_max, rtol : float
        Upper limit (rad/s, validated by the caller) and relative tolerance.
    fit : callable, optional
        `_fit_brackets` or its compiled twin (the default is the vectorised one; the
        compiled search passes `mstmm.solvers._mode_derivative.fit_brackets`).

    Examples
    --------
    >>> roots = np.array([1.0, 2.0, 2.0, 3.0 + 1e-11, 3.0, 5.0])
    >>> def evaluate(w, slope=True):  # det D = prod(ω_i² − ω²)
    ...     d = np.subtract.outer(roots**2, np.asarray(w) ** 2)
    ...     with np.errstate(divide="ignore"):
    ...         logdet, slope = np.log(np.abs(d)).sum(axis=0), (-1 / d).sum(axis=0)
    ...     count = (roots[None, :] < np.asarray(w)[:, None]).sum(axis=1)
    ...     return count, np.prod(np.sign(d), axis=0), logdet, slope
    >>> found = newton_search(evaluate, 4.2, 1e-13)
    >>> found.round(9).tolist(), bool(abs(found[4] - found[3] - 1e-11) < 1e-12)
    ([1.0, 2.0, 2.0, 3.0, 3.0], True)
    """
    return _NewtonSearch(evaluate, rtol, fit or _fit_brackets).run(float(omega_max))


def _new(**values) -> dict:
    n = len(next(iter(values.values())))
    out = {name: np.full(n, np.nan) for name in _FLOATS}
    out.update({name: np.zeros(n, np.int64) for name in _INTS})
    out.update(values)
    return out


def _take(state: dict, keep) -> dict:
    return {key: value[keep] for key, value in state.items()}


def _join(parts: list[dict]) -> dict:
    return {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}


def _fitted_t(c, left, right, iterations=40):
    """t in (0, 1) with log(t/(1−t)) + right/(1−t) − left/t = c (monotone in t).

    Bisection-safeguarded Newton, vectorised; ``left``/``right`` are 0, ½ or 1.
    """
    lo, hi = np.zeros_like(c), np.ones_like(c)
    # A start from the dominant term: the logit where the poles are not weighted.
    t = 1.0 / (1.0 + np.exp(-np.clip(c, -700, 700)))
    with np.errstate(divide="ignore", invalid="ignore"):
        # Near an end the pole term dominates: −left/t ≈ c or right/(1 − t) ≈ c.
        t = np.where((left > 0) & (c < -1), np.maximum(t, left / -c), t)
        t = np.where((right > 0) & (c > 1), np.minimum(t, 1 - right / c), t)
    t = np.clip(t, 1e-300, 1 - 1e-16)
    with np.errstate(all="ignore"):
        for _ in range(iterations):
            value = np.log(t) - np.log1p(-t) + right / (1 - t) - left / t - c
            lo = np.where(value < 0, t, lo)
            hi = np.where(value > 0, t, hi)
            slope = 1 / t + 1 / (1 - t) + right / (1 - t) ** 2 + left / t**2
            new = t - value / slope
            inside = (new >= lo) & (new <= hi)
            # Bisection where Newton leaves the bracket (geometric near 0: roots at t ~ 1e-12).
            middle = np.where(hi < 0.5, np.sqrt(np.maximum(lo, 1e-300) * hi), 0.5 * (lo + hi))
            middle = np.where(lo > 0.5, 1 - np.sqrt(np.maximum(1 - hi, 1.1e-16) * (1 - lo)),
                              middle)
            # Converged: to 1e-15 of the nearer end, or to the spacing of doubles near 1.
            done = np.abs(new - t) <= np.maximum(1e-15 * np.minimum(t, 1 - t), 2.3e-16 * t)
            t = np.where(done | inside, new, middle)
            if done.all():
                break
    return np.where(np.isfinite(c), t, np.where(c > 0, 1.0, 0.0))


def _fit_brackets(estimates, spread, a, b, logdet, slope, k):
    """Per bracket (ends a < b in λ, log|det| and slope at both, k roots): G and G' with
    the neighbours' estimates divided out (the two nearest on each side, sorted
    ``estimates``, each if good to 10 % of its distance by ``spread``), then the model's
    root (module notes).  Returns the root, its distance from the nearer end and the
    plain Newton distance 1/|G'| from that end (near a simple root the two are equal)."""
    x = np.stack([a, b], axis=1)
    g, d = logdet / k[:, None], slope / k[:, None]
    if len(estimates):
        left = np.searchsorted(estimates, a, side="left")
        right = np.searchsorted(estimates, b, side="right")
        for index in (left - 1, left - 2, right, right + 1):
            valid = (index >= 0) & (index < len(estimates))
            safe = np.clip(index, 0, len(estimates) - 1)
            mu = estimates[safe]
            far = np.maximum(a - mu, mu - b)
            valid &= (spread[safe] < 0.1 * far) & (far > 0)
            with np.errstate(divide="ignore", invalid="ignore"):
                g = g - np.where(valid[:, None], np.log(np.abs(mu[:, None] - x)), 0.0) / k[:, None]
                d = d - np.where(valid[:, None], 1.0 / (x - mu[:, None]), 0.0) / k[:, None]
    width = b - a
    has_l, has_r = np.isfinite(d[:, 0]), np.isfinite(d[:, 1])
    wl = np.where(has_l, np.where(has_r, 0.5, 1.0), 0.0)
    wr = np.where(has_r, np.where(has_l, 0.5, 1.0), 0.0)
    c = g[:, 0] - g[:, 1] + width * (wl * np.nan_to_num(d[:, 0]) + wr * np.nan_to_num(d[:, 1]))
    t = _fitted_t(c, wl, wr)
    root = np.minimum(np.maximum(a + t * width, a), b)
    near = np.where(t < 0.5, d[:, 0], d[:, 1])
    with np.errstate(divide="ignore"):
        return root, np.where(t < 0.5, root - a, b - root), 1.0 / np.abs(near)


class _NewtonSearch:
    #: Fits per sweep: the second uses the neighbours' new estimates (measured on the
    #: 100-body chain: 4.7 sweeps per mode with 2, 5.1 with 1, no gain with 3).
    refits = 2
    #: Isolation trials without the slope (the count-only sweep, 0.75x the cost): their
    #: brackets' first fits are then worse; measured no faster overall.
    cheap_isolation = False
    #: An estimate never checked by a trial is taken as good to this part of its bracket.
    first_spread = 0.3
    #: The predicted error of a settled root is below tol / safety.
    safety = 10.0

    def __init__(self, evaluate, rtol, fit=None) -> None:
        self.evaluate = evaluate
        self.fit_brackets = fit or _fit_brackets
        self.rtol = rtol
        self.found: list[np.ndarray] = []

    def run(self, omega_max: float) -> np.ndarray:
        count, _, logdet, slope = self.call(np.array([0.0, omega_max]))
        state = _new(lo=np.zeros(1), hi=np.array([omega_max]), n_lo=count[:1],
                     n_hi=count[1:], l_lo=logdet[:1], l_hi=logdet[1:], d_lo=slope[:1],
                     d_hi=slope[1:])
        state = self.admit(state, clustered=np.zeros(1, dtype=bool))
        for _ in range(_MAX_ITERATIONS):
            if not len(state["lo"]):
                roots = np.concatenate(self.found) if self.found else np.zeros(0)
                return np.sort(roots)
            state = self.step(state)
        raise SolverError(f"natural frequency search: {len(state['lo'])} brackets still "
                          f"open after {_MAX_ITERATIONS} sweeps; report this model")

    def call(self, omega, slope=True):
        count, sign, logdet, slope = self.evaluate(np.asarray(omega, dtype=float), slope)
        if slope is None:
            slope = np.full(len(count), np.nan)
        logdet = np.asarray(logdet, dtype=float)
        slope = np.asarray(slope, dtype=float)
        return np.asarray(count, dtype=np.int64), sign, logdet, np.where(
            np.isfinite(logdet) & np.isfinite(slope), slope, np.nan)

    def emit(self, values, multiplicity):
        self.found.append(np.repeat(values, multiplicity))

    def admit(self, s: dict, clustered: np.ndarray) -> dict:
        """Drop empty brackets, return narrow ones, and mark which take Newton steps."""
        keep = s["n_hi"] > s["n_lo"]
        s, clustered = _take(s, keep), clustered[keep]
        narrow = s["hi"] - s["lo"] <= self.rtol * s["hi"]
        self.emit(0.5 * (s["lo"][narrow] + s["hi"][narrow]), (s["n_hi"] - s["n_lo"])[narrow])
        s, clustered = _take(s, ~narrow), clustered[~narrow]
        k = s["n_hi"] - s["n_lo"]
        s["newton"] = ((k == 1) | clustered | (s["newton"] > 0)).astype(np.int64)
        # A k = 1 bracket with log|det| = −inf at an end: the root is that end, exactly.
        exact = (k == 1) & ~(np.isfinite(s["l_lo"]) & np.isfinite(s["l_hi"]))
        exact &= np.isneginf(s["l_lo"]) | np.isneginf(s["l_hi"])
        self.emit(np.where(np.isneginf(s["l_lo"]), s["lo"], s["hi"])[exact], 1)
        return _take(s, ~exact)

    # -- one sweep for every bracket ---------------------------------------------------

    def step(self, s: dict) -> dict:
        t_points, t_owner, s = self.newton_points(s)  # may return settled brackets' roots
        if not len(s["lo"]):
            return s
        # Isolation: k − 1 (or one) equally spaced cuts in ω of every open bracket.
        o = np.flatnonzero(s["newton"] == 0)
        pieces = _pieces(s["n_hi"][o] - s["n_lo"][o])
        i_owner = np.repeat(o, pieces - 1)
        first = np.repeat(np.cumsum(pieces - 1) - (pieces - 1), pieces - 1)
        j = np.arange(len(i_owner)) - first + 1
        i_points = (s["lo"][i_owner] + (s["hi"] - s["lo"])[i_owner] * j
                    / np.repeat(pieces, pieces - 1))
        # Isolation trials need the count only: the cheaper sweep, without the slope.
        parts = [self.call(p, slope=wanted) for p, wanted in
                 ((i_points, not self.cheap_isolation), (t_points, True)) if len(p)]
        count, logdet, slope = (np.concatenate([r[i] for r in parts]) for i in (0, 2, 3))
        trial, who = np.concatenate([i_points, t_points]), np.concatenate([i_owner, t_owner])
        return self.update(s, trial, who, count, logdet, slope)

    def fit(self, s, n, k, a, b):
        """Fitted root (λ), its distance from the nearer end and the plain Newton distance
        1/|G'| from that end, for every bracket in ``n``; ``k``, ``a``, ``b`` are theirs."""
        found = np.concatenate(self.found) ** 2 if self.found else np.zeros(0)
        guess = np.where((s["newton"] > 0) & np.isfinite(s["root"]), s["root"], np.nan)
        # How far each estimate may be off: its last step (or a part of its bracket, never
        # yet checked by a trial), a found root's tolerance.
        spread = np.where(np.isfinite(s["step"]), 10 * np.abs(s["step"]),
                          self.first_spread * (s["hi"] ** 2 - s["lo"] ** 2))
        has = np.isfinite(guess)
        estimates = np.concatenate([guess[has], found])
        spread = np.concatenate([spread[has], 2 * self.rtol * found])
        order = np.argsort(estimates)
        return self.fit_brackets(
            np.ascontiguousarray(estimates[order]), np.ascontiguousarray(spread[order]),
            a, b, np.stack([s["l_lo"][n], s["l_hi"][n]], axis=1),
            np.stack([s["d_lo"][n], s["d_hi"][n]], axis=1), k)

    def newton_points(self, s):
        """Fit every Newton bracket's model, emit settled roots, return the trials."""
        n = np.flatnonzero(s["newton"] > 0)
        if not n.size:
            return np.zeros(0), np.zeros(0, np.int64), s
        k = (s["n_hi"] - s["n_lo"]).astype(float)
        a, b = s["lo"] ** 2, s["hi"] ** 2
        previous, old_step = s["root"][n].copy(), s["step"][n].copy()
        for _ in range(self.refits):
            # Re-fitted with the neighbours' new estimates (no new sweep): each
            # bracket's neighbours divided out improve its model, as in Aberth's method.
            root, distance, newton_distance = self.fit(s, n, k[n], a[n], b[n])
            s["root"][n] = root
            s["step"][n] = np.abs(root - previous)
        step = np.abs(root - previous)
        tol = 2 * self.rtol * root  # λ-tolerance: Ω within rtol
        single = k[n] == 1
        contracting = np.isfinite(step) & np.isfinite(old_step) & (step <= 0.1 * old_step)
        with np.errstate(divide="ignore", invalid="ignore"):
            predicted = step**3 / old_step**2
        strictly = (root > a[n]) & (root < b[n])
        # The fit must agree with Newton from the nearer end (within 2x): a fit stuck at
        # an end of the bracket (a neighbour just outside it not yet divided out) creeps
        # by ever smaller steps, which look converged but are not.
        agree = (distance <= 2 * newton_distance + tol) & (newton_distance <= 2 * distance + tol)
        settled = single & strictly & agree & np.isfinite(step) & (
            (step < 0.25 * tol) | (contracting & (self.safety * predicted < tol)))
        self.emit(np.sqrt(root[settled]), 1)
        # Slow: the step did not halve (rounding noise of det near the root, or a poor
        # model).  The first time, two trials at the estimate ± twice the step cut the
        # bracket down to it; after that, bisection in Ω, which always halves it.
        slow = np.isfinite(step) & np.isfinite(old_step) & (step > 0.5 * old_step) & ~settled
        middle = 0.5 * (s["lo"][n] + s["hi"][n])
        bisect = slow & (s["slow"][n] > 0)
        trial = np.where(bisect, middle, np.sqrt(root))
        inside = (trial > s["lo"][n]) & (trial < s["hi"][n])
        trial = np.where(inside, trial, middle)
        # Two trials around the estimate: a cluster whose steps have settled (±rtol/2:
        # its k roots are returned if their counts enclose them), or a first slow step.
        cluster_closing = ~single & np.isfinite(step) & (step < 0.25 * tol)
        closing = cluster_closing | (slow & ~bisect)
        half = np.where(cluster_closing, 0.5 * self.rtol * root,
                        np.maximum(2 * step, 2 * self.rtol * root))
        s["root"][n] = root
        s["step"][n] = np.where(slow, np.nan, step)
        s["slow"][n] += slow
        keep = np.ones(len(s["lo"]), dtype=bool)
        keep[n[settled]] = False
        lo_c = np.sqrt(np.maximum(root - half, a[n]))[closing]
        hi_c = np.sqrt(np.minimum(root + half, b[n]))[closing]
        lo_c = np.where(lo_c > s["lo"][n][closing], lo_c, middle[closing])
        hi_c = np.where(hi_c < s["hi"][n][closing], hi_c, middle[closing])
        open_ = ~settled & ~closing
        points = np.concatenate([trial[open_], lo_c, hi_c])
        owner = np.concatenate([n[open_], n[closing], n[closing]])
        # Re-index owners onto the brackets kept.
        new_index = np.cumsum(keep) - 1
        return points, new_index[owner], _take(s, keep)

    def update(self, s, trial, who, count, logdet, slope):
        """Cut every bracket at its trials; the parts holding roots are the new brackets."""
        nb = len(s["lo"])
        k = s["n_hi"] - s["n_lo"]
        order = np.lexsort((trial, who))
        trial, who, count, logdet, slope = (v[order] for v in (trial, who, count, logdet,
                                                                slope))
        per = np.bincount(who, minlength=nb)
        size = per + 2
        start = np.cumsum(size) - size
        total = int(size.sum())
        x, c, ld, dd = (np.empty(total), np.empty(total, np.int64), np.empty(total),
                        np.empty(total))
        is_end = np.zeros(total, dtype=bool)
        last = start + size - 1
        is_end[start] = is_end[last] = True
        x[start], c[start], ld[start], dd[start] = s["lo"], s["n_lo"], s["l_lo"], s["d_lo"]
        x[last], c[last], ld[last], dd[last] = s["hi"], s["n_hi"], s["l_hi"], s["d_hi"]
        inner = np.flatnonzero(~is_end)
        x[inner], ld[inner], dd[inner] = trial, logdet, slope
        c[inner] = np.clip(count, s["n_lo"][who], s["n_hi"][who])
        bracket = np.repeat(np.arange(nb), size)
        c = _monotone(c, bracket)
        pair = np.flatnonzero(bracket[:-1] == bracket[1:])
        owner = bracket[pair]
        jump = c[pair + 1] - c[pair]
        parts = _new(lo=x[pair], hi=x[pair + 1], n_lo=c[pair], n_hi=c[pair + 1],
                     l_lo=ld[pair], l_hi=ld[pair + 1], d_lo=dd[pair], d_hi=dd[pair + 1])
        # A Newton bracket's part keeping all its roots keeps its history; an isolated
        # bracket's part holding all k ≥ 2 of them is a cluster at the bracket's scale.
        whole = jump == k[owner]
        carried = whole & (s["newton"][owner] > 0)
        parts["root"] = np.where(carried, s["root"][owner], np.nan)
        parts["step"] = np.where(carried, s["step"][owner], np.nan)
        parts["newton"] = carried.astype(np.int64)
        parts["slow"] = np.where(carried, s["slow"][owner], 0)
        return self.admit(parts, clustered=whole)
