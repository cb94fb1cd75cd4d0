"""Independent jobs on worker processes (camsync.parallel)."""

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
