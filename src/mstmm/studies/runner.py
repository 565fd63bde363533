"""Run a study: in this process, on a local Dask cluster, or on an existing one.

Points are grouped into the study's fixed batches; each batch is one task
and one batched solve.  Finished batches are stored as they arrive (see
:mod:`mstmm.studies.store`), so an interrupted run resumes where it stopped,
and a task lost with a dead worker is simply run again by the scheduler:
results are written by this process only, once per batch, so no point is
missing or duplicated.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Callable

import xarray as xr

from .evaluate import BatchResult, evaluate_points
from .store import PartStore, ResultsError, assemble, write_dataset
from .study import Study

__all__ = ["SCHEDULER_VARIABLE", "evaluate_batch", "run_study"]

#: Environment variable naming an existing dask.distributed scheduler.
SCHEDULER_VARIABLE = "DASK_SCHEDULER_ADDRESS"


def evaluate_batch(study: Study, index: int) -> BatchResult:
    """Evaluate batch ``index`` of ``study`` (the task each worker runs)."""
    rows = study.batches()[index]
    return evaluate_points(study.model, study.parameters, study.design[rows], study.metrics)


def run_study(study: Study, output: str | Path | None = None, scheduler: str | None = None,
              workers: int | None = None,
              on_batch: Callable[[int, int], None] | None = None) -> xr.Dataset:
    """Evaluate every point of ``study`` and return the labelled result.

    Parameters
    ----------
    study : Study
    output : path, optional
        netCDF file for the result.  Finished batches are kept in
        ``OUTPUT.parts/`` until the end, so running again resumes.
    scheduler : str, optional
        Address of a dask.distributed scheduler (``tcp://HOST:PORT``); by
        default the ``DASK_SCHEDULER_ADDRESS`` environment variable, and if
        that is unset a local cluster with ``workers`` processes.
    workers : int, optional
        Local worker processes (default: all cores); 1 runs in this process.
    on_batch : callable, optional
        ``on_batch(points_done, points_total)`` at the start and after each batch, for
        progress bars.

    Returns
    -------
    xarray.Dataset
        Dimension ``point``; one coordinate per parameter, one variable per
        metric value, ``error`` per point.
    """
    if output is not None and Path(output).exists():
        return _finished(study, Path(output), on_batch)
    store = PartStore(output, study) if output is not None else None
    results = store.completed() if store else {}
    total = len(study.batches())
    pending = [i for i in range(total) if i not in results]

    def report() -> None:
        if on_batch:
            on_batch(sum(len(r.error) for r in results.values()), len(study))

    def finished(index: int, result: BatchResult) -> None:
        if store:
            store.write(index, result)
        results[index] = result
        report()

    report()
    address = scheduler or os.environ.get(SCHEDULER_VARIABLE)
    workers = workers or os.cpu_count() or 1
    if pending and (address or (workers > 1 and len(pending) > 1)):
        _run_on_dask(study, pending, finished, address, workers)
    else:
        for index in pending:
            finished(index, evaluate_batch(study, index))
    dataset = assemble(study, results)
    if output is not None:
        write_dataset(dataset, output)
        store.remove()
    return dataset


def _finished(study: Study, output: Path, on_batch) -> xr.Dataset:
    """A complete earlier run of the same study; any other file is left untouched."""
    try:
        dataset = xr.load_dataset(output, engine="h5netcdf")
    except (OSError, ValueError) as exc:
        raise ResultsError(f"{output} exists and is not a study result ({exc}); delete it "
                           "or choose another -o") from None
    if dataset.attrs.get("fingerprint") != study.fingerprint():
        raise ResultsError(f"{output} holds the result of a different study; delete it or "
                           "choose another -o")
    if on_batch:
        on_batch(len(study), len(study))
    return dataset


def _run_on_dask(study, pending, finished, address, workers) -> None:
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = None
    if address is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
    try:
        try:
            client = Client(cluster or address)
        except (OSError, TimeoutError) as exc:
            raise ResultsError(f"cannot reach the Dask scheduler at {address} ({exc}); start "
                               "one (`dask scheduler`, then `dask worker ADDRESS` on each "
                               "machine, with mstmm installed) or run without --scheduler and "
                               f"with {SCHEDULER_VARIABLE} unset") from None
        with client:
            # The study is small (model, design table, settings); send it once.
            shared = client.scatter(study, broadcast=True)
            futures = {client.submit(evaluate_batch, shared, i, pure=False,
                                     key=f"mstmm-batch-{study.fingerprint()}-{i}"): i
                       for i in pending}
            for future in as_completed(list(futures)):
                finished(futures.pop(future), future.result())
    finally:
        if cluster is not None:
            cluster.close()
