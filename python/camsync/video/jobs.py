"""Videos tracked as jobs: each video one task on a local process pool or a Dask cluster, its
tracking run through the content-keyed cache (shared by the workers of one machine, or of a
shared folder)."""

from __future__ import annotations

from dataclasses import dataclass

from ..parallel import map_jobs
from .run import TrackingRun
from .tracking import run_tracking


@dataclass(frozen=True)
class TrackJob:
    """One video to track: camsync.video.run_tracking's arguments (paths as strings, so that a job
    travels to another process or machine)."""

    path: str
    start: float | None = None
    end: float | None = None
    mask: str | None = None
    motion: str = "auto"
    cache: bool | str = True


def run_job(job: TrackJob) -> TrackingRun:
    """The job's tracking run (threads: one decoder thread each, the jobs share the cores)."""
    return run_tracking(job.path, start=job.start, end=job.end, mask=job.mask, motion=job.motion,
                        cache=job.cache, threads=1)


def track_all(jobs: list[TrackJob], *, scheduler=None, workers: int | None = None, progress=None) -> list[TrackingRun]:
    """Every job's tracking run, in order: on a process pool of `workers` (default: the CPU count;
    1 here, in this process) or on a Dask scheduler (camsync.parallel.map_jobs); progress(done,
    total) as videos finish."""
    return map_jobs(run_job, list(jobs), scheduler=scheduler, workers=workers, progress=progress)
