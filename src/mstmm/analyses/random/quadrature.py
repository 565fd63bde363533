"""Adaptive Gauss–Kronrod quadrature of response spectra that knows where the poles are.

A response PSD G_y(f) = |H(f)|² G_u(f) of a lightly damped structure is a sum
of sharp peaks of half-power bandwidth Δf_k = 2 ζ_k f_k on a smooth, log-log
piecewise-power background.  A fixed log grid either wastes points or misses
peaks; this module integrates with panels placed where the integrand is not
smooth and refines them until an error estimate is met for every channel.

Notes
-----
**Where the integrand is not smooth.**  On the real axis G_y is smooth except
at the PSD breakpoints (kinks of a log-log interpolant).  Off the axis it has
poles at f_k ± i Δf_k/2 (the complex natural frequencies of H and H̄) and a
branch point of f^n at f = 0.  Gauss rules on a panel [a, b] converge like
ρ^(-2n), where ρ > 1 is the largest Bernstein ellipse with foci a, b free of
singularities; zeros of H (anti-resonances) are harmless, since multiplying a
well-resolved function by a quadratic costs only two polynomial degrees.

**Initial panels.**  The knots are the band edges, every breakpoint, octave
knots f_lo·2^i (which keep the branch point at 0 at ρ ≈ 5.8) and, for every
pole, f_k and f_k ± Δf_k/2: a panel one bandwidth wide centred on each peak
(ρ = 1 + √2 for its pole), so that every peak is integrated by a panel that
resolves it and whose |K − G| measures it, whatever the coarse panels around
it.  The panels next to it start on the peak's flank; where the pole's share
of the integral requires, they show a large |K − G| and are bisected towards
it, which grades them geometrically down to the bandwidth.  ``levels`` > 1
lays more of that grading out in advance: knots f_k ± Δf_k/2·(2^(j+1) − 1),
j < levels, panels doubling in width that keep the pole about one panel width
away (ρ ≳ 3).

**Rule and error estimate.**  Each panel is integrated by the 15-point Kronrod
rule K and its embedded 7-point Gauss rule G.  The estimate |K − G| is the
error of G, which for analytic integrands exceeds that of K (exact to degree 22
against 13) by orders of magnitude once the panel is resolved, so the sum over
panels is a conservative bound on the error of the returned K value.

**Refinement.**  With E_c = Σ_p |K_p − G_p| and the tolerance
τ_c = max(rtol·S_c, atol) (S_c = ∫|g_c| df, taken as the largest S over the
channel's group), each round bisects, for every channel with E_c > τ_c, its
panels of largest error until the remaining error is below τ_c / 2.  All new
nodes of a round go to ``evaluate`` in one call.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from ...errors import MstmmError, SelectionError
from .panels import check_band, gauss_kronrod_15, initial_knots

__all__ = ["DEFAULT_MAX_EVALUATIONS", "QuadratureError", "QuadratureResult",
           "gauss_kronrod_15", "initial_knots", "integrate_adaptive", "integrate_adaptive_batch"]

#: Budget of integrand evaluations before :func:`integrate_adaptive` gives up.
DEFAULT_MAX_EVALUATIONS = 200_000


class QuadratureError(MstmmError, ArithmeticError):
    """The adaptive quadrature could not meet its tolerance within its budget."""


@dataclass(frozen=True)
class QuadratureResult:
    """An integral over frequency with its error estimate and the nodes used.

    Attributes
    ----------
    value : ndarray, shape (...)
        ∫ g(f) df of each channel (the trailing shape of ``evaluate``'s output).
    error_estimate : ndarray, shape (...)
        Σ over panels of |Kronrod − Gauss|: a conservative bound on ``value``'s error.
    scale : ndarray, shape (...)
        ∫ |g| df of each channel's group, the scale ``rtol`` applies to.
    evaluations : int
        Number of frequencies passed to ``evaluate`` (all rounds).
    rounds : int
        Calls to ``evaluate``.
    frequency_hz : ndarray, shape (nf,)
        Ascending nodes of the final panels (``evaluations`` ≥ nf: bisected
        parents' nodes are not kept).
    weights : ndarray, shape (nf,)
        Kronrod weights, Hz: ``value = weights @ integrand``.
    integrand : ndarray, shape (nf, ...)
        g at ``frequency_hz``.
    panels_hz : ndarray, shape (npanels + 1,)
        Edges of the final panels.
    """

    value: np.ndarray
    error_estimate: np.ndarray
    scale: np.ndarray
    evaluations: int
    rounds: int
    frequency_hz: np.ndarray
    weights: np.ndarray
    integrand: np.ndarray
    panels_hz: np.ndarray


def integrate_adaptive(evaluate: Callable[[np.ndarray], np.ndarray], band_hz: tuple[float, float],
                  poles_hz=(), half_power_bandwidth_hz=(), breakpoints_hz=(),
                  rtol: float = 1e-6, atol: float = 0.0, groups=None,
                  max_evaluations: int = DEFAULT_MAX_EVALUATIONS,
                  levels: int | None = 1) -> QuadratureResult:
    """∫ g(f) df over a band, adaptively, to a relative tolerance on every channel.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(f_hz)`` with f_hz of shape (nf,) returns g, shape (nf, ...),
        real: one or many channels (responses, a flattened PSD matrix, the
        three components of a rate).  It is called once per refinement round
        with every new frequency of that round.
    band_hz : (float, float)
        Integration range, 0 < f_lo < f_hi, Hz.
    poles_hz, half_power_bandwidth_hz : array_like, shape (npoles,)
        Damped natural frequencies and half-power bandwidths 2 ζ f, Hz
        (see :func:`mstmm.analyses.random.rms.modal_poles`).  They place the
        initial panels; accuracy comes from the refinement, so estimates do.
    breakpoints_hz : array_like
        Kinks of the integrand (PSD breakpoints), Hz.
    rtol : float
        Relative tolerance on each channel's integral, relative to
        S = ∫|g| df (equal to the integral for a PSD; for signed integrands
        such as coning rates it keeps cancelling components meaningful).
    atol : float or array_like
        Absolute tolerance, broadcast over the channels.
    groups : array_like of int, optional
        Channels (flattened, C order) that share one scale: each gets
        rtol × the largest S in its group.  By default every channel is its own group.
    max_evaluations : int
        Raise :class:`QuadratureError` rather than evaluate more frequencies.
    levels : int or None
        Graded knots per pole side laid out in advance (see
        :func:`~mstmm.analyses.random.panels.initial_knots`); the default 1 is the
        panel on each peak, the refinement grades the rest only where needed.

    Returns
    -------
    QuadratureResult

    Raises
    ------
    QuadratureError
        If the tolerance is not met within ``max_evaluations``.
    SelectionError
        For a malformed band, tolerance or pole list.

    Examples
    --------
    One lightly damped Lorentzian, ζ = 1e-3 at 100 Hz, against its closed form:

    >>> import numpy as np
    >>> f0, g = 100.0, 0.1
    >>> lorentz = lambda f: g / ((f - f0) ** 2 + g**2)
    >>> r = integrate_adaptive(lorentz, (10.0, 1000.0), [f0], [2 * g], rtol=1e-9)
    >>> exact = np.arctan((1000 - f0) / g) - np.arctan((10 - f0) / g)
    >>> bool(abs(r.value - exact) <= r.error_estimate <= 1e-9 * exact)
    True
    """
    return integrate_adaptive_batch(lambda f, members: evaluate(f), band_hz, [poles_hz],
                               [half_power_bandwidth_hz], breakpoints_hz, rtol, atol, groups,
                               max_evaluations, levels)[0]


def integrate_adaptive_batch(evaluate: Callable[[np.ndarray, np.ndarray], np.ndarray],
                        band_hz: tuple[float, float], poles_hz: Sequence, half_power_bandwidth_hz:
                        Sequence, breakpoints_hz=(), rtol: float = 1e-6, atol: float = 0.0,
                        groups=None, max_evaluations: int = DEFAULT_MAX_EVALUATIONS,
                        levels: int | None = 1) -> list[QuadratureResult]:
    """:func:`integrate_adaptive` for several integrands at once (design points of a study).

    Member m has its own poles ``poles_hz[m]`` and panels; every round's new
    frequencies of all members go to ``evaluate(f_hz, members)`` in one call,
    with ``members`` (int, same shape as f_hz) saying whose integrand is wanted,
    the convention of :class:`~mstmm.solvers.DesignBatch`'s ``members``.
    ``max_evaluations`` applies to each member.  Returns one result per member
    (``rounds`` counts the shared calls).

    Examples
    --------
    >>> import numpy as np
    >>> peaks = np.array([50.0, 80.0])
    >>> g = lambda f, m: 0.1 / ((f - peaks[m]) ** 2 + 0.01)
    >>> a, b = integrate_adaptive_batch(g, (10.0, 100.0), [[50.0], [80.0]], [[0.2], [0.2]])
    >>> exact = [np.arctan((100 - p) / 0.1) - np.arctan((10 - p) / 0.1) for p in peaks]
    >>> bool(abs(a.value - exact[0]) <= a.error_estimate and a.rounds == b.rounds)
    True
    """
    lo, hi = _checked_options(band_hz, rtol, max_evaluations, poles_hz,
                              half_power_bandwidth_hz)
    count = len(poles_hz)
    knots = [initial_knots((lo, hi), p, w, breakpoints_hz, levels)
             for p, w in zip(poles_hz, half_power_bandwidth_hz)]
    nodes, wk, wg = gauss_kronrod_15()
    a = np.concatenate([k[:-1] for k in knots])
    b = np.concatenate([k[1:] for k in knots])
    m = np.repeat(np.arange(count), [k.size - 1 for k in knots])
    leaves: _Leaves | None = None
    evaluations = np.zeros(count, int)
    rounds = 0
    while True:
        new = evaluations + 15 * np.bincount(m, minlength=count)
        if np.any(new > max_evaluations):
            worst = int(np.argmax(new))
            shown = ("?" if leaves is None else
                     _worst(leaves.err, leaves.absolute, leaves.member, worst))
            raise QuadratureError(
                f"the quadrature needs more than max_evaluations={max_evaluations} integrand "
                f"values to reach rtol={rtol:g}" + (f" for member {worst}" if count > 1 else "")
                + f" (error estimate {shown} of the scale "
                f"after {evaluations[worst]}); raise max_evaluations or rtol")
        values, shape = _panel_values(evaluate, a, b, m, nodes)
        evaluations, rounds = new, rounds + 1
        half = 0.5 * (b - a)
        panels = _Leaves(a, b, m, half[:, None] * np.einsum("k,pkc->pc", wk, values),
                         half[:, None] * np.einsum("k,pkc->pc", wg, values),
                         half[:, None] * np.einsum("k,pkc->pc", wk, np.abs(values)), values)
        leaves = panels if leaves is None else leaves.joined(panels)
        scale = _group_scale(_member_sum(leaves.absolute, leaves.member, count), groups)
        tolerance = np.maximum(rtol * scale, np.broadcast_to(
            np.asarray(atol, float).ravel(), scale.shape[1:])[None, :])
        error = _member_sum(leaves.err, leaves.member, count)
        if np.all(error <= tolerance):
            break
        split = _panels_to_split(leaves.err, leaves.member, error, tolerance)
        _refuse_roundoff_panels(leaves, split, poles_hz, half_power_bandwidth_hz, rtol)
        mid = 0.5 * (leaves.a[split] + leaves.b[split])
        a = np.concatenate([leaves.a[split], mid])
        b = np.concatenate([mid, leaves.b[split]])
        m = np.tile(leaves.member[split], 2)
        leaves = leaves.kept(~split)
    return _member_results(leaves, count, scale, error, evaluations, rounds, shape, nodes, wk)


def _checked_options(band_hz, rtol, max_evaluations, poles_hz, half_power_bandwidth_hz
                     ) -> tuple[float, float]:
    """The band, after refusing options outside what the quadrature can honour."""
    lo, hi = check_band(band_hz)
    if not (np.isfinite(rtol) and 1e-13 <= rtol < 1):
        raise SelectionError(f"rtol must be between 1e-13 and 1, got {rtol!r}: the solver's "
                             "own relative accuracy is about 1e-13")
    if int(max_evaluations) < 15:
        raise SelectionError(f"max_evaluations must be at least 15, got {max_evaluations!r}")
    if len(poles_hz) != len(half_power_bandwidth_hz) or len(poles_hz) == 0:
        raise SelectionError(f"give poles_hz and half_power_bandwidth_hz for each member, got "
                             f"{len(poles_hz)} and {len(half_power_bandwidth_hz)} lists")
    return lo, hi


def _panel_values(evaluate, a: np.ndarray, b: np.ndarray, m: np.ndarray, nodes: np.ndarray
                  ) -> tuple[np.ndarray, tuple[int, ...]]:
    """The integrand at the 15 Kronrod nodes of every panel: (npanels, 15, nch), and the
    shape of one value (the channels)."""
    centre, half = 0.5 * (a + b), 0.5 * (b - a)
    f = (centre[:, None] + half[:, None] * nodes[None, :]).ravel()
    values = np.asarray(evaluate(f, np.repeat(m, 15)), dtype=float)
    if values.shape[:1] != f.shape:
        raise SelectionError(f"evaluate returned shape {values.shape} for {f.size} "
                             "frequencies; the frequency must be axis 0")
    if not np.all(np.isfinite(values)):
        bad = f[~np.isfinite(values.reshape(f.size, -1)).all(axis=1)]
        raise QuadratureError(f"the integrand is not finite at {bad[:3].tolist()} Hz; "
                              "check the model's damping and the band")
    return values.reshape(a.size, 15, -1), values.shape[1:]


@dataclass(frozen=True)
class _Leaves:
    """The current panels: edges, member, Kronrod sums, Gauss sums, ∫|g|, node values."""

    a: np.ndarray
    b: np.ndarray
    member: np.ndarray
    kron: np.ndarray
    gauss: np.ndarray
    absolute: np.ndarray
    values: np.ndarray

    @property
    def err(self) -> np.ndarray:
        """|Kronrod − Gauss| per panel and channel: the local error estimate."""
        return np.abs(self.kron - self.gauss)

    def joined(self, other: "_Leaves") -> "_Leaves":
        return _Leaves(*(np.concatenate([x, y]) for x, y in zip(self._arrays(),
                                                                 other._arrays())))

    def kept(self, keep: np.ndarray) -> "_Leaves":
        return _Leaves(*(x[keep] for x in self._arrays()))

    def _arrays(self) -> tuple[np.ndarray, ...]:
        return (self.a, self.b, self.member, self.kron, self.gauss, self.absolute, self.values)


def _refuse_roundoff_panels(leaves: _Leaves, split: np.ndarray, poles_hz,
                            half_power_bandwidth_hz, rtol: float) -> None:
    """Stop, saying why, when panels to split are already at roundoff width."""
    narrow = split & (leaves.b - leaves.a <= 1e-11 * leaves.b)
    if not narrow.any():
        return
    near = leaves.a[narrow]
    undamped = np.concatenate([np.asarray(p, float).ravel()[np.asarray(w).ravel() == 0]
                               for p, w in zip(poles_hz, half_power_bandwidth_hz)])
    hit = undamped[np.any(np.abs(undamped[:, None] - near) <= 1e-9 * near, axis=1)]
    if hit.size:
        raise QuadratureError(
            f"the integral diverges at the undamped mode at {hit[0]:.6g} Hz (zero "
            "half-power bandwidth, seen by the response); give its joints damping")
    raise QuadratureError(
        f"panels near {near[:3].tolist()} Hz are down to roundoff width and "
        f"the error estimate is still above rtol={rtol:g}; the integrand is not smooth "
        "there (a breakpoint or pole missing from the lists?) or rtol is below its noise")


def _member_results(leaves: _Leaves, count: int, scale, error, evaluations, rounds, shape,
                    nodes, wk) -> list[QuadratureResult]:
    """One result per member: its value, estimate, scale, nodes and weights in order."""
    value = _member_sum(leaves.kron, leaves.member, count)
    order = np.lexsort((leaves.a, leaves.member))
    bounds = np.r_[0, np.cumsum(np.bincount(leaves.member, minlength=count))]
    results = []
    for i in range(count):  # one result object per member (not a numerical loop)
        rows = order[bounds[i]:bounds[i + 1]]
        half = 0.5 * (leaves.b - leaves.a)[rows]
        freq = (0.5 * (leaves.a + leaves.b)[rows, None] + half[:, None] * nodes[None, :]).ravel()
        results.append(QuadratureResult(
            value[i].reshape(shape), error[i].reshape(shape), scale[i].reshape(shape),
            int(evaluations[i]), rounds, freq, (half[:, None] * wk[None, :]).ravel(),
            leaves.values[rows].reshape((freq.size,) + shape),
            np.append(leaves.a[rows], leaves.b[rows][-1])))
    return results


def _member_sum(x: np.ndarray, members: np.ndarray, count: int) -> np.ndarray:
    """Per-member sums of panel rows: (npanels, nch) -> (count, nch)."""
    out = np.zeros((count, x.shape[1]))
    np.add.at(out, members, x)
    return out


def _group_scale(scale: np.ndarray, groups) -> np.ndarray:
    """Each channel's scale (count, nch) replaced by the largest scale in its group."""
    if groups is None:
        return scale
    groups = np.asarray(groups).ravel()
    if groups.shape != scale.shape[1:]:
        raise SelectionError(f"groups must label each of the {scale.shape[1]} channels, got "
                             f"{groups.size} labels")
    labels, inverse = np.unique(groups, return_inverse=True)
    largest = np.zeros((scale.shape[0], labels.size))
    np.maximum.at(largest.T, inverse, scale.T)  # per channel, into its group's column
    return largest[:, inverse]


def _panels_to_split(err: np.ndarray, members: np.ndarray, total: np.ndarray,
                     tolerance: np.ndarray) -> np.ndarray:
    """Panels to bisect: per failing (member, channel), its largest errors until the rest
    is below τ/2."""
    split = np.zeros(err.shape[0], bool)
    failing = total > tolerance
    for c in np.flatnonzero(failing.any(axis=0)):  # channels, not frequencies
        order = np.lexsort((-err[:, c], members))
        owner = members[order]
        ranked = err[order, c]
        running = np.cumsum(ranked)
        start = np.searchsorted(owner, np.arange(total.shape[0]))
        within = running - np.r_[0.0, running][start][owner]
        before = total[owner, c] - within + ranked  # error left before this panel
        chosen = (before > 0.5 * tolerance[owner, c]) & failing[owner, c]
        split[order[chosen]] = True
    return split


def _worst(err, absolute, members, member) -> str:
    if err is None:
        return "unknown"
    rows = members == member
    ratio = err[rows].sum(axis=0) / np.maximum(absolute[rows].sum(axis=0), 1e-300)
    return f"{ratio.max():.2g}"
