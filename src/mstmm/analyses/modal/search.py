"""Every natural frequency below a limit: Sturm counts to isolate, Brent to converge.

`find_natural_frequencies` on a compiled solver without frequency-dependent joints
uses `._newton_search` instead, which also has the slope of log|det D| from the sweep;
this module's Brent search serves the numpy kernels, tabulated joints and
`search_natural_frequencies` (any count and determinant).

The Wittrick–Williams count N(Ω) of the Riccati sweep is exact: it is what
guarantees that no mode is missed and that multiplicities are right.  It is
used here only to cut [0, Ω_max] into brackets that hold known numbers of
roots.  Inside each bracket the root is then found from a smooth function
of the same sweep, det D(λ), λ = Ω², by Brent's method (inverse quadratic
interpolation and secant steps, safeguarded by bisection), which converges
superlinearly where bisection gains one bit per count.

Notes
-----
Let a bracket (λ_a, λ_b) hold k = N(Ω_b) − N(Ω_a) roots.  The search
function is::

    g(λ) = σ(λ) · |det D(λ) / det D_ref|^(1/k)

where σ = +1 if N(√λ) = N(Ω_a) (left of every root in the bracket) and −1
if N(√λ) = N(Ω_b), and det D_ref is the larger end value.  det D is a
polynomial in λ with no poles (the product of the pivot determinants), so
for k = 1 g is smooth with a simple root, and for an exact k-fold root
(symmetric branches) |det|^(1/k) ∝ |λ − λ₀| is again linear: Brent converges
superlinearly in both cases.  Taking σ from the count rather than from
sign(det) keeps the bracket exact even where det is rounding noise.  A trial
whose count lies strictly between N(Ω_a) and N(Ω_b) splits the bracket in two.

Isolation: a bracket with k ≥ 2 roots is cut into k equal parts (halved for
k = 2), all trial frequencies of all brackets in one sweep.  A part that keeps all k
roots is a cluster at the bracket's scale and goes to Brent with the 1/k
root above; its trials split it as soon as they fall between its roots.
A bracket narrower than ``rtol`` times its upper end returns its k roots
at its midpoint, as bisection did: exact multiplicities and clusters
closer than ``rtol`` come out k times.

Convergence: det D = C ∏(λ_i − λ) over all 6n roots, so across a bracket
the nearest roots outside it bend g, and the many roots above Ω_max act like
a factor e^(βλ).  Each sweep therefore (1) divides g by (μ_j − λ) for the
two nearest root estimates μ_j on each side (when they are good to 10% of
their distance), and (2) once three points are known, steps to the root of
the model log|g| = log|r − λ| + α + βλ through them instead of Brent's
inverse quadratic interpolation; Brent's acceptance tests and bisection
fallback are kept.  A simple root is taken without the bracket-closing
evaluation when two interpolation steps in a row contract by 10x or more
and the second is below a quarter of the tolerance.  Measured on a stiff
chain of 100 bodies: 8.3 sweeps' worth of evaluations per mode (1.4 to
isolate), against 45 for bisection.

Every iteration evaluates the trial points of every bracket in one call,
so the sweep's cost is paid once per iteration for all modes.

It is a little longer than 400 lines because isolation, the Brent steps and the cluster fallback share the bracket state; the vectorised step helpers are already in `_search_steps`.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from ...errors import SearchOptionError, SolverError
from ._newton_search import newton_search
from ._search_steps import _append, _empty, _g, _log_linear_root, _monotone, _pieces

__all__ = ["find_natural_frequencies", "search_natural_frequencies"]

#: Evaluations of one trial vector before the search gives up (a safeguard; never reached
#: in tests: Brent halves every bracket at least every few steps).
_MAX_ITERATIONS = 400




def find_natural_frequencies(solver, omega_max: float, rtol: float = 1e-13) -> np.ndarray:
    """Every undamped natural frequency below ``omega_max``, base fixed, with multiplicity.

    Parameters
    ----------
    solver : RiccatiSolver
    omega_max : float
        Upper limit, rad/s.
    rtol : float
        Each root is located to within ``rtol`` times itself (the final bracket's
        width); clusters narrower than that are returned as repeated roots.

    Returns
    -------
    ndarray
        Sorted natural frequencies, rad/s; a root of multiplicity k appears k times.

    Raises
    ------
    SearchOptionError
        If ``omega_max`` is not positive and finite or ``rtol`` is outside [1e-15, 0.1].

    Examples
    --------
    >>> import numpy as np, mstmm
    >>> model = mstmm.load(mstmm.example_path())
    >>> hz = find_natural_frequencies(model.riccati, 2 * np.pi * 200) / (2 * np.pi)
    >>> reference = model.natural_frequencies(200, method="newton-euler")
    >>> len(hz) == len(reference), bool(np.allclose(hz, reference, rtol=1e-9, atol=0))
    (True, True)
    """
    if getattr(solver, "has_cuts", False):
        # Closed loops: the cut tree's count with the cut correction, in one elimination
        # per tree (`mstmm.solvers.riccati.loops`); the beams' J₀ and pole factors added.
        evaluate = solver.count_and_determinant
    elif getattr(solver, "kernels", "compiled") == "numpy" or getattr(solver, "beams", ()):
        # (beams: their J₀ and pole factors are added by the solver's own count)
        # The general sweep (numpy kernels): no numba for a small model in a short process.
        def evaluate(omega):
            return (solver.mode_count(omega, warn_doubtful=False), *solver.determinant(omega))
    else:
        from ...solvers._mode_derivative import fit_brackets, sturm_sweep_with_derivative
        from ...solvers._mode_kernels import sturm_forest, sturm_sweep

        if not sturm_forest(solver).frequency_dependent:
            # The sweep gives d log|det| / dΩ² too: Hermite–Newton steps (`._newton_search`).
            _check_options(omega_max, rtol)
            return newton_search(lambda omega, slope: sturm_sweep_with_derivative(
                solver, omega, slope), float(omega_max), rtol, fit_brackets)

        def evaluate(omega):
            return sturm_sweep(solver, omega)
    return search_natural_frequencies(evaluate, omega_max, rtol)


def search_natural_frequencies(evaluate: Callable, omega_max: float, rtol: float = 1e-13
                               ) -> np.ndarray:
    """The search of :func:`find_natural_frequencies` on any count and determinant.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(omega) -> (count, sign, logdet)`` for an array of trial
        frequencies: the number of roots below each, and det D(Ω) as
        ``sign * exp(logdet)`` (``sign`` and ``logdet`` may be None: the
        search then bisects on the count alone).  ``count(0) == 0``.
    omega_max, rtol : float
        As in :func:`find_natural_frequencies`.

    Returns
    -------
    ndarray
        Sorted roots with multiplicity.

    Examples
    --------
    >>> roots = np.array([1.0, 2.0, 2.0, 3.0 + 1e-11, 3.0, 5.0])
    >>> def evaluate(w):  # det D = prod(ω_i² − ω²); log 0 = -inf at an exact root
    ...     d = np.subtract.outer(roots**2, np.asarray(w) ** 2)
    ...     with np.errstate(divide="ignore"):
    ...         logdet = np.log(np.abs(d)).sum(axis=0)
    ...     count = (roots[None, :] < np.asarray(w)[:, None]).sum(axis=1)
    ...     return count, np.prod(np.sign(d), axis=0), logdet
    >>> found = search_natural_frequencies(evaluate, 4.2)
    >>> found.round(9).tolist(), bool(abs(found[4] - found[3] - 1e-11) < 1e-12)
    ([1.0, 2.0, 2.0, 3.0, 3.0], True)
    """
    _check_options(omega_max, rtol)
    return _Search(evaluate, rtol).run(float(omega_max))


def _check_options(omega_max, rtol) -> None:
    omega_max = float(omega_max)
    if not np.isfinite(omega_max) or omega_max <= 0:
        raise SearchOptionError(f"omega_max: expected a positive finite frequency in rad/s, "
                                f"got {omega_max!r}; pass the upper limit of the search")
    if not 1e-15 <= rtol <= 0.1:
        raise SearchOptionError(f"rtol: expected a relative tolerance in [1e-15, 0.1], got "
                                f"{rtol!r}; the default 1e-13 is near the count's accuracy")


class _Search:
    """Brackets being subdivided (``open``) and brackets under Brent (``brent``)."""

    def __init__(self, evaluate, rtol) -> None:
        self.evaluate = evaluate
        self.rtol = rtol
        self.found: list[np.ndarray] = []
        self.open = _empty(("lo", "hi", "l_lo", "l_hi"), ("n_lo", "n_hi"))
        self.brent = _empty(("xpre", "xcur", "xblk", "fpre", "fcur", "fblk", "lpre", "lcur",
                             "lblk", "spre", "scur", "interpolated"), ("n_lo", "n_hi"))

    def call(self, omega):
        count, sign, logdet = self.evaluate(np.asarray(omega, dtype=float))
        count = np.asarray(count, dtype=np.int64)
        self.has_det = logdet is not None
        if logdet is None:
            logdet = np.full(len(count), np.nan)
        return count, np.asarray(logdet, dtype=float)

    def run(self, omega_max: float) -> np.ndarray:
        count, logdet = self.call(np.array([0.0, omega_max]))
        self.add(np.array([0.0]), np.array([omega_max]), count[:1], count[1:], logdet[:1],
                 logdet[1:], clustered=np.zeros(1, dtype=bool))
        for _ in range(_MAX_ITERATIONS):
            if not (len(self.open["lo"]) or len(self.brent["xcur"])):
                roots = np.concatenate(self.found) if self.found else np.zeros(0)
                return np.sort(roots)
            self.step()
        raise SolverError(f"natural frequency search: {len(self.open['lo'])} brackets still "
                          f"open after {_MAX_ITERATIONS} sweeps; report this model")

    # -- bookkeeping ------------------------------------------------------------------

    def emit(self, values, multiplicity):
        self.found.append(np.repeat(values, multiplicity))

    def add(self, lo, hi, n_lo, n_hi, l_lo, l_hi, clustered):
        """New brackets (ω ends, counts, log|det| at the ends)."""
        keep = n_hi > n_lo
        lo, hi, n_lo, n_hi, l_lo, l_hi, clustered = (
            v[keep] for v in (lo, hi, n_lo, n_hi, l_lo, l_hi, clustered))
        narrow = hi - lo <= self.rtol * hi
        self.emit(0.5 * (lo[narrow] + hi[narrow]), n_hi[narrow] - n_lo[narrow])
        k = n_hi - n_lo
        to_brent = ~narrow & self.has_det & ((k == 1) | clustered)
        sub = ~narrow & ~to_brent
        _append(self.open, lo=lo[sub], hi=hi[sub], l_lo=l_lo[sub], l_hi=l_hi[sub],
                n_lo=n_lo[sub], n_hi=n_hi[sub])
        b = to_brent
        if not b.any():
            return
        a_, b_ = lo[b] ** 2, hi[b] ** 2
        la, lb = l_lo[b], l_hi[b]
        # Only the sides are set here; `deflate` forms every magnitude before a step.
        fa, fb = np.ones(len(la)), -np.ones(len(la))
        # Brent's first pass sets the contrapoint to xpre: start with (xpre, xcur) = (a, b).
        _append(self.brent, xpre=a_, xcur=b_, xblk=a_, fpre=fa, fcur=fb, fblk=fa, lpre=la,
                lcur=lb, lblk=la, spre=b_ - a_, scur=b_ - a_, interpolated=np.zeros(len(la)),
                n_lo=n_lo[b], n_hi=n_hi[b])

    # -- one sweep for every bracket --------------------------------------------------

    def step(self):
        opened = self.open
        self.open = _empty(("lo", "hi", "l_lo", "l_hi"), ("n_lo", "n_hi"))
        trials_open, owner = self.subdivision_points(opened)
        trials_brent = self.brent_points()
        count, logdet = self.call(np.concatenate([trials_open, np.sqrt(trials_brent)]))
        n = len(trials_open)
        self.update_brent(count[n:], logdet[n:])  # before any bracket is added
        self.update_open(opened, trials_open, owner, count[:n], logdet[:n])

    @staticmethod
    def subdivision_points(o):
        pieces = _pieces(o["n_hi"] - o["n_lo"])
        owner = np.repeat(np.arange(len(pieces)), pieces - 1)
        first = np.repeat(np.cumsum(pieces - 1) - (pieces - 1), pieces - 1)
        j = np.arange(len(owner)) - first + 1
        points = o["lo"][owner] + (o["hi"] - o["lo"])[owner] * j / pieces[owner]
        return points, owner

    def update_open(self, o, points, owner, count, logdet):
        if not len(o["lo"]):
            return
        nb = len(o["lo"])
        k = o["n_hi"] - o["n_lo"]
        # Ends and trial points of every bracket in order: lo, t1.., hi.
        size = _pieces(k) + 1
        start = np.cumsum(size) - size
        total = int(size.sum())
        x, c, ld = np.empty(total), np.empty(total, np.int64), np.empty(total)
        inner = np.arange(total)
        is_end = np.zeros(total, dtype=bool)
        is_end[start] = is_end[start + size - 1] = True
        x[start], c[start], ld[start] = o["lo"], o["n_lo"], o["l_lo"]
        last = start + size - 1
        x[last], c[last], ld[last] = o["hi"], o["n_hi"], o["l_hi"]
        x[inner[~is_end]], ld[inner[~is_end]] = points, logdet
        bracket = np.repeat(np.arange(nb), size)
        # Counts are monotone: clip rounding-level disagreements into [n_lo, n_hi].
        c[inner[~is_end]] = np.clip(count, o["n_lo"][owner], o["n_hi"][owner])
        c = _monotone(c, bracket)
        pair = np.flatnonzero(bracket[:-1] == bracket[1:])
        jump = c[pair + 1] - c[pair]
        # A part holding every root of its bracket is a cluster at the bracket's scale.
        clustered = jump == k[bracket[pair]]
        self.add(x[pair], x[pair + 1], c[pair], c[pair + 1], ld[pair], ld[pair + 1],
                 clustered)

    def brent_points(self):
        """Emit converged Brent brackets; return the next trial λ of the others.

        One pass of the loop of scipy's ``brentq`` (Brent 1973), vectorised; the
        current point ``xcur`` has just been evaluated.
        """
        s = self.brent
        if not len(s["xcur"]):
            return np.zeros(0)
        self.deflate()
        opposite = s["fpre"] * s["fcur"] < 0
        for key in ("xblk", "fblk", "lblk"):
            s[key] = np.where(opposite, s[key.replace("blk", "pre")], s[key])
        s["spre"] = np.where(opposite, s["xcur"] - s["xpre"], s["spre"])
        s["scur"] = np.where(opposite, s["spre"], s["scur"])
        swap = np.abs(s["fblk"]) < np.abs(s["fcur"])  # make xcur the best point
        for x in ("x", "f", "l"):
            cur, blk = s[x + "cur"].copy(), s[x + "blk"].copy()
            s[x + "pre"] = np.where(swap, cur, s[x + "pre"])
            s[x + "cur"] = np.where(swap, blk, cur)
            s[x + "blk"] = np.where(swap, cur, blk)
        delta = self.rtol * np.abs(s["xcur"])  # half-width in λ: Ω-width below rtol·Ω
        sbis = 0.5 * (s["xblk"] - s["xcur"])
        done = np.abs(sbis) < delta
        if done.any():
            k = s["n_hi"][done] - s["n_lo"][done]
            single = np.sqrt(s["xcur"][done])
            middle = np.sqrt(0.5 * (s["xcur"][done] + s["xblk"][done]))
            self.emit(np.where(k == 1, single, middle), k)
            for key in s:
                s[key] = s[key][~done]
            delta, sbis = delta[~done], sbis[~done]
        fpre, fcur, fblk = s["fpre"], s["fcur"], s["fblk"]
        xpre, xcur, xblk = s["xpre"], s["xcur"], s["xblk"]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            secant = -fcur * (xcur - xpre) / (fcur - fpre)
            dpre = (fpre - fcur) / (xpre - xcur)
            dblk = (fblk - fcur) / (xblk - xcur)
            iqi = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
        stry = np.where(xpre == xblk, secant, iqi)
        # Three points: fit log|g| = log|r − λ| + α + βλ instead (the roots outside the
        # deflated neighbours act across a bracket like e^(βλ), which IQI models poorly).
        three = xpre != xblk
        if three.any():
            fitted = _log_linear_root(xcur[three], fcur[three], xblk[three], fblk[three],
                                      xpre[three], fpre[three], xcur[three] + stry[three])
            stry[three] = np.where(np.isfinite(fitted), fitted - xcur[three], stry[three])
        interpolate = (np.abs(s["spre"]) > delta) & (np.abs(fcur) < np.abs(fpre))
        accept = interpolate & np.isfinite(stry) & (
            2 * np.abs(stry) < np.minimum(np.abs(s["spre"]), 3 * np.abs(sbis) - delta))
        # Two interpolation steps in a row, the second below a quarter of the tolerance and
        # a tenth of the first: superlinear convergence makes the error of xcur + stry
        # smaller still, so the root is taken without the bracket-closing evaluation (one
        # sweep per root saved).
        k = s["n_hi"] - s["n_lo"]
        # The contraction |stry / previous step| ≈ C·e_(n−1) bounds the next error by
        # itself times |stry|: require it below 0.1 as well.
        settled = (accept & (s["interpolated"] > 0) & (k == 1) & (np.abs(stry) < 0.25 * delta)
                   & (np.abs(stry) <= 0.1 * np.abs(s["scur"])))
        if settled.any():
            self.emit(np.sqrt(xcur[settled] + stry[settled]), 1)
            for key in s:
                s[key] = s[key][~settled]
            keep = ~settled
            accept, stry, sbis, delta = accept[keep], stry[keep], sbis[keep], delta[keep]
            xcur, fcur = xcur[keep], fcur[keep]
        s["interpolated"] = accept.astype(float)
        s["spre"] = np.where(accept, s["scur"], sbis)
        s["scur"] = np.where(accept, stry, sbis)
        s["xpre"], s["fpre"], s["lpre"] = xcur.copy(), fcur.copy(), s["lcur"].copy()
        step = np.where(np.abs(s["scur"]) > delta, s["scur"], np.copysign(delta, sbis))
        s["xcur"] = xcur + step
        return s["xcur"]

    def deflate(self, reach: int = 2) -> None:
        """Re-form every Brent bracket's g with its neighbours' roots divided out.

        det D(λ) = C ∏(λ_i − λ): near-double roots in adjacent brackets make det
        strongly curved across a bracket, and secant steps then crawl (measured:
        a tenth of the brackets of a stiff chain still 1e-3 off after ten steps).
        Dividing by (μ_j − λ) for the ``reach`` nearest estimates μ_j on each side
        (false position in the other brackets, and roots already found; all lie
        outside this bracket) leaves a nearly linear function.  The estimates improve from
        one sweep to the next, so all three points' values are re-formed from their
        log|det| each time; Brent's steps depend only on ratios of g, so the common
        scale may change too.
        """
        s = self.brent
        found = np.concatenate(self.found) ** 2 if self.found else np.zeros(0)
        opposite = s["fpre"] * s["fcur"] < 0
        other = np.where(opposite, s["xpre"], s["xblk"])
        f_other = np.where(opposite, s["fpre"], s["fblk"])
        lo, hi = np.minimum(s["xcur"], other), np.maximum(s["xcur"], other)
        # Each bracket's root estimate: false position between its ends (last values).
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            guess = s["xcur"] - s["fcur"] * (other - s["xcur"]) / (f_other - s["fcur"])
        guess = np.where(np.isfinite(guess), np.clip(guess, lo, hi), s["xcur"])
        estimates = np.concatenate([guess, found])
        order = np.argsort(estimates)
        estimates = estimates[order]
        # How far each estimate may be off: its bracket, or the tolerance of a found root.
        spread = np.concatenate([hi - lo, 2 * self.rtol * found])[order]
        left = np.searchsorted(estimates, lo, side="left")
        right = np.searchsorted(estimates, hi, side="right")
        index = np.array([left - o for o in range(1, reach + 1)]
                         + [right + o for o in range(reach)])  # (2 reach, nb)
        valid = ((index >= 0) & (index < len(estimates)))
        safe = np.clip(index, 0, max(len(estimates) - 1, 0))
        mu = np.where(valid, estimates[safe] if len(estimates) else 0.0, np.nan)
        # Divide out only estimates good to 10% of their distance from this bracket: a
        # rough one next to the bracket would bend g more than the root it removes.
        distance = np.maximum(lo - mu, mu - hi)
        valid &= np.where(valid, spread[safe] if len(estimates) else np.inf, np.inf) < (
            0.1 * distance)
        k = s["n_hi"] - s["n_lo"]
        reduced = {}
        for point in ("pre", "cur", "blk"):
            x = s["x" + point]
            with np.errstate(divide="ignore", invalid="ignore"):
                terms = np.log(np.abs(mu - x[None, :]))
            reduced[point] = s["l" + point] - np.where(valid, terms, 0.0).sum(axis=0)
        finite = [np.where(np.isfinite(v), v, -np.inf) for v in reduced.values()]
        ref = np.maximum.reduce(finite)
        ref = np.where(np.isfinite(ref), ref, 0.0)
        for point, value in reduced.items():
            s["f" + point] = _g(value, ref, k, np.sign(s["f" + point]))

    def update_brent(self, count, logdet):
        s = self.brent
        if not len(s["xcur"]):
            return
        count = np.clip(count, s["n_lo"], s["n_hi"])
        split = (count > s["n_lo"]) & (count < s["n_hi"])
        side = np.where(count == s["n_lo"], 1.0, -1.0)
        s["fcur"] = side  # magnitude formed by `deflate` before the next step
        s["lcur"] = logdet
        if split.any():
            # The bracket before this trial was (xpre, xblk): cut it at xcur.
            lower = np.minimum(s["xpre"], s["xblk"])[split]
            upper = np.maximum(s["xpre"], s["xblk"])[split]
            l_lower = np.where(s["xpre"] < s["xblk"], s["lpre"], s["lblk"])[split]
            l_upper = np.where(s["xpre"] < s["xblk"], s["lblk"], s["lpre"])[split]
            mid, l_mid, n_mid = np.sqrt(s["xcur"][split]), logdet[split], count[split]
            n_lo, n_hi = s["n_lo"][split], s["n_hi"][split]
            for key in s:
                s[key] = s[key][~split]
            no = np.zeros(len(mid), dtype=bool)
            join = np.concatenate
            self.add(join([np.sqrt(lower), mid]), join([mid, np.sqrt(upper)]),
                     join([n_lo, n_mid]), join([n_mid, n_hi]), join([l_lower, l_mid]),
                     join([l_mid, l_upper]), join([no, no]))
