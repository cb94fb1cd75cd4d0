"""A camera filming an object whose 3D trajectory is logged on the log's own clock: a drone flying
between random waypoints of a ~40 m box (minimum-jerk legs at 3-8 m/s, hovering 0-3 s at each),
a 1000x1000 px camera 60-90 m away, a log at its own rate with gaps and position noise, a known
mapping.

The camera's frame i sees the object at the log's time k = rho * i + beta (docs/CONVENTIONS.md,
"Trajectories"), rho = log_rate / fps: k counts log samples.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry.camera import Camera
from ..log3d.trajectory3d import Trajectory3D
from ..tracks.container import Tracks
from .scenes import _corrupt, _look_at

SIZE = 1000  # px, square image
BOX = np.array([40.0, 15.0, 40.0])  # m: the waypoints' box (y up to down: 15 m of altitude)


def waypoint_flight(rng: np.random.Generator, duration: float):
    """position(seconds) of a flight through random waypoints: each leg a minimum-jerk move at
    3-8 m/s on average, a hover of 0-3 s after it; it covers [0, duration]."""
    starts, points, ends = [0.0], [rng.uniform(-0.5, 0.5, 3) * BOX], []
    while starts[-1] < duration:
        target = rng.uniform(-0.5, 0.5, 3) * BOX
        move = np.linalg.norm(target - points[-1]) / rng.uniform(3.0, 8.0)
        ends.append(starts[-1] + max(move, 0.5))
        starts.append(ends[-1] + rng.uniform(0.0, 3.0))
        points.append(target)
    starts, ends, points = np.array(starts[:-1]), np.array(ends), np.array(points)

    def position(seconds):
        seconds = np.asarray(seconds, dtype=float)
        leg = np.clip(np.searchsorted(starts, seconds, side="right") - 1, 0, len(ends) - 1)
        tau = np.clip((seconds - starts[leg]) / (ends[leg] - starts[leg]), 0.0, 1.0)
        s = tau**3 * (10 - 15 * tau + 6 * tau**2)
        return points[leg] + s[:, None] * (points[leg + 1] - points[leg])

    return position


@dataclass
class LoggedScene:
    tracks: Tracks  # the camera's samples, rows [frame, x, y] (in view only)
    trajectory: Trajectory3D  # the log: samples k, points in metres
    camera: Camera  # K and fps
    R: np.ndarray  # world -> camera rotation: X_c = R X + t
    t: np.ndarray
    rho: float
    beta: float


def make_logged_scene(n_frames: int = 3000, *, fps: float = 30.0, log_rate: float = 10.0, beta: float | None = None,
                      noise: float = 0.5, outlier_ratio: float = 0.1, log_noise: float = 0.02, gaps: int = 3,
                      line: bool = False, seed: int | None = None) -> LoggedScene:
    """noise: pixel noise; outlier_ratio: share of samples replaced by random image points;
    log_noise: metres of noise on the logged positions; gaps: gaps of 2-5 s cut out of the log;
    line: the object flies a straight line at 4 m/s (time and pose are then not observable
    together); beta: log samples at camera frame 0 (default: a draw that keeps the log covering
    the recording)."""
    return make_logged_cameras([beta], n_frames, fps=fps, log_rate=log_rate, noise=noise, outlier_ratio=outlier_ratio,
                               log_noise=log_noise, gaps=gaps, line=line, seed=seed)[0]


def make_logged_cameras(betas, n_frames: int = 3000, *, fps: float = 30.0, log_rate: float = 10.0,
                        noise: float = 0.5, outlier_ratio: float = 0.1, log_noise: float = 0.02, gaps: int = 3,
                        line: bool = False, seed: int | None = None) -> list[LoggedScene]:
    """Cameras filming one logged flight from different places, camera c starting at the log's
    sample betas[c] (None: drawn); the other parameters as make_logged_scene's. Every scene holds
    the same trajectory."""
    rng = np.random.default_rng(seed)
    rho = log_rate / fps
    duration = n_frames / fps
    betas = [float(rng.uniform(2.0, 10.0) * log_rate) if b is None else float(b) for b in betas]
    direction = rng.standard_normal(3)
    direction /= np.linalg.norm(direction)
    flight = waypoint_flight(rng, duration + 20.0 + max(betas) / log_rate)

    def path(seconds):
        if line:
            return np.outer(np.asarray(seconds) * 4.0 - 2.0 * duration, direction)
        return flight(seconds)

    # The log covers the recordings and more, on its own time: k samples at k / log_rate seconds.
    k = np.arange(0.0, np.ceil((duration + 20.0) * log_rate + max(betas)))
    keep = np.ones(len(k), bool)
    for _ in range(gaps):
        start = rng.uniform(0, len(k))
        keep[(k >= start) & (k < start + rng.uniform(2.0, 5.0) * log_rate)] = False
    k = k[keep]
    trajectory = Trajectory3D(k, path(k / log_rate) + log_noise * rng.standard_normal((len(k), 3)), "log")
    scenes = []
    for beta in betas:
        X = path((rho * np.arange(n_frames) + beta) / log_rate)
        tracks, camera, R, t = _film(rng, X, fps, noise, outlier_ratio)
        scenes.append(LoggedScene(tracks, trajectory, camera, R, t, rho, beta))
    return scenes


def _film(rng: np.random.Generator, X: np.ndarray, fps: float, noise: float, outlier_ratio: float):
    """A camera 60-90 m from the middle of the path X (one point per frame), from a little below
    as from the ground: its samples in view, the Camera, R and t."""
    centre = X.mean(axis=0)
    view = rng.standard_normal(3)
    view[1] = -abs(view[1]) * 0.3
    view /= np.linalg.norm(view)
    R, t = _look_at(centre + rng.uniform(60.0, 90.0) * view, centre)
    centre_px = (SIZE - 1) / 2  # pixel centres at integers
    K = np.array([[1000.0, 0.0, centre_px], [0.0, 1000.0, centre_px], [0.0, 0.0, 1.0]])
    y = (X @ R.T + t) @ K.T
    x = y[:, :2] / y[:, 2:]
    _corrupt(rng, x, noise, outlier_ratio)
    visible = (x >= 0).all(axis=1) & (x < SIZE).all(axis=1) & (y[:, 2] > 0)
    frames = np.arange(len(X), dtype=float)
    tracks = Tracks(np.column_stack([frames, x])[visible], "camera")
    return tracks, Camera(K, fps=fps, resolution=(SIZE, SIZE)), R, t
