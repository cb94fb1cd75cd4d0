"""A fixed model scored against camera 2 at a mapping j = rho * i + beta, and the time contrast.

A model fitted at the right shift loses its moving inliers when camera 2's points are taken a few
frames earlier or later; a hovering or degenerate stretch keeps them at any shift. The time
contrast of (model, beta) compares the inlier count at beta with the larger count at beta +- delta,
the same model scored on a fixed footing (every camera-1 sample that overlaps, no refit), so that
a ratio on a tiny overlap or a motionless stretch cannot pass for a synchronization.

The refit contrast asks the same with the model refitted at beta +- delta (a classical RANSAC at
that mapping): where some other model explains the samples as well a few frames away (slow or
straight motion that any shift slides along), time is not observable, whatever the fixed model
says.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..tracks.container import Tracks
from ..tracks.curve import TrackCurve, correspondences, curve_points
from .models import errors

# delta moves camera 2's median point by this many thresholds (clipped to [1, max_delta] frames).
DELTA_THRESHOLDS = 4.0


@dataclass
class TimeContrast:
    inliers: int  # at beta
    shifted_inliers: int  # the larger count at beta +- delta
    n_overlap: int
    delta: float

    @property
    def excess(self) -> int:
        """Inliers that depend on time: at beta minus delta frames away."""
        return self.inliers - self.shifted_inliers

    @property
    def ratio(self) -> float:
        """inliers / shifted_inliers: 1 when time does not matter."""
        return self.inliers / max(self.shifted_inliers, 1)


def sample_masks(cam1: Tracks, curves: list[TrackCurve], matrix, beta: float, rho: float, threshold: float,
                 error: str) -> tuple[np.ndarray, np.ndarray]:
    """Over camera 1's samples (tracks concatenated): (inlier of a fixed model with camera 2 at
    j = rho * i + beta, camera 2 has a curve at j)."""
    points, valid = curve_points(curves, cam1.track_ids, rho * cam1.frames + beta)
    return valid & (errors(matrix, cam1.points, points, error) < threshold), valid


def inlier_mask(cam1: Tracks, curves: list[TrackCurve], matrix, beta: float, rho: float, threshold: float,
                error: str) -> np.ndarray:
    return sample_masks(cam1, curves, matrix, beta, rho, threshold, error)[0]


def inliers_at(cam1: Tracks, curves: list[TrackCurve], matrix, beta: float, rho: float, threshold: float,
               error: str) -> tuple[int, int]:
    """(inliers, overlap) of a fixed model with camera 2 taken at j = rho * i + beta."""
    inliers, overlap = sample_masks(cam1, curves, matrix, beta, rho, threshold, error)
    return int(inliers.sum()), int(overlap.sum())


def median_speed(cam1: Tracks, curves: list[TrackCurve], beta: float, rho: float) -> float:
    """Median image speed of camera 2 (px per frame) over the overlap."""
    data = correspondences(cam1, curves, beta, rho, 1.0)
    return float(np.median(np.linalg.norm(data.v, axis=1))) if len(data) else 0.0


def time_step(speed: float, threshold: float, max_delta: float) -> float:
    """delta: the shift that moves camera 2's median point by DELTA_THRESHOLDS thresholds, in [1, max_delta]."""
    return float(np.clip(DELTA_THRESHOLDS * threshold / max(speed, 1e-9), 1.0, max_delta))


def time_contrast(cam1: Tracks, curves: list[TrackCurve], matrix, beta: float, rho: float, *, threshold: float,
                  error: str, max_delta: float = 16.0, speed: float | None = None,
                  delta: float | None = None) -> TimeContrast:
    """speed: camera 2's median_speed at (beta, rho) when the caller has it; delta: the shift to
    compare with (default: the time_step of that speed)."""
    if delta is None:
        speed = median_speed(cam1, curves, beta, rho) if speed is None else speed
        delta = time_step(speed, threshold, max_delta)
    inliers, n = inliers_at(cam1, curves, matrix, beta, rho, threshold, error)
    shifted = max(inliers_at(cam1, curves, matrix, beta + s * delta, rho, threshold, error)[0]
                  for s in (-1.0, 1.0))
    return TimeContrast(inliers, shifted, n, delta)


REFIT_ITERATIONS = 500  # of the classical RANSAC at each shifted mapping


def refit_inliers(cam1: Tracks, curves: list[TrackCurve], model: str, beta: float, rho: float, *,
                  threshold: float, error: str, seed: int = 0) -> int:
    """Inliers of the best classical model (7-point F or 4-point H, no time shift) refitted with
    camera 2 at j = rho * i + beta, counted over every camera-1 sample that overlaps."""
    from .robust import ransac, ransac_options

    data = correspondences(cam1, curves, beta, rho, 1.0)
    if len(data) < 8:
        return 0
    fit = ransac(data, solver="f_7pt" if model == "F" else "h_4pt", beta0=beta, d=1.0, error=error,
                 options=ransac_options(threshold=threshold, seed=seed, max_iterations=REFIT_ITERATIONS))
    if fit.matrix is None:
        return 0
    return inliers_at(cam1, curves, fit.matrix, beta, rho, threshold, error)[0]
