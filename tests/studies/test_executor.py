"""Executor choice: the measured cost of a point decides in process or a local cluster."""

import math
import os
import subprocess
import sys

import pytest

import mstmm
from mstmm.studies import Study, run_study
from mstmm.studies import runner
from mstmm.studies.runner import (CLUSTER_GAIN, TASK_SECONDS, TASKS_PER_WORKER,
                                  WORKER_EFFICIENCY, choose_workers, plan_tasks)

PSD = str(mstmm.example_path("lgsimu-psd.csv"))


def _study(points, batch_size):
    return Study.from_dict({
        "model": str(mstmm.example_path()), "batch_size": batch_size,
        "sampling": {"method": "lhs", "samples": points, "seed": 3},
        "parameters": [
            {"name": "damping", "mode": "scale",
             "path": "joints.platform_isolators.mounts[*].damping",
             "distribution": {"kind": "uniform", "low": 0.5, "high": 2.0}},
            {"name": "stiffness", "mode": "scale",
             "path": "joints.foundation_isolators.mounts[*].stiffness",
             "distribution": {"kind": "normal", "mean": 1.0, "std": 0.05}}],
        "metrics": [{"kind": "natural_frequencies", "first": 6},
                    {"kind": "random", "response": "platform.y", "psd": PSD}]})


@pytest.mark.parametrize("cores", [2, 4, 16])
def test_the_cluster_threshold_is_the_break_even_of_the_cost_model(cores):
    startup = 6.0
    # c n = s / (g - 1 / (eta w)): below it in process, above it a cluster.
    work = startup / (CLUSTER_GAIN - 1 / (WORKER_EFFICIENCY * cores))
    assert choose_workers(work * 0.99 / 1000, 1000, cores, startup) == 1
    assert choose_workers(work * 1.01 / 1000, 1000, cores, startup) == cores


def test_one_core_or_one_point_never_starts_a_cluster():
    assert choose_workers(100.0, 10**6, 1) == 1
    assert choose_workers(1e6, 1, 8) == 1


@pytest.mark.parametrize("batches, per_batch, workers", [
    (1, 1.0, 2), (7, 0.01, 2), (100, 0.01, 2), (1000, 0.5, 2), (1001, 3.0, 4), (40, 0.2, 16)])
def test_tasks_cover_every_batch_once_in_order_and_are_big_enough(batches, per_batch, workers):
    pending = list(range(3, 3 + batches))
    tasks = plan_tasks(pending, per_batch, workers)
    assert [i for task in tasks for i in task] == pending
    assert all(task for task in tasks)
    sizes = [len(t) for t in tasks]
    assert max(sizes) - min(sizes) <= 1
    wanted = max(math.ceil(batches * per_batch / TASK_SECONDS), TASKS_PER_WORKER * workers)
    assert len(tasks) == min(batches, wanted)
    if len(tasks) < batches:  # batches were grouped: no task is far below the target
        assert min(sizes) * per_batch >= min(TASK_SECONDS / 2,
                                             batches * per_batch / wanted / 2)


def test_a_small_study_runs_in_process():
    chosen = []
    result = run_study(_study(8, 4), on_start=chosen.append)
    assert [(c.where, c.workers) for c in chosen] == [("in process", 1)]
    assert chosen[0].seconds_per_point > 0
    assert (result.error.values == "").all()


def test_explicit_workers_one_skips_the_measurement():
    chosen = []
    run_study(_study(8, 4), workers=1, on_start=chosen.append)
    assert chosen[0].where == "in process" and math.isnan(chosen[0].seconds_per_point)


@pytest.mark.thorough   # 13 s: a real dask cluster (test_runner also runs one)
def test_a_study_above_the_threshold_runs_on_a_real_local_cluster(monkeypatch):
    # The cost model sees a tiny start-up, so 24 points (about 1 s here) pass the
    # threshold; the cluster itself is real: 2 worker processes.
    from dask.distributed import LocalCluster
    made, spawn_env = [], []

    class Recording(LocalCluster):
        def __init__(self, **kwargs):
            import dask
            made.append(kwargs)
            # The workers are spawned without Dask's malloc trimming (2x slower points).
            spawn_env.append(dict(dask.config.get("distributed.nanny.pre-spawn-environ")))
            super().__init__(**kwargs)

    monkeypatch.setattr(runner, "CLUSTER_STARTUP_SECONDS", 1e-3)
    monkeypatch.setattr(runner, "PROBE_SECONDS", 0.0)
    monkeypatch.setattr(runner.os, "cpu_count", lambda: 2)
    monkeypatch.setattr("dask.distributed.LocalCluster", Recording)
    study = _study(24, 2)
    chosen, done = [], []
    result = run_study(study, on_start=chosen.append, on_batch=lambda d, t: done.append(d))
    assert [(c.where, c.workers) for c in chosen] == [("local cluster", 2)]
    assert made and made[0]["n_workers"] == 2 and made[0]["processes"] is True
    assert made[0]["dashboard_address"] == ":0"
    assert spawn_env[0].get("MALLOC_TRIM_THRESHOLD_") is None
    assert spawn_env[0].get("OPENBLAS_NUM_THREADS") == 1  # the rest of Dask's defaults stay
    assert chosen[0].tasks == TASKS_PER_WORKER * 2  # 11 batches left, in 8 tasks
    assert sorted(done) == [2 * k for k in range(13)]
    reference = run_study(study, workers=1)
    assert result.identical(reference)  # bitwise: the same batches, the same arithmetic


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallopt: Linux only")
@pytest.mark.parametrize("trim, changed", [("65536", "True"), (None, "False")])
def test_a_worker_undoes_dasks_malloc_trimming_where_it_is_set(trim, changed):
    # A worker of a cluster the user started has MALLOC_TRIM_THRESHOLD_ set by its nanny;
    # each task raises glibc's thresholds again (benchmarks/studies.py measures why).
    env = {k: v for k, v in os.environ.items() if k != "MALLOC_TRIM_THRESHOLD_"}
    if trim:
        env["MALLOC_TRIM_THRESHOLD_"] = trim
    done = subprocess.run([sys.executable, "-c", "from mstmm.studies.runner import "
                           "untrim_malloc; print(untrim_malloc())"],
                          env=env, capture_output=True, text=True, check=True)
    assert done.stdout.strip() == changed
