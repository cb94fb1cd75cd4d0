"""Running independent jobs (videos to track, camera pairs) in parallel: a local process pool, kept
for later calls, or a Dask cluster."""

from __future__ import annotations

import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool


def map_jobs(function, jobs: list, *, scheduler=None, workers: int | None = None, progress=None) -> list:
    """[function(job) for job in jobs], in order.

    scheduler: None for a local process pool of `workers` processes (default: the CPU count;
    1 runs in this process; the pool serves later calls too), a Dask scheduler address ("tcp://host:8786") or a
    dask.distributed.Client. progress(done, total) is called as jobs finish."""
    total = len(jobs)
    if scheduler is not None:
        return _map_dask(function, jobs, scheduler, progress)
    workers = workers or os.cpu_count() or 1
    if workers <= 1 or total <= 1:
        results = []
        for job in jobs:
            results.append(function(job))
            if progress is not None:
                progress(len(results), total)
        return results
    results = [None] * total
    pool = _pool(workers)
    futures = {pool.submit(function, job): k for k, job in enumerate(jobs)}
    try:
        for done, future in enumerate(as_completed(futures), start=1):
            results[futures[future]] = future.result()
            if progress is not None:
                progress(done, total)
    except BaseException as error:
        for future in futures:
            future.cancel()
        if isinstance(error, BrokenProcessPool):  # a worker died: the next call starts a new pool
            _pools.pop(workers, None)
        raise
    return results


_pools: dict[int, ProcessPoolExecutor] = {}


def _pool(workers: int) -> ProcessPoolExecutor:
    """The process pool of `workers` processes, kept for this process's life: starting one costs
    about a second (each worker imports camsync), and a network runs several rounds of jobs."""
    if workers not in _pools:
        # Workers forked from a fresh server, not from this process: a process that already runs
        # threads (OpenCV's, BLAS's, a caller's) can leave a forked copy holding a lock forever, or kill it.
        context = multiprocessing.get_context("forkserver")
        _pools[workers] = ProcessPoolExecutor(max_workers=workers, mp_context=context, initializer=one_thread_each)
    return _pools[workers]


def one_thread_each() -> None:
    """A worker's BLAS and OpenCV pools at one thread: the pool's processes already share the
    cores (two workers of two BLAS threads each ran the drone network slower than one worker)."""
    import cv2
    import numpy  # noqa: F401  the BLAS libraries loaded first: the limit holds for those loaded
    import scipy.linalg  # noqa: F401
    from threadpoolctl import threadpool_limits

    threadpool_limits(limits=1)
    cv2.setNumThreads(1)


def _map_dask(function, jobs, scheduler, progress):
    try:
        from dask.distributed import Client
        from dask.distributed import as_completed as dask_completed
    except ImportError:
        raise ValueError("a Dask scheduler needs dask[distributed]: pip install 'dask[distributed]'") from None
    client = scheduler if isinstance(scheduler, Client) else Client(scheduler)
    try:
        futures = client.map(function, _shared_once(client, jobs), pure=False)
        if progress is not None:
            for done, _ in enumerate(dask_completed(futures), start=1):
                progress(done, len(jobs))
        return client.gather(futures)
    finally:
        if client is not scheduler:
            client.close()


def _shared_once(client, jobs: list) -> list:
    """The jobs (tuples) with every part that several jobs hold (a camera's tracks in each of its
    pairs) scattered to the cluster once: each job then carries a reference, not a copy, so the
    task graph stays the size of its distinct data."""
    count: dict[int, int] = {}
    for job in jobs:
        for part in job if isinstance(job, tuple) else ():
            count[id(part)] = count.get(id(part), 0) + 1
    repeated = {id(part): part for job in jobs if isinstance(job, tuple) for part in job
                if count[id(part)] > 1 and not isinstance(part, (str, int, float, bool, type(None)))}
    if not repeated:
        return jobs
    futures = dict(zip(repeated, client.scatter(list(repeated.values()), hash=False)))
    return [tuple(futures.get(id(part), part) for part in job) if isinstance(job, tuple) else job for job in jobs]
