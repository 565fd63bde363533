"""Natural frequencies and mode shapes, base fixed, undamped.

* ``mstmm``: the Riccati sweep's pivots count the modes below any trial
  frequency (Sturm sequence / Wittrick–Williams), and a bisection on that
  count, vectorised over all brackets at once, isolates every root with its
  multiplicity.  None can be missed: the count is exact.
* ``mstmm-plain``: the paper's route, the minima of the smallest singular
  value of the overall transfer matrix U_sub on a scan, then refined.  It
  cannot see multiplicity and can miss roots closer than the scan step;
  it is kept for comparison only.
* ``newton-euler``: ``scipy.linalg.eigh(K, M)``.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from ...results.modes import ModeShapes
from ...solvers import PlainSolver, RiccatiSolver
from .search import search_natural_frequencies

__all__ = ["ModeShapes", "bisect_design_natural_frequencies", "bisect_natural_frequencies",
           "mode_shapes_by_inverse_iteration", "normalise_sign", "scan_natural_frequencies"]


def bisect_natural_frequencies(count: Callable[[np.ndarray], np.ndarray], omega_max: float,
                               rtol: float = 1e-13,
                               determinant: Callable | None = None) -> np.ndarray:
    """Every root below ``omega_max`` of a monotone mode count, with multiplicity.

    Delegates to :func:`.mode_search.search_natural_frequencies`: the count
    isolates the roots, and with ``determinant`` each is converged by Brent's
    method on det D(Ω²); without it, by subdivision on the count alone.

    Parameters
    ----------
    count : callable
        ``count(omega)`` -> number of natural frequencies below each omega
        (vectorised); ``count(0) == 0``.
    omega_max : float
        Upper limit, rad/s.
    rtol : float
        Each root is located to within ``rtol`` times itself.
    determinant : callable, optional
        ``determinant(omega) -> (sign, log|det|)`` of the dynamic stiffness.

    Returns
    -------
    ndarray
        Sorted roots, rad/s; a root of multiplicity k appears k times.

    Examples
    --------
    >>> roots = np.array([1.0, 2.0, 2.0, 5.0])
    >>> counter = lambda w: np.sum(roots[None, :] < np.asarray(w)[:, None], axis=1)
    >>> bisect_natural_frequencies(counter, 4.0).round(12).tolist()
    [1.0, 2.0, 2.0]
    """
    def evaluate(omega):
        if determinant is None:
            return count(omega), None, None
        return (count(omega), *determinant(omega))
    return search_natural_frequencies(evaluate, omega_max, rtol)


def bisect_design_natural_frequencies(count: Callable, omega_max: np.ndarray,
                                      rtol: float = 1e-13, determinant: Callable | None = None,
                                      first: int | None = None
                                      ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`bisect_natural_frequencies` for several designs at once.

    Every bracket of every design is refined in the same vectorised call, so
    the Python overhead is paid once per iteration, not once per design.

    Parameters
    ----------
    count, determinant : callable
        ``count(omega, owner)`` and ``determinant(omega, owner)``, where
        ``owner[k]`` is the design of trial frequency ``omega[k]``.
    omega_max : ndarray, shape (ndesign,)
        Upper limit of each design, rad/s.
    first : int, optional
        Keep only the lowest ``first`` roots of each design.

    Returns
    -------
    roots, owners : ndarray
        Roots with multiplicity, sorted by (owner, root).

    Examples
    --------
    >>> roots = np.array([[1.0, 2.0, 3.0], [0.5, 0.6, 9.0]])
    >>> counter = lambda w, o: np.sum(roots[o] < w[:, None], axis=1)
    >>> r, o = bisect_design_natural_frequencies(counter, np.array([5.0, 5.0]), first=2)
    >>> r.round(12).tolist(), o.tolist()
    ([1.0, 2.0, 0.5, 0.6], [0, 0, 1, 1])
    """
    hi = np.asarray(omega_max, dtype=float)
    owner = np.arange(len(hi))
    n_hi = count(hi, owner).astype(int)
    lo, n_lo = np.zeros(len(hi)), np.zeros(len(hi), dtype=int)
    cap = np.iinfo(np.int64).max if first is None else int(first)
    found: list[tuple[np.ndarray, np.ndarray]] = []

    def emit(where, values):
        k = np.maximum(np.minimum(n_hi[where], cap) - n_lo[where], 0)
        found.append((np.repeat(values, k), np.repeat(owner[where], k)))

    keep = n_hi > n_lo
    while True:
        lo, hi, n_lo, n_hi, owner = lo[keep], hi[keep], n_lo[keep], n_hi[keep], owner[keep]
        if not lo.size:
            break
        narrow = (hi - lo) <= rtol * hi
        emit(narrow, 0.5 * (lo[narrow] + hi[narrow]))
        # The other factors of det D vary little across a narrow bracket, which
        # is what false position needs; wide brackets keep bisecting.
        single = ((n_hi - n_lo) == 1) & ((hi - lo) <= 1e-3 * hi) & ~narrow
        if determinant is not None and single.any():
            emit(single, _illinois(determinant, lo[single], hi[single], owner[single], rtol))
        active = ~narrow & ~single if determinant is not None else ~narrow
        lo, hi, n_lo, n_hi, owner = lo[active], hi[active], n_lo[active], n_hi[active], \
            owner[active]
        mid = 0.5 * (lo + hi)
        n_mid = np.clip(count(mid, owner), n_lo, n_hi)
        lo, hi = np.r_[lo, mid], np.r_[mid, hi]
        n_lo, n_hi = np.r_[n_lo, n_mid], np.r_[n_mid, n_hi]
        owner = np.r_[owner, owner]
        keep = (n_hi > n_lo) & (n_lo < cap)
    roots = np.concatenate([r for r, _ in found]) if found else np.zeros(0)
    owners = np.concatenate([o for _, o in found]) if found else np.zeros(0, dtype=int)
    order = np.lexsort((roots, owners))
    return roots[order], owners[order]


def _illinois(determinant, lo, hi, owner, rtol, max_iterations=100):
    """Vectorised Illinois (modified regula falsi) on det D in λ = Ω², one root per bracket.

    With f = s·e^l the false-position weight f_a/(f_a − f_b) is
    1/(1 + e^{l_b − l_a}) for a sign change, so huge determinants never overflow.
    Brackets where a trial point hits a clamped-subtree pole (log|det| not
    finite) take a bisection step instead.
    """
    a, b = lo**2, hi**2
    sa, la = determinant(lo, owner)
    sb, lb = determinant(hi, owner)
    side = np.zeros(len(a), dtype=int)
    root = 0.5 * (lo + hi)
    active = np.ones(len(a), dtype=bool)
    for _ in range(max_iterations):
        if not active.any():
            break
        i = np.flatnonzero(active)
        weight = 1 / (1 + np.exp(np.clip(lb[i] - la[i], -700, 700)))
        usable = np.isfinite(weight) & np.isfinite(la[i]) & np.isfinite(lb[i]) & (
            sa[i] * sb[i] < 0)
        c = np.where(usable, a[i] + weight * (b[i] - a[i]), 0.5 * (a[i] + b[i]))
        sc, lc = determinant(np.sqrt(c), owner[i])
        root[i] = np.sqrt(c)
        left = sc * sa[i] > 0  # the root lies in (c, b)
        # Illinois: halve the retained end's weight when the same end is kept twice.
        keep_b = left & (side[i] == 1)
        keep_a = ~left & (side[i] == -1)
        lb[i[keep_b]] -= np.log(2)
        la[i[keep_a]] -= np.log(2)
        a[i[left]], sa[i[left]], la[i[left]] = c[left], sc[left], lc[left]
        b[i[~left]], sb[i[~left]], lb[i[~left]] = c[~left], sc[~left], lc[~left]
        side[i] = np.where(left, 1, -1)
        # Illinois shrinks the bracket from both ends; stop when it is narrow.
        done = ((b[i] - a[i]) <= 2 * rtol * b[i]) | (sc == 0)
        root[i[~(sc == 0)]] = np.sqrt(0.5 * (a[i] + b[i]))[~(sc == 0)]
        active[i[done]] = False
    return root


def mode_shapes_by_inverse_iteration(solver: RiccatiSolver, omega: np.ndarray,
                                     mass: np.ndarray, cluster_rtol: float = 1e-5,
                                     iterations: int = 3) -> np.ndarray:
    """Mode shapes from MSTMM solves at shifts next to each natural frequency.

    Roots closer than ``cluster_rtol`` form a cluster whose invariant
    subspace is found by block inverse iteration with the Riccati load
    solver, then resolved by Rayleigh–Ritz (M-symmetric operator
    D(σ)⁻¹ M), which separates near-double modes and gives an M-orthonormal
    basis for exactly repeated ones.

    Parameters
    ----------
    solver : RiccatiSolver
    omega : ndarray
        Natural frequencies with multiplicity, rad/s, sorted.
    mass : ndarray, shape (nbodies, 6, 6)
        Body mass matrices at the centroids.

    Returns
    -------
    ndarray, shape (nmodes, nbodies, 6)

    With beams the shapes come from `.beam_modes.beam_mode_shapes` (normalised with the
    beams' exact mass as well; ``mass`` is not used).
    """
    if getattr(solver, "beams", ()):
        from .beam_modes import beam_mode_shapes
        return beam_mode_shapes(solver, omega, cluster_rtol, iterations)
    nbodies = mass.shape[0]
    shapes = np.zeros((len(omega), nbodies, 6))
    rng = np.random.default_rng(20130854583)  # fixed: the result must not vary run to run
    clusters, start = [], 0
    while start < len(omega):
        stop = start + 1
        while stop < len(omega) and omega[stop] - omega[stop - 1] <= cluster_rtol * omega[stop]:
            stop += 1
        clusters.append((start, stop))
        start = stop
    # Isolated roots: every one iterated at once, one sweep per iteration over all their
    # shifts (a frequency axis of shifts), not one sweep per mode.
    single = np.array([a for a, b in clusters if b - a == 1], dtype=int)
    if single.size:
        sigma = omega[single] * (1 + 1e-8)
        vectors = rng.standard_normal((single.size, nbodies, 6))
        for _ in range(iterations + 1):
            vectors = _m_normalised(vectors, mass)
            loads = np.einsum("bij,nbj->nbi", mass, vectors)[..., None]
            vectors = solver.load_response(sigma, loads, damped=False,
                                           reroot=False)[..., 0].real
        vectors = _m_normalised(vectors, mass)
        flat = vectors.reshape(single.size, -1)
        signs = np.sign(flat[np.arange(single.size), np.argmax(np.abs(flat), axis=1)])
        shapes[single] = vectors * signs[:, None, None]
    for start, stop in clusters:
        k = stop - start
        if k == 1:
            continue
        sigma = omega[start:stop].mean() * (1 + 1e-8)
        basis = rng.standard_normal((nbodies, 6, k))
        for _ in range(iterations):
            basis = _m_orthonormal(basis, mass)
            basis = _apply_inverse(solver, sigma, mass, basis)
        basis = _m_orthonormal(basis, mass)
        image = _apply_inverse(solver, sigma, mass, basis)
        projected = np.einsum("bik,bij,bjl->kl", basis, mass, image)
        _, ritz = np.linalg.eigh(0.5 * (projected + projected.T))
        # eigh sorts 1/(ω² − σ²) ascending: the lowest ω (most negative) comes first.
        vectors = np.einsum("bik,kl->lbi", basis, ritz)
        for j, vector in enumerate(vectors):
            flat = vector.ravel()
            shapes[start + j] = vector * np.sign(flat[np.argmax(np.abs(flat))])
    return shapes


def _apply_inverse(solver, sigma, mass, basis):
    loads = np.einsum("bij,bjk->bik", mass, basis)[None]
    return solver.load_response(np.array([sigma]), loads, damped=False, reroot=False)[0].real


def _m_normalised(vectors: np.ndarray, mass: np.ndarray) -> np.ndarray:
    """(n, nbodies, 6) vectors scaled to φᵀMφ = 1 each (M block-diagonal by body)."""
    norms = np.sqrt(np.einsum("nbi,bij,nbj->n", vectors, mass, vectors))
    return vectors / norms[:, None, None]


def _m_orthonormal(basis, mass):
    gram = np.einsum("bik,bij,bjl->kl", basis, mass, basis)
    factor = np.linalg.cholesky(0.5 * (gram + gram.T))
    flat = basis.reshape(-1, basis.shape[-1])
    return np.linalg.solve(factor, flat.T).T.reshape(basis.shape)


def normalise_sign(shapes: np.ndarray) -> np.ndarray:
    """(nmodes, ...) shapes with the largest entry of each positive (the sign rule)."""
    flat = shapes.reshape(len(shapes), -1)
    signs = np.sign(flat[np.arange(len(flat)), np.argmax(np.abs(flat), axis=1)])
    return shapes * signs.reshape((-1,) + (1,) * (shapes.ndim - 1))


def scan_natural_frequencies(solver: PlainSolver, omega_max: float, npoints: int = 4000,
                             omega_min: float | None = None) -> np.ndarray:
    """Roots of the overall transfer equation by a scan of its smallest singular value.

    The paper's route.  Each local minimum of σ_min(U_sub)/σ_max(U_sub) on
    a log-spaced scan is refined by a bounded scalar minimisation and kept
    if it is a near-zero.  Repeated roots appear once and roots closer than
    the scan step can be missed: use the ``mstmm`` method when it matters.
    """
    lowest = omega_min if omega_min is not None else omega_max * 1e-4
    grid = np.geomspace(lowest, omega_max, npoints)
    roots = []
    for index in range(len(solver.forest)):
        def conditioning(w, index=index):
            s = np.linalg.svd(solver.overall_matrix(np.atleast_1d(w))[index], compute_uv=False)
            return s[..., -1] / s[..., 0]
        values = conditioning(grid)
        minima = np.flatnonzero((values[1:-1] < values[:-2]) & (values[1:-1] < values[2:])) + 1
        import scipy.optimize  # 0.6 s to import: only for the plain method's search
        for i in minima:
            result = scipy.optimize.minimize_scalar(
                lambda w: conditioning(w)[0], bounds=(grid[i - 1], grid[i + 1]),
                method="bounded", options={"xatol": 1e-13 * grid[i]})
            if result.fun < 1e-8:
                roots.append(result.x)
    return np.sort(np.array(roots))
