"""The shift prior of a camera against a 3D trajectory: every time shift ranked at once.

As camsync.pair.prior does for two cameras, with the camera's projection in place of F: x x P X = 0 is
linear in P's 12 entries, and the moment matrix of its rows summed over the samples,
sum (|x|^2 I - x x^T) (x) X X^T, is a sum of products x_a x_b X_c X_d of the homogeneous
(normalised) image and trajectory points: 60 cross-correlations give it at every shift of the
trajectory's time k = rho * i + beta. Its smallest eigenvalue over the second smallest is near 0
where one camera explains every sample (the DLT's algebraic residual). The speed score correlates
the log image speed with the log 3D speed.
"""

from __future__ import annotations

import numpy as np

from .. import native
from ..pair.prior import (
    MAX_GRID,
    MIN_SEGMENT,
    PRODUCTS,
    SPEED_PAIRS,
    Grid,
    ShiftScores,
    cross_sums,
    grid,
    high_passed,
    normaliser,
    scored,
    segments,
    signals,
    smoothed,
)
from .trajectory3d import Trajectory3D

# Products X_c X_d of homogeneous 3D points, c <= d.
PRODUCTS_3D = tuple((c, d) for c in range(4) for d in range(c, 4))
# Camera product p with trajectory product q at 6 q + p, then the speed's sums.
PAIRS_3D = [(p, q) for q in range(len(PRODUCTS_3D)) for p in range(6)] + [(6 + a, 10 + b) for a, b in SPEED_PAIRS]
OVERLAP = 6 * PRODUCTS_3D.index((3, 3)) + PRODUCTS.index((2, 2))  # the sums of 1 * 1: samples in the overlap
NOISE = 1e-3  # relative size of a negative eigenvalue taken for rounding
MIN_SPEED_SHARE = 0.02  # of the median 3D speed, added before the logarithm


def trajectory_grid(trajectory: Trajectory3D, run: tuple[float, float], unit: float, normalise,
                    min_speed: float) -> Grid | None:
    """One run of the trajectory at the multiples of unit inside it (None: fewer than 3 points)."""
    first, last = int(np.ceil(run[0] / unit)), int(np.floor(run[1] / unit))
    if last - first < 2:
        return None
    at = np.arange(first, last + 1) * unit
    X, valid = trajectory.position(at)
    valid = valid.astype(float)
    points = np.column_stack([normalise(X), np.ones(len(at))]) * valid[:, None]
    speed_valid = valid.copy()
    speed = np.log(np.linalg.norm(trajectory.velocity(at), axis=1) + min_speed) * speed_valid
    return Grid(first, points, valid, high_passed(speed, speed_valid), speed_valid)


def camera_matrices(sums: np.ndarray) -> np.ndarray:
    """The 12x12 moment matrices of the DLT rows at every lag, (lags, 12, 12): entry (4m + n,
    4m' + n') is sum (delta_mm' |x|^2 - x_m x_m') X_n X_n'."""
    lags = sums.shape[1]
    image = np.zeros((3, 3, 4, 4, lags))
    for q, (c, d) in enumerate(PRODUCTS_3D):
        for p, (a, b) in enumerate(PRODUCTS):
            value = sums[6 * q + p]
            for i, j in {(a, b), (b, a)}:
                for k, l in {(c, d), (d, c)}:
                    image[i, j, k, l] = value
    squared = image[0, 0] + image[1, 1] + image[2, 2]  # sum |x|^2 X_n X_n'
    m = -image
    for i in range(3):
        m[i, i] += squared
    return np.ascontiguousarray(m.transpose(4, 0, 2, 1, 3).reshape(lags, 12, 12))


class TrajectoryPrior:
    """The prior of one camera (its samples as one track, undistorted) against a trajectory: the
    camera's grids built once, the scores at any rho (log units per camera frame) where at least
    min_overlap camera frames, and min_share of the frames the camera's segments span, meet the
    trajectory."""

    def __init__(self, track: np.ndarray, trajectory: Trajectory3D, min_overlap: float, min_share: float = 0.0,
                 max_gap: float = 8.0):
        self.trajectory, self.max_gap = trajectory, max_gap
        self.pieces = [smoothed(s) for s in segments(track)]
        self.runs = trajectory.runs(min_samples=MIN_SEGMENT // 3)
        self.span1 = sum(s[-1, 0] - s[0, 0] for s in self.pieces)
        self.span2 = sum(b - a for a, b in self.runs)
        self.min_overlap = max(min_overlap, min_share * self.span1)
        self.normalise1 = normaliser(track[:, 1:3])
        self.normalise2 = normaliser(trajectory.points)
        speeds = np.linalg.norm(np.diff(trajectory.points, axis=0), axis=1) / np.diff(trajectory.samples)
        self.min_speed = max(MIN_SPEED_SHARE * float(np.median(speeds)), 1e-300)  # > 0 for a log that never moves
        self._grids1: dict[int, list[Grid]] = {}

    def grids1(self, step: int) -> list[Grid]:
        if step not in self._grids1:
            self._grids1[step] = [g for s in self.pieces if (g := grid(s, step, self.max_gap * step, self.normalise1))]
        return self._grids1[step]

    def scores(self, rho: float, min_step: int = 1) -> ShiftScores | None:
        """The scores at every shift (log units) with the overlap (None: none), on a grid of at
        least min_step camera frames."""
        step = max(min_step, int(np.ceil(max(self.span1, self.span2 / rho) / MAX_GRID)))
        grids2 = [g for run in self.runs if (g := trajectory_grid(self.trajectory, run, step * rho, self.normalise2,
                                                                     self.min_speed))]
        parts = []
        for g1 in self.grids1(step):
            s1 = signals(g1)
            for g2 in grids2:
                parts.append((g2.first - (g1.first + len(g1.valid) - 1),
                              cross_sums(s1, signals(g2, PRODUCTS_3D), PAIRS_3D)))
        return scored(parts, OVERLAP, 6 * len(PRODUCTS_3D), step, rho, self.min_overlap, _geometric)


def _geometric(sums: np.ndarray) -> np.ndarray:
    """Minus the smallest over the second smallest eigenvalue of the moment matrices."""
    if sums.shape[1] == 0:
        return np.zeros(0)
    matrices = camera_matrices(sums) / sums[OVERLAP][:, None, None]
    eigen = native.smallest_eigenvalues(matrices)
    score = -eigen[:, 0] / np.maximum(eigen[:, 1], 1e-300)
    # A sum of positive semi-definite terms: a clearly negative eigenvalue is the FFT's rounding
    # at a small overlap, no evidence.
    return np.where(eigen[:, 0] > -NOISE * np.abs(eigen[:, 1]), np.minimum(score, 0.0), -np.inf)
