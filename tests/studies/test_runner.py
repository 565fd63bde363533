"""Execution: a real local dask.distributed cluster, worker faults, interrupted runs."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import tomlkit
import xarray as xr

import mstmm
from mstmm.studies import ResultsError, Study, read_study, run_study

PSD = str(mstmm.example_path("lgsimu-psd.csv"))


def _study_data(points=24, batch_size=1):
    return {
        "model": str(mstmm.example_path()),
        "batch_size": batch_size,
        "sampling": {"method": "lhs", "samples": points, "seed": 7},
        "parameters": [
            {"name": "damping", "mode": "scale",
             "path": "joints.platform_isolators.mounts[*].damping",
             "distribution": {"kind": "uniform", "low": 0.5, "high": 2.0}},
            {"name": "mass", "mode": "scale", "path": "bodies.platform.mass",
             "distribution": {"kind": "normal", "mean": 1.0, "std": 0.03}}],
        "metrics": [{"kind": "natural_frequencies", "first": 6},
                    {"kind": "random", "response": "platform.y", "psd": PSD}]}


def _study(points=24, batch_size=1):
    return Study.from_dict(_study_data(points, batch_size))


@pytest.fixture(scope="module")
def cluster():
    from dask.distributed import LocalCluster
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=":0") as cluster:
        yield cluster


@pytest.fixture(scope="module")
def local_result():
    return run_study(_study(), workers=1)


def _assert_complete_and_equal(result, reference):
    assert result.point.values.tolist() == list(range(len(reference.point)))
    assert (result.error.values == "").all()
    assert result.identical(reference)


def test_cluster_gives_the_local_numbers(cluster, local_result, tmp_path):
    result = run_study(_study(), tmp_path / "out.nc", scheduler=cluster.scheduler_address)
    _assert_complete_and_equal(result, local_result)
    _assert_complete_and_equal(xr.load_dataset(tmp_path / "out.nc"), local_result)
    assert not (tmp_path / "out.nc.parts").exists()


def test_environment_variable_selects_the_cluster(cluster, local_result, monkeypatch):
    monkeypatch.setenv("DASK_SCHEDULER_ADDRESS", cluster.scheduler_address)
    _assert_complete_and_equal(run_study(_study(), workers=1), local_result)


def test_killing_a_worker_mid_study_loses_and_repeats_nothing(cluster, local_result, tmp_path):
    from dask.distributed import Client
    with Client(cluster.scheduler_address) as client:
        pids = client.run(os.getpid)
    victim = sorted(pids.values())[0]
    done_counts = []

    def kill_once(done, total):
        done_counts.append(done)
        if done == 3:
            os.kill(victim, signal.SIGKILL)

    result = run_study(_study(), tmp_path / "out.nc", scheduler=cluster.scheduler_address,
                       on_batch=kill_once)
    _assert_complete_and_equal(result, local_result)
    # Every batch was reported exactly once.
    assert done_counts == list(range(len(_study()) + 1))  # batch size 1: a point each
    with Client(cluster.scheduler_address) as client:
        client.wait_for_workers(2, timeout=60)
        assert victim not in client.run(os.getpid).values()  # it really died


def test_an_interrupted_process_resumes_to_the_same_result(local_result, tmp_path):
    study_file = tmp_path / "study.toml"
    study_file.write_text(tomlkit.dumps(_study_data()))
    out = tmp_path / "out.nc"
    parts = tmp_path / "out.nc.parts"
    command = [sys.executable, "-m", "mstmm.cli", "sweep", str(study_file), "-o", str(out),
               "--workers", "1"]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while len(list(parts.glob("batch-*.npz"))) < 3 and time.monotonic() < deadline:
        time.sleep(0.01)
    process.send_signal(signal.SIGKILL)
    process.wait()
    finished = len(list(parts.glob("batch-*.npz")))
    assert 3 <= finished < 24 and not out.exists(), "the run was not caught mid-study"
    reported = []
    resumed = run_study(read_study(study_file), out, workers=1,
                        on_batch=lambda done, total: reported.append(done))
    assert reported[0] == finished  # finished batches were not recomputed
    assert reported == list(range(finished, 25))
    study = read_study(study_file)
    assert study.fingerprint() == _study().fingerprint()
    _assert_complete_and_equal(resumed, local_result)
    _assert_complete_and_equal(xr.load_dataset(out), local_result)


def test_parts_of_another_study_are_not_mixed_in(tmp_path):
    out = tmp_path / "out.nc"
    study = _study(points=4)
    (tmp_path / "out.nc.parts").mkdir()
    (tmp_path / "out.nc.parts" / "manifest.json").write_text('{"fingerprint": "0123"}')
    with pytest.raises(ResultsError, match="different study"):
        run_study(study, out, workers=1)


def test_same_seed_same_design_and_lhs_stratifies():
    a, b = _study(points=24).design, _study(points=24).design
    assert np.array_equal(a, b)
    bins = np.floor((a[:, 0] - 0.5) / 1.5 * 24).astype(int)
    assert sorted(bins.tolist()) == list(range(24))


def test_an_unreachable_scheduler_is_explained():
    import dask
    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}):
        with pytest.raises(ResultsError, match="cannot reach the Dask scheduler at tcp://"):
            run_study(_study(points=2), scheduler="tcp://127.0.0.1:9")
