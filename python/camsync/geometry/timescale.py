"""The time scale rho: common frame-rate ratios, and refinement from local shifts.

A nominal rho (from the fps) that is off by 0.1 % drifts 10 frames over 10 000 frames, enough to
push most of the overlap out of the inliers. refine_timescale keeps the model fixed (the cameras
are static, so F or H holds at every time), finds the best local shift in windows along camera 1's
overlap, and fits the line j = rho * i + beta through them robustly.
"""

from __future__ import annotations

from itertools import product

import numpy as np

from ..tracks.container import Tracks
from ..tracks.curve import TrackCurve, correspondences
from .models import errors

COMMON_FPS = (24.0, 25.0, 29.97, 30.0, 50.0, 59.94, 60.0)
N_WINDOWS = 8
OFFSET_STEP = 0.5  # frames of camera 2
MIN_WINDOW_INLIERS = 10
MAX_RELATIVE_CHANGE = 0.01
MAX_SAMPLES = 3000  # camera-1 samples used (evenly thinned beyond)


def common_ratios(tolerance: float = 3e-3) -> list[float]:
    """fps2 / fps1 over every pair of common frame rates; ratios closer than tolerance (e.g. 29.97
    and 30 fps) are one candidate, their mean, which the refinement of rho then corrects."""
    ratios = sorted(b / a for a, b in product(COMMON_FPS, repeat=2))
    clusters = [[ratios[0]]]
    for r in ratios[1:]:
        if r / clusters[-1][0] - 1 > tolerance:
            clusters.append([])
        clusters[-1].append(r)
    return [float(np.mean(c)) for c in clusters]


def local_shifts(cam1: Tracks, curves: list[TrackCurve], matrix, beta: float, rho: float, *, threshold: float,
                 error: str, max_offset: float, n_windows: int = N_WINDOWS):
    """Best offset of beta in each window of camera 1's overlap, with the model fixed, on a grid of
    OFFSET_STEP frames.

    Returns (window centres i, offsets, inlier counts at the best offset)."""
    offsets = np.arange(-max_offset, max_offset + OFFSET_STEP / 2, OFFSET_STEP)
    windows = _window_errors(cam1, curves, matrix, beta, rho, offsets, error, n_windows)
    if windows is None:
        return np.zeros(0), np.zeros(0), np.zeros(0, int)
    centres, window, e = windows
    inlier = e < threshold
    counts = np.stack([inlier[window == w].sum(axis=0) for w in range(n_windows)])
    # Smooth over neighbouring offsets: the peak of a noisy count is better centred.
    kernel = np.ones(5) / 5
    smooth = np.array([np.convolve(c, kernel, mode="same") for c in counts])
    best = smooth.argmax(axis=1)
    keep = counts[np.arange(n_windows), best] >= MIN_WINDOW_INLIERS
    return centres[keep], offsets[best][keep], counts[np.arange(n_windows), best][keep]


def local_optima(cam1: Tracks, curves: list[TrackCurve], matrix, beta: float, rho: float, *, threshold: float,
                 error: str, max_offset: float, step: float = 0.05, n_windows: int = N_WINDOWS):
    """The shift of each window of camera 1's overlap that minimises its robust cost (the sum of
    min(e^2, threshold^2), the model fixed), to a fraction of a frame, and its standard error from
    the cost's curvature there (the residual variance over the cost's second derivative, as a
    least-squares fit of the one offset; residuals of neighbouring samples are correlated, so the
    spread of the windows' shifts can exceed it).

    Returns (window centres i, offsets, standard errors, inlier counts at the offset)."""
    offsets = np.arange(-max_offset, max_offset + step / 2, step)
    windows = _window_errors(cam1, curves, matrix, beta, rho, offsets, error, n_windows)
    if windows is None:
        return np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0, int)
    centres, window, e = windows
    rows = []
    for w in range(n_windows):
        cost = np.minimum(e[window == w], threshold) ** 2
        total, counts = cost.sum(axis=0), (e[window == w] < threshold).sum(axis=0)
        k = int(np.clip(total.argmin(), 1, len(offsets) - 2))
        curvature = (total[k - 1] - 2 * total[k] + total[k + 1]) / step**2
        if counts[k] < MIN_WINDOW_INLIERS or not curvature > 0:
            continue
        shift = offsets[k] + step * (total[k - 1] - total[k + 1]) / (2 * (total[k - 1] - 2 * total[k] + total[k + 1]))
        variance = total[k] / max(counts[k] - 1, 1)  # px^2 per inlier residual
        rows.append((centres[w], shift, np.sqrt(2 * variance / curvature), counts[k]))
    if not rows:
        return np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0, int)
    centre, shift, std, count = (np.array(c) for c in zip(*rows))
    return centre, shift, std, count.astype(int)


def _window_errors(cam1, curves, matrix, beta, rho, offsets, error, n_windows):
    """Camera 1's overlap in n_windows windows of equal sample counts, and every sample's error at
    every offset of beta: (window centres, each sample's window, errors (samples, offsets)), or
    None when the overlap is too small for the windows."""
    cam1 = cam1.every(max(1, cam1.n_samples // MAX_SAMPLES))
    base = correspondences(cam1, curves, beta, rho, 1.0)
    if len(base) < n_windows * MIN_WINDOW_INLIERS:
        return None
    edges = np.quantile(base.frames, np.linspace(0, 1, n_windows + 1))
    window = np.clip(np.searchsorted(edges, base.frames, side="right") - 1, 0, n_windows - 1)
    # Every (sample, offset) pair at once: camera 2's point at rho * i + beta + offset.
    e = np.full((len(base), len(offsets)), np.inf)
    for k in np.unique(base.track):
        rows = np.flatnonzero(base.track == k)
        j = (rho * base.frames[rows] + beta)[:, None] + offsets[None, :]
        points, valid = curves[k](j.ravel())
        x1 = np.repeat(base.x1[rows], len(offsets), axis=0)
        e[rows] = np.where(valid, errors(matrix, x1, points, error), np.inf).reshape(j.shape)
    return (edges[:-1] + edges[1:]) / 2, window, e


def fit_line(x: np.ndarray, y: np.ndarray, weights: np.ndarray, scale: float, iterations: int = 10):
    """Robust weighted line y = a + b x (Tukey IRLS with the given residual scale); (a, b, inlier mask)."""
    w = weights.astype(float)
    a, b = float(np.median(y)), 0.0
    for _ in range(iterations):
        if (w > 0).sum() < 2:
            break
        design = np.column_stack([np.ones_like(x), x]) * np.sqrt(w)[:, None]
        a, b = np.linalg.lstsq(design, y * np.sqrt(w), rcond=None)[0]
        r = (y - a - b * x) / scale
        w = weights * np.where(np.abs(r) < 1, (1 - r**2) ** 2, 0.0)
    r = y - a - b * x
    return float(a), float(b), np.abs(r) < scale


def refine_timescale(cam1: Tracks, curves: list[TrackCurve], matrix, beta: float, rho: float, *,
                     threshold: float, error: str, max_offset: float) -> tuple[float, float, int]:
    """(rho, beta) from the line through the local shifts, and the number of windows that agree.

    Unchanged when fewer than 3 windows agree (too little to tell a drift), or when the line asks
    for more than MAX_RELATIVE_CHANGE: clocks drift by far less, such a line fits noise."""
    centres, offsets, counts = local_shifts(cam1, curves, matrix, beta, rho, threshold=threshold, error=error,
                                            max_offset=max_offset)
    if len(centres) < 3:
        return rho, beta, len(centres)
    middle = float(np.median(centres))
    a, b, agree = fit_line(centres - middle, offsets, np.sqrt(counts), scale=2.0)
    if agree.sum() < 3 or abs(b) > MAX_RELATIVE_CHANGE * rho:
        return rho, beta, int(agree.sum())
    return rho + b, beta + a - b * middle, int(agree.sum())
