"""Camera networks: camsync.synchronize_network.

The pairs are synchronized in parallel (a local process pool, or a Dask cluster): every pair, or
for large networks a spanning set with redundancy (camsync.selection), then one
timeline is solved for all cameras: camera k's frame is rho_k * t + beta_k with t the frames of
the reference camera (rho = 1, beta = 0). log rho_k and then beta_k come from weighted least
squares on the graph of reliable pairs, each pair measured at the middle of its overlap; the pair
that disagrees most with the others (by more than MAX_PAIR_RESIDUAL frames) is dropped and the
solve repeated, so one wrong pair cannot bend the timeline. Cycle errors (a -> b -> c against
a -> c) are reported for every triangle of used pairs.

Trajectories (3D logs of the filmed object on their own clocks, camsync.trajectory3d) join the
timeline as nodes after the cameras: every camera is synchronized with every log
(camsync.synchronize_3d), and those links count as pairs, so that a camera seen by no other
camera but synced to a log still gets a place.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from itertools import combinations

import numpy as np

from .camera import Camera
from .clock import Clock, on_clock
from .options import given_fps
from .parallel import map_pairs
from .phases import log
from .selection import MAX_ROUNDS, MIN_LINKS, covisibility, needed_pairs, resolve_selection, spanning_pairs
from .result import JSON_SCHEMA_VERSION, finite_or_none
from .result3d import Sync3DResult
from .sync import SyncResult, inlier_or_all, synchronize
from .sync3d import synchronize_3d
from .tracks import Tracks
from .trajectory3d import Trajectory3D

MAX_PAIR_RESIDUAL = 2.0  # frames of the pair's camera b at the middle of its overlap
BETA_STD_FLOOR = 0.5  # frames: the pairwise standard errors are optimistic (unmodelled effects)


@dataclass
class PairLink:
    a: int
    b: int
    result: SyncResult | Sync3DResult  # b a trajectory: its time k = rho * frame + beta
    middle: float  # camera-a frame at the middle of the overlap
    used: bool = False  # in the final global solve
    residual: float = float("nan")  # frames of camera b, global timeline minus pair estimate, at middle
    seconds: float = float("nan")  # wall time of the pair's synchronize, in the process that ran it


@dataclass
class NetworkResult:
    """Camera k's frame = rho[k] * t + beta[k], t in frames of the reference camera; the nodes
    from n_cameras on are trajectories (their time = rho[k] * t + beta[k])."""

    rho: np.ndarray  # NaN for a camera the timeline does not place (see unplaced_reason)
    beta: np.ndarray
    reliable: np.ndarray  # per camera: placed, connected to the reference through reliable, consistent pairs
    reference: int
    pairs: list[PairLink]
    cycle_errors: list[tuple[tuple[int, int, int], float]] = field(default_factory=list)
    names: list[str] = field(default_factory=list)
    selection: str = "all"  # which pairs were synchronized: "all", "spanning" or "given"
    evidence: np.ndarray | None = None  # the spanning selection's co-visibility evidence, (n, n)
    n_cameras: int | None = None  # None: every node is a camera
    clocks: list[Clock | None] = field(default_factory=list)  # per node: frames = clock frames (None: no rate)
    reference_frame: float = 0.0  # the reference camera's median sample frame: where clocks are quoted

    def clock_mapping(self, k: int) -> tuple[float, float] | None:
        """(rate, offset_seconds) of camera k's clock against the reference camera's:
        t_k = rate * t_ref + offset_seconds, in seconds on each clock (None when unplaced or
        without both frame rates)."""
        reference = self.clocks[self.reference] if self.reference < len(self.clocks) else None
        clock = self.clocks[k] if k < len(self.clocks) else None
        if reference is None or clock is None or not self.reliable[k]:
            return None
        rate = self.rho[k] * reference.fps / clock.fps
        offset = (self.rho[k] * reference.origin + self.beta[k] - clock.origin) / clock.fps
        return float(rate), float(offset)

    @property
    def reference_time(self) -> float | None:
        """The reference camera's clock at the reference instant (its median sample frame), seconds."""
        clock = self.clocks[self.reference] if self.reference < len(self.clocks) else None
        return None if clock is None else float(clock.seconds(self.reference_frame))

    def offset_at_reference(self, k: int) -> tuple[float, float] | None:
        """(t_ref, t_k - t_ref) in seconds at the reference instant: the reference camera's clock
        there and camera k's offset from it, None when unplaced or without both frame rates
        (docs/CONVENTIONS.md)."""
        clock, t_ref = self.clock_mapping(k), self.reference_time
        if clock is None or t_ref is None:
            return None
        return t_ref, clock[0] * t_ref + clock[1] - t_ref

    def _clock_fields(self, k: int) -> dict:
        """Camera k's clock against the reference camera's at the reference instant, seconds:
        t_k = t_ref + offset_seconds there, and dt_k / dt_ref."""
        clock, at = self.clock_mapping(k), self.offset_at_reference(k)
        return {"offset_seconds": None if at is None else at[1], "rate": None if clock is None else clock[0]}

    def to_dict(self) -> dict:
        """The documented JSON object (docs/JSON.md, "network")."""
        return {
            "schema_version": JSON_SCHEMA_VERSION,
            "kind": "network",
            "reference": self.reference,
            "reference_instant": {"frame": self.reference_frame, "time": self.reference_time},
            "time_model": "camera k frame (a trajectory's time) = rho * t + beta, t in frames of the reference camera",
            "cameras": [{"name": self.name(k), "rho": finite_or_none(self.rho[k]), "beta": finite_or_none(self.beta[k]),
                         "reliable": bool(self.reliable[k]), "unplaced": self.unplaced_reason(k),
                         "trajectory": self.is_trajectory(k), **self._clock_fields(k)}
                        for k in range(len(self.rho))],
            "pairs": [dict(p.result.to_dict(), a=p.a, b=p.b, used=p.used, residual=finite_or_none(p.residual),
                           seconds=finite_or_none(p.seconds))
                      for p in self.pairs],
            "cycle_errors": [{"cameras": list(c), "frames": e} for c, e in self.cycle_errors],
            "selection": self.selection,
        }

    def is_trajectory(self, k: int) -> bool:
        return self.n_cameras is not None and k >= self.n_cameras

    def mapping(self, a: int, b: int) -> tuple[float, float]:
        """(rho, beta) with camera-a frame i <-> camera-b frame rho * i + beta."""
        rho = self.rho[b] / self.rho[a]
        return float(rho), float(self.beta[b] - rho * self.beta[a])

    def pair(self, a: int, b: int) -> PairLink | None:
        return next((p for p in self.pairs if (p.a, p.b) == (a, b)), None)

    def name(self, k: int) -> str:
        return self.names[k] if k < len(self.names) else f"cam{k}"

    def unplaced_reason(self, k: int) -> str | None:
        """Why camera k has no place on the timeline (None: it has one)."""
        if self.reliable[k]:
            return None
        pairs = [p for p in self.pairs if k in (p.a, p.b)]
        if not any(p.result.reliable for p in pairs):
            return f"none of its {len(pairs)} pairs is reliable"
        return "its reliable pairs do not reach the reference camera's group, or disagree with the timeline"

    def summary(self) -> str:
        lines = [f"reference camera {self.reference}; camera k frame = rho_k * t + beta_k"]
        for k in range(len(self.rho)):
            if self.reliable[k]:
                clock, at = self.clock_mapping(k), self.offset_at_reference(k)
                seconds = "" if clock is None else f"  offset {at[1]:+10.4f} s  rate {clock[0]:.6f}"
                lines.append(f"  {k} {self.name(k):<24} rho {self.rho[k]:.6f}  beta {self.beta[k]:+10.2f}{seconds}  reliable")
            else:
                lines.append(f"  {k} {self.name(k):<24} unplaced: {self.unplaced_reason(k)}")
        used, n = sum(p.used for p in self.pairs), len(self.rho)
        lines.append(f"pairs: {used} used of {len(self.pairs)} synchronized "
                     f"({sum(p.result.reliable for p in self.pairs)} reliable; {self.selection} of {n * (n - 1) // 2})")
        if self.cycle_errors:
            worst = max(e for _, e in self.cycle_errors)
            lines.append(f"cycle errors: {len(self.cycle_errors)} triangles, worst {worst:.2f} frames")
        return "\n".join(lines)


def inlier_frames(result: SyncResult | Sync3DResult) -> np.ndarray:
    """Camera 1's (the camera's) frames of the result's inliers (all its frames when there are none)."""
    frames = result.rows[:, 0] if isinstance(result, Sync3DResult) else result.pair.cam1.frames
    return inlier_or_all(frames, result.inliers)


def _solve(n: int, links: list[PairLink], reference: int):
    """Weighted least squares for (log rho_k) then beta_k over the given links."""
    weights = np.array([1.0 / (BETA_STD_FLOOR**2 + np.nan_to_num(p.result.beta_std, nan=1.0) ** 2) for p in links])
    unknowns = [k for k in range(n) if k != reference]
    column = {k: c for c, k in enumerate(unknowns)}
    A = np.zeros((len(links), len(unknowns)))
    y = np.array([np.log(p.result.rho) for p in links])
    for r, p in enumerate(links):  # log rho_ab = l_b - l_a
        if p.b in column:
            A[r, column[p.b]] += 1
        if p.a in column:
            A[r, column[p.a]] -= 1
    w = np.sqrt(weights)[:, None]
    logs = np.zeros(n)
    logs[unknowns] = np.linalg.lstsq(A * w, y * w[:, 0], rcond=None)[0]
    rho = np.exp(logs)
    # At camera-a frame m: j = (rho_b / rho_a) (m - beta_a) + beta_b. Divided by rho_b it is
    # u_b - u_a = (j - (rho_b / rho_a) m) / rho_b with u_k = beta_k / rho_k: every row in frames
    # of the reference, so no pair outweighs the others by its cameras' frame rates.
    B = np.zeros((len(links), len(unknowns)))
    z = np.zeros(len(links))
    for r, p in enumerate(links):
        z[r] = (p.result.mapping(p.middle) - rho[p.b] / rho[p.a] * p.middle) / rho[p.b]
        if p.b in column:
            B[r, column[p.b]] += 1
        if p.a in column:
            B[r, column[p.a]] -= 1
    u = np.zeros(n)
    u[unknowns] = np.linalg.lstsq(B * w, z * w[:, 0], rcond=None)[0]
    return rho, u * rho


def _connected(n: int, links: list[PairLink], reference: int) -> np.ndarray:
    reached = np.zeros(n, bool)
    reached[reference] = True
    changed = True
    while changed:
        changed = False
        for p in links:
            if reached[p.a] != reached[p.b]:
                reached[p.a] = reached[p.b] = changed = True
    return reached


def choose_reference(n: int, links: list[PairLink], nodes: int | None = None) -> int:
    """The camera (of the first n nodes) in the largest group joined by reliable pairs, with the
    most reliable pairs."""
    nodes = n if nodes is None else nodes
    reliable = [p for p in links if p.result.reliable]
    degree = np.bincount([k for p in reliable for k in (p.a, p.b)], minlength=nodes)
    group = [int(_connected(nodes, reliable, k).sum()) for k in range(n)]
    return max(range(n), key=lambda k: (group[k], degree[k], -k))


def confirmed_links(links: list[PairLink]) -> list[PairLink]:
    """The links of at least one triangle whose cycle error is at most MAX_PAIR_RESIDUAL frames:
    two wrong pairs rarely agree with a third."""
    by_pair = {(p.a, p.b): p for p in links}
    neighbours: dict[int, set[int]] = {}
    for a, b in by_pair:
        neighbours.setdefault(a, set()).add(b)
        neighbours.setdefault(b, set()).add(a)
    confirmed = set()
    for a, c in by_pair:
        for b in neighbours[a] & neighbours[c]:
            if _cycle_error(by_pair, a, b, c) <= MAX_PAIR_RESIDUAL:
                confirmed |= {(a, c), tuple(sorted((a, b))), tuple(sorted((b, c)))}
    return [p for p in links if (p.a, p.b) in confirmed]


def _cycle_error(by_pair: dict, a: int, b: int, c: int) -> float:
    """|a -> b -> c minus a -> c| in frames of c, at the middle of the a-c overlap (a < c; b any
    other camera)."""
    ac = by_pair[(a, c)]
    ab, bc = by_pair[tuple(sorted((a, b)))], by_pair[tuple(sorted((b, c)))]
    return float(abs(_map(bc, b, _map(ab, a, ac.middle)) - ac.result.mapping(ac.middle)))


def _map(link: PairLink, source: int, frame: float) -> float:
    """A frame of camera `source` mapped through the link to its other camera."""
    if source == link.a:
        return link.result.mapping(frame)
    return (frame - link.result.beta) / link.result.rho


def solve_timeline(n: int, links: list[PairLink], reference: int = 0, min_links: int = 1):
    """The global timeline from pairwise links: (rho, beta, reliable per camera), marking links used.
    The reliable links that some consistent triangle confirms come first; a camera none of whose
    links is confirmed is placed by its unconfirmed ones where they all agree with the timeline and
    there are at least min_links of them (a single pair checks nothing: min_links 2 leaves such a
    camera unplaced)."""
    reliable = [p for p in links if p.result.reliable]
    confirmed = confirmed_links(reliable)
    touched = {k for p in confirmed for k in (p.a, p.b)}
    active = confirmed + [p for p in reliable if p not in confirmed and not {p.a, p.b} <= touched]
    rho, beta, reached, component = _solve_links(n, links, active, reference)
    placed = [p for p in reliable if reached[p.a] and reached[p.b]]
    disagreeing = {k for p in placed if abs(p.residual) > MAX_PAIR_RESIDUAL for k in (p.a, p.b)}
    links_of = np.bincount([k for p in placed for k in (p.a, p.b)], minlength=n)
    doubtful = {k for k in range(n) if reached[k] and (k in disagreeing or links_of[k] < min_links)}
    doubtful -= touched | {reference}
    if doubtful:
        active = [p for p in active if not {p.a, p.b} & doubtful]
        rho, beta, reached, component = _solve_links(n, links, active, reference)
    for p in links:
        p.used = p in component
        if not (reached[p.a] and reached[p.b]):
            p.residual = float("nan")  # against a camera the timeline does not place
    rho[~reached], beta[~reached] = np.nan, np.nan  # unplaced: no number to invent
    return rho, beta, reached


def _solve_links(n: int, links: list[PairLink], active: list[PairLink], reference: int):
    """The timeline from the active links, the worst dropped while it disagrees by more than
    MAX_PAIR_RESIDUAL: (rho, beta, reached, the links used); every link's residual set."""
    active = list(active)
    while True:
        reached = _connected(n, active, reference)
        component = [p for p in active if reached[p.a] and reached[p.b]]
        rho, beta = _solve(n, component, reference) if component else (np.ones(n), np.zeros(n))
        for p in links:
            ratio = rho[p.b] / rho[p.a]
            p.residual = float(ratio * (p.middle - beta[p.a]) + beta[p.b] - p.result.mapping(p.middle))
        worst = max(component, key=lambda p: abs(p.residual) / rho[p.b], default=None)
        # Cameras joined by a single link cannot be checked against anything: keep such links.
        if worst is None or abs(worst.residual) <= MAX_PAIR_RESIDUAL or len(component) <= n - 1:
            return rho, beta, reached, component
        active.remove(worst)


def cycle_errors(links: list[PairLink]) -> list[tuple[tuple[int, int, int], float]]:
    """|a -> b -> c minus a -> c| in frames of c, at the middle of the a-c overlap, per triangle."""
    by_pair = {(p.a, p.b): p for p in links if p.used}
    return [((a, b, c), _cycle_error(by_pair, a, b, c))
            for a, b, c in combinations(sorted({k for pair in by_pair for k in pair}), 3)
            if {(a, b), (b, c), (a, c)} <= by_pair.keys()]


def _sync_pair(job) -> tuple[SyncResult, float]:
    """One pair's synchronize and its wall time (top level, so that process pools and Dask can ship it)."""
    tracks_a, tracks_b, camera_a, camera_b, options = job
    start = time.perf_counter()
    result = synchronize(tracks_a, tracks_b, camera1=camera_a, camera2=camera_b, **options)
    return result, time.perf_counter() - start


def _sync_log(job) -> tuple[Sync3DResult, float]:
    """One camera's synchronize_3d against a trajectory, and its wall time."""
    tracks, trajectory, camera, fps, seed = job
    start = time.perf_counter()
    result = synchronize_3d(tracks, trajectory, camera=camera, fps=fps, seed=seed)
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


def synchronize_network(cams, *, fps=None, cameras: list[Camera] | None = None, model: str = "F",
                        reference: int | None = None, seed: int = 0, scheduler=None, workers: int | None = None,
                        names: list[str] | None = None, progress=None, pairs="auto", trajectories=None,
                        trajectory_names: list[str] | None = None, **options) -> NetworkResult:
    """Synchronize N cameras (and trajectory logs) on one timeline.

    Every pair (a < b) runs camsync.synchronize with seed + its index among all pairs (whichever
    are synchronized), in parallel; camera k's frame is then rho[k] * t + beta[k], t the frames of
    the reference camera.

    Parameters
    ----------
    cams : list of camsync.Tracks or arrays
        N cameras' tracks; timed tracks (videos) are placed by their clock frames (camsync.clock).
    fps : list of float, optional
        N nominal frame rates (default: from cameras).
    cameras : list of camsync.Camera, optional
        N calibrations for undistortion.
    model : "F" or "H"
    reference : int, optional
        The camera whose frames are the timeline; None picks the camera with the most reliable
        pairs in the largest connected group, so one bad camera cannot sink the rest.
    seed : int
    scheduler : str or dask.distributed.Client, optional
        None: a local process pool of `workers` processes (1: in this process); a Dask scheduler
        address or client runs the pairs on that cluster, with identical results for the same seeds.
    workers : int, optional
    names : list of str, optional
    progress : callable, optional
        progress(done, total) as pairs finish.
    pairs : "auto", "all", "spanning" or a list of (a, b)
        "all": every pair; "spanning": a spanning set with redundancy from co-visibility evidence,
        pairs added where a camera is reached once or cycles disagree (camsync.selection); "auto":
        all up to camsync.selection.MAX_ALL_PAIRS cameras, else spanning.
    trajectories : list, optional
        3D logs of the filmed object (camsync.Trajectory3D, paths or arrays): nodes N, N + 1, ...
        of the timeline, each synchronized with every camera (camsync.synchronize_3d).
    trajectory_names : list of str, optional
    **options
        Passed to camsync.synchronize.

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
    cams = [Tracks.coerce(c, f"camera {k}") for k, c in enumerate(cams)]
    if cameras is not None and len(cameras) != n:
        raise ValueError(f"got {len(cameras)} cameras for {n} tracks")
    if fps is not None and len(fps) != n:
        raise ValueError(f"got {len(fps)} frame rates for {n} cameras")
    if reference is not None and not 0 <= reference < n:
        raise ValueError(f"reference must be a camera index in [0, {n}), got {reference}")
    cameras = cameras or [None] * n
    cams, fps, clocks = _on_clocks(cams, fps, cameras)
    selection = resolve_selection(pairs, n)
    index = {pair: k for k, pair in enumerate(combinations(range(n), 2))}

    def synchronized(chosen: list[tuple[int, int]]) -> list[PairLink]:
        jobs = []
        for a, b in chosen:
            pair_options = dict(options, model=model, seed=seed + index[(a, b)])  # the same seed whatever the selection
            if fps is not None:
                pair_options.update(fps1=fps[a], fps2=fps[b])
            jobs.append((cams[a], cams[b], cameras[a], cameras[b], pair_options))
        results = map_pairs(_sync_pair, jobs, scheduler=scheduler, workers=workers, progress=progress)
        for (a, b), (r, seconds) in zip(chosen, results):
            log.info("pair %d-%d: beta %+.3f, rho %.6f, %s in %.2f s", a, b, r.beta, r.rho,
                     "reliable" if r.reliable else "unreliable", seconds)
        return [PairLink(a, b, r, float(np.median(inlier_frames(r))), seconds=seconds)
                for (a, b), (r, seconds) in zip(chosen, results)]

    evidence = None
    if selection == "spanning":
        evidence = covisibility(cams, fps)
        links = synchronized(spanning_pairs(evidence))
        for _ in range(MAX_ROUNDS):
            solve_timeline(n, links, choose_reference(n, links) if reference is None else reference, MIN_LINKS)
            extra = needed_pairs(n, links, evidence)
            if not extra:
                break
            links = sorted(links + synchronized(extra), key=lambda p: (p.a, p.b))
    else:
        links = synchronized(list(index) if selection == "all" else selection)
    logs = [Trajectory3D.coerce(t, f"trajectory {k}") for k, t in enumerate(trajectories or [])]
    if logs:
        logged = [(c, k) for c in range(n) for k in range(len(logs))]
        jobs = [(cams[c], logs[k], cameras[c], None if fps is None else fps[c], seed + len(index) + m)
                for m, (c, k) in enumerate(logged)]
        results = map_pairs(_sync_log, jobs, scheduler=scheduler, workers=workers, progress=progress)
        for (c, k), (r, seconds) in zip(logged, results):
            log.info("camera %d against trajectory %d: %s in %.2f s", c, k, "reliable" if r.reliable else "unreliable",
                     seconds)
        links += [PairLink(c, n + k, r, float(np.median(inlier_frames(r))), seconds=seconds)
                  for (c, k), (r, seconds) in zip(logged, results)]
    nodes = n + len(logs)
    reference = choose_reference(n, links, nodes) if reference is None else reference
    rho, beta, reliable = solve_timeline(nodes, links, reference, MIN_LINKS if selection == "spanning" else 1)
    names = names or [getattr(c, "name", f"cam{k}") if c else f"cam{k}" for k, c in enumerate(cameras)]
    names = list(names) + (list(trajectory_names) if trajectory_names else [log.name for log in logs])
    return NetworkResult(rho, beta, reliable, reference, links, cycle_errors(links), names,
                         selection if isinstance(selection, str) else "given", evidence,
                         n if logs else None, clocks + [None] * len(logs), float(np.median(cams[reference].frames)))
