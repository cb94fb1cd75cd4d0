"""Baselines the paper and camsync are compared with.

exhaustive_search (Stein 1999; Tresadern & Reid 2009 style): every shift on a grid over the whole
range, a classical RANSAC (no time shift) at each, the shift with the most inliers, then a local
refinement with the time-shift solver. The cost is O(range / step) RANSACs: the baseline that
method="auto" (O(range / d) short RANSACs) has to beat.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .estimate import CLASSICAL_SOLVER, DEFAULT_SOLVER, DEFAULT_THRESHOLD, check_model, ransac
from .search import shift_range
from .tracks import Tracks, correspondences, trajectories


@dataclass
class ExhaustiveResult:
    beta: float
    matrix: np.ndarray | None
    n_inliers: int
    scores: np.ndarray  # (shift, inliers) per grid point
    n_ransac: int


def exhaustive_search(cam1, cam2, *, model: str = "F", rho: float = 1.0, step: float = 1.0,
                      threshold: float | None = None, iterations: int = 200, max_correspondences: int = 1000,
                      min_overlap: int = 30, seed: int = 0) -> ExhaustiveResult:
    """Best shift on a grid of `step` frames by the inliers of a classical RANSAC, refined with d = 1."""
    model = check_model(model)
    threshold = threshold or DEFAULT_THRESHOLD[model]
    cam1, cam2 = Tracks.coerce(cam1, "cam1"), Tracks.coerce(cam2, "cam2")
    trajectory = trajectories(cam2)
    low, high = shift_range(cam1, trajectory, rho)
    scores, best, n_ransac = [], None, 0
    for k, shift in enumerate(np.arange(np.ceil(low), high, step)):
        data = correspondences(cam1, trajectory, float(shift), rho, 1.0)
        if len(data) < min_overlap:
            continue
        e = ransac(data.subset(max_correspondences), model=model, solver=CLASSICAL_SOLVER[model], beta0=float(shift),
                   d=1.0, threshold=threshold, seed=seed + k, max_iterations=iterations, local_optimization=False)
        n_ransac += 1
        # Inliers over the whole overlap, as the subset saw them.
        inliers = e.inlier_ratio * len(data)
        scores.append((float(shift), inliers))
        if best is None or inliers > best[1]:
            best = (float(shift), inliers)
    if best is None:
        return ExhaustiveResult(0.0, None, 0, np.zeros((0, 2)), n_ransac)
    data = correspondences(cam1, trajectory, best[0], rho, 1.0)
    refined = ransac(data, model=model, solver=DEFAULT_SOLVER[model], beta0=best[0], d=1.0, threshold=threshold,
                     seed=seed, max_iterations=2000)
    n_ransac += 1
    beta = refined.beta if refined.matrix is not None and abs(refined.dbeta) <= step else best[0]
    return ExhaustiveResult(beta, refined.matrix, refined.n_inliers, np.array(scores), n_ransac)
