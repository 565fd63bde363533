"""Benchmark: MSTMM against Newton–Euler solvers, all measured in one run.

"time / mstmm time" > 1 means MSTMM is faster.

    python benchmarks/run.py            # full table (several minutes)
    python benchmarks/run.py --quick    # smaller cases, for a smoke run

Times are medians over repeats; every ratio divides two times from this run.
Peak memory is the tracemalloc peak of the timed call (numpy reports its
buffers to tracemalloc).  This script is not a test: CI never runs it.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
import scipy.linalg
import scipy.sparse.linalg as spla

sys.path.insert(0, str(Path(__file__).parent))
import mstmm  # noqa: E402
import mstmm.solvers  # noqa: E402
from models import branched, chain  # noqa: E402

ROWS: list[tuple] = []


def measure(func, repeats=3):
    """(median seconds, peak MiB of one call, result)."""
    return measure_together([func], repeats)[0]


def measure_together(funcs, repeats=3):
    """`measure` for several methods, their repeats interleaved (A B C A B C ...).

    This machine is shared: its speed drifts by tens of percent within a minute, so
    methods timed one after the other would compare different machines.
    """
    times = [[] for _ in funcs]
    results = [None] * len(funcs)
    for _ in range(repeats):
        for k, func in enumerate(funcs):
            t0 = time.perf_counter()
            results[k] = func()
            times[k].append(time.perf_counter() - t0)
    out = []
    for k, func in enumerate(funcs):
        tracemalloc.start()
        func()
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        out.append((statistics.median(times[k]), peak / 2**20, results[k]))
    return out


def row(case, method, seconds, memory, reference_seconds=None, error=None, note=""):
    ratio = "" if reference_seconds is None else f"{seconds / reference_seconds:.3g}"
    ROWS.append((case, method, f"{seconds:.4g}", ratio, f"{memory:.0f}",
                 "" if error is None else f"{error:.1e}", note))
    print(" | ".join(map(str, ROWS[-1])), flush=True)


# -- Newton–Euler as a user would write it -------------------------------------------

def dense_newton_euler(ne, omega, dof):
    """Batched dense solve of (K − Ω²M + iΩC) x = (K_b + iΩC_b) w for base y."""
    w = omega[:, None, None]
    dynamic = ne.stiffness - w**2 * ne.mass + 1j * w * ne.damping
    rhs = (ne.base_stiffness[:, 1] + 1j * omega[:, None] * ne.base_damping[:, 1])[..., None]
    return np.linalg.solve(dynamic, rhs)[:, dof, 0]


class ModalNewtonEuler:
    """State-space eigendecomposition once, then per-frequency modal sums."""

    def __init__(self, ne, dof):
        n = ne.mass.shape[0]
        minv = np.linalg.inv(ne.mass)
        a = np.block([[np.zeros((n, n)), np.eye(n)],
                      [-minv @ ne.stiffness, -minv @ ne.damping]])
        b_k = np.r_[np.zeros(n), minv @ ne.base_stiffness[:, 1]]
        b_c = np.r_[np.zeros(n), minv @ ne.base_damping[:, 1]]
        lam, vec = np.linalg.eig(a)
        left = np.linalg.inv(vec)
        self.lam = lam
        self.res_k = vec[dof] * (left @ b_k)
        self.res_c = vec[dof] * (left @ b_c)

    def __call__(self, omega):
        s = 1j * omega[:, None]
        return ((self.res_k + s * self.res_c) / (s - self.lam)).sum(axis=1)


def sparse_newton_euler(ne, omega, dof):
    """One sparse LU factorisation per frequency (scipy.sparse.linalg.splu)."""
    return ne.sparse_base_response(omega, column=1, dofs=[dof])[:, 0]


def plain_frf(model, freq, response):
    return model.frf(freq, "base.y", response, method="mstmm-plain")


# -- cases ---------------------------------------------------------------------------

def case_a(counts):
    model = mstmm.load(mstmm.example_path())
    ne = model.newton_euler
    dof = 6 * list(model.spec.bodies).index("platform") + 1
    model.frf([1.0, 2.0], "base.y", "platform.y")  # compiled kernels loaded
    for nf in counts:
        f = np.geomspace(1, 2000, nf)
        omega = 2 * np.pi * f
        repeats = 7 if nf <= 10**4 else 3
        (t_m, mem_m, h), (t_d, mem_d, h_d), (t_s, mem_s, h_s) = measure_together(
            [lambda: model.frf(f, "base.y", "platform.y"),
             lambda: dense_newton_euler(ne, omega, dof),
             lambda: ModalNewtonEuler(ne, dof)(omega)], repeats)
        err = lambda x: float(np.max(np.abs(x - h) / np.abs(h)))  # noqa: E731
        case = f"(a) LGSIMU FRF, {nf:.0e} freq"
        row(case, "mstmm", t_m, mem_m, t_m)
        row(case, "NE dense batched solve", t_d, mem_d, t_m, err(h_d))
        row(case, "NE modal superposition", t_s, mem_s, t_m, err(h_s),
            "no frequency-dependent joints")


def case_a_memory():
    model = mstmm.load(mstmm.example_path())
    f = np.geomspace(1, 2000, 10**6)
    t, mem, _ = measure(lambda: model.frf(f, "base.y", "platform.y"), 1)
    row("(d) LGSIMU FRF, 1e6 freq", "mstmm (chunked)", t, mem, note="peak memory, target < 2048 MiB")


def case_b(sizes, nf=1000):
    f = np.linspace(2000 / nf, 2000, nf)
    omega = 2 * np.pi * f
    for make in (chain, branched):
        for n in sizes:
            model = mstmm.Model.from_dict(make(n))
            response = f"b{n - 1}.y"
            dof = 6 * (n - 1) + 1
            case = f"(b) {make.__name__} N={n}, {nf} freq"
            model.frf(f[:2], "base.y", response)  # compiled kernels loaded, tree planned
            t_m, mem_m, h = measure(lambda: model.frf(f, "base.y", response), 3)
            sparse = mstmm.solvers.NewtonEulerModel(model.spec)
            t_s, mem_s, h_s = measure(lambda: sparse_newton_euler(sparse, omega, dof), 1)
            # Double-precision Newton–Euler cannot resolve the tip responses of long chains
            # at high frequency (they fall to 1e-100; a 40-digit solve shows MSTMM right
            # there): errors are relative to |H| floored at 1e-4 of the peak.
            scale = np.maximum(np.abs(h_s), 1e-4 * np.abs(h_s).max())
            err = lambda x: float(np.max(np.abs(x - h_s) / scale))  # noqa: E731
            row(case, "mstmm", t_m, mem_m, t_m, err(h), "error vs sparse NE")
            row(case, "NE sparse LU per frequency", t_s, mem_s, t_m)
            if n <= 100:
                ne = sparse
                t_d, mem_d, _ = measure(lambda: dense_newton_euler(ne, omega, dof), 3)
                row(case, "NE dense batched solve", t_d, mem_d, t_m)
            elif n <= 1000:
                ne = sparse
                k = 2
                t_d, mem_d, _ = measure(lambda: dense_newton_euler(ne, omega[:k], dof), 1)
                row(case, "NE dense (2 freq, x500)", t_d * nf / k, mem_d, t_m, None,
                    "extrapolated from 2 frequencies")
            else:
                row(case, "NE dense", float("nan"), float("nan"), note=f"{(6 * n) ** 2 * 16 / 2**30:.0f} GiB per matrix: does not fit")
            if make is chain and n <= 1000:
                try:
                    t_p, mem_p, h_p = measure(lambda: plain_frf(model, f, response), 1)
                    row(case, "mstmm-plain (paper)", t_p, mem_p, t_m, err(h_p),
                        "error vs sparse NE")
                except mstmm.SolverError as exc:
                    row(case, "mstmm-plain (paper)", float("nan"), float("nan"),
                        note=f"refused: {str(exc)[:60]}...")


def case_c(large):
    model = mstmm.load(mstmm.example_path())
    ne = model.newton_euler
    t_m, mem_m, found = measure(lambda: model.natural_frequencies(2000), 3)
    t_e, mem_e, vals = measure(lambda: scipy.linalg.eigh(ne.stiffness, ne.mass,
                                                          eigvals_only=True), 3)
    ref = np.sqrt(vals) / (2 * np.pi)
    ref = ref[ref < 2000]
    _modes_rows("(c) LGSIMU modes < 2 kHz", "scipy.linalg.eigh(K, M)", t_m, mem_m, found,
                t_e, mem_e, ref)
    for n in (100, large):
        model = mstmm.Model.from_dict(chain(n, damped=False, stiffness_scale=100))
        t_m, mem_m, found = measure(lambda: model.natural_frequencies(2000), 1)
        sparse = mstmm.solvers.NewtonEulerModel(model.spec)

        def shift_invert():
            k = len(found) + 10
            vals = spla.eigsh(sparse.sparse_stiffness, k=k, M=sparse.sparse_mass, sigma=0,
                              which="LM", return_eigenvectors=False)
            f = np.sort(np.sqrt(np.abs(vals)) / (2 * np.pi))
            return f[f < 2000]
        t_e, mem_e, by_eigsh = measure(shift_invert, 1)
        # cond(K, M) reaches 1e10 on this chain, where eigsh's lowest modes are off by up
        # to 1e-6: the values are judged against the square-root form (eps·√cond).
        t_r, mem_r, (hz, _) = measure(sparse.natural_frequencies, 1)
        reference = hz[hz < 2000]
        case = f"(c) chain N={n} modes < 2 kHz"
        same = len(found) == len(by_eigsh) == len(reference)
        def error(x):
            return float(np.max(np.abs(x - reference) / reference)) if same else float("nan")
        row(case, f"mstmm ({len(found)} modes)", t_m, mem_m, t_m, error(found),
            f"count {'equals' if same else 'differs from'} eigsh's ({len(by_eigsh)}); "
            "error vs square-root NE")
        row(case, "scipy eigsh shift-invert", t_e, mem_e, t_m, error(by_eigsh),
            "error vs square-root NE")
        row(case, "NE square-root SVD (reference)", t_r, mem_r, t_m)


def _modes_rows(case, reference_name, t_m, mem_m, found, t_e, mem_e, ref):
    same = len(found) == len(ref)
    error = float(np.max(np.abs(found - ref) / ref)) if same else float("nan")
    row(case, f"mstmm ({len(found)} modes)", t_m, mem_m, t_m, error,
        f"count {'equals' if same else 'differs from'} reference ({len(ref)})")
    row(case, reference_name, t_e, mem_e, t_m)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="small cases only")
    args = parser.parse_args()
    print("case | method | median s | time / mstmm time | peak MiB | max rel. error | note")
    print("---|---|---|---|---|---|---")
    if args.quick:
        case_a([10**3, 10**4])
        case_b([10, 100])
        case_c(300)
    else:
        case_a([10**3, 10**4, 10**5])
        case_a_memory()
        case_b([10, 100, 1000, 5000])
        case_c(1000)
    return 0


if __name__ == "__main__":
    sys.exit(main())
