"""Videos tracked as jobs: each video (each chunk of a long one) one task on a local process pool
or a Dask cluster, its tracking run through the content-keyed cache (shared by the workers of one
machine, or of a shared folder)."""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..parallel import map_jobs
from .chunks import CHUNK_SECONDS, ChunkPlan, plan_chunks, stitched
from .decode import probe
from .detect import DetectorSettings
from .run import TrackingRun
from .tracker import TrackerSettings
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
    detector: DetectorSettings | None = None
    tracker: TrackerSettings | None = None


def run_job(job: TrackJob) -> TrackingRun:
    """The job's tracking run (threads: one decoder thread each, the jobs share the cores)."""
    return run_tracking(job.path, start=job.start, end=job.end, mask=job.mask, motion=job.motion,
                        cache=job.cache, threads=1, detector=job.detector, tracker=job.tracker)


def track_all(jobs: list[TrackJob], *, scheduler=None, workers: int | None = None, progress=None,
              chunk: float | None = CHUNK_SECONDS) -> list[TrackingRun]:
    """Every job's tracking run, in order: on a process pool of `workers` (default: the CPU count;
    1 here, in this process) or on a Dask scheduler (camsync.parallel.map_jobs); progress(done,
    total) as jobs finish. A video longer than 1.5 chunks of `chunk` seconds is tracked in chunks,
    each a job of its own, and stitched (camsync.video.chunks; None: every video whole)."""
    plans = [chunks_of(job, chunk) for job in jobs]
    parts = [part for job, plan in zip(jobs, plans) for part in _parts(job, plan)]
    runs = iter(map_jobs(run_job, parts, scheduler=scheduler, workers=workers, progress=progress))
    chunked = [[next(runs) for _ in plan.spans] for plan in plans]
    # A moving camera's chunks have reference views of their own: such videos are tracked again
    # whole, together on the workers.
    again = [k for k, mine in enumerate(chunked) if len(mine) > 1 and any(run.motion.moving for run in mine)]
    whole = dict(zip(again, map_jobs(run_job, [jobs[k] for k in again], scheduler=scheduler, workers=workers,
                                     progress=progress)))
    return [whole[k] if k in whole else stitched(mine, plan.cuts)
            for k, (mine, plan) in enumerate(zip(chunked, plans))]


def chunks_of(job: TrackJob, chunk: float | None = CHUNK_SECONDS) -> ChunkPlan:
    """The job's chunks of `chunk` seconds (one, the job itself, for a video up to 1.5 chunks long,
    a moving camera, or a video that cannot be probed: its run says why)."""
    whole = ChunkPlan([(job.start, job.end)], [])
    if chunk is None or job.motion == "moving":
        return whole
    try:
        info = probe(job.path)
    except ValueError:
        return whole
    first = info.start_time if job.start is None else max(job.start, info.start_time)
    last = info.start_time + info.duration if job.end is None else min(job.end, info.start_time + info.duration)
    return plan_chunks(first, last, chunk) if last > first else whole


def _parts(job: TrackJob, plan: ChunkPlan) -> list[TrackJob]:
    if len(plan.spans) == 1:
        return [job]  # as asked: the cache knows it by the job's own start and end
    return [replace(job, start=start, end=end) for start, end in plan.spans]
