"""Benchmark: natural frequencies below 2 kHz, mstmm's search against eigensolvers, one run.

    python benchmarks/modes.py            # LGSIMU, stiff chains of 100 and 1000 bodies
    python benchmarks/modes.py --quick    # chains of 100 and 300
    python benchmarks/modes.py --cpu      # CPU time, one BLAS thread (a loaded machine)
    python benchmarks/modes.py --repeats 15 --no-bisection   # more repeats, skip the slow one

"time / search" > 1 means the search is faster.  Every ratio divides two times of this
run; methods are timed interleaved (A B C A B C) because this machine is shared.

Methods:
* ``search``: `find_natural_frequencies` (count isolation, then Hermite–Newton steps on
  log|det D| and its slope from the compiled sweep).
* ``old bisection``: what `Model.natural_frequencies` did before: bisection on
  `RiccatiSolver.mode_count` with Illinois on `RiccatiSolver.determinant` for
  narrow single-root brackets.
* ``eigsh``: scipy's ARPACK in shift-invert mode about 0, given k = count + 10 (its best
  case: one call that covers the band), and as a user without the count would call it:
  k = 32, doubled until the band is covered.
* ``eig_banded``: LAPACK dsbevx on R⁻ᵀ K R⁻¹ (M = RᵀR body by body) in band storage,
  eigenvalues in [0, Ω_max²]; the band is formed inside the timed call.  The
  specialist's bound for a chain (bandwidth 11).

Accuracy: against the square-root form of the Newton–Euler model (singular values of
F = diag(√k) B R⁻¹, computed here without vectors: abs. error ≈ eps·σ_max, so
eps·ω_top/ω relative) and against eig_banded (abs. error ≈ eps·λ_top, so
eps·λ_top/(2λ) relative in ω).  "error / allowance" is
max |ω − ω_ref| / (1e-9 ω_ref + 10·(reference's own error)): at most 1 meets the
target of 1e-9 relative allowing for the reference's error.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

if "--cpu" in sys.argv:  # before numpy loads OpenBLAS: one thread, so CPU time is fair
    for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[_name] = "1"

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg as spla

sys.path.insert(0, str(Path(__file__).parent))
import mstmm  # noqa: E402
from mstmm.analyses.modal.search import find_natural_frequencies  # noqa: E402
from mstmm.analyses.modal.modes import bisect_design_natural_frequencies  # noqa: E402
from models import chain  # noqa: E402

EPS = np.finfo(float).eps
OMEGA_MAX = 2 * np.pi * 2000
#: Wall time, or with --cpu this process's CPU time (other jobs on a shared machine do
#: not count; with one BLAS thread every method is timed alike).
CLOCK = time.process_time if "--cpu" in sys.argv else time.perf_counter


def timed(funcs, repeats):
    """Median seconds and last result of each function, repeats interleaved."""
    times = [[] for _ in funcs]
    results = [None] * len(funcs)
    for _ in range(repeats):
        for k, func in enumerate(funcs):
            t0 = CLOCK()
            results[k] = func()
            times[k].append(CLOCK() - t0)
    return [(statistics.median(t), r) for t, r in zip(times, results)]


def old_bisection(solver):
    roots, _ = bisect_design_natural_frequencies(
        lambda w, owner: solver.mode_count(w), np.array([OMEGA_MAX]),
        determinant=lambda w, owner: solver.determinant(w))
    return roots


def eigsh(ne, k):
    """Shift-invert about 0 with k given, then with k doubled until the band is covered."""
    while True:
        k = min(k, ne.mass.shape[0] - 1)
        values = spla.eigsh(ne.sparse_stiffness, k=k, M=ne.sparse_mass, sigma=0, which="LM",
                            return_eigenvectors=False)
        omega = np.sort(np.sqrt(np.abs(values)))
        if omega[-1] >= OMEGA_MAX or k == ne.mass.shape[0] - 1:
            return omega[omega < OMEGA_MAX]
        k *= 2


def _inverse_mass_factor(spec):
    blocks = [scipy.linalg.solve_triangular(scipy.linalg.cholesky(b.mass_matrix), np.eye(6))
              for b in spec.bodies.values()]
    return scipy.sparse.block_diag(blocks, format="csr")


def banded(spec, ne):
    """Eigenvalues of R⁻ᵀ K R⁻¹ below Ω_max² by LAPACK's banded solver."""
    inverse = _inverse_mass_factor(spec)
    a = (inverse.T @ ne.sparse_stiffness @ inverse).tocsr()
    coo = a.tocoo()
    width = int(np.max(np.abs(coo.row - coo.col)))
    band = np.array([np.r_[a.diagonal(-i), np.zeros(i)] for i in range(width + 1)])
    values = scipy.linalg.eig_banded(band, lower=True, eigvals_only=True, select="v",
                                     select_range=(-1.0, OMEGA_MAX**2))
    return np.sqrt(np.sort(values)), band


def square_root_reference(spec, ne):
    """σ of F = diag(√k) B R⁻¹ (the Newton–Euler square-root form), no vectors."""
    factor = (scipy.sparse.diags(np.sqrt(ne.mount_stiffness)) @ ne.incidence
              @ _inverse_mass_factor(spec)).toarray()
    sigma = np.sort(scipy.linalg.svdvals(factor))
    return sigma


def accuracy(found, reference, own_error):
    if len(found) != len(reference):
        return float("nan"), float("nan")
    error = np.abs(found - reference)
    return (float(np.max(error / reference)),
            float(np.max(error / (1e-9 * reference + 10 * own_error))))


def print_row(case, method, seconds, search_seconds, count, errors=None, note=""):
    ratio = f"{seconds / search_seconds:.3g}" if search_seconds else ""
    text = ["" if e is None or np.isnan(e) else f"{e:.1e}" for e in (errors or (None,) * 4)]
    print(f"{case} | {method} | {seconds:.4g} | {ratio} | {count} | " + " | ".join(text)
          + f" | {note}", flush=True)


def lgsimu():
    model = mstmm.load(mstmm.example_path())
    solver, ne = model.riccati, model.newton_euler
    (t_s, found), (t_o, old), (t_e, vals) = timed(
        [lambda: find_natural_frequencies(solver, OMEGA_MAX), lambda: old_bisection(solver),
         lambda: scipy.linalg.eigh(ne.stiffness, ne.mass, eigvals_only=True)], 5)
    ref = np.sqrt(vals)
    ref = ref[ref < OMEGA_MAX]
    own = EPS * ref.max() ** 2 / ref  # eigh: eps·λ_max abs. in λ, bounded loosely
    case = "LGSIMU"
    print_row(case, "search", t_s, t_s, len(found), (*accuracy(found, ref, own), None, None))
    print_row(case, "old bisection", t_o, t_s, len(old), (*accuracy(old, ref, own), None, None))
    print_row(case, "scipy eigh(K, M) dense", t_e, t_s, len(ref), note="reference")


def chain_case(n, repeats, bisection=True):
    model = mstmm.Model.from_dict(chain(n, damped=False, stiffness_scale=100))
    spec, solver = model.spec, model.riccati
    ne = mstmm.solvers.NewtonEulerModel(spec)
    count = int(solver.mode_count(np.array([OMEGA_MAX]))[0])
    (t_s, found), (t_e, by_eigsh), (t_b, (by_band, band)) = timed(
        [lambda: find_natural_frequencies(solver, OMEGA_MAX), lambda: eigsh(ne, count + 10),
         lambda: banded(spec, ne)], repeats)
    t_g, grown = timed([lambda: eigsh(ne, 32)], 1 if n > 300 else repeats)[0]
    t_o, old = timed([lambda: old_bisection(solver)], 1)[0] if bisection else (0.0, None)
    t0 = CLOCK()
    sigma = square_root_reference(spec, ne)
    t_r = CLOCK() - t0
    ref = sigma[sigma < OMEGA_MAX]
    # Reference errors: square-root form eps·σ_max absolute; banded eps·λ_top absolute in λ.
    top = scipy.linalg.eigvals_banded(band, lower=True, select="i",
                                      select_range=(band.shape[1] - 1, band.shape[1] - 1))[0]
    own_sqrt = EPS * sigma.max() * np.ones_like(ref)
    own_band = EPS * top / (2 * ref)
    case = f"chain N={n}"

    def errors(x):
        return (*accuracy(x, ref, own_sqrt), *accuracy(x, by_band, own_band))
    print_row(case, "search", t_s, t_s, len(found), errors(found))
    if old is not None:
        print_row(case, "old bisection", t_o, t_s, len(old), errors(old), "timed once")
    print_row(case, "scipy eigsh shift-invert", t_e, t_s, len(by_eigsh), errors(by_eigsh),
              "k = count + 10 given: its best case")
    print_row(case, "scipy eigsh shift-invert", t_g, t_s, len(grown), errors(grown),
              "k = 32, doubled until the band is covered")
    print_row(case, "LAPACK eig_banded", t_b, t_s, len(by_band), errors(by_band),
              "specialist bound")
    print_row(case, "NE square-root svdvals", t_r, t_s, len(ref), note="reference, timed once")
    print(f"{case} | cond(K, M) = {top / ref[0] ** 2:.1e}, eps·√cond = "
          f"{EPS * np.sqrt(top) / ref[0]:.1e}, eps·cond = {EPS * top / ref[0] ** 2:.1e} | "
          f"counts equal: {len(found) == len(by_eigsh) == len(by_band) == len(ref)}"
          + ("" if old is None else f", bisection's too: {len(old) == len(found)}"),
          flush=True)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="chains of 100 and 300 only")
    parser.add_argument("--cpu", action="store_true",
                        help="time CPU seconds of this process, one BLAS thread")
    parser.add_argument("--repeats", type=int, default=5,
                        help="interleaved repeats at 100 bodies (medians)")
    parser.add_argument("--no-bisection", action="store_true",
                        help="skip the old bisection (69 s at 1000 bodies)")
    args = parser.parse_args()
    warm = mstmm.Model.from_dict(chain(3, damped=False))
    find_natural_frequencies(warm.riccati, OMEGA_MAX)  # compiled kernels loaded
    old_bisection(warm.riccati)
    print("case | method | median s | time / search | modes | max rel. err vs sqrt NE | "
          "err / allowance | max rel. err vs banded | err / allowance | note")
    print("---|---|---|---|---|---|---|---|---|---")
    print(f"clock: {'CPU time, one BLAS thread' if args.cpu else 'wall time'}")
    lgsimu()
    chain_case(100, args.repeats, not args.no_bisection)
    chain_case(300 if args.quick else 1000, 1 if not args.quick else 3, not args.no_bisection)
    return 0


if __name__ == "__main__":
    sys.exit(main())
