"""Benchmark: transient response on the tree against pyyeti, chain scaling, memory.

    python benchmarks/transient.py           # full table (a few minutes)
    python benchmarks/transient.py --quick   # smaller cases

All times come from this one run (medians of interleaved repeats, see
`run.measure_together`).  Accuracy is measured against the exact
matrix-exponential state space of the Newton–Euler model (tests/
transient_reference.py) on an 8x finer grid, where the half-sine's linear
interpolation error is (πh/8T)²/8 ≈ 2e-8 relative.  Not a test.
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests"))
import mstmm  # noqa: E402
from mstmm.analyses.time.transient import transient_response  # noqa: E402
from mstmm.time_axis import Time  # noqa: E402
from models import chain  # noqa: E402
from run import measure_together  # noqa: E402

G = 9.80665
ROWS: list[tuple] = []


def row(*cells):
    ROWS.append(tuple(str(c) for c in cells))
    print(" | ".join(ROWS[-1]), flush=True)


def half_sine(t, peak=30 * G, duration=0.011):
    return np.where(t <= duration, peak * np.sin(np.pi * t / duration), 0.0)


def lgsimu(nsteps: int) -> None:
    from pyyeti import ode
    from transient_reference import ExactStateSpace
    spec = mstmm.load(mstmm.example_path()).spec
    ne = mstmm.solvers.NewtonEulerModel(spec)
    h = 1e-5
    time_axis = Time(h, nsteps + 1)
    t = time_axis.seconds
    a = half_sine(t)
    b = list(spec.bodies).index("platform")
    force = -(ne.mass @ ne.rigid_motion[:, 1])[:, None] * a[None, :]

    def pyyeti_run():
        solver = ode.SolveUnc(ne.mass, ne.damping, ne.stiffness, h, order=1, rb=[])
        return (solver.tsolve(force).a[6 * b + 1] + a) / G

    def pulse(t):
        return half_sine(t)
    pulse.breakpoints = (0.0, 0.011)

    def mstmm_run(levels, mounts=True, record=False):
        def go():
            r = transient_response(spec, time_axis, {"base.y": a if record else pulse},
                                   ["platform.y"], end_s=time_axis.duration, levels=levels,
                                   mounts=mounts)
            return r.history[:, 0], r.peak[0]
        return go

    cases = [("pyyeti SolveUnc (1st-order hold on the samples)", pyyeti_run),
             ("mstmm Newmark, 1 level", mstmm_run(1)),
             ("mstmm Newmark + Richardson, 2 levels", mstmm_run(2)),
             ("mstmm 2 levels, no mount peaks", mstmm_run(2, mounts=False)),
             ("mstmm default (tolerance 1e-4: 2 levels suffice)", mstmm_run(None)),
             ("mstmm 2 levels, input as samples (4 steps/sample)", mstmm_run(2, record=True))]
    pyyeti_run(), mstmm_run(1)()  # compile / warm up
    results = measure_together([f for _, f in cases], repeats=3)
    # Exact reference for the continuous half-sine: 16x finer grid (input linear between
    # the fine samples: relative error (π h / 16 T)² / 8 ≈ 4e-9); first 2e4 samples compared.
    sub = 16
    nref = min(nsteps, 20_000)
    fine_t = np.arange(nref * sub + 1) * (h / sub)
    x, v, acc, *_ = ExactStateSpace(spec, [1]).run(h / sub, half_sine(fine_t)[:, None])
    exact = (acc[::sub, 6 * b + 1] + half_sine(fine_t[::sub])) / G
    k = int(np.argmax(np.abs(exact)))
    from mstmm.analyses.time.sample_peaks import refine_peak
    fine = (acc[:, 6 * b + 1] + half_sine(fine_t)) / G
    kf = int(np.argmax(np.abs(fine)))
    exact_peak = refine_peak(fine[kf - 3:kf + 4], 3, np.array([]))[0]
    base = results[0][0]
    for (name, _), (seconds, memory, result) in zip(cases, results):
        history = result if name.startswith("pyyeti") else result[0]
        peak = np.abs(history).max() if name.startswith("pyyeti") else result[1]
        err = np.abs(history[:nref + 1] - exact).max() / abs(exact[k])
        row(f"LGSIMU half-sine 30 g 11 ms, {nsteps} steps", name, f"{seconds:.3g}",
            f"{base / seconds:.2f}", f"{memory:.0f}", f"{err:.1e}",
            f"{abs(peak - exact_peak) / exact_peak:.1e}")


def chains(sizes, nsteps=2000) -> None:
    times = {}
    for mounts in (True, False):
        for n in sizes:
            spec = mstmm.Model.from_dict(chain(n)).spec
            time_axis = Time(1e-5, nsteps + 1)
            a = half_sine(time_axis.seconds, duration=0.005)

            def go():
                return transient_response(spec, time_axis, {"base.y": a}, [f"b{n - 1}.y"],
                                          step_s=1e-5, end_s=time_axis.duration, levels=1,
                                          mounts=mounts)
            go()
            (seconds, memory, _), = measure_together([go], repeats=3)
            times[n, mounts] = seconds
            ratio = f"{seconds / times[sizes[0], mounts]:.2f}" if n != sizes[0] else "1"
            row(f"chain N={n}, {nsteps} steps", f"mstmm, mount peaks {'on' if mounts else 'off'}",
                f"{seconds:.3g}", ratio, f"{memory:.0f}", "", "")


def memory_child(nsteps: int) -> None:
    spec = mstmm.load(mstmm.example_path()).spec
    time_axis = Time(1e-6, nsteps + 1)
    a = half_sine(time_axis.seconds)
    t0 = time.perf_counter()
    transient_response(spec, time_axis, {"base.y": a}, ["platform.y"],
                       end_s=time_axis.duration)
    seconds = time.perf_counter() - t0
    print(f"{resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**10:.0f} {seconds:.3g}")


def memory(nsteps: int) -> None:
    out = subprocess.run([sys.executable, __file__, "--memory-child", str(nsteps)],
                         capture_output=True, text=True, check=True).stdout.split()
    row(f"LGSIMU {nsteps} output steps, one history, default tolerance",
        "mstmm default (2 levels: 3x steps)", out[1], "", f"peak RSS {out[0]} MiB", "", "")


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--memory-child", type=int)
    parser.add_argument("--part", choices=["lgsimu", "chains", "memory"], action="append",
                        help="run only these parts (default: all)")
    args = parser.parse_args()
    if args.memory_child:
        memory_child(args.memory_child)
        return 0
    print("case | method | seconds | speed-up vs first row | peak MiB | history error | "
          "peak error")
    parts = args.part or ["lgsimu", "chains", "memory"]
    if "lgsimu" in parts:
        lgsimu(10_000 if args.quick else 100_000)
    if "chains" in parts:
        chains([200, 1000] if args.quick else [1000, 5000])
    if "memory" in parts:
        memory(100_000 if args.quick else 1_000_000)
    print("\n| " + " | ".join(("case", "method", "s", "speed-up", "MiB", "history err",
                                "peak err")) + " |")
    for r in ROWS:
        print("| " + " | ".join(r) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
