"""The paper's iterative synchronization (Albl et al. 2017, Algorithm 1), exactly as published.

From an integer shift j, RANSAC runs with interpolation distances +d and -d, d = 2^p; the
direction with more inliers is kept. A step is accepted when the inlier count grows: j moves by
the rounded estimate. Otherwise p grows, wrapping from p_max back to p_min. The walk stops when
more than p_max steps in a row were skipped, or after k_max steps. The result is the last accepted
estimate, j + dbeta at that step (sub-frame).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..assess import convergence_reasons
from ..geometry.robust import Estimate, ransac, ransac_options
from ..tracks.container import Tracks
from ..tracks.curve import TrackCurve, correspondences
from .options import SyncOptions
from .prepare import PreparedPair
from .solution import Solution

# The walk's RANSACs give an inlier count and a step, not the final model. Far from the true shift
# (5 % inliers) every one runs to its cap and scores models about as poor as the best, so the cap
# and the early-rejection test of the scoring set the walk's time. `python benchmark/walk.py` (the
# same scenes walked with each setting; 10k samples; the 9-point solver): 500 iterations at 0.9999
# confidence with 3-sigma rejection against 200 at 0.99 with 2 sigmas recover 70 against 71 % of
# 100 scenes with |shift| <= 40, 30 against 30 % of 50 with 40-50, 66 against 56 % of 50 with
# 30 % outliers, in 0.35-0.38 of the time.
WALK_ITERATIONS = 200
WALK_CONFIDENCE = 0.99
WALK_REJECTION_SIGMAS = 2.0
WALK_RANSAC = dict(max_iterations=WALK_ITERATIONS, confidence=WALK_CONFIDENCE, rejection_sigmas=WALK_REJECTION_SIGMAS,
                   local_optimization=False)


@dataclass
class TraceStep:
    """One RANSAC of the walk."""

    step: int  # index of the walk step (two RANSACs, +d and -d, per step)
    d: float  # signed interpolation distance
    j: int  # integer shift the correspondences were built at
    inliers: int
    beta: float  # estimated shift, frames of camera 2
    chosen: bool  # this direction had more inliers at its step
    accepted: bool  # the step was accepted (j moved)


@dataclass
class IterativeResult:
    beta: float
    estimate: Estimate | None  # the last accepted RANSAC
    trace: list[TraceStep] = field(default_factory=list)
    n_ransac: int = 0
    converged: bool = False  # stopped by skipped > p_max rather than k_max


def iterative_sync(cam1: Tracks, curves: list[TrackCurve], options: SyncOptions, *,
                   max_correspondences: int = 2000, ransac_settings: dict | None = None,
                   progress=None) -> IterativeResult:
    """Algorithm 1 on camera 1's tracks and camera 2's interpolated track curves, with resolved
    options (the walk's own, and the model, rho, threshold, error and seed).

    Each RANSAC sees every k-th sample of camera 1, k fixed for the walk so that camera 1 gives at
    most max_correspondences: inlier counts stay proportional to the overlap, as in the paper. The
    walk's RANSACs are plain (WALK_RANSAC: no local optimisation), as published; the Walk strategy
    refines the end. ransac_settings: other RansacOptions fields for them."""
    walk, rho, threshold, error, seed = options.walk, options.rho, options.threshold, options.error, options.seed
    settings = WALK_RANSAC if ransac_settings is None else ransac_settings
    p_min, p_max, k_max, beta0 = walk.p_min, walk.p_max, walk.k_max, walk.beta0
    thinned = cam1.every(max(1, -(-cam1.n_samples // max_correspondences)))
    j = int(round(beta0))
    result = IterativeResult(beta=float(beta0), estimate=None)
    best_inliers, p, skipped = -1, p_min, 0
    for k in range(k_max):
        d = 2.0**p
        runs = []
        for direction in (1, -1):
            data = correspondences(thinned, curves, j, rho, direction * d)
            runs.append(ransac(data, solver=walk.solver, beta0=j, d=direction * d, error=error,
                               options=ransac_options(threshold=threshold, seed=seed + result.n_ransac, **settings)))
            result.n_ransac += 1
        chosen = max(runs, key=lambda e: e.n_inliers)
        accepted = chosen.n_inliers > best_inliers and chosen.matrix is not None
        for run in runs:
            result.trace.append(TraceStep(k, run.d, j, run.n_inliers, run.beta, run is chosen, accepted and run is chosen))
        if progress is not None:
            progress(k, chosen)
        if accepted:
            best_inliers = chosen.n_inliers
            result.beta = chosen.beta  # j + dbeta: the sub-frame estimate of this step
            result.estimate = chosen
            j += int(round(chosen.dbeta))
            skipped = 0
            if walk.reset_on_accept:
                p = p_min
        else:
            skipped += 1
            if skipped > p_max:
                result.converged = True
                break
            p = p + 1 if p < p_max else p_min
    return result


class Walk:
    """method="iterative": Algorithm 1 from beta0 at the fixed rho, then one RANSAC with local
    optimisation linearised at the estimate for the sub-frame shift."""

    def __init__(self, pair: PreparedPair, options: SyncOptions):
        self.pair, self.options = pair, options
        self.result: IterativeResult | None = None

    def estimate(self, progress=None) -> tuple[Solution, IterativeResult]:
        o = self.options
        walk = iterative_sync(self.pair.cam1, self.pair.curves, o,
                              progress=None if progress is None else lambda k, _: progress(k + 1, o.walk.k_max))
        self.result = walk
        reasons = convergence_reasons(walk.converged, o.walk.k_max)
        matrix = None if walk.estimate is None else walk.estimate.matrix
        return Solution(matrix, walk.beta, o.rho, walk.n_ransac, reasons=reasons), walk

    def refine(self, solution: Solution) -> Solution:
        o, final = self.options, self.result.estimate
        if final is None:
            return solution
        data = correspondences(self.pair.cam1, self.pair.curves, solution.beta, o.rho, 1.0)
        refined = ransac(data, solver=o.solver, beta0=solution.beta, d=1.0, error=o.error,
                         options=ransac_options(threshold=o.threshold, seed=o.seed + solution.n_ransac))
        n_ransac = solution.n_ransac + 1
        # The refinement linearises at the estimate; a correction beyond a frame, or a tenth fewer
        # inliers, means the walk had not converged, and the walk's own answer stands. (Ratios:
        # the walk saw every k-th sample, the refinement sees them all.)
        if (refined.matrix is not None and abs(refined.dbeta) < 1.0
                and refined.inlier_ratio >= final.inlier_ratio * 0.9):
            return Solution(refined.matrix, refined.beta, o.rho, n_ransac, reasons=solution.reasons)
        return Solution(solution.matrix, solution.beta, o.rho, n_ransac, reasons=solution.reasons)
