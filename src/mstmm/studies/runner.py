"""Run a study: in this process, on a local Dask cluster, or on an existing one.

Points are grouped into the study's fixed batches; each batch is one batched
solve.  Finished batches are stored as they arrive (see
:mod:`mstmm.studies.store`), so an interrupted run resumes where it stopped,
and a task lost with a dead worker is simply run again by the scheduler:
results are written by this process only, once per batch, so no point is
missing or duplicated.

Choosing where to run
---------------------
Unless told (``workers`` or ``scheduler``), the runner evaluates batches in
this process for about :data:`PROBE_SECONDS`, takes the cost of a point from
the last of them (the first also loads the compiled kernels), and starts a
local cluster only if its predicted time, start-up included, beats the
in-process time by :data:`CLUSTER_GAIN` (see :func:`choose_workers`).  Tasks
sent to a cluster hold several consecutive batches, about
:data:`TASK_SECONDS` of work each, so that scheduling costs little.
"""

from __future__ import annotations

import ctypes
import math
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

import xarray as xr

from .evaluate import BatchResult, evaluate_points
from .store import PartStore, ResultsError, assemble, write_dataset
from .protocol import StudyLike

__all__ = ["CLUSTER_GAIN", "CLUSTER_STARTUP_SECONDS", "PROBE_SECONDS", "SCHEDULER_VARIABLE",
           "TASK_SECONDS", "Execution", "check_address", "choose_workers", "evaluate_batch",
           "evaluate_batches", "plan_tasks", "run_study", "untrim_malloc"]

#: Environment variable naming an existing dask.distributed scheduler.
SCHEDULER_VARIABLE = "DASK_SCHEDULER_ADDRESS"
#: Seconds of in-process evaluation used to measure the cost of a point.
PROBE_SECONDS = 0.5
#: Start-up of a local cluster: worker processes started, mstmm imported and its
#: compiled kernels loaded in each (measured by ``benchmarks/studies.py``).
CLUSTER_STARTUP_SECONDS = 6.0
#: Efficiency assumed per local worker (the workers share memory bandwidth, and the
#: process that collects the results runs beside them).
WORKER_EFFICIENCY = 0.9
#: A local cluster is started only if its predicted time is below this share of the
#: in-process time.
CLUSTER_GAIN = 0.8
#: Target work per task on a cluster; a task holds whole batches.
TASK_SECONDS = 2.0
#: Tasks per worker at least, so that a slow worker delays the end by little.
TASKS_PER_WORKER = 4


@dataclass(frozen=True)
class Execution:
    """How a study ran: ``where`` is "in process", "local cluster" or "scheduler"."""

    where: str
    workers: int
    seconds_per_point: float
    tasks: int


def evaluate_batch(study: StudyLike, index: int) -> BatchResult:
    """Evaluate batch ``index`` of ``study``."""
    rows = study.batches()[index]
    return evaluate_points(study.model, study.parameters, study.design[rows], study.metrics)


def evaluate_batches(study: StudyLike, indices: Sequence[int]) -> list[tuple[int, BatchResult]]:
    """Evaluate several batches of ``study`` (the task each worker runs)."""
    untrim_malloc()
    return [(i, evaluate_batch(study, i)) for i in indices]


#: glibc ``mallopt`` parameters and the values restored in a worker (bytes).
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3
_MMAP_THRESHOLD = 32 * 2**20
_TRIM_THRESHOLD = 1024 * 2**20


def untrim_malloc() -> bool:
    """Undo Dask's ``MALLOC_TRIM_THRESHOLD_`` in this process, where it is set.

    Dask's nannies start workers with ``MALLOC_TRIM_THRESHOLD_=65536``.  Setting
    it turns off glibc's dynamic mmap threshold, so every temporary above
    128 KiB (a sweep allocates many) is mapped and unmapped, page faults
    included: an LGSIMU study point then costs 2.1x its in-process time
    (measured, 200 points: 27.8 s against 13.1 s).  Raising both thresholds
    again restores the in-process speed (13.8 s).  Returns whether anything
    was changed; a no-op off glibc or where the variable is unset.
    """
    if "MALLOC_TRIM_THRESHOLD_" not in os.environ or not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL("libc.so.6")
        return bool(libc.mallopt(_M_MMAP_THRESHOLD, _MMAP_THRESHOLD)
                    and libc.mallopt(_M_TRIM_THRESHOLD, _TRIM_THRESHOLD))
    except (OSError, AttributeError):  # not glibc
        return False


def choose_workers(seconds_per_point: float, points: int, cores: int,
                   startup: float | None = None) -> int:
    r"""Local worker processes for ``points`` more points: 1 (this process) or ``cores``.

    Parameters
    ----------
    seconds_per_point : float
        Measured in this process.
    points : int
        Points still to evaluate.
    cores : int
        Cores available to a local cluster.
    startup : float, optional
        Seconds to start a local cluster and load mstmm in its workers
        (default :data:`CLUSTER_STARTUP_SECONDS`).

    Returns
    -------
    int

    Notes
    -----
    In process the rest takes :math:`T_1 = c\,n`; on :math:`w` workers
    :math:`T_w = s + c\,n / (\eta w)` with start-up :math:`s` and efficiency
    :math:`\eta`.  A cluster is chosen when :math:`T_w < g\,T_1` (gain
    :math:`g`), that is when :math:`c\,n > s / (g - 1/(\eta w))`: with the
    defaults, about 25 s of in-process work on two cores and 9 s on eight.

    Examples
    --------
    >>> choose_workers(0.05, 100, 2)      # 5 s of work: not worth a cluster
    1
    >>> choose_workers(0.05, 2000, 2)     # 100 s of work
    2
    """
    if cores < 2 or points < 2:
        return 1
    startup = CLUSTER_STARTUP_SECONDS if startup is None else startup
    serial = seconds_per_point * points
    parallel = startup + serial / (WORKER_EFFICIENCY * cores)
    return cores if parallel < CLUSTER_GAIN * serial else 1


def plan_tasks(pending: Sequence[int], seconds_per_batch: float, workers: int
               ) -> list[list[int]]:
    """Split ``pending`` batches into consecutive runs, one per task.

    Each task holds about :data:`TASK_SECONDS` of work, and there are at least
    :data:`TASKS_PER_WORKER` tasks per worker while batches last.

    Examples
    --------
    >>> plan_tasks(range(10), 0.5, 2)     # 4 batches would make 2 s; 8 tasks at least
    [[0, 1], [2, 3], [4], [5], [6], [7], [8], [9]]
    """
    pending = list(pending)
    if not pending:
        return []
    by_time = math.ceil(len(pending) * seconds_per_batch / TASK_SECONDS)
    count = min(len(pending), max(by_time, TASKS_PER_WORKER * workers, 1))
    size, extra = divmod(len(pending), count)
    tasks, start = [], 0
    for k in range(count):
        stop = start + size + (k < extra)
        tasks.append(pending[start:stop])
        start = stop
    return tasks


def run_study(study: StudyLike, output: str | Path | None = None, scheduler: str | None = None,
              workers: int | None = None,
              on_batch: Callable[[int, int], None] | None = None,
              on_start: Callable[[Execution], None] | None = None) -> xr.Dataset:
    """Evaluate every point of ``study`` and return the labelled result.

    Parameters
    ----------
    study : Study
        (any :class:`~mstmm.studies.protocol.StudyLike`).
    output : path, optional
        netCDF file for the result.  Finished batches are kept in
        ``OUTPUT.parts/`` until the end, so running again resumes.
    scheduler : str, optional
        Address of a dask.distributed scheduler (``tcp://HOST:PORT``); by
        default the ``DASK_SCHEDULER_ADDRESS`` environment variable.
    workers : int, optional
        Local worker processes; 1 runs in this process.  By default the
        runner measures the cost of a point in this process and starts a
        local cluster on every core only when that pays (see
        :func:`choose_workers`).
    on_batch : callable, optional
        ``on_batch(points_done, points_total)`` at the start and after each batch, for
        progress bars.
    on_start : callable, optional
        ``on_start(execution)`` once the executor is chosen (an :class:`Execution`).

    Returns
    -------
    xarray.Dataset
        Dimension ``point``; one coordinate per parameter, one variable per
        metric value, ``error`` per point.  The values do not depend on where
        the batches ran (each batch is the same computation).

    Examples
    --------
    >>> import mstmm
    >>> from mstmm.studies import Study
    >>> study = Study.from_dict({
    ...     "model": str(mstmm.example_path()),
    ...     "parameters": [{"path": "bodies.platform.mass", "mode": "scale",
    ...                     "values": [0.9, 1.1]}],
    ...     "metrics": [{"kind": "natural_frequencies", "first": 3}]})
    >>> chosen = []
    >>> result = run_study(study, on_start=chosen.append)
    >>> chosen[0].where, result.sizes["point"]
    ('in process', 2)
    """
    if output is not None and Path(output).exists():
        return _finished(study, Path(output), on_batch)
    store = PartStore(output, study) if output is not None else None
    results = store.completed() if store else {}
    batches = study.batches()
    pending = [i for i in range(len(batches)) if i not in results]

    def report() -> None:
        if on_batch:
            on_batch(sum(len(r.error) for r in results.values()), len(study))

    def finished(index: int, result: BatchResult) -> None:
        if store:
            store.write(index, result)
        results[index] = result
        report()

    def probe(once: bool) -> float:
        """Evaluate pending batches here for PROBE_SECONDS (or one); the last one's cost."""
        per_point, probe_started = math.nan, time.perf_counter()
        while pending:
            index = pending.pop(0)
            started = time.perf_counter()
            finished(index, evaluate_batch(study, index))
            per_point = (time.perf_counter() - started) / len(results[index].error)
            if once or time.perf_counter() - probe_started >= PROBE_SECONDS:
                break
        return per_point

    address = scheduler or os.environ.get(SCHEDULER_VARIABLE)
    if address:
        check_address(address, "--scheduler" if scheduler else SCHEDULER_VARIABLE)
    report()
    if pending and address:
        _run_on_dask(study, pending, finished, address, 0, probe, on_start)
    elif pending:
        count, per_point = workers or 0, math.nan
        if count != 1:
            per_point = probe(once=bool(count))
            points_left = sum(batches[i].stop - batches[i].start for i in pending)
            count = count or choose_workers(per_point, points_left, os.cpu_count() or 1)
        if count > 1 and len(pending) > 1:
            _run_on_dask(study, pending, finished, None, count, lambda once: per_point,
                         on_start)
        else:
            _started(on_start, Execution("in process", 1, per_point, len(pending)))
            for index in pending:
                finished(index, evaluate_batch(study, index))
    dataset = assemble(study, results)
    if store is not None:
        write_dataset(dataset, store.output)
        store.remove()
    return dataset


def check_address(address: str, origin: str = "scheduler") -> None:
    """Refuse a scheduler address that cannot name one, before any work.

    Examples
    --------
    >>> check_address("tcp://127.0.0.1:8786")
    >>> check_address("garbage", SCHEDULER_VARIABLE)
    Traceback (most recent call last):
    ...
    mstmm.errors.ResultsError: DASK_SCHEDULER_ADDRESS = 'garbage' is not a scheduler address; \
give tcp://HOST:PORT (e.g. tcp://127.0.0.1:8786), or unset DASK_SCHEDULER_ADDRESS to run here
    """
    from distributed.comm import parse_address, parse_host_port
    try:
        scheme, location = parse_address(address)
        if scheme in ("tcp", "tls", "ws", "wss"):
            host, port = parse_host_port(location)
            if not host or not 0 < int(port) < 65536:
                raise ValueError(address)
    except (ValueError, TypeError):
        shown = repr(address) if len(address) <= 60 else repr(address[:57] + "...")
        unset = f", or unset {SCHEDULER_VARIABLE} to run here" if origin == SCHEDULER_VARIABLE \
            else ""
        raise ResultsError(f"{origin} = {shown} is not a scheduler address; give "
                           f"tcp://HOST:PORT (e.g. tcp://127.0.0.1:8786){unset}") from None


def _started(on_start, execution: Execution) -> None:
    if on_start:
        on_start(execution)


def _finished(study: StudyLike, output: Path, on_batch) -> xr.Dataset:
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


def _run_on_dask(study, pending, finished, address, workers, probe, on_start) -> None:
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = None
    if address is None:
        import dask
        # Workers of our own start without Dask's malloc trimming (see untrim_malloc).
        with dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_":
                              None}):
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   dashboard_address=":0")
    try:
        try:
            client = Client(cluster or address)
        except (OSError, TimeoutError, ValueError) as exc:
            raise ResultsError(f"cannot reach the Dask scheduler at {address} ({exc}); start "
                               "one (`dask scheduler`, then `dask worker ADDRESS` on each "
                               "machine, with mstmm installed) or run without --scheduler and "
                               f"with {SCHEDULER_VARIABLE} unset") from None
        with client:
            per_point = probe(True)  # with a given scheduler: one batch here, to size tasks
            workers = workers or max(1, sum(client.nthreads().values()))
            batches = study.batches()
            per_batch = per_point * (batches[0].stop - batches[0].start)
            tasks = plan_tasks(pending, 0.0 if math.isnan(per_batch) else per_batch, workers)
            _started(on_start, Execution("local cluster" if cluster else "scheduler",
                                         workers, per_point, len(tasks)))
            if not tasks:
                return
            # The study is small (model, design table, settings); send it once.
            shared = client.scatter(study, broadcast=True)
            key = f"mstmm-batches-{study.fingerprint()}"
            futures = [client.submit(evaluate_batches, shared, task, pure=False,
                                     key=f"{key}-{task[0]}-{task[-1]}") for task in tasks]
            for future in as_completed(futures):
                for index, result in future.result():
                    finished(index, result)
    finally:
        if cluster is not None:
            cluster.close()
