"""Benchmark: design-study throughput on the bundled LGSIMU, all measured in one run.

    python benchmarks/studies.py            # 512-point Monte Carlo
    python benchmarks/studies.py --quick    # 64 points

Prints points per second for one study (Latin hypercube over isolator
damping and stiffness) evaluated

* as a loop over points on one core (one `evaluate_points` call per point),
* batched on one core (the design axis: one sweep over point x frequency),
* on all local cores and on a 2-worker local Dask cluster (batched tasks),

for three metric sets: the issue's "first 6 natural frequencies + Grms"
and each half alone, and the ratio of each to batched on one core (the
"1 process" figure).  Cluster times exclude the cluster's start-up (workers started,
mstmm imported and its compiled kernels loaded), which is printed separately.  This
script is not a test: CI never runs it.
"""

from __future__ import annotations

import argparse
import os
import time

import mstmm
from mstmm.studies import Study, evaluate_points, run_study

PSD = str(mstmm.example_path("lgsimu-psd.csv"))
METRICS = {
    "6 modes + Grms": [{"kind": "natural_frequencies", "first": 6},
                       {"kind": "random", "response": "platform.y", "psd": PSD}],
    "6 modes": [{"kind": "natural_frequencies", "first": 6}],
    "Grms (1000 frequencies)": [{"kind": "random", "response": "platform.y", "psd": PSD}],
}


def study(points: int, metrics: list, batch_size: int = 64) -> Study:
    return Study.from_dict({
        "model": str(mstmm.example_path()), "batch_size": batch_size,
        "sampling": {"method": "lhs", "samples": points, "seed": 1},
        "parameters": [
            {"name": "damping", "mode": "scale",
             "path": "joints.platform_isolators.mounts[*].damping",
             "distribution": {"kind": "uniform", "low": 0.5, "high": 2.0}},
            {"name": "stiffness", "mode": "scale",
             "path": "joints.foundation_isolators.mounts[*].stiffness",
             "distribution": {"kind": "normal", "mean": 1.0, "std": 0.05}}],
        "metrics": metrics})


def warm_up() -> None:
    """Import mstmm and load its compiled kernels in a worker (part of the start-up)."""
    model = mstmm.load(mstmm.example_path())
    model.frf([1.0, 2.0], "base.y", "platform.y")
    model.natural_frequencies(50)


def timed(func) -> float:
    start = time.perf_counter()
    func()
    return time.perf_counter() - start


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    points = 64 if args.quick else 512
    cores = os.cpu_count() or 1
    from dask.distributed import LocalCluster
    started = time.perf_counter()
    local = LocalCluster(n_workers=cores, threads_per_worker=1, dashboard_address=None)
    two = local if cores == 2 else LocalCluster(n_workers=2, threads_per_worker=1,
                                                dashboard_address=None)
    from dask.distributed import Client
    for cluster in {id(local): local, id(two): two}.values():
        with Client(cluster) as client:
            client.run(warm_up)
    warm_up()  # and in this process, for the loop and the 1-process figures
    startup = time.perf_counter() - started
    print(f"LGSIMU, {points} Latin-hypercube points, batch size 64, {cores} cores; "
          f"cluster start-up {startup:.1f} s (not counted)\n")
    print("metrics | execution | points/s | ratio to batched, 1 process")
    print("---|---|---|---")
    try:
        for label, metrics in METRICS.items():
            s = study(points, metrics)
            loop_points = max(8, points // 8)  # the loop is slow; time a share of it
            loop = timed(lambda: [evaluate_points(s.model, s.parameters, s.design[i:i + 1],
                                                  s.metrics) for i in range(loop_points)])
            rates = {"loop over points, 1 core": loop_points / loop,
                     "batched, 1 process": points / timed(lambda: run_study(s, workers=1))}
            rates[f"batched, all {cores} local cores (Dask)"] = points / timed(
                lambda: run_study(s, scheduler=local.scheduler_address))
            rates["batched, 2-worker local Dask cluster"] = points / timed(
                lambda: run_study(s, scheduler=two.scheduler_address))
            reference = rates["batched, 1 process"]
            for name, rate in rates.items():
                print(f"{label} | {name} | {rate:.3g} | {rate / reference:.2f}", flush=True)
    finally:
        local.close()
        if two is not local:
            two.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
