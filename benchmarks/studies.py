"""Benchmark: design-study throughput on the bundled LGSIMU, all measured in one run.

    python benchmarks/studies.py                 # executor table: 2000-point Monte Carlo
    python benchmarks/studies.py --quick         # executor table: 400 points
    python benchmarks/studies.py --metric-sets   # the metric-set table below (512 points)

The executor table times an 8-parameter Monte Carlo (first 6 natural
frequencies + Grms) as ``run_study`` runs it, one whole study each: in this
process (``workers=1``, no cluster alive), on a 2-worker local cluster already
started (start-up not counted), and with the automatic choice (start-up
counted when it starts one), at the full size and at 200 points.  Run it on an
idle machine: it times the cores themselves.  It prints the measured cluster
start-up, the figure behind ``mstmm.studies.runner.CLUSTER_STARTUP_SECONDS``.

The metric-set table:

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


EIGHT = [("platform_damping", "joints.platform_isolators.mounts[*].damping", 0.5, 2.0),
         ("platform_stiffness", "joints.platform_isolators.mounts[*].stiffness", 0.8, 1.25),
         ("foundation_damping", "joints.foundation_isolators.mounts[*].damping", 0.5, 2.0),
         ("foundation_stiffness", "joints.foundation_isolators.mounts[*].stiffness", 0.8, 1.25),
         ("platform_mass", "bodies.platform.mass", 0.95, 1.05),
         ("foundation_mass", "bodies.foundation.mass", 0.95, 1.05),
         ("gyro_x_stiffness", "joints.gyro_x_hinge.stiffness", 0.8, 1.25),
         ("gyro_y_stiffness", "joints.gyro_y_hinge.stiffness", 0.8, 1.25)]


def monte_carlo(points: int, seed: int = 13) -> Study:
    """The issue's study: 8 uniform scale factors, first 6 modes + Grms."""
    return Study.from_dict({
        "model": str(mstmm.example_path()),
        "sampling": {"method": "random", "samples": points, "seed": seed},
        "parameters": [{"name": name, "path": path, "mode": "scale",
                        "distribution": {"kind": "uniform", "low": low, "high": high}}
                       for name, path, low, high in EIGHT],
        "metrics": METRICS["6 modes + Grms"]})


def executor_table(points: int) -> None:
    """In process (no cluster alive), then a started 2-worker cluster, then the
    automatic choice with its start-up counted; one whole study each."""
    from dask.distributed import Client, LocalCluster
    warm_up()
    print(f"LGSIMU, 8-parameter Monte Carlo (6 modes + Grms), batch size 16, "
          f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} at the start\n")
    print("points | execution | chosen | seconds | points/s | ratio to in process")
    print("---|---|---|---|---|---")
    reference = None

    def row(n, label, options):
        nonlocal reference
        chosen = []
        t = timed(lambda: run_study(monte_carlo(n, seed=n), on_start=chosen.append,
                                    **options))
        reference = reference or n / t
        print(f"{n} | {label} | {chosen[0].where}, {chosen[0].tasks} tasks | {t:.1f} | "
              f"{n / t:.3g} | {(n / t) / reference:.2f}", flush=True)

    # A cluster alive beside an in-process run slows it (its scheduler runs in this
    # process): the in-process study runs first, alone.
    row(points, "in process (workers=1)", dict(workers=1))
    started = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           dashboard_address=":0")
    with Client(cluster) as client:
        client.run(warm_up)
    startup = time.perf_counter() - started
    try:
        row(points, "2-worker cluster, started before (not counted)",
            dict(scheduler=cluster.scheduler_address))
    finally:
        cluster.close()
    row(points, "automatic choice (start-up counted)", {})
    row(200, "automatic choice", {})
    print(f"\n2-worker cluster start-up (processes, mstmm imported, kernels loaded): "
          f"{startup:.1f} s; load average {os.getloadavg()[0]:.1f} at the end")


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
    parser.add_argument("--metric-sets", action="store_true")
    args = parser.parse_args()
    if not args.metric_sets:
        executor_table(400 if args.quick else 2000)
        return 0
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
