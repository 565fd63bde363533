"""Benchmark: the whole job on long chains and wide trees, past 100k DOF, in one run.

    python benchmarks/scaling.py                  # 5000, 10,000 and 20,000 bodies
    python benchmarks/scaling.py --sizes 2500 5000

For each model (a 6-DOF chain and a branched tree, ``benchmarks/models.py``)
one job is timed as a user runs it: build the model from a dict
(``Model.from_dict``: parsing, trees, elements, plans), the FRF of the last
body at 200 frequencies, and a mode count at 2 frequencies.  Each job runs in
its own process, so its peak RSS is its own; sizes are run interleaved, 3 times
by default, and the table gives medians; the compiled kernels are loaded
first (not counted).  At the smallest chain and tree size the FRF is checked
against sparse Newton–Euler (one sparse LU per frequency), with the relative
error floored at 1e-4 of the peak as in ``benchmarks/run.py`` (double-precision
Newton–Euler cannot resolve a long chain's tip at high frequency).

Targets (issue 13): t(20,000) / t(5000) <= 4.8 and peak RSS < 2 GiB at
20,000 bodies (120k DOF); issue 20: the same in single runs.  Each job also
reports its CPU time (one BLAS thread), which other work on a shared machine
does not inflate.  This script is not a test: CI never runs it.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from models import branched, chain  # noqa: E402

NF = 200
FREQUENCIES = np.linspace(2000 / NF, 2000, NF)
COUNT_AT = [1000.0, 2000.0]
MAKERS = {"chain": chain, "branched": branched}


def warm_up() -> None:
    import mstmm
    model = mstmm.Model.from_dict(chain(3))
    model.frf(FREQUENCIES[:2], "base.y", "b2.y")
    model.mode_count(COUNT_AT)


def job(kind: str, n: int, check: bool) -> dict:
    """One job in this process; returns its times, peak RSS and warnings."""
    import mstmm
    warm_up()
    data = MAKERS[kind](n)
    caught = []
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        c0, t0 = time.process_time(), time.perf_counter()
        model = mstmm.Model.from_dict(data)
        t1 = time.perf_counter()
        h = model.frf(FREQUENCIES, "base.y", f"b{n - 1}.y")
        t2 = time.perf_counter()
        counts = model.mode_count(COUNT_AT)
        t3, c3 = time.perf_counter(), time.process_time()
        caught = [str(w.message)[:90] for w in record]
    out = {"kind": kind, "n": n, "build": t1 - t0, "frf": t2 - t1, "count": t3 - t2,
           "total": t3 - t0, "cpu": c3 - c0, "counts": [int(c) for c in counts],
           "rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
           "warnings": caught}
    if check:
        ne = mstmm.solvers.NewtonEulerModel(model.spec)
        t4 = time.perf_counter()
        h_s = ne.sparse_base_response(2 * np.pi * FREQUENCIES, column=1, dofs=[6 * (n - 1) + 1])
        out["ne_seconds"] = time.perf_counter() - t4
        h_s = h_s[:, 0]
        h = np.asarray(h).reshape(NF, -1)[:, 0]
        scale = np.maximum(np.abs(h_s), 1e-4 * np.abs(h_s).max())
        out["error_vs_sparse_ne"] = float(np.max(np.abs(h - h_s) / scale))
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sizes", type=int, nargs="+", default=[5000, 10000, 20000])
    parser.add_argument("--kinds", nargs="+", default=list(MAKERS))
    parser.add_argument("--repeats", type=int, default=3,
                        help="interleaved runs per size; the table gives medians")
    parser.add_argument("--one", nargs=2, metavar=("KIND", "N"), help=argparse.SUPPRESS)
    parser.add_argument("--check", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        print(json.dumps(job(args.one[0], int(args.one[1]), args.check)))
        return 0
    print(f"whole job: Model.from_dict, FRF of the last body at {NF} frequencies, "
          f"mode count at {len(COUNT_AT)}; one process per job\n")
    print(f"medians of {args.repeats} interleaved runs (the totals in brackets)\n")
    print("model | bodies | DOF | build s | FRF s | count s | total s | t/t(smallest) | "
          "CPU s | CPU/CPU(smallest) | peak RSS MiB | error vs sparse NE | notes")
    print("---|---|---|---|---|---|---|---|---|---|---|---|---")
    for kind in args.kinds:
        # Interleaved repeats, medians: single runs of one size drift by 30-40 % on a
        # shared 2-core VM (measured: 5.05 s and 6.97 s for the same 5000-body job).
        runs = {n: [] for n in args.sizes}
        for _ in range(args.repeats):
            for n in args.sizes:
                command = [sys.executable, __file__, "--one", kind, str(n)]
                if n == min(args.sizes) and not runs[n]:
                    command.append("--check")
                # One BLAS thread: the job's CPU time then counts its own work only.
                env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
                done = subprocess.run(command, capture_output=True, text=True, check=False,
                                      env=env)
                if done.returncode:
                    print(f"{kind} | {n} | {6 * n} | failed: {done.stderr.strip()[-200:]}")
                    continue
                runs[n].append(json.loads(done.stdout.strip().splitlines()[-1]))
        first = first_cpu = None
        for n in args.sizes:
            if not runs[n]:
                continue
            med = {key: statistics.median(r[key] for r in runs[n])
                   for key in ("build", "frf", "count", "total", "cpu", "rss_mib")}
            r = runs[n][0]
            first = first or med["total"]
            first_cpu = first_cpu or med["cpu"]
            error = f"{r['error_vs_sparse_ne']:.1e}" if "error_vs_sparse_ne" in r else ""
            notes = "; ".join(r["warnings"])[:120] or "-"
            spread = ", ".join(f"{x['total']:.1f}" for x in runs[n])
            print(f"{kind} | {n} | {6 * n} | {med['build']:.2f} | {med['frf']:.2f} | "
                  f"{med['count']:.2f} | {med['total']:.2f} ({spread}) | "
                  f"{med['total'] / first:.2f} | {med['cpu']:.2f} | "
                  f"{med['cpu'] / first_cpu:.2f} | {med['rss_mib']:.0f} | {error} | "
                  f"counts {r['counts']}; {notes}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
