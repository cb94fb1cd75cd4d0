"""synchronize_network: the pairs (and cameras against 3D logs) synchronized in parallel, then one
timeline solved from their links."""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from itertools import combinations

import numpy as np

from ..geometry.camera import Camera
from ..log3d.result3d import Sync3DResult
from ..log3d.sync3d import synchronize_3d
from ..log3d.trajectory3d import Trajectory3D
from ..pair.options import SyncOptions, given_fps
from ..pair.sync import SyncResult, synchronize
from ..parallel import map_jobs
from ..phases import log
from ..tracks.clock import Clock, on_clock
from ..tracks.container import Tracks
from .options import NetworkOptions, network_options
from .overlap import Recordings, spans_on_timeline
from .result import NetworkResult
from .selection import (
    MAX_ROUNDS,
    MIN_LINKS,
    covisibility,
    needed_pairs,
    resolve_selection,
    spanning_pairs,
)
from .timeline import (
    Link,
    choose_reference,
    cycle_errors,
    inlier_frames,
    solve_timeline,
)


def _sync_pair(job) -> tuple[SyncResult, float]:
    """One pair's synchronize and its wall time (top level, so that process pools and Dask can ship it)."""
    tracks_a, tracks_b, camera_a, camera_b, match, options = job
    start = time.perf_counter()
    result = synchronize(tracks_a, tracks_b, camera1=camera_a, camera2=camera_b, match=match, options=options)
    return result, time.perf_counter() - start


def _sync_log(job) -> tuple[Sync3DResult, float]:
    """One camera's synchronize_3d against a trajectory, and its wall time."""
    tracks, trajectory, camera, fps, seed, options = job
    start = time.perf_counter()
    result = synchronize_3d(tracks, trajectory, camera=camera, fps=fps, seed=seed, options=options)
    return result, time.perf_counter() - start


def _on_clocks(cams: list[Tracks], fps, cameras):
    """Timed cameras on their clock frames up front, so that every pair, timed or not, sees the
    same frames of a camera (synchronize keeps clock frames as they are); their fps: the clocks'.
    Also every camera's clock (frames at its fps from 0 without times; None without a rate)."""
    rates = list(fps) if fps is not None else [given_fps(None, c) for c in cameras]
    out, clocks = [], []
    for k, tracks in enumerate(cams):
        clock = None if rates[k] is None else Clock(float(rates[k]))
        if tracks.timed:
            clock = Clock.of(tracks, rates[k])
            tracks, rates[k] = on_clock(tracks, clock), clock.fps
        out.append(tracks)
        clocks.append(clock)
    return out, rates if fps is not None or any(r is not None for r in rates) else None, clocks


def synchronize_network(cams, *, fps=None, cameras: list[Camera] | None = None, model: str | None = None,
                        reference: int | None = None, seed: int | None = None, scheduler=None,
                        workers: int | None = None, names: list[str] | None = None, progress=None, pairs=None,
                        trajectories=None, trajectory_names: list[str] | None = None, match: str | None = None,
                        options: NetworkOptions | SyncOptions | None = None) -> NetworkResult:
    """Synchronize N cameras (and trajectory logs) on one timeline.

    Every pair (a < b) runs camsync.synchronize with seed + its index among all pairs (whichever
    are synchronized), in parallel; camera k's frame is then rho[k] * t + beta[k], t the frames of
    the reference camera.

    Parameters
    ----------
    cams : list of camsync.Tracks or arrays
        N cameras' tracks; timed tracks (videos) are placed by their clock frames (camsync.tracks.clock).
    fps : list of float, optional
        N nominal frame rates (default: from cameras).
    cameras : list of camsync.Camera, optional
        N calibrations for undistortion.
    model : "F", "H" or "auto", optional
        Every pair's model (default: options.pair.model, "auto").
    reference : int, optional
        The camera whose frames are the timeline; None picks the camera with the most reliable
        pairs in the largest connected group, so one bad camera cannot sink the rest.
    seed : int, optional
        Pair k's seed is seed + k (default: options.seed, 0).
    scheduler : str or dask.distributed.Client, optional
        None: a local process pool of `workers` processes (1: in this process); a Dask scheduler
        address or client runs the pairs on that cluster, with identical results for the same seeds.
    workers : int, optional
    names : list of str, optional
    progress : callable, optional
        progress(done, total) as pairs finish.
    pairs : "auto", "all", "spanning" or a list of (a, b), optional
        Default: options.pairs, "auto". "all": every pair; "spanning": a spanning set with redundancy from co-visibility evidence,
        pairs added where a camera is reached once or cycles disagree (camsync.network.selection); "auto":
        all up to camsync.network.selection.MAX_ALL_PAIRS cameras, else spanning.
    trajectories : list, optional
        3D logs of the filmed object (camsync.Trajectory3D, paths or arrays): nodes N, N + 1, ...
        of the timeline, each synchronized with every camera (camsync.synchronize_3d).
    trajectory_names : list of str, optional
    match : "given", "auto" or None
        How every pair's tracks are matched across its cameras (camsync.synchronize's match).
    options : camsync.NetworkOptions or camsync.SyncOptions, optional
        The network's options (camsync.network.options), or every pair's; the keywords above win
        over the same options. Checked once, before any pair runs; every pair's seed and frame
        rates are the network's.

    Returns
    -------
    NetworkResult
        rho, beta and reliable per node (NaN for an unplaced one), the reference, every pair's
        link with its residual, the cycle errors, names, and each camera's clock in seconds.

    Raises
    ------
    ValueError
        On bad input: fewer than 2 cameras (or a camera and a trajectory), lists of the wrong
        length, a reference out of range, bad tracks or options.
    """
    n = len(cams)
    if n < 2 and not (n == 1 and trajectories):
        raise ValueError(f"a network needs at least 2 cameras, or a camera and a trajectory, got {n} cameras")
    o = network_options(options, model=model, reference=reference, seed=seed, pairs=pairs, match=match)
    run = _Network.of(cams, fps, cameras, o, scheduler, workers, progress)
    reference = o.reference
    if reference is not None and not 0 <= reference < n:
        raise ValueError(f"reference must be a camera index in [0, {n}), got {reference}")
    selection = resolve_selection(o.pairs, n)
    links, evidence = run.pair_links(selection, reference)
    logs = [Trajectory3D.coerce(t, f"trajectory {k}") for k, t in enumerate(trajectories or [])]
    links += run.log_links(logs)
    nodes = n + len(logs)
    reference = choose_reference(n, links, nodes) if reference is None else reference
    rho, beta, reliable = solve_timeline(nodes, links, reference, MIN_LINKS if selection == "spanning" else 1)
    names = names or [getattr(c, "name", f"cam{k}") if c else f"cam{k}" for k, c in enumerate(run.cameras)]
    names = list(names) + (list(trajectory_names) if trajectory_names else [log.name for log in logs])
    return NetworkResult(rho, beta, reliable, reference, links, cycle_errors(links), names,
                         selection if isinstance(selection, str) else "given", evidence,
                         n if logs else None, run.clocks + [None] * len(logs),
                         float(np.median(run.cams[reference].frames)))


@dataclass
class _Network:
    """A network's cameras on their clocks, its options checked, and how its jobs run."""

    cams: list[Tracks]
    fps: list[float] | None
    cameras: list[Camera | None]
    clocks: list[Clock | None]
    options: NetworkOptions
    scheduler: object
    workers: int | None
    progress: object

    @classmethod
    def of(cls, cams, fps, cameras, options: NetworkOptions, scheduler, workers, progress) -> "_Network":
        n = len(cams)
        cams = [Tracks.coerce(c, f"camera {k}") for k, c in enumerate(cams)]
        if cameras is not None and len(cameras) != n:
            raise ValueError(f"got {len(cameras)} cameras for {n} tracks")
        if fps is not None and len(fps) != n:
            raise ValueError(f"got {len(fps)} frame rates for {n} cameras")
        cameras = cameras or [None] * n
        cams, fps, clocks = _on_clocks(cams, fps, cameras)
        return cls(cams, fps, cameras, clocks, options, scheduler, workers, progress)

    def index(self, a: int, b: int) -> int:
        """Pair (a < b)'s index among all pairs in order (0, 1), (0, 2), ...: its seed offset,
        the same whatever the selection."""
        n = len(self.cams)
        return a * n - a * (a + 1) // 2 + b - a - 1

    @property
    def pair_count(self) -> int:
        n = len(self.cams)
        return n * (n - 1) // 2

    def pair_links(self, selection, reference: int | None) -> tuple[list[Link], object]:
        """The links of the selected pairs (a spanning set grown where the timeline needs more),
        and the co-visibility evidence of a spanning selection."""
        n = len(self.cams)
        if selection != "spanning":
            return self.synchronized(list(combinations(range(n), 2)) if selection == "all" else selection), None
        evidence = covisibility(self.cams, self.fps)
        links = self.synchronized(spanning_pairs(evidence))
        spans = np.array([[c.frames.min(), c.frames.max()] if len(c.frames) else [np.nan, np.nan]
                          for c in self.cams])
        for _ in range(MAX_ROUNDS):
            rho, beta, _ = solve_timeline(n, links, choose_reference(n, links) if reference is None else reference,
                                          MIN_LINKS)
            extra = needed_pairs(n, links, evidence, Recordings(spans_on_timeline(links, rho, beta, spans)))
            if not extra:
                break
            links = sorted(links + self.synchronized(extra), key=lambda p: (p.a, p.b))
        return links, evidence

    def synchronized(self, chosen: list[tuple[int, int]]) -> list[Link]:
        jobs = []
        for a, b in chosen:
            options = replace(self.options.pair, seed=self.options.seed + self.index(a, b))
            if self.fps is not None:
                options = replace(options, fps1=self.fps[a], fps2=self.fps[b])
            jobs.append((self.cams[a], self.cams[b], self.cameras[a], self.cameras[b], self.options.match, options))
        results = map_jobs(_sync_pair, jobs, scheduler=self.scheduler, workers=self.workers, progress=self.progress)
        for (a, b), (r, seconds) in zip(chosen, results):
            log.info("pair %d-%d: beta %+.3f, rho %.6f, %s in %.2f s", a, b, r.beta, r.rho,
                     "reliable" if r.reliable else "unreliable", seconds)
        return [Link(a, b, r, float(np.median(inlier_frames(r))), seconds=seconds)
                for (a, b), (r, seconds) in zip(chosen, results)]

    def log_links(self, logs: list[Trajectory3D]) -> list[Link]:
        """Every camera against every trajectory: nodes N, N + 1, ... of the timeline."""
        n, first_seed = len(self.cams), self.options.seed + self.pair_count
        logged = [(c, k) for c in range(n) for k in range(len(logs))]
        jobs = [(self.cams[c], logs[k], self.cameras[c], None if self.fps is None else self.fps[c], first_seed + m,
                 self.options.log) for m, (c, k) in enumerate(logged)]
        results = map_jobs(_sync_log, jobs, scheduler=self.scheduler, workers=self.workers, progress=self.progress)
        for (c, k), (r, seconds) in zip(logged, results):
            log.info("camera %d against trajectory %d: %s in %.2f s", c, k, "reliable" if r.reliable else "unreliable",
                     seconds)
        return [Link(c, n + k, r, float(np.median(inlier_frames(r))), seconds=seconds)
                for (c, k), (r, seconds) in zip(logged, results)]
