"""A large network: many cameras spread along the path of one object over a wide area, each seeing
it for a short stretch of its recording, so that each camera shares its view with a few others."""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline

from ..tracks.container import Tracks
from .scenes import NetworkScene, _corrupt, _look_at, _project

PATH_SPEED = 0.06  # m per frame of the reference clock (30 fps): ~6.5 km/h
CAMERA_DISTANCE = (30.0, 45.0)  # m from the point of the path each camera looks at
WIGGLE_STEP = 40.0  # frames between the path's random offsets
WIGGLE_SIZE = np.array([5.0, 3.0, 5.0])  # m: the largest offset along x, y (up), z


def _area_path(rng: np.random.Generator, duration: float):
    """A smooth open path over duration frames at about PATH_SPEED m per frame, about 4 m above
    the ground, with a random wiggle of a few metres in every direction: a cubic spline through
    random offsets every WIGGLE_STEP frames (turns, climbs, speed changes, never periodic: a motion
    that repeats itself shifted in space fits a two-view geometry at the wrong time shift too)."""
    length = PATH_SPEED * duration
    frequencies = rng.uniform(0.5, 3.0, (4, 2)) * 2 * np.pi / duration
    phases = rng.uniform(0, 2 * np.pi, (4, 2))
    amplitudes = rng.uniform(0.1, 0.25, (4, 2)) * length / np.arange(1, 5)[:, None]
    knots = np.arange(-WIGGLE_STEP, duration + 2 * WIGGLE_STEP, WIGGLE_STEP)
    wiggle = CubicSpline(knots, rng.uniform(-1, 1, (len(knots), 3)) * WIGGLE_SIZE)

    def path(t):
        t = np.asarray(t, dtype=float)
        ground = (amplitudes[None] * np.sin(frequencies[None] * t[:, None, None] + phases[None])).sum(axis=1)
        return np.column_stack([ground[:, 0], np.full(len(t), 4.0), ground[:, 1]]) + wiggle(t)

    return path


def make_area_network(n_cameras: int = 100, recording: int = 1500, *, spacing: float = 60.0, fps=None,
                      noise: float = 0.5, outlier_ratio: float = 0.05, seed: int | None = None) -> NetworkScene:
    """n_cameras (1000x1000 px, focal 1000 px) along one object's path: camera k looks at the path
    where the object is at reference time ~spacing * k (cameras in random order), from 15-25 m in
    a random direction, and records `recording` frames at its fps (default 30) starting at a random
    time up to half a recording before; it sees the object where it projects inside the image.
    The truth: camera k's frame = rho[k] * t + beta[k], t in camera 0's frames."""
    rng = np.random.default_rng(seed)
    fps = [30.0] * n_cameras if fps is None else [float(f) for f in fps]
    if len(fps) != n_cameras:
        raise ValueError(f"got {len(fps)} frame rates for {n_cameras} cameras")
    duration = spacing * n_cameras + 2 * recording
    path = _area_path(rng, duration)
    K = np.array([[1000.0, 0, 500], [0, 1000.0, 500], [0, 0, 1]])
    looks = recording + spacing * rng.permutation(n_cameras) + rng.uniform(-0.3, 0.3, n_cameras) * spacing
    cams, starts = [], []
    for k in range(n_cameras):
        target = path([looks[k]])[0]
        angle = rng.uniform(0, 2 * np.pi)
        offset = np.array([np.cos(angle), rng.uniform(0.05, 0.3), np.sin(angle)])
        R, t = _look_at(target + rng.uniform(*CAMERA_DISTANCE) * offset / np.linalg.norm(offset), target)
        rate = fps[k] / 30.0  # camera frames per reference frame
        start = looks[k] - rng.uniform(0.2, 0.8) * recording / rate
        frames = np.arange(recording, dtype=float)
        X = path(start + frames / rate)
        depth = (X @ R.T + t)[:, 2]
        x = _project(K, R, t, X)
        seen = (depth > 1.0) & (x >= 0).all(axis=1) & (x < 1000).all(axis=1)
        x = x[seen]
        _corrupt(rng, x, noise, outlier_ratio)
        cams.append(Tracks(np.column_stack([frames[seen], x]), f"cam{k}"))
        starts.append(start)
    # Camera k's frame j shows reference time start_k + j / rate_k; in camera 0's frames t,
    # reference time = start_0 + t / rate_0, so j = rate_k / rate_0 * t + rate_k * (start_0 - start_k).
    rates = np.array(fps) / 30.0
    rho = rates / rates[0]
    beta = rates * (starts[0] - np.array(starts))
    return NetworkScene(cams, rho, beta, fps)
