"""Independent jobs on worker processes (camsync.parallel)."""

import os

import pytest
from threadpoolctl import threadpool_info

from camsync.parallel import map_jobs


def blas_threads(_) -> list[int]:
    import numpy  # noqa: F401
    import scipy.linalg  # noqa: F401

    return [pool["num_threads"] for pool in threadpool_info() if pool["user_api"] == "blas"]


def test_each_worker_runs_blas_on_one_thread():
    # The pool's processes share the cores: BLAS pools of their own would oversubscribe them (two
    # workers ran the drone network slower than one).
    for threads in map_jobs(blas_threads, [0, 1], workers=2):
        assert threads and all(count == 1 for count in threads), threads


def test_jobs_come_back_in_order_whatever_finishes_first():
    assert map_jobs(abs, [-3, 2, -1, 0], workers=2) == [3, 2, 1, 0]


def worker_id(_) -> int:
    return os.getpid()


def fail_on_two(x: int) -> int:
    if x == 2:
        raise ValueError("job 2 fails")
    return x


def test_later_calls_reuse_the_workers_and_a_failing_job_leaves_them_usable():
    first = set(map_jobs(worker_id, list(range(6)), workers=2))
    with pytest.raises(ValueError, match="job 2 fails"):
        map_jobs(fail_on_two, [1, 2, 3], workers=2)
    later = set(map_jobs(worker_id, list(range(6)), workers=2))
    assert len(first | later) <= 2  # no worker started again
